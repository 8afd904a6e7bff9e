# sweep.mk: simulation sweeps (tools/sweep/): the basin-cell job program, the sweep tests, and
#   make sweep-push-map      the standing push map (8 directions x 10 impulses) on all cores
#   make sweep-push-map-walk the walking push map per push time (192 jobs)
#   make sweep-push-compare  the same map checked against push_sweep (same numbers)
#   make sweep-basin         the Fig. 6.1 basin map (forward gait, both strategies) as 820 jobs,
#                            checked cell by cell against `experiments --only basins`
#   make sweep-slurm-test    a one-node Slurm cluster on localhost (as root) runs a small array
SWEEP := $(PYTHON) tools/sweep/sweep.py
SWEEP_OUT ?= $(BUILD)/sweep
BASIN_CELL_BIN := $(BUILD)/bin/basin-cell
ifeq ($(IS_HOST),1)
$(BASIN_CELL_BIN): $(BUILD)/obj/tools/sweep/basin_cell_main.o $(LIB_EXPERIMENTS) $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $< $(LIB_EXPERIMENTS) $(STACK_LIBS)
PROGRAMS += $(BASIN_CELL_BIN)
TEST_SCRIPT_DEPS += $(BASIN_CELL_BIN) $(SIM_BIN) $(PUSH_SWEEP_BIN)
SCRIPT_TESTS += tests/tools/sweep/sweep_unit_test.py tests/tools/sweep/sweep_parallel_test.sh
endif
$(call obj_of,tools/sweep/basin_cell_main.cc): | $(CLI11_LINK)

.PHONY: sweep-push-map sweep-push-map-walk sweep-push-compare sweep-basin sweep-slurm-test
sweep-push-map: $(SIM_BIN)
	$(Q)$(SWEEP) run tools/sweep/examples/push_map_stand.sweep --out $(SWEEP_OUT)/push_map_stand
	$(Q)$(SWEEP) aggregate $(SWEEP_OUT)/push_map_stand
sweep-push-map-walk: $(SIM_BIN)
	$(Q)$(SWEEP) run tools/sweep/examples/push_map_walk.sweep --out $(SWEEP_OUT)/push_map_walk
	$(Q)$(SWEEP) aggregate $(SWEEP_OUT)/push_map_walk
sweep-push-compare: sweep-push-map $(PUSH_SWEEP_BIN)
	$(Q)$(PYTHON) tools/sweep/compare_push_sweep.py $(SWEEP_OUT)/push_map_stand
sweep-basin: $(BASIN_CELL_BIN) $(EXPERIMENTS_BIN)
	$(Q)$(SWEEP) run tools/sweep/examples/basin_x_both.sweep --out $(SWEEP_OUT)/basin_x_both
	$(Q)$(SWEEP) aggregate $(SWEEP_OUT)/basin_x_both
	$(Q)$(EXPERIMENTS_BIN) --only basins --out $(SWEEP_OUT)/basin_experiment >/dev/null
	$(Q)$(PYTHON) tools/sweep/compare_basin.py $(SWEEP_OUT)/basin_x_both $(SWEEP_OUT)/basin_experiment/basin_x_both.csv
sweep-slurm-test: $(SIM_BIN)
	$(Q)tests/tools/sweep/slurm_array_test.sh
