// qp_instances.cc: instantiates the solver and cost builder at the firmware's sizes, so that the
// embedded checks (forbidden symbols, -fno-exceptions build, cross build) see all of their code.
#include "firmware/qp/least_squares_cost.h"
#include "firmware/qp/qp_solver.h"

namespace fw::qp {

// Whole-body inverse dynamics: about 48 variables, 6 equalities, 90 inequalities (thesis 3.5).
template class Solver<48, 6, 90>;
// TSID benchmark family: 60 variables, 36 equalities, 40 inequalities.
template class Solver<60, 36, 40>;
// Flywheel QP (thesis Eq. 5.7-5.8): 120 variables, bounds only.
template class Solver<120, 0, 0>;
template class LeastSquaresCost<48>;
template class LeastSquaresCost<120>;

}  // namespace fw::qp
