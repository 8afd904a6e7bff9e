// solver_sizes_large.cc: the large test capacities of solver_sizes.h, instantiated once.
#include "tests/firmware/qp/solver_sizes.h"

#define FW_QP_TEST_INSTANTIATE(NV, NE, NI) template class fw::qp::Solver<NV, NE, NI>;
FW_QP_TEST_SIZES_LARGE(FW_QP_TEST_INSTANTIATE)
