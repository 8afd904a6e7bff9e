# manipulation.mk: `make reach-grid`: the reach workspace grid of both hands (120 closed-loop runs
# of sim --scenario reach, about 15 minutes on 2 cores; not part of make test), its CSV and figure
# in build/host/reach_grid/. REACH_GRID_ARGS='--quick' runs one height.
REACH_GRID_DIR := $(HOST_BUILD)/reach_grid
REACH_GRID_ARGS ?=
.PHONY: reach-grid
ifeq ($(IS_HOST),1)
reach-grid: $(SETUP_STAMP) $(SIM_BIN)
	$(Q)$(PYTHON) tools/manipulation/reach_grid.py $(SIM_BIN) $(REACH_GRID_DIR) --jobs $(JOBS) $(REACH_GRID_ARGS)
else
reach-grid:
	$(Q)echo 'reach-grid: runs the simulation on the host only (without CROSS=)' >&2; exit 2
endif
