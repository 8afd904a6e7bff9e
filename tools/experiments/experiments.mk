# experiments.mk: the reduced-model experiments tool (thesis Fig. 5.1, 6.1, 5.9) and `make experiments`.
# The experiment code is an archive so tests can link it (TEST_DEPS) without duplicate objects.
EXPERIMENT_SRCS := $(filter-out tools/experiments/experiments_main.cc,$(wildcard tools/experiments/*.cc))
LIB_EXPERIMENTS := $(BUILD)/lib/libexperiments.a
EXPERIMENTS_BIN := $(BUILD)/bin/experiments
EXPERIMENTS_OUT ?= $(BUILD)/experiments

$(LIB_EXPERIMENTS): $(call obj_of,$(EXPERIMENT_SRCS))

$(EXPERIMENTS_BIN): $(BUILD)/obj/tools/experiments/experiments_main.o $(LIB_EXPERIMENTS) $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $< $(LIB_EXPERIMENTS) $(STACK_LIBS)

PROGRAMS += $(if $(IS_HOST),$(EXPERIMENTS_BIN))

# `make experiments`: every experiment at full resolution, CSV + PNG into EXPERIMENTS_OUT, one
# summary line each; fails when an experiment fails.
.PHONY: experiments
experiments: $(EXPERIMENTS_BIN)
	$(Q)$(if $(IS_HOST),,echo 'experiments: host only' >&2; exit 2;)
	$(Q)$(EXPERIMENTS_BIN) --out $(EXPERIMENTS_OUT) --plot tools/experiments/plot_experiments.py
