# experiments.mk (tests): the reduced-model experiments as tests; they link the experiment code.
TEST_DEPS_test_tools_experiments += $(LIB_EXPERIMENTS)
HOST_ONLY_TESTS += test_tools_experiments
SCRIPT_TESTS += tests/tools/experiments/experiments_tool_test.sh
TEST_SCRIPT_DEPS += $(if $(IS_HOST),$(EXPERIMENTS_BIN))
