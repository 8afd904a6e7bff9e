# push_sweep.mk: the push-recovery sweep tool (host only: it runs the ODE simulation).
PUSH_SWEEP_BIN := $(BUILD)/bin/push_sweep
ifeq ($(IS_HOST),1)
$(eval $(call program,$(PUSH_SWEEP_BIN),$(BUILD)/obj/tools/push_sweep/push_sweep_main.o $(LIB_SIM_HOST) $(LIB_FW_APP) $(STACK_LIBS),$(SIM_LIBS)))
TEST_SCRIPT_DEPS += $(PUSH_SWEEP_BIN)
endif
SCRIPT_TESTS += tests/sim_host/balance/push_sweep_test.sh
$(call obj_of,tools/push_sweep/push_sweep_main.cc): | $(CLI11_LINK)
