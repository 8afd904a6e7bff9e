# qp_tests.mk: test_firmware_qp links its support code (problem generators, the solver at the
# test capacities, each compiled once instead of in every test file) and qpsolve's KKT residuals.
LIB_QP_TEST_SUPPORT := $(BUILD)/lib/libqp_test_support.a
$(LIB_QP_TEST_SUPPORT): $(call obj_of,tests/firmware/qp/qp_test_support.cc \
  tests/firmware/qp/solver_sizes_small.cc tests/firmware/qp/solver_sizes_large.cc)
TEST_DEPS_test_firmware_qp += $(LIB_QP_TEST_SUPPORT) $(BUILD)/lib/libqps.a
