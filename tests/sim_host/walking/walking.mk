# walking.mk: the walking scenarios run the ODE simulation (host only). `make test` runs the
# short ones; `make walk-tests` the long ones (20 m, turning, sidestepping, speeds, terrain) and
# prints their figures.
HOST_ONLY_TESTS += test_sim_host_walking
TEST_DEPS_test_sim_host_walking += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_walking += $(SIM_LIBS)

.PHONY: walk-tests
ifeq ($(IS_HOST),1)
walk-tests: $(BUILD)/bin/test_sim_host_walking
	$(Q)FW_WALK_LONG=1 $(BUILD)/bin/test_sim_host_walking --gtest_filter='WalkLong*'
else
walk-tests:
	$(Q)echo 'walk-tests: the simulation runs on the host only' >&2; exit 2
endif
