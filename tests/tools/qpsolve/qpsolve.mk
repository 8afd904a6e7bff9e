# qpsolve.mk (tests): the QPS reader test links the reader; the HS script runs the qpsolve binary.
TEST_DEPS_test_tools_qpsolve += $(BUILD)/lib/libqps.a
SCRIPT_TESTS_ALL += tests/tools/qpsolve/qpsolve_hs_test.sh
