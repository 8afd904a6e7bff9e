# timing_tests.mk: test_tools_timing (the iteration caps of the tick and of the planner and
# middle level, every toolchain) and the `make timing` harness checks (host: valgrind).
TEST_DEPS_test_tools_timing += $(call obj_of,tools/timing/planner_cases.cc)
SCRIPT_TESTS += tests/tools/timing/timing_harness_test.sh
TEST_SCRIPT_DEPS += $(if $(IS_HOST),$(TIMING_BIN))
