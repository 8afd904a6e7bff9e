# timing.mk: fw-timing (per-tick instruction counts under callgrind, host only), `make timing`
# and `make size` (static footprint of the controller's state, host and aarch64).
TIMING_BIN := $(BUILD)/bin/fw-timing
TIMING_LIB_OBJS := $(call obj_of,tools/timing/callgrind_dump.cc tools/timing/callgrind_sink.cc tools/timing/planner_cases.cc \
  tools/timing/ik_cases.cc tools/timing/timing_report.cc)
LIB_TIMING := $(BUILD)/lib/libtiming.a
$(LIB_TIMING): $(TIMING_LIB_OBJS)

ifeq ($(IS_HOST),1)
$(eval $(call program,$(TIMING_BIN),$(BUILD)/obj/tools/timing/timing_main.o $(LIB_TIMING) $(LIB_REPLAY) $(LIB_FW_APP) $(STACK_LIBS)))
endif

.PHONY: timing
ifeq ($(IS_HOST),1)
timing: $(SETUP_STAMP) $(TIMING_BIN) $(SIM_BIN)
	$(Q)BUILD=$(BUILD) tools/timing/run_timing.sh $(TIMING_ARGS)
else
timing:
	$(Q)echo 'timing: runs on the host (valgrind); make timing without CROSS=' >&2; exit 2
endif

# make size: .fw_state of fw-robot and the size manifest, for the host and aarch64 (the aarch64
# half is built by a sub-make; nothing is run, everything is read with nm).
SIZE_MANIFEST_O := $(BUILD)/obj/tools/timing/size_manifest.o
SIZE_CROSS := aarch64-linux-gnu-
.PHONY: size size-artifacts
size-artifacts: $(BUILD)/bin/fw-robot $(SIZE_MANIFEST_O)
ifeq ($(IS_HOST),1)
size: $(SETUP_STAMP) size-artifacts
	$(Q)$(MAKE) CROSS=$(SIZE_CROSS) size-artifacts
	$(Q)$(PYTHON) tools/timing/size_report.py \
	  --target host $(BUILD)/bin/fw-robot $(SIZE_MANIFEST_O) nm \
	  --target aarch64 build/$(patsubst %-,%,$(SIZE_CROSS))/bin/fw-robot \
	    build/$(patsubst %-,%,$(SIZE_CROSS))/obj/tools/timing/size_manifest.o $(SIZE_CROSS)nm
else
size:
	$(Q)echo 'size: run it without CROSS= (it reports the host and aarch64 builds)' >&2; exit 2
endif
$(call obj_of,tools/timing/timing_main.cc): | $(CLI11_LINK)
