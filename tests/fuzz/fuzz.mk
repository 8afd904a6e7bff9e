# fuzz.mk: the input fuzzer of fw-robot's configuration parser, the QPS reader and the tick-
# recording reader (tests/fuzz/fuzz_inputs.cc), built with AddressSanitizer and
# UndefinedBehaviorSanitizer (every report aborts). Host only.
#   make fuzz                     200,000 random and mutated inputs per reader (FUZZ_ITERATIONS=N)
#   make test                     a short run (2,000 per reader, tests/fuzz/fuzz_test.sh)
# The readers' sources are compiled again into $(FUZZ_DIR) with the sanitizers (the normal
# objects stay uninstrumented).
FUZZ_DIR := $(HOST_BUILD)/fuzz
FUZZ_BIN := $(FUZZ_DIR)/fuzz_inputs
FUZZ_ITERATIONS ?= 200000
FUZZ_SRCS := tests/fuzz/fuzz_inputs.cc firmware/app/robot_config.cc firmware/app/tick_record.cc \
  firmware/core/number_parse.cc hal/status.cc drivers/wiring.cc drivers/mit_protocol.cc \
  drivers/imu_codec.cc drivers/foot_ft_codec.cc hal/can_frame.cc hal/udp/udp_operator_link.cc \
  tools/qpsolve/qps_reader.cc
FUZZ_OBJS := $(patsubst %.cc,$(FUZZ_DIR)/obj/%.o,$(FUZZ_SRCS))
SANITIZE := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
ifeq ($(IS_HOST),1)
$(FUZZ_OBJS): $(FUZZ_DIR)/obj/%.o: %.cc | $(SETUP_STAMP)
	$(call msg,CXX-SAN,$<)
	$(Q)mkdir -p $(@D) && $(HOST_CXX) $(CPPFLAGS) -std=c++20 -O1 -g -ffp-contract=off $(WARNINGS) $(SANITIZE) -c $< -o $@
$(FUZZ_BIN): $(FUZZ_OBJS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(HOST_CXX) $(SANITIZE) -o $@ $^
-include $(wildcard $(FUZZ_DIR)/obj/*/*.d $(FUZZ_DIR)/obj/*/*/*.d $(FUZZ_DIR)/obj/*/*/*/*.d)
SCRIPT_TESTS += tests/fuzz/fuzz_test.sh
TEST_SCRIPT_DEPS += $(FUZZ_BIN)
.PHONY: fuzz
fuzz: $(FUZZ_BIN)
	$(Q)$(FUZZ_BIN) --root . --iterations $(FUZZ_ITERATIONS) --seed $${FUZZ_SEED:-1}
else
.PHONY: fuzz
fuzz:
	$(Q)echo 'fuzz: runs on the host only (make fuzz without CROSS=)' >&2; exit 2
endif
