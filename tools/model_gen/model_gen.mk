# model_gen.mk: the URDF -> C++ model generator (a host tool, also under CROSS=) and the robot header.
#
#   make ROBOT=path/to/robot.urdf     builds everything against another robot
# The header for ROBOT is $(BUILD)/gen/robot_model.h (`#include "gen/robot_model.h"`, namespace
# fw::robot::<robot name>, alias fw::RobotModel). It is regenerated when the URDF, the generator
# or the ROBOT choice changes, and rewritten only when its bytes change.

ROBOT ?= firmware/robot/atlas_v5.urdf
ifeq ($(wildcard $(ROBOT)),)
  $(error ROBOT=$(ROBOT): no such file)
endif

MODEL_GEN_SRCS := $(sort $(wildcard tools/model_gen/*.cc))
MODEL_GEN_OBJS := $(patsubst %.cc,$(HOST_BUILD)/obj/%.o,$(MODEL_GEN_SRCS))
MODEL_GEN := $(HOST_BUILD)/bin/model-gen
MODEL_GEN_LIBS := -lurdfdom_model -ltinyxml

# Always the host compiler: the generator runs on the build machine.
$(MODEL_GEN_OBJS): $(HOST_BUILD)/obj/tools/model_gen/%.o: tools/model_gen/%.cc | $(SETUP_STAMP)
	$(call msg,HOSTCXX,$<)
	$(Q)mkdir -p $(@D) && $(HOST_CXX) -I. -isystem $(EIGEN_INC) -MMD -MP $(HOST_CXXFLAGS) -c $< -o $@
$(MODEL_GEN): $(MODEL_GEN_OBJS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(HOST_CXX) -o $@ $^ $(MODEL_GEN_LIBS)
ifneq ($(CROSS),)
  -include $(wildcard $(HOST_BUILD)/obj/tools/model_gen/*.d)
endif

# Generated headers live under $(BUILD)/gen and are included as "gen/...".
GEN_DIR := $(BUILD)/gen
CPPFLAGS += -I$(BUILD)
ROBOT_HEADER := $(GEN_DIR)/robot_model.h
ROBOT_STAMP := $(GEN_DIR)/robot_model.stamp
ROBOT_CHOICE := $(GEN_DIR)/robot_choice.txt

.PHONY: model-gen-force
$(ROBOT_CHOICE): model-gen-force
	$(Q)mkdir -p $(@D) && printf '%s\n' '$(abspath $(ROBOT))' > $@.new && \
	  { cmp -s $@.new $@ && rm -f $@.new || mv -f $@.new $@; }
$(ROBOT_STAMP): $(ROBOT_CHOICE) $(ROBOT) $(MODEL_GEN)
	$(call msg,GEN,$(ROBOT_HEADER) ($(ROBOT)))
	$(Q)$(MODEL_GEN) --urdf $(ROBOT) --out $(ROBOT_HEADER) --default-alias
	$(Q)touch $@
$(ROBOT_HEADER): $(ROBOT_STAMP) ;

# Every object that may include a generated header waits for it on a clean build (order-only;
# afterwards the compiler's .d files carry the real dependency).
MODEL_GEN_USERS := $(call obj_of,$(filter-out tools/model_gen/%,$(call find_cc,firmware hal drivers sim_host tests tools)))
$(MODEL_GEN_USERS): | $(ROBOT_HEADER)

PROGRAMS += $(MODEL_GEN)
