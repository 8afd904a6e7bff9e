// solver_sizes.h: the solver capacities the QP tests use, each compiled once (solver_sizes_*.cc).
//
// A test that needs another capacity adds it here and to one of the .cc files (an unlisted one
// still works, compiled implicitly in that test's file). Include this instead of qp_solver.h.
#pragma once

#include "firmware/qp/qp_solver.h"

#define FW_QP_TEST_SIZES_SMALL(X) X(2, 0, 2) X(3, 2, 4) X(6, 3, 12) X(8, 4, 8) X(10, 0, 0)
#define FW_QP_TEST_SIZES_LARGE(X) X(24, 10, 48) X(30, 3, 60) X(48, 6, 90) X(60, 36, 40) X(120, 1, 1)

#define FW_QP_TEST_EXTERN(NV, NE, NI) extern template class fw::qp::Solver<NV, NE, NI>;
FW_QP_TEST_SIZES_SMALL(FW_QP_TEST_EXTERN)
FW_QP_TEST_SIZES_LARGE(FW_QP_TEST_EXTERN)
#undef FW_QP_TEST_EXTERN
