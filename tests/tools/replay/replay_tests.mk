# replay_tests.mk: test_tools_replay (codec, replay loop, stream comparison; every toolchain),
# the replay of a simulation recording (host) and the aarch64-versus-host stream comparison
# (cross toolchains only; it needs the host simulation and replay, built by a host sub-make).
TEST_DEPS_test_tools_replay += $(LIB_REPLAY) $(LIB_FW_APP)
SCRIPT_TESTS += tests/tools/replay/replay_sim_test.sh tests/tools/replay/replay_cli_test.sh
ifneq ($(IS_HOST),1)
SCRIPT_TESTS_ALL += tests/tools/replay/replay_cross_test.sh
.PHONY: host-replay-tools
host-replay-tools: | $(SETUP_STAMP)
	$(Q)$(MAKE) CROSS= $(HOST_BUILD)/bin/sim $(HOST_BUILD)/bin/fw-replay
TEST_SCRIPT_DEPS += host-replay-tools $(REPLAY_BIN)
else
TEST_SCRIPT_DEPS += $(REPLAY_BIN)
endif
