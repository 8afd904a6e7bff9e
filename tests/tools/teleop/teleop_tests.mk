# teleop_tests.mk: fw-teleop's command parser (test_tools_teleop), the Python hashlib/hmac oracle
# of the message format, and the loopback drive of a short simulation (host).
TEST_DEPS_test_tools_teleop += $(LIB_TELEOP)
SCRIPT_TESTS += tests/tools/teleop/teleop_oracle_test.py tests/tools/teleop/teleop_sim_test.sh
TEST_SCRIPT_DEPS += $(if $(IS_HOST),$(TELEOP_BIN) $(SIM_BIN))
