# recovery_sweep.mk: the standing push map with and without recovery steps (issue 15 item 4;
# firmware/walking/README.md "Recovery steps while standing"): not in make test.
#   make sweep-push-map-recovery   64 jobs (off / placement x 4 directions x 60-200 N s)
.PHONY: sweep-push-map-recovery
sweep-push-map-recovery: $(SIM_BIN)
	$(Q)$(SWEEP) run tools/sweep/examples/push_map_stand_recovery.sweep --out $(SWEEP_OUT)/push_map_stand_recovery
	$(Q)$(SWEEP) aggregate $(SWEEP_OUT)/push_map_stand_recovery
