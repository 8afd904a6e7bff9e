# plot.mk: the log plot tool's script test (host: it runs the sim to make a log).
SCRIPT_TESTS += tests/tools/plot_sim_test.sh
SCRIPT_TESTS += tests/tools/plot_walk_test.sh
SCRIPT_TESTS += tests/tools/plot_model_error_test.sh

# make model-error-fig: thesis Fig. 6.3 (6.2.3): an error-free and an erroneous stand (plant hands
# 3.5 kg heavier than the model, left knee +10 N m command / -10 N m sensor), the Eq. 6.4
# compensation from 7.2 s in both, and the figure (build/host/model_error/fig6_3.png).
MODEL_ERROR_DIR := $(HOST_BUILD)/model_error
MODEL_ERROR_SIM := --scenario stand --duration 12 --force-comp off --model-error-comp on --model-error-comp-start 7.2 --quiet
.PHONY: model-error-fig
model-error-fig: $(SETUP_STAMP) $(HOST_BUILD)/bin/sim
	$(Q)mkdir -p $(MODEL_ERROR_DIR)
	$(Q)$(HOST_BUILD)/bin/sim $(MODEL_ERROR_SIM) --log $(MODEL_ERROR_DIR)/error_free.csv
	$(Q)$(HOST_BUILD)/bin/sim $(MODEL_ERROR_SIM) --mass-add l_hand=1.75 --mass-add r_hand=1.75 \
	  --torque-offset l_leg_kny=10 --torque-sensor-offset l_leg_kny=-10 --log $(MODEL_ERROR_DIR)/fig6_3.csv
	$(Q)$(PYTHON) tools/plot/plot_model_error.py $(MODEL_ERROR_DIR)/fig6_3.csv \
	  --reference $(MODEL_ERROR_DIR)/error_free.csv --start 7.2 --out $(MODEL_ERROR_DIR)/fig6_3.png
