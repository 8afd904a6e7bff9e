// id_qp_instances.cc: the ID QP's solver and cost builder, compiled once (extern in id_sizes.h).
#include "firmware/wbc/id_sizes.h"

template class fw::qp::Solver<fw::wbc::kNumVariables, fw::wbc::kNumEqualities, fw::wbc::kNumInequalities>;
template class fw::qp::LeastSquaresCost<fw::wbc::kNumVariables, 32>;
