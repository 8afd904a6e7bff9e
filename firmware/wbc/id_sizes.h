// id_sizes.h: compile-time sizes of the whole-body inverse dynamics QP (thesis 3.5) for the
// build's robot, and the QP types at those sizes.
//
// Unknowns X = [qdd (kNv); lambda (6 per contact)], thesis Eq. 3.16. The QP always carries every
// contact of the model (both soles), as 3.5.1 asks: an unused contact is regularised to zero
// wrench and its Fz capped by a blended bound, never removed.
#pragma once

#include "firmware/model/robot.h"
#include "firmware/qp/least_squares_cost.h"
#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"
#include "firmware/qp/qp_solver.h"

namespace fw::wbc {

inline constexpr int kNv = RobotModel::kNv;                // generalised velocity size
inline constexpr int kNumJoints = RobotModel::kNumJoints;  // actuated joints
inline constexpr int kNumContacts = RobotModel::kNumSoles; // contact wrenches (index 0 = left)
inline constexpr int kWrenchSize = 6;                      // [F; M], world axes, at the sole origin
inline constexpr int kNumWrench = kWrenchSize * kNumContacts;
inline constexpr int kNumVariables = kNv + kNumWrench;     // X = [qdd; lambda]
inline constexpr int kNumEqualities = 6;                   // floating-base rows, Eq. 3.16
// Per contact: 4 friction (Eq. 3.30), 4 CoP (Eq. 3.31), Fz >= 0 (Eq. 3.32) and the blended
// upper bound Fz <= s Fz_max of the structural-change smoothing (3.5.1).
inline constexpr int kRowsPerContact = 10;
inline constexpr int kNumInequalities = kRowsPerContact * kNumContacts + 2 * kNumJoints;  // + torque limits
inline constexpr int kFirstLambda = kNv;                   // column of lambda_0 in X

static_assert(kNumContacts == 2, "the ID QP and the weight distribution term assume two feet");

using IdProblem = qp::Problem<kNumVariables, kNumEqualities, kNumInequalities>;
using IdSolver = qp::Solver<kNumVariables, kNumEqualities, kNumInequalities>;
using IdResult = qp::Result<kNumVariables, kNumEqualities, kNumInequalities>;
using IdCost = qp::LeastSquaresCost<kNumVariables, 32>;

using JointVec = Vec<kNumJoints>;
using TangentVec = Vec<kNv>;
using ConfigVec = Vec<RobotModel::kNq>;
using WrenchVec = Vec<kNumWrench>;
using VariableVec = Vec<kNumVariables>;

}  // namespace fw::wbc

// Compiled once, in id_qp_instances.cc (every includer would otherwise compile them again).
extern template class fw::qp::Solver<fw::wbc::kNumVariables, fw::wbc::kNumEqualities, fw::wbc::kNumInequalities>;
extern template class fw::qp::LeastSquaresCost<fw::wbc::kNumVariables, 32>;
