// ik_sizes.h: compile-time sizes of the velocity-level QP inverse kinematics (thesis 3.6) for the
// build's robot, and the QP types at those sizes.
//
// Unknowns X = qd_ik (kNv, the model's generalised velocity). No equalities (3.6.4). Inequalities:
// two rows per checked capsule pair (Eq. 3.36 at the closest points, and at the second witness
// of a nearly parallel pair, capsule_geometry.h), two per axis of each Cartesian limit and four
// for the CoM support box (Eq. 3.42); joint position and velocity limits (Eq. 3.41) are the QP's
// simple bounds.
#pragma once

#include "firmware/ik/capsule_geometry.h"
#include "firmware/model/model_types.h"
#include "firmware/model/robot.h"
#include "firmware/qp/least_squares_cost.h"
#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"
#include "firmware/qp/qp_solver.h"

namespace fw::ik {

using model::kInfinity;
inline constexpr int kNq = RobotModel::kNq;
inline constexpr int kNumJoints = RobotModel::kNumJoints;
inline constexpr int kMaxCartesianLimits = 4;
inline constexpr int kNumVariables = kNv;
inline constexpr int kFirstSecondWitnessRow = kMaxCollisionPairs;
inline constexpr int kNumCollisionRows = 2 * kMaxCollisionPairs;
inline constexpr int kFirstLimitRow = kNumCollisionRows;
inline constexpr int kFirstComLimitRow = kFirstLimitRow + 6 * kMaxCartesianLimits;
inline constexpr int kNumInequalities = kFirstComLimitRow + 4;  // CoM x, y lower and upper

using IkProblem = qp::Problem<kNumVariables, 0, kNumInequalities>;
using IkSolver = qp::Solver<kNumVariables, 0, kNumInequalities>;
using IkResult = qp::Result<kNumVariables, 0, kNumInequalities>;
using IkCost = qp::LeastSquaresCost<kNumVariables, 16>;

using JointVec = Vec<kNumJoints>;
using TangentVec = Vec<kNv>;
using ConfigVec = Vec<kNq>;

}  // namespace fw::ik
