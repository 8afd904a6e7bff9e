// controller_target.cc: the operator channel's commands mapped onto the controller's behaviours.
#include "firmware/operator/controller_target.h"

namespace fw::op {

using controller::BehaviourKind;
using controller::ControllerMode;

namespace {
bool WholeBody(const controller::Controller& c) {
  return c.mode() == ControllerMode::kHandover || c.mode() == ControllerMode::kBalance;
}
}  // namespace

Status ControllerTarget::Walk(const walking::MotionCommand& command, walking::CommandCheck* check) {
  return controller_->SetMotionCommand(command, check);
}

Status ControllerTarget::Reach(const ReachTarget& t, double t_s) {
  if (controller_->config().behaviour != BehaviourKind::kManipulate || !WholeBody(*controller_)) {
    return Status::kNotReady;
  }
  const Quat q(t.quat_wxyz[0], t.quat_wxyz[1], t.quat_wxyz[2], t.quat_wxyz[3]);
  const Mat3 rot = q.normalized().toRotationMatrix();
  return controller_->manipulation().MoveHand(t.hand, Vec3(t.pos_m[0], t.pos_m[1], t.pos_m[2]), rot,
                                              t.track_orientation, t.duration_s, t_s);
}

Status ControllerTarget::HoldStill(double t_s) {
  if (!WholeBody(*controller_)) return Status::kOk;
  switch (controller_->config().behaviour) {
    case BehaviourKind::kWalk: {
      stop_.kind = walking::MotionKind::kStop;
      walking::CommandCheck check;
      return controller_->SetMotionCommand(stop_, &check);
    }
    case BehaviourKind::kManipulate: return controller_->manipulation().Stop(t_s);
    case BehaviourKind::kStand: return Status::kOk;
  }
  return Status::kOk;
}

void ControllerTarget::Summarise(StatusReport* r) const {
  const controller::Controller& c = *controller_;
  r->controller_mode = static_cast<std::uint8_t>(c.mode());
  r->behaviour = static_cast<std::uint8_t>(c.config().behaviour);
  r->walk_mode = static_cast<std::uint8_t>(c.walking().mode());
  const estimation::EstimatorOutput& e = c.estimate();
  r->estimate_valid = e.health.valid;
  for (int i = 0; i < 3; ++i) {
    r->pelvis_pos_m[i] = e.base_pos_world_m[i];
    r->pelvis_vel_mps[i] = e.base_vel_world_mps[i];
  }
}

}  // namespace fw::op
