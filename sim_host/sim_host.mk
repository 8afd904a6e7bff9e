# sim_host.mk: the host simulation program (build/host/bin/sim, host only) and `make sim`.
#
#   make sim                    set up, build and run the default scenario headless
#   make sim SIM_ARGS='--scenario stairs --duration 5'   other options (see sim --help)

# The default robot description is the one the firmware model is generated from.
$(BUILD)/obj/sim_host/lockstep_runner.o: EXTRA_CXXFLAGS += -DFW_SIM_DEFAULT_URDF='"$(abspath $(ROBOT))"' \
  -DFW_SIM_DEFAULT_CONFIG='"$(abspath firmware/app/config/atlas_v5.conf)"'

SIM_BIN := $(HOST_BUILD)/bin/sim
SIM_LOG_DIR := $(HOST_BUILD)/sim
# Default: the full stack (estimator -> balance -> ID QP -> joint law -> CAN -> ODE) standing
# 10 s with a 40 N s forward push at the pelvis at t = 5 s.
# Snapshot strip of the default run (tools/viewer/snapshots.py): around the push.
SNAPSHOT_ARGS ?= --times 0,5.05,5.2,5.35,5.5,5.7,6,8
SIM_ARGS ?= --scenario stand --duration 10 --push t=5,body=pelvis,fx=400,fy=0,fz=0,dur=0.1

ifeq ($(IS_HOST),1)
$(eval $(call program,$(SIM_BIN),$(BUILD)/obj/sim_host/sim_main.o $(LIB_SIM_HOST) $(LIB_FW_APP) $(STACK_LIBS),$(SIM_LIBS)))
endif

.PHONY: sim
ifeq ($(IS_HOST),1)
sim: $(SETUP_STAMP) $(SIM_BIN)
	$(Q)mkdir -p $(SIM_LOG_DIR)
	$(Q)$(SIM_BIN) --log $(SIM_LOG_DIR)/default.csv --replay-out $(SIM_LOG_DIR)/default.replay.json $(SIM_ARGS)
	$(Q)$(PYTHON) tools/plot/plot_sim.py $(SIM_LOG_DIR)/default.csv
	$(Q)$(PYTHON) tools/viewer/snapshots.py $(SIM_LOG_DIR)/default.replay.json --viewer $(VIEWER_DIR) \
	  --out $(SIM_LOG_DIR)/default_snapshots.png $(SNAPSHOT_ARGS)
	$(Q)echo "replay page: file://$(abspath $(VIEWER_DIR))/index.html (open $(SIM_LOG_DIR)/default.replay.json with its" \
	  "file button, or: $(PYTHON) -m http.server -d build & open" \
	  "http://localhost:8000/host/viewer/index.html?replay=../sim/default.replay.json)"
else
sim:
	$(Q)echo 'sim: the simulation runs on the host only (make sim without CROSS=)' >&2; exit 2
endif
