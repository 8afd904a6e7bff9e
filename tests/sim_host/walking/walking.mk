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

# The Fig. 6.1 comparison on the full robot (not in make test: 256 walks of 9 s, minutes on 2
# cores): pushes x strategies, table and plot into build/walk_push_grid (firmware/walking/README.md).
.PHONY: walk-push-grid
ifeq ($(IS_HOST),1)
walk-push-grid: $(BUILD)/bin/sim
	$(Q)/usr/bin/python3 tools/walk_push_grid/walk_push_grid.py --sim $(BUILD)/bin/sim --out $(BUILD)/walk_push_grid -j 2
else
walk-push-grid:
	$(Q)echo 'walk-push-grid: the simulation runs on the host only' >&2; exit 2
endif
