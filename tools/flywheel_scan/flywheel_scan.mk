# flywheel_scan.mk: `make flywheel-scan`: the largest one-foot pelvis push recovered per direction
# with --middle off and flywheel (tools/flywheel_scan/flywheel_push_scan.sh; about 10 min, not in
# make test). `make flywheel-plot`: the angular momentum / torso lean figure of one push for
# firmware/behaviour/README.md.
.PHONY: flywheel-scan flywheel-plot
flywheel-scan: $(SIM_BIN)
	$(Q)BUILD=$(BUILD) tools/flywheel_scan/flywheel_push_scan.sh
flywheel-plot: $(SIM_BIN)
	$(Q)BUILD=$(BUILD) tools/flywheel_scan/flywheel_plot.sh
