# vcan_bench.mk: the vcan bench: the actuator/sensor emulator (the device library of
# sim_host/devices/ over a one-joint plant per actuator) and the checker (host tools), the
# user-mode Linux boot, and `make vcan-bench`, which also runs inside `make test` (host only).
VCAN_EMULATOR_BIN := $(HOST_BUILD)/bin/vcan-emulator
VCAN_CHECK_BIN := $(HOST_BUILD)/bin/vcan-bench-check
VCAN_BENCH_LIB_OBJS := $(call obj_of,tools/vcan_bench/one_joint_plant.cc tools/vcan_bench/emulator.cc)
LIB_VCAN_BENCH := $(BUILD)/lib/libvcan_bench.a
# The archive carries the device library it is built on, so its users link one archive.
$(LIB_VCAN_BENCH): $(VCAN_BENCH_LIB_OBJS) $(SIM_DEVICES_OBJS)

ifeq ($(IS_HOST),1)
$(eval $(call program,$(VCAN_EMULATOR_BIN),$(BUILD)/obj/tools/vcan_bench/vcan_emulator_main.o $(LIB_VCAN_BENCH) $(LIB_FW_APP) $(STACK_LIBS)))
$(eval $(call program,$(VCAN_CHECK_BIN),$(BUILD)/obj/tools/vcan_bench/bench_check.o $(LIB_FW_APP) $(STACK_LIBS)))

# Everything the bench runs inside the bench kernel.
VCAN_BENCH_DEPS := $(FW_ROBOT_BIN) $(VCAN_EMULATOR_BIN) $(VCAN_CHECK_BIN) \
  $(BUILD)/bin/test_hal_conformance $(BUILD)/bin/test_hal_socketcan
TEST_SCRIPT_DEPS += $(VCAN_BENCH_DEPS)

endif

.PHONY: vcan-bench
ifeq ($(IS_HOST),1)
vcan-bench: $(SETUP_STAMP) $(VCAN_BENCH_DEPS)
	$(Q)tools/vcan_bench/vcan_bench.sh
else
vcan-bench:
	$(Q)echo 'vcan-bench: runs on the host only (make vcan-bench without CROSS=)' >&2; exit 2
endif
$(call obj_of,tools/vcan_bench/vcan_emulator_main.cc tools/vcan_bench/bench_check.cc): | $(CLI11_LINK)
