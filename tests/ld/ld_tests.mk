# ld_tests.mk: the .fw_state link fragment: a script test (link, budgets, compile-time refusal,
# fw-robot's slots) and test_ld (the region at run time: bounds, parts, prefault and lock),
# both on every toolchain; test_ld is linked with the fragment.
SCRIPT_TESTS_ALL += tests/ld/fw_state_link_test.sh
TEST_DEPS_test_ld += $(LIB_FW_APP)
$(BUILD)/bin/test_ld: LDFLAGS += $(FW_STATE_LDFLAGS)
$(BUILD)/bin/test_ld: $(FW_STATE_LD_DEPS)
