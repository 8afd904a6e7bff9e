# timing.mk: fw-timing (per-tick instruction counts under callgrind, host only), `make timing`
# and `make size` (static footprint of the controller's state, host and aarch64).
TIMING_BIN := $(HOST_BUILD)/bin/fw-timing
TIMING_LIB_OBJS := $(call obj_of,tools/timing/callgrind_dump.cc tools/timing/callgrind_sink.cc \
  tools/timing/timing_report.cc)
LIB_TIMING := $(BUILD)/lib/libtiming.a
$(LIB_TIMING): $(TIMING_LIB_OBJS)

ifeq ($(IS_HOST),1)
$(TIMING_BIN): $(BUILD)/obj/tools/timing/timing_main.o $(LIB_TIMING) $(LIB_REPLAY) $$(LIB_FW_APP) $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $< $(LIB_TIMING) $(LIB_REPLAY) $(LIB_FW_APP) $(STACK_LIBS)
PROGRAMS += $(TIMING_BIN)
endif

.PHONY: timing
ifeq ($(IS_HOST),1)
timing: $(SETUP_STAMP) $(TIMING_BIN) $$(SIM_BIN)
	$(Q)BUILD=$(BUILD) tools/timing/run_timing.sh $(TIMING_ARGS)
else
timing:
	$(Q)echo 'timing: runs on the host (valgrind); make timing without CROSS=' >&2; exit 2
endif
