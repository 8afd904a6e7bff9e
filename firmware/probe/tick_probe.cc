// tick_probe.cc: names of the tick components and counters.
#include "firmware/probe/tick_probe.h"

namespace fw::probe {

const char* ComponentName(Component c) {
  switch (c) {
    case Component::kTick: return "tick";
    case Component::kEstimator: return "estimator";
    case Component::kModelTerms: return "model_terms";
    case Component::kCostAssembly: return "cost_assembly";
    case Component::kQpSolve: return "qp_solve";
    case Component::kPlanner: return "planner";
    case Component::kMiddleLevel: return "middle_level";
    case Component::kJointLaw: return "joint_law";
    case Component::kBehaviour: return "behaviour";
    case Component::kInverseKinematics: return "inverse_kinematics";
    case Component::kCount: break;
  }
  return "?";
}

const char* CounterName(Counter c) {
  switch (c) {
    case Counter::kQpIterations: return "qp_iterations";
    case Counter::kDdpIterations: return "ddp_iterations";
    case Counter::kMiddleQpIterations: return "middle_qp_iterations";
    case Counter::kIkQpIterations: return "ik_qp_iterations";
    case Counter::kCount: break;
  }
  return "?";
}

}  // namespace fw::probe
