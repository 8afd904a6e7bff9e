# delay_comp.mk: make delay-comp-fig: the fixed-delay compensation figure (thesis 6.2.4, issue
# 21; not in make test): largest standing pelvis push recovered with no delay, with a command
# latency of DELAY_COMP_LATENCY ticks uncompensated and compensated, standing oscillation and
# walking CoM tracking and foot placement per latency
# (build/host/delay_comp/delay_comp.png, push.csv, standing.csv). About 15 CPU minutes.
DELAY_COMP_DIR := $(HOST_BUILD)/delay_comp
DELAY_COMP_LATENCY ?= 2,8
.PHONY: delay-comp-fig
delay-comp-fig: $(SETUP_STAMP) $(HOST_BUILD)/bin/sim
	$(Q)$(PYTHON) tools/delay_comp/delay_comp_fig.py --sim $(HOST_BUILD)/bin/sim --latency $(DELAY_COMP_LATENCY) --walk-latency 1,2,4,8 \
	  --out $(DELAY_COMP_DIR) --jobs $(JOBS)
