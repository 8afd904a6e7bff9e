# model.mk: the robot the firmware is built for and its generated compile-time model header.
#
#   make ROBOT=path/to/robot.urdf     builds everything against another robot
# The header for ROBOT is $(BUILD)/gen/robot_model.h (`#include "gen/robot_model.h"`, namespace
# fw::robot::<robot name>, alias fw::RobotModel), made by the host tool $(MODEL_GEN)
# (tools/model_gen/model_gen.mk builds it). It is regenerated when the URDF, the generator or the
# ROBOT choice changes, and rewritten only when its bytes change.

# ROBOT, MODEL_GEN, GEN_DIR and ROBOT_HEADER are defined in the top-level Makefile, so every
# fragment can name them whatever the include order.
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
# afterwards the compiler's .d files carry the real dependency). The generator's own objects are
# excluded (they are built with the host compiler into $(HOST_BUILD)).
MODEL_GEN_USERS := $(call obj_of,$(filter-out tools/model_gen/%,$(call find_cc,firmware hal drivers sim_host tests tools)))
$(MODEL_GEN_USERS): | $(ROBOT_HEADER)
