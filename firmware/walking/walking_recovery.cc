// walking_recovery.cc: WalkingBehaviour::StartRecovery, the walking behaviour's entry for
// recovery steps while standing (recovery_step.h, issue 15 item 4).
#include "firmware/walking/walking_behaviour.h"

namespace fw::walking {

Status WalkingBehaviour::StartRecovery(const behaviour::BehaviourContext& ctx, const FootstepList& steps,
                                       CommandCheck* check) {
  *check = CommandCheck{};
  if (!configured_ || planner_.in_flight()) {
    check->status = Status::kNotReady;
    return Status::kNotReady;
  }
  const Status started = Start(ctx);
  if (!Ok(started)) return check->status = started;
  MotionCommand command;
  command.kind = MotionKind::kWalkFootsteps;
  command.footsteps = steps;
  const Status s = SetCommand(command, check);
  if (!Ok(s)) return s;
  // The estimated CoM state in the plan's frame (model CoM plus the estimated offset).
  const Vec3 off = ctx.est.com_offset.valid && ctx.est.com_offset.offset_world_m.allFinite()
                       ? ctx.est.com_offset.offset_world_m
                       : Vec3::Zero();
  Vec6 x_now;
  x_now << ctx.dyn.CoM() + off, ctx.dyn.CoMVelocity();
  return RequestStart(ctx.t_s, x_now);
}

}  // namespace fw::walking
