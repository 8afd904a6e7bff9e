# model_gen.mk: the URDF -> C++ model generator $(MODEL_GEN), a host tool (also under CROSS=).
# The variables it is used through (MODEL_GEN, ROBOT, ROBOT_HEADER) are in firmware/model/model.mk.

MODEL_GEN_SRCS := $(sort $(wildcard tools/model_gen/*.cc))
MODEL_GEN_OBJS := $(patsubst %.cc,$(HOST_BUILD)/obj/%.o,$(MODEL_GEN_SRCS))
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

PROGRAMS += $(MODEL_GEN)
