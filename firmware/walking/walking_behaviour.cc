// walking_behaviour.cc: the walking behaviour's modes, steps, plans and targets (see the header).
#include "firmware/robot/robot_constants.h"
#include "firmware/walking/walking_behaviour.h"

#include <cmath>

#include "firmware/behaviour/min_jerk.h"
#include "firmware/probe/tick_probe.h"

namespace fw::walking {
namespace {

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Mean of two headings (the shorter way round).
double MeanYaw(double a, double b) { return WrapAngle(b + 0.5 * WrapAngle(a - b)); }

void PopFront(StepQueue* q) {
  for (std::size_t i = 1; i < q->size(); ++i) (*q)[i - 1] = (*q)[i];
  q->PopBack();
}

}  // namespace

const char* WalkModeName(WalkMode m) {
  switch (m) {
    case WalkMode::kStanding: return "standing";
    case WalkMode::kStarting: return "starting";
    case WalkMode::kWalking: return "walking";
    case WalkMode::kPaused: return "paused";
  }
  return "unknown";
}

Status WalkingBehaviour::Configure(const WalkingConfig& config, const wbc::IdParams& id_params) {
  configured_ = false;
  started_ = false;
  if (!Ok(ValidateWalkingConfig(config)) || !Ok(wbc::ValidateIdParams(id_params))) return Status::kInvalidInput;
  if (!Ok(gait_.Configure(config.gait)) || !Ok(adjuster_.Configure(config.middle))) return Status::kInvalidInput;
  config_ = config;
  id_params_ = id_params;
  dt_s_ = id_params.dt_s;
  const Status s = planner_.Configure(config.planner_model, config.handoff, config.ddp, RobotModel::kTotalMass_kg,
                                      robot::kGravity_mps2, com_height_m_);
  if (!Ok(s)) return s;
  mode_ = WalkMode::kStanding;
  command_ = MotionCommand{};
  stats_ = WalkingStats{};
  configured_ = true;
  return Status::kOk;
}

void WalkingBehaviour::MeasureFeet(const RobotDynamics& dyn) {
  for (int c = 0; c < 2; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    Vec3 p;
    Mat3 r;
    IgnoreStatus(dyn.FramePlacement(id_params_.contacts[i].frame, &r, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
    feet_[i] = FootPose{p, YawOf(r)};
    feet_rot_[i] = r;
  }
}

Status WalkingBehaviour::Start(const behaviour::BehaviourContext& ctx) {
  if (!configured_) return Status::kNotReady;
  probe_ = &ctx.probe;
  Begin(ctx.dyn, ctx.t_s);
  return Status::kOk;
}

Status WalkingBehaviour::Step(const behaviour::BehaviourContext& ctx, wbc::IdTargets* targets) {
  probe_ = &ctx.probe;
  WalkingInput in;
  in.foot_fz_N = ctx.est.foot_fz_N;
  // A foot whose F/T cannot be used (the controller then stops the walk) is taken to carry its
  // share of the weight except in its swing before the planned touchdown: a blind swing foot lands
  // on schedule instead of being pushed into the ground for the late-swing time.
  for (std::size_t f = 0; f < 2; ++f) {
    if (ctx.est.foot_ft_usable[f]) continue;
    const bool swinging = gait_.swinging() && static_cast<std::size_t>(SideIndex(gait_.swing_side())) == f;
    in.foot_fz_N[f] = swinging && ctx.t_s < gait_.touchdown_s() ? 0.0 : 0.5 * RobotModel::kTotalMass_kg * -ctx.dyn.gravity().z();
  }
  in.external_force_N = ctx.est.com_offset.force_world_N;
  in.com_offset_m = ctx.est.com_offset.offset_world_m;
  in.estimate_valid = ctx.est.com_offset.valid;
  Tick(ctx.dyn, ctx.est.q, in, ctx.t_s, targets);
  return Status::kOk;
}

void WalkingBehaviour::Begin(const RobotDynamics& dyn, double t_s) {
  if (!configured_) return;
  MeasureFeet(dyn);
  const Vec3 com = dyn.CoM();
  com_height_m_ = com.z() - 0.5 * (feet_[0].pos_m.z() + feet_[1].pos_m.z()) - config_.com_height_drop_m;
  const FootPose mid{0.5 * (feet_[0].pos_m + feet_[1].pos_m), MeanYaw(feet_[0].yaw_rad, feet_[1].yaw_rad)};
  width_m_ = config_.stance_width_m > 0.0 ? config_.stance_width_m : std::fabs(Relative(mid, feet_[0]).pos_m.y()) * 2.0;
  Vec3 p;
  IgnoreStatus(dyn.FramePlacement(id_params_.pelvis_frame, &pelvis_rot0_, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
  if (id_params_.torso_frame >= 0) IgnoreStatus(dyn.FramePlacement(id_params_.torso_frame, &torso_rot0_, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
  feet_yaw0_ = mid.yaw_rad;
  IgnoreStatus(planner_.Configure(config_.planner_model, config_.handoff, config_.ddp, RobotModel::kTotalMass_kg,
                                 -dyn.gravity().z(), com_height_m_),
               "hand-off and DDP settings validated in Configure; a planner that refuses takes no requests, so "
               "the robot keeps standing");
  gait_.Reset();
  steps_.Clear();
  pending_steps_.Clear();
  awaiting_plan_ = false;
  stop_requested_ = false;
  walked_distance_m_ = 0.0;
  offset_.setZero();
  alpha_ = 0.0;
  tick_ = 0;
  for (int c = 0; c < 2; ++c) {
    wbc::FrameTarget& f = foot_target_[static_cast<std::size_t>(c)];
    f = wbc::FrameTarget{};
    f.pos_m = feet_[static_cast<std::size_t>(c)].pos_m;
    f.rot = feet_rot_[static_cast<std::size_t>(c)];
  }
  step_target_ = feet_[0];
  com_target_ = com;
  com_vel_target_.setZero();
  mode_ = WalkMode::kStanding;
  BeginStanding(t_s, com, Vec3::Zero());
  started_ = true;
}

Status WalkingBehaviour::SetCommand(const MotionCommand& cmd, CommandCheck* check) {
  *check = CommandCheck{};
  if (!started_) {
    check->status = Status::kNotReady;
    ++stats_.commands_rejected;
    return Status::kNotReady;
  }
  Status s = Status::kOk;
  MotionCommand accepted = cmd;
  switch (cmd.kind) {
    case MotionKind::kNone:
    case MotionKind::kStand:
    case MotionKind::kStop:
      check->status = Status::kOk;
      if (mode_ == WalkMode::kWalking || mode_ == WalkMode::kStarting) stop_requested_ = true;
      break;
    case MotionKind::kWalkVelocity:
      s = CheckVelocityCommand(cmd.velocity, config_.limits, config_.default_step_time_s, &accepted.velocity, check);
      if (Ok(s) && (!std::isfinite(cmd.distance_m) || cmd.distance_m < 0.0)) {
        s = check->status = Status::kInvalidInput;
        check->error = std::isfinite(cmd.distance_m) ? CommandError::kNegativeTime : CommandError::kNonFinite;
      }
      if (Ok(s)) {
        stop_requested_ = false;
        walked_distance_m_ = 0.0;
      }
      break;
    case MotionKind::kWalkFootsteps:
      if (mode_ != WalkMode::kStanding) {
        check->status = s = Status::kNotReady;
        break;
      }
      s = CheckFootstepList(cmd.footsteps, feet_[0], feet_[1], config_.limits, config_.default_step_time_s,
                            &accepted.footsteps, check);
      break;
  }
  if (!Ok(s)) {
    ++stats_.commands_rejected;
    return s;
  }
  ++stats_.commands_accepted;
  if (check->saturated_values > 0) {
    ++stats_.saturated_commands;
    stats_.saturated_values += static_cast<std::uint32_t>(check->saturated_values);
  }
  command_ = accepted;
  return Status::kOk;
}

double WalkingBehaviour::DoubleSupportOf(double step_time_s) const {
  return std::fmin(config_.double_support_s, 0.4 * step_time_s);
}

bool WalkingBehaviour::Stable(const RobotDynamics& dyn, const WalkingInput& in) const {
  // With the middle level the swing is how a disturbance is answered: liftoffs are not held back
  // by the CoM error or the external force (a paused robot in double support cannot step).
  if (config_.middle.strategy != MiddleStrategy::kOff) return true;
  const Vec3 offset = in.estimate_valid && in.com_offset_m.allFinite() ? in.com_offset_m : Vec3::Zero();
  const double com_error = (dyn.CoM() + offset - com_target_).head<2>().norm();
  const bool force_ok = !in.estimate_valid || !in.external_force_N.allFinite() ||
                        in.external_force_N.head<2>().norm() <= config_.pause_force_N;
  return force_ok && com_error <= config_.pause_com_error_m;
}

void WalkingBehaviour::BeginStanding(double t_s, const Vec3& from_pos, const Vec3& from_vel) {
  (void)from_vel;  // the blend starts at rest; the plans end at rest (settled), so it is small
  stand_t0_s_ = t_s;
  stand_from_ = from_pos;
}

void WalkingBehaviour::StandingTarget(double t_s, wbc::IdTargets* t) {
  const Vec3 to(0.5 * (feet_[0].pos_m.x() + feet_[1].pos_m.x()), 0.5 * (feet_[0].pos_m.y() + feet_[1].pos_m.y()),
                0.5 * (feet_[0].pos_m.z() + feet_[1].pos_m.z()) + com_height_m_);
  const behaviour::MinJerk m = behaviour::MinJerkAt(t_s - stand_t0_s_, config_.stand_blend_s);
  const Vec3 d = to - stand_from_;
  t->com_pos_m = stand_from_ + m.s * d;
  t->com_vel_mps = m.ds * d;
  t->com_acc_mps2 = m.dds * d;
  t->weight_left = -1.0;
  cop_target_ = t->com_pos_m.head<2>();
}

Status WalkingBehaviour::BuildSteps(double t0_s, StepQueue* out) {
  const bool start = out->empty();
  if (start) walk_kind_ = command_.kind;
  if (walk_kind_ == MotionKind::kWalkFootsteps && stop_requested_ && !start) {
    // Stop during a list: finish the current step, then one closing step beside it.
    GeneratorInput g;
    g.velocity = VelocityCommand{0.0, 0.0, 0.0, config_.default_step_time_s};
    g.left = feet_[0];
    g.right = feet_[1];
    const ScheduledStep& cur = (*out)[0];
    (cur.target.side == FootSide::kLeft ? g.left : g.right) = cur.target.pose;
    g.first_swing = OtherSide(cur.target.side);
    g.width_m = width_m_;
    g.count = 1;
    g.close_after = true;
    GeneratorOutput gen;
    CommandCheck check;
    if (!cur.closing && Ok(GenerateFootsteps(g, config_.limits, &gen, &check)) && !gen.steps.empty()) {
      ScheduledStep st;
      st.target = gen.steps[0];
      st.closing = true;
      IgnoreStatus(out->PushBack(st), "a full queue leaves the closing step out: the walk ends at the last queued step");
    }
  } else if (walk_kind_ == MotionKind::kWalkFootsteps) {
    if (start) {
      for (const FootstepTarget& f : command_.footsteps) {
        ScheduledStep s;
        s.target = f;
        IgnoreStatus(out->PushBack(s), "the command list has the queue's capacity");
      }
      if (!out->empty()) (*out)[out->size() - 1].closing = true;
    } else {
      // A replan keeps the list: the queue as it stands.
      for (std::size_t i = 1; i < steps_.size(); ++i) IgnoreStatus(out->PushBack(steps_[i]), "fewer steps than the queue they come from");
    }
  } else {
    GeneratorInput g;
    g.velocity = command_.velocity;
    g.left = feet_[0];
    g.right = feet_[1];
    g.width_m = width_m_;
    double done = walked_distance_m_;
    if (start) {
      g.first_swing = PreferredFirstSwing(command_.velocity);
      g.count = config_.plan_steps;
    } else {
      const ScheduledStep& cur = (*out)[0];
      if (cur.closing) return Status::kOk;  // the walk ends with the current step
      (cur.target.side == FootSide::kLeft ? g.left : g.right) = cur.target.pose;
      // Level walking: the steps to come are at the height of the stance foot as estimated now,
      // not chained from earlier targets (the estimate's height moves by millimetres at every
      // touchdown; chained targets fell 11 cm behind it in 60 steps).
      (cur.target.side == FootSide::kLeft ? g.left : g.right).pos_m.z() =
          feet_[static_cast<std::size_t>(SideIndex(OtherSide(cur.target.side)))].pos_m.z();
      g.first_swing = OtherSide(cur.target.side);
      g.count = config_.plan_steps > 1 ? config_.plan_steps - 1 : 1;
      done += cur.frame_distance_m;
    }
    g.remaining_distance_m = command_.distance_m > 0.0 ? std::fmax(0.0, command_.distance_m - done) : -1.0;
    g.close_after = stop_requested_;
    if (stop_requested_) g.count = 1;
    GeneratorOutput gen;
    CommandCheck check;
    const Status s = GenerateFootsteps(g, config_.limits, &gen, &check);
    if (!Ok(s)) return s;
    stats_.saturated_values += static_cast<std::uint32_t>(check.saturated_values);
    for (std::size_t i = 0; i < gen.steps.size(); ++i) {
      ScheduledStep st;
      st.target = gen.steps[i];
      st.frame_distance_m = gen.step_distance_m[i];
      st.closing = gen.closes && i + 1 == gen.steps.size();
      IgnoreStatus(out->PushBack(st), "a full queue leaves the last generated steps out; each replan generates them again");
    }
  }
  // Times: each step's touchdown one step time after the previous one; liftoff after the
  // double support. The first step of a walk lifts off first_transfer_s after the plan starts.
  for (std::size_t i = start ? 0 : 1; i < out->size(); ++i) {
    ScheduledStep& s = (*out)[i];
    const double step_s = s.target.duration_s > 0.0 ? s.target.duration_s : config_.default_step_time_s;
    const double ds = DoubleSupportOf(step_s);
    if (i == 0) {
      s.liftoff_s = t0_s + config_.first_transfer_s;
      s.touchdown_s = s.liftoff_s + step_s - ds;
    } else {
      const double prev_td = (*out)[i - 1].touchdown_s;
      s.liftoff_s = prev_td + ds;
      s.touchdown_s = prev_td + step_s;
    }
  }
  return out->empty() ? Status::kNotFound : Status::kOk;
}

Status WalkingBehaviour::BuildRequest(double t0_s, bool start, const StepQueue& steps,
                                      planner::PlanRequest* r) const {
  r->t0_s = t0_s;
  r->dt_s = WalkPlanner::kKnot_s;
  r->com_height_m = com_height_m_;
  r->footsteps.Clear();
  auto anchor = [&](const Vec3& p, double yaw, double t, FootSide side) {
    planner::Footstep f;
    f.pos_m = p;
    f.yaw_rad = yaw;
    f.touchdown_s = t;
    f.side = side;
    return r->footsteps.PushBack(f);
  };
  double ds = config_.double_support_s;
  for (const ScheduledStep& s : steps) {
    ds = std::fmin(ds, DoubleSupportOf(s.target.duration_s > 0.0 ? s.target.duration_s : config_.default_step_time_s));
  }
  r->double_support_s = ds;
  // The other feet: the current ones; the stance foot is the one that does not step first.
  std::array<FootPose, 2> feet = feet_;
  const FootSide first = steps[0].target.side;
  const FootPose& stance = feet[static_cast<std::size_t>(SideIndex(OtherSide(first)))];
  Status st = Status::kOk;
  if (start) {
    // CoP from the support centre to the first stance foot, done by the first liftoff.
    const Vec3 mid = 0.5 * (feet[0].pos_m + feet[1].pos_m);
    st = anchor(mid, MeanYaw(feet[0].yaw_rad, feet[1].yaw_rad), t0_s, first);
    if (Ok(st)) st = anchor(stance.pos_m, stance.yaw_rad, steps[0].liftoff_s - ds, OtherSide(first));
  } else {
    st = anchor(stance.pos_m, stance.yaw_rad, t0_s, OtherSide(first));
  }
  double horizon_end = t0_s;
  const int max_steps = config_.plan_steps;
  for (int i = 0; Ok(st) && i < static_cast<int>(steps.size()) && i < max_steps; ++i) {
    const ScheduledStep& s = steps[static_cast<std::size_t>(i)];
    const bool last_of_walk = s.closing && i + 1 == static_cast<int>(steps.size());
    const double end = s.touchdown_s + (last_of_walk ? ds + config_.plan_settle_s : config_.plan_settle_s);
    if (end - t0_s > WalkPlanner::MaxHorizon() - WalkPlanner::kKnot_s && i > 0) break;
    feet[static_cast<std::size_t>(SideIndex(s.target.side))] = s.target.pose;
    if (last_of_walk) {
      // The walk ends: the CoP goes to the centre of the final feet, not onto the last foot.
      st = anchor(0.5 * (feet[0].pos_m + feet[1].pos_m), MeanYaw(feet[0].yaw_rad, feet[1].yaw_rad), s.touchdown_s,
                  s.target.side);
    } else {
      st = anchor(s.target.pose.pos_m, s.target.pose.yaw_rad, s.touchdown_s, s.target.side);
    }
    horizon_end = end;
  }
  if (!Ok(st)) return st;
  r->horizon_s = std::fmin(horizon_end - t0_s, WalkPlanner::MaxHorizon() - WalkPlanner::kKnot_s);
  return planner::ValidatePlanRequest(*r);
}

void WalkingBehaviour::TryStart(double t_s, const RobotDynamics& dyn) {
  (void)dyn;
  const bool walk = command_.kind == MotionKind::kWalkVelocity || command_.kind == MotionKind::kWalkFootsteps;
  if (!walk || stop_requested_ || t_s < stand_t0_s_ + config_.stand_blend_s || planner_.in_flight()) return;
  Vec6 x_now;
  x_now << com_target_, Vec3::Zero();
  IgnoreStatus(RequestStart(t_s, x_now), "a refused start leaves the robot standing (retried next tick)");
}

Status WalkingBehaviour::RequestStart(double t_s, const Vec6& x_now) {
  const double latency_s = static_cast<double>(config_.handoff.latency_ticks) * dt_s_;
  const double t0 = t_s + latency_s;
  pending_steps_.Clear();
  planner::PlanRequest req;
  Status s = BuildSteps(t0, &pending_steps_);
  if (Ok(s)) s = BuildRequest(t0, true, pending_steps_, &req);
  if (!Ok(s)) {
    command_.kind = MotionKind::kStand;
    return s;
  }
  // The state where the plan takes over (L ticks on, at constant velocity).
  Vec6 x0 = x_now;
  x0.head<3>() += latency_s * x_now.tail<3>();
  s = planner_.Request(*probe_, tick_, req, x0, 0.5 * (feet_[0].pos_m.z() + feet_[1].pos_m.z()));
  if (Ok(s)) {
    ++stats_.plan_requests;
    awaiting_plan_ = true;
    pending_touchdowns_ = touchdowns_;
    mode_ = WalkMode::kStarting;
    if (command_.kind == MotionKind::kWalkFootsteps) command_.kind = MotionKind::kStand;  // a list is walked once
  }
  return s;
}

void WalkingBehaviour::Replan(double t_s, const RobotDynamics& dyn, const WalkingInput& in) {
  replanned_this_step_ = true;
  if (planner_.in_flight() || steps_.empty()) return;
  const bool from_estimate = config_.replan_from_estimate;
  const double t0 = from_estimate ? t_s : t_s + static_cast<double>(config_.handoff.latency_ticks) * dt_s_;
  pending_steps_.Clear();
  IgnoreStatus(pending_steps_.PushBack(steps_[0]), "the queue was just cleared");
  if (!Ok(BuildSteps(t0, &pending_steps_))) return;
  planner::PlanRequest req;
  if (!Ok(BuildRequest(t0, false, pending_steps_, &req))) return;
  Vec6 x0;
  if (from_estimate) {
    // The estimated CoM in the plan's frame (model CoM plus the estimated offset).
    const Vec3 off = in.estimate_valid && in.com_offset_m.allFinite() ? in.com_offset_m : Vec3::Zero();
    x0 << dyn.CoM() + off, dyn.CoMVelocity();
  } else {
    ComPlanPoint p;
    if (!Ok(planner_.Sample(t0, &p))) return;
    // From the last plan's state where it will be replaced, moved by the touchdown offset it
    // was being followed with (Eq. 4.3, alpha is 1 by now): the target stays continuous.
    const double a =
        config_.offset_ramp_s > 0.0 ? Clamp((t0 - offset_t0_s_) / config_.offset_ramp_s, 0.0, 1.0) : 1.0;
    x0 << p.com_m + a * offset_, p.com_vel_mps;
  }
  const double ground = feet_[static_cast<std::size_t>(SideIndex(OtherSide(steps_[0].target.side)))].pos_m.z();
  if (Ok(planner_.Request(*probe_, tick_, req, x0, ground))) {
    ++stats_.plan_requests;
    awaiting_plan_ = true;
    pending_touchdowns_ = touchdowns_;
  }
}

void WalkingBehaviour::OnLiftoff(double t_s, const RobotDynamics& dyn) {
  if (steps_.empty()) return;
  const ScheduledStep& s = steps_[0];
  const std::size_t i = static_cast<std::size_t>(SideIndex(s.target.side));
  Vec3 p0;
  Mat3 r0;
  IgnoreStatus(dyn.FramePlacement(id_params_.contacts[i].frame, &r0, &p0), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
  Vec3 p1 = s.target.pose.pos_m;
  p1.z() -= config_.touchdown_depth_m;
  const Mat3 r1 = YawRotation(s.target.pose.yaw_rad);
  const bool stairs = std::fabs(s.target.pose.pos_m.z() - p0.z()) > config_.step_height_threshold_m;
  IgnoreStatus(swing_.Plan(p0, r0, p1, r1, t_s, std::fmax(s.touchdown_s - t_s, 2.0 * dt_s_),
                           stairs ? config_.swing_stairs : config_.swing),
               "poses from the model and the checked footstep, at least two ticks long, shapes validated in Configure");
  step_target_ = s.target.pose;
  replanned_this_step_ = false;
  adjuster_.BeginSwing(t_s, s.touchdown_s, s.target.pose.pos_m.head<2>());
  placement_m_.setZero();
  plan_touchdown_s_ = liftoff_touchdown_s_ = s.touchdown_s;
  swing_baked_m_.setZero();
  blend_t0_s_ = t_s;
  swing_stairs_ = stairs;
  retimed_this_swing_ = false;
  retime_replanned_this_swing_ = false;
}

void WalkingBehaviour::OnTouchdown(double t_s, const RobotDynamics& dyn, bool missed) {
  (void)missed;
  if (steps_.empty()) return;
  const ScheduledStep s = steps_[0];
  const std::size_t i = static_cast<std::size_t>(SideIndex(s.target.side));
  Vec3 p;
  Mat3 r;
  IgnoreStatus(dyn.FramePlacement(id_params_.contacts[i].frame, &r, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
  feet_[i] = FootPose{p, YawOf(r)};
  feet_rot_[i] = r;
  last_step_side_ = s.target.side;
  ++touchdowns_;
  // The foothold aimed at: the footstep, moved by the middle level's adjustment when it runs
  // (the Eq. 4.3 offset is then the error against the adjusted foothold: the adjustment was
  // chosen to bring the CoM back to the plan, so it must not shift the plan with it).
  Vec3 aim = s.target.pose.pos_m;
  if (config_.middle.strategy != MiddleStrategy::kOff) aim.head<2>() += placement_m_;
  const double err = (p - aim).head<2>().norm();
  stats_.last_placement_error_m = err;
  stats_.max_placement_error_m = std::fmax(stats_.max_placement_error_m, err);
  offset_ = p - aim;
  offset_t0_s_ = t_s;
  walked_distance_m_ += s.frame_distance_m;
  PopFront(&steps_);
  if (!steps_.empty()) {
    const ScheduledStep& n = steps_[0];
    IgnoreStatus(gait_.Schedule(n.target.side, std::fmax(n.liftoff_s, t_s + dt_s_), n.touchdown_s), "the queued times are finite and ordered (BuildSteps) and the foot has touched down");
  } else {
    end_touchdown_s_ = t_s;
  }
}

void WalkingBehaviour::PlanTargets(double t_s, const RobotDynamics& dyn, const WalkingInput& in,
                                   wbc::IdTargets* t) {
  ComPlanPoint p;
  if (!Ok(planner_.Sample(t_s, &p))) {
    StandingTarget(t_s, t);
    return;
  }
  double alpha_rate = 0.0;
  if (config_.offset_ramp_s > 0.0) {
    const double u = (t_s - offset_t0_s_) / config_.offset_ramp_s;
    alpha_ = Clamp(u, 0.0, 1.0);
    if (u > 0.0 && u < 1.0) alpha_rate = 1.0 / config_.offset_ramp_s;
  } else {
    alpha_ = 1.0;
  }
  t->com_pos_m = p.com_m + alpha_ * offset_;
  t->com_vel_mps = p.com_vel_mps + alpha_rate * offset_;
  t->com_acc_mps2 = p.com_acc_mps2;
  if (switch_t0_s_ >= 0.0) {
    const behaviour::MinJerk m = behaviour::MinJerkAt(t_s - switch_t0_s_, config_.switch_blend_s);
    if (m.s >= 1.0) {
      switch_t0_s_ = -1.0;
    } else {
      // (1 - s) of the position step and of the velocity step, with the blend's own rates.
      t->com_pos_m += (1.0 - m.s) * switch_pos_;
      t->com_vel_mps += (1.0 - m.s) * switch_vel_ - m.ds * switch_pos_;
      t->com_acc_mps2 += -m.ds * switch_vel_ - m.dds * switch_pos_;
    }
  }
  cop_target_ = p.cop_m + alpha_ * offset_.head<2>();
  if (config_.com_feedback == ComFeedback::kPolicy) {
    // The estimated CoM (model CoM plus the estimated offset, the frame the plan lives in),
    // moved into the plan's frame by the touchdown offset.
    const Vec3 off = in.estimate_valid && in.com_offset_m.allFinite() ? in.com_offset_m : Vec3::Zero();
    Vec6 x;
    x << dyn.CoM() + off - alpha_ * offset_, dyn.CoMVelocity() - alpha_rate * offset_;
    Vec3 acc;
    Vec2 cop;
    if (Ok(planner_.Policy(t_s, x, &acc, &cop))) {
      // Position and velocity targets at the estimate: the PD is silent in x, y (and in z for
      // the point mass, whose policy includes the height).
      t->com_acc_mps2 = acc;
      t->com_pos_m.head<2>() = dyn.CoM().head<2>() + off.head<2>();
      t->com_vel_mps.head<2>() = dyn.CoMVelocity().head<2>();
      if (config_.planner_model == PlannerModel::kPointMass) {
        t->com_pos_m.z() = dyn.CoM().z() + off.z();
        t->com_vel_mps.z() = dyn.CoMVelocity().z();
      }
      cop_target_ = cop + alpha_ * offset_.head<2>();
    }
  }
  // Value function (Eq. 3.22): V ~ 0.5 (X' - X*)' Vxx (X' - X*) with X* = x_nom - Vxx^-1 V_x, the
  // minimum of the local model of Eq. 2.2, at the next tick; V' = L' (Vxx = L L').
  ComPlanPoint next;
  t->value_sqrt.setZero();
  t->value_setpoint << t->com_pos_m, t->com_vel_mps;
  Mat6 v_sqrt;
  Vec6 setpoint;
  if (Ok(planner_.Sample(t_s + dt_s_, &next)) &&
      ValueFunctionTerm(next, config_.planner_model == PlannerModel::kLipm, &v_sqrt, &setpoint)) {
    setpoint.head<3>() += alpha_ * offset_;  // in the frame the plan is followed in (Eq. 4.3)
    t->value_sqrt = v_sqrt;
    t->value_setpoint = setpoint;
  }
  // Weight split and CoP per foot from the planned CoP.
  const std::array<bool, 2> plan = gait_.contact_plan();
  if (plan[0] && plan[1]) {
    const Vec2 pl = feet_[0].pos_m.head<2>(), pr = feet_[1].pos_m.head<2>();
    const Vec2 d = pl - pr;
    t->weight_left = d.squaredNorm() > 1e-9 ? Clamp((cop_target_ - pr).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.5;
  } else {
    t->weight_left = -1.0;
    const std::size_t k = plan[0] ? 0 : 1;
    const wbc::ContactParams& cp = id_params_.contacts[k];
    const Vec3 rel = feet_rot_[k].transpose() * (Vec3(cop_target_.x(), cop_target_.y(), feet_[k].pos_m.z()) - feet_[k].pos_m);
    t->cop_sole_m[k] = Vec2(Clamp(rel.x(), cp.x_min_m, cp.x_max_m), Clamp(rel.y(), cp.y_min_m, cp.y_max_m));
  }
}

void WalkingBehaviour::UpdateMiddle(double t_s, const RobotDynamics& dyn, const WalkingInput& in) {
  if (gait_.phase() != GaitPhase::kSwing || steps_.empty()) {
    if (!gait_.swinging()) placement_m_.setZero();
    return;
  }
  const probe::Scope mark(*probe_, probe::Component::kMiddleLevel);
  const ScheduledStep& s = steps_[0];
  const FootSide stance_side = OtherSide(s.target.side);
  const FootPose& stance = feet_[static_cast<std::size_t>(SideIndex(stance_side))];
  // Everything in the frame the plan is followed in: the estimate (model CoM plus the estimated
  // offset) minus the Eq. 4.3 offset (alpha is 1 by the swing: the ramp ends in the double
  // support before it).
  const Vec3 off = in.estimate_valid && in.com_offset_m.allFinite() ? in.com_offset_m : Vec3::Zero();
  const Vec3 com = dyn.CoM() + off - alpha_ * offset_;
  const Vec3 vel = dyn.CoMVelocity();
  StepAdjusterInput a;
  a.t_s = t_s;
  a.com << com.x(), com.y(), vel.x(), vel.y();
  a.stance_xy_m = (stance.pos_m - alpha_ * offset_).head<2>();
  a.stance_yaw_rad = stance.yaw_rad;
  a.stance_side = stance_side;
  a.planned_xy_m = s.target.pose.pos_m.head<2>();
  // The plan's own timing of this swing (with step timing the gait carries the re-timed one).
  a.planned_touchdown_s = MiddleOptimisesTiming(config_.middle.strategy) ? plan_touchdown_s_ : gait_.touchdown_s();
  a.swing_liftoff_s = gait_.actual_liftoff_s();
  if (steps_.size() > 1) {
    a.double_support_s = std::fmax(steps_[1].liftoff_s - s.touchdown_s, 0.0);
    a.next_stance_s = std::fmax(steps_[1].touchdown_s - steps_[1].liftoff_s, 2.0 * dt_s_);
  } else {
    a.double_support_s = DoubleSupportOf(config_.default_step_time_s);
    a.next_stance_s = config_.default_step_time_s - a.double_support_s;
  }
  a.omega_radps = std::sqrt(-dyn.gravity().z() / com_height_m_);
  IgnoreStatus(adjuster_.Update(planner_, a, &middle_out_),
               "a failed solve holds the last good foothold of this swing (p* at its start); counted in the adjuster");
  // The adjusted step must still be a valid step from the stance foot (feet never cross).
  FootPose want = s.target.pose;
  want.pos_m.head<2>() += middle_out_.adjustment_m;
  CommandCheck check;
  const FootPose got = SaturateStep(stance, s.target.side, want, config_.limits, &check);
  placement_m_ = got.pos_m.head<2>() - s.target.pose.pos_m.head<2>();
  if (MiddleOptimisesTiming(config_.middle.strategy)) RetimeSwing(t_s, middle_out_.touchdown_s, dyn, in);
}

void WalkingBehaviour::ShiftQueue(double delta_s) {
  if (steps_.empty()) return;
  steps_[0].touchdown_s += delta_s;
  for (std::size_t i = 1; i < steps_.size(); ++i) {
    steps_[i].liftoff_s += delta_s;
    steps_[i].touchdown_s += delta_s;
  }
}

void WalkingBehaviour::RetimeSwing(double t_s, double touchdown_s, const RobotDynamics& dyn, const WalkingInput& in) {
  // Thesis 6.1.1 applied: the swing lands at the chosen time. Moves of less than half a tick are
  // not applied (the gait acts on whole ticks).
  const bool move = std::isfinite(touchdown_s) && std::fabs(touchdown_s - gait_.touchdown_s()) >= 0.5 * dt_s_ &&
                    touchdown_s > t_s + 2.0 * dt_s_;
  if (move && gait_.phase() == GaitPhase::kSwing && !steps_.empty()) {
    // From the sole target commanded now (the Eq. 5.4 blend included) to the adjusted foothold.
    wbc::FrameTarget from;
    SwingTarget(t_s, &from);
    const ScheduledStep& s = steps_[0];
    Vec3 p1 = s.target.pose.pos_m;
    p1.head<2>() += placement_m_;
    p1.z() -= config_.touchdown_depth_m;
    if (Ok(swing_.Replan(t_s, from, p1, touchdown_s, swing_stairs_ ? config_.swing_stairs : config_.swing)) &&
        Ok(gait_.Retime(touchdown_s))) {
      ShiftQueue(touchdown_s - steps_[0].touchdown_s);
      swing_baked_m_ = placement_m_;
      blend_t0_s_ = t_s;
      ++stats_.swing_retimes;
      if (!retimed_this_swing_) ++stats_.retimed_swings;
      retimed_this_swing_ = true;
      stats_.max_retime_s = std::fmax(stats_.max_retime_s, std::fabs(touchdown_s - liftoff_touchdown_s_));
    }
  }
  // The CoM plan (its CoP, CoM and weight-transfer times) follows the new touchdown: the
  // once-per-swing replan (replan_fraction) and the touchdown's replan take the re-timed queue;
  // after the former, one more replan per swing when the plan in force is more than
  // kRetimeReplan_s off and the touchdown far enough ahead for the hand-off (L ticks + 10).
  // Evidence (sim --scenario walk --middle timing, no push): on the plan the chosen touchdown
  // jitters by +-30 ms from tick to tick; replanning whenever it was 20 ms off made every plan
  // agree with the last choice, and the steps shortened each other to timing_min_s and fell.
  constexpr double kRetimeReplan_s = 0.05;
  const double lead_s = static_cast<double>(config_.handoff.latency_ticks + 10) * dt_s_;
  if (mode_ == WalkMode::kWalking && gait_.phase() == GaitPhase::kSwing && replanned_this_step_ &&
      !retime_replanned_this_swing_ && !planner_.in_flight() && !awaiting_plan_ &&
      std::fabs(gait_.touchdown_s() - plan_touchdown_s_) > kRetimeReplan_s && gait_.touchdown_s() - t_s > lead_s) {
    Replan(t_s, dyn, in);
    retime_replanned_this_swing_ = true;
    if (awaiting_plan_) ++stats_.retime_replans;
  }
}

void WalkingBehaviour::SwingTarget(double t_s, wbc::FrameTarget* f) const {
  IgnoreStatus(swing_.Sample(t_s, f), "the swing was planned at liftoff (OnLiftoff)");
  if (!swing_.replanned()) {
    // Eq. 5.4: the placement feedback blended in over the swing (position only).
    const double swing_s = swing_.end_s() - swing_.start_s();
    const double a = swing_s > 0.0 ? Clamp((t_s - swing_.start_s()) / swing_s, 0.0, 1.0) : 1.0;
    f->pos_m.head<2>() += a * placement_m_;
    // With the middle level the blend's own rate is fed forward (the foot PD otherwise damps
    // the re-targeting towards the spline's velocity and the foot lands short).
    if (config_.middle.strategy != MiddleStrategy::kOff && swing_s > 0.0 && a < 1.0) {
      f->vel_mps.head<2>() += placement_m_ / swing_s;
    }
    return;
  }
  // Re-timed: the swing lands on the foothold of its last re-plan; Eq. 5.4 blends in what the
  // placement moved since, over the rest of the swing.
  const double rest_s = swing_.end_s() - blend_t0_s_;
  const Vec2 d = placement_m_ - swing_baked_m_;
  const double a = rest_s > 0.0 ? Clamp((t_s - blend_t0_s_) / rest_s, 0.0, 1.0) : 1.0;
  f->pos_m.head<2>() += a * d;
  if (rest_s > 0.0 && a < 1.0) f->vel_mps.head<2>() += d / rest_s;
}

void WalkingBehaviour::UpdatePlacement(double t_s, const RobotDynamics& dyn, const WalkingInput& in) {
  if (config_.middle.strategy != MiddleStrategy::kOff) {
    UpdateMiddle(t_s, dyn, in);
    return;
  }
  if (!(config_.placement_gain > 0.0) || gait_.phase() != GaitPhase::kSwing || steps_.empty()) {
    if (!gait_.swinging()) placement_m_.setZero();
    return;
  }
  const probe::Scope mark(*probe_, probe::Component::kMiddleLevel);
  ComPlanPoint p;
  if (!Ok(planner_.Sample(t_s, &p))) return;
  const Vec3 off = in.estimate_valid && in.com_offset_m.allFinite() ? in.com_offset_m : Vec3::Zero();
  const Vec2 e_pos = (dyn.CoM() + off).head<2>() - (p.com_m + alpha_ * offset_).head<2>();
  const Vec2 e_vel = dyn.CoMVelocity().head<2>() - p.com_vel_mps.head<2>();
  const double omega = std::sqrt(-dyn.gravity().z() / com_height_m_);
  Vec2 d = config_.placement_gain * (e_pos + e_vel / omega);
  const double n = d.norm();
  if (n > config_.placement_max_m) d *= config_.placement_max_m / n;
  // The adjusted step must still be a valid step from the stance foot.
  const ScheduledStep& s = steps_[0];
  FootPose want = s.target.pose;
  want.pos_m.head<2>() += d;
  CommandCheck check;
  const FootPose got = SaturateStep(feet_[static_cast<std::size_t>(SideIndex(OtherSide(s.target.side)))],
                                    s.target.side, want, config_.limits, &check);
  placement_m_ = got.pos_m.head<2>() - s.target.pose.pos_m.head<2>();
}

void WalkingBehaviour::FootTargets(double t_s, const RobotDynamics& dyn, wbc::IdTargets* t) {
  const std::array<bool, 2> plan = gait_.contact_plan();
  t->in_contact = plan;
  for (int c = 0; c < 2; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    wbc::FrameTarget f;
    const bool swinging = gait_.swinging() && SideIndex(gait_.swing_side()) == c;
    if (swinging && gait_.phase() == GaitPhase::kSwing) {
      SwingTarget(t_s, &f);
    } else if (swinging) {
      // 4.2.1 late touchdown: straight down, fast.
      Vec3 p;
      Mat3 r;
      IgnoreStatus(dyn.FramePlacement(id_params_.contacts[i].frame, &r, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
      f.pos_m = Vec3(swing_.end_pos().x(), swing_.end_pos().y(), p.z());
      f.rot = swing_.end_rot();
      f.vel_mps = Vec3(0.0, 0.0, -config_.late_speed_mps);
      f.acc_mps2 = Vec3(0.0, 0.0, -config_.late_acc_mps2);
    } else {
      f.pos_m = feet_[i].pos_m;
      f.rot = feet_rot_[i];
    }
    t->foot[i] = f;
    foot_target_[i] = f;
  }
  // Pelvis and torso: level as at Start, heading turned with the mean heading of the feet.
  const double turn = WrapAngle(MeanYaw(YawOf(foot_target_[0].rot), YawOf(foot_target_[1].rot)) - feet_yaw0_);
  t->pelvis.rot = YawRotation(turn) * pelvis_rot0_;
  t->torso.rot = YawRotation(turn) * torso_rot0_;
}

void WalkingBehaviour::Tick(const RobotDynamics& dyn, const wbc::ConfigVec& q, const WalkingInput& in, double t_s,
                            wbc::IdTargets* t) {
  *t = wbc::IdTargets{};
  if (!started_) {
    t->com_pos_m = dyn.CoM();
    for (int c = 0; c < 2; ++c) {
      wbc::FrameTarget& f = t->foot[static_cast<std::size_t>(c)];
      IgnoreStatus(dyn.FramePlacement(id_params_.contacts[static_cast<std::size_t>(c)].frame, &f.rot, &f.pos_m), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
    }
    Vec3 p;
    IgnoreStatus(dyn.FramePlacement(id_params_.pelvis_frame, &t->pelvis.rot, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
    if (id_params_.torso_frame >= 0) IgnoreStatus(dyn.FramePlacement(id_params_.torso_frame, &t->torso.rot, &p), "the contact, pelvis and torso frames were validated with the ID parameters in Configure");
    t->joint_q_ref_rad = q.tail<wbc::kNumJoints>();
    t->value_sqrt.setZero();
    t->value_setpoint << t->com_pos_m, Vec3::Zero();
    return;
  }
  ++tick_;
  // A plan of ours published this tick brings its steps.
  if (planner_.Update(tick_) && awaiting_plan_) {
    awaiting_plan_ = false;
    steps_ = pending_steps_;
    // Steps that touched down while the plan was in flight are done (step timing: a replan
    // requested in the swing may be published after an early touchdown).
    for (std::uint32_t k = pending_touchdowns_; k < touchdowns_ && !steps_.empty(); ++k) PopFront(&steps_);
    if (MiddleOptimisesTiming(config_.middle.strategy) && gait_.swinging() && !steps_.empty()) {
      // The plan's timing of this swing; the queue follows the swing's (re-timed) touchdown.
      plan_touchdown_s_ = steps_[0].touchdown_s;
      ShiftQueue(gait_.touchdown_s() - steps_[0].touchdown_s);
    }
    if (mode_ == WalkMode::kStarting) {
      mode_ = WalkMode::kWalking;
      ++stats_.walks;
      offset_.setZero();
      end_touchdown_s_ = -1.0;
      if (!steps_.empty()) IgnoreStatus(gait_.Schedule(steps_[0].target.side, steps_[0].liftoff_s, steps_[0].touchdown_s), "the plan's first step has finite, ordered times (BuildSteps) and no swing is in progress");
    } else {
      offset_.setZero();  // the new plan starts from the actual stance foot
      if (config_.replan_from_estimate) {
        // Blend from the target of the last tick (old plan) to the new plan.
        ComPlanPoint p;
        if (Ok(planner_.Sample(t_s, &p))) {
          switch_pos_ = com_target_ - p.com_m;
          switch_vel_ = com_vel_target_ - p.com_vel_mps;
          switch_t0_s_ = t_s;
        }
      }
    }
  } else if (awaiting_plan_ && !planner_.in_flight()) {
    awaiting_plan_ = false;  // dropped (missed or failed): the previous plan and steps stay
    if (mode_ == WalkMode::kStarting) {
      mode_ = WalkMode::kStanding;
      ++stats_.plan_start_retries;
    }
  }

  const bool stable = Stable(dyn, in);
  GaitInput gi;
  gi.t_s = t_s;
  gi.foot_fz_N = in.foot_fz_N;
  gi.stable = stable;
  const std::uint32_t ev = gait_.Update(gi);
  if (ev & kEventLiftoff) OnLiftoff(t_s, dyn);
  if (ev & kEventTouchdown) {
    OnTouchdown(t_s, dyn, (ev & kEventMissed) != 0);
    // Thesis 5.2.3: with the middle level the CoM plan is made again at every touchdown, from
    // the estimated state and the actual stance foot (the once-per-swing replan stays too).
    if (config_.middle.strategy != MiddleStrategy::kOff && mode_ == WalkMode::kWalking && !steps_.empty()) {
      // Step timing: a replan for a re-timed touchdown may still be in flight; this one follows.
      touchdown_replan_due_ = MiddleOptimisesTiming(config_.middle.strategy) && planner_.in_flight();
      Replan(t_s, dyn, in);
      replanned_this_step_ = false;
    }
  } else if (touchdown_replan_due_ && !planner_.in_flight() && !awaiting_plan_) {
    touchdown_replan_due_ = false;
    if (mode_ == WalkMode::kWalking && !steps_.empty()) {
      const bool swinging = gait_.swinging();
      Replan(t_s, dyn, in);
      if (!swinging) replanned_this_step_ = false;
    }
  }
  if (ev & kEventPause) {
    mode_ = WalkMode::kPaused;
    steps_.Clear();
    awaiting_plan_ = false;
    stable_since_s_ = -1.0;
    BeginStanding(t_s, com_target_, com_vel_target_);
  }
  if (mode_ == WalkMode::kWalking && gait_.swinging() && !replanned_this_step_ &&
      t_s >= gait_.actual_liftoff_s() + config_.replan_fraction * (gait_.touchdown_s() - gait_.liftoff_s())) {
    Replan(t_s, dyn, in);
  }
  if (mode_ == WalkMode::kWalking && steps_.empty() && gait_.phase() == GaitPhase::kStand &&
      end_touchdown_s_ >= 0.0 && t_s >= end_touchdown_s_ + config_.double_support_s + config_.settle_after_s) {
    mode_ = WalkMode::kStanding;
    stop_requested_ = false;
    if (command_.kind == MotionKind::kWalkVelocity && command_.distance_m > 0.0) command_.kind = MotionKind::kStand;
    BeginStanding(t_s, com_target_, com_vel_target_);
  }
  if (mode_ == WalkMode::kPaused) {
    if (stable) {
      if (stable_since_s_ < 0.0) stable_since_s_ = t_s;
    } else {
      stable_since_s_ = -1.0;
    }
    if (stable_since_s_ >= 0.0 && t_s - stable_since_s_ >= config_.resume_stable_s) {
      gait_.Resume();
      mode_ = WalkMode::kStanding;
    }
  }
  if (mode_ == WalkMode::kStanding) {
    if (stop_requested_) {
      stop_requested_ = false;
      command_.kind = MotionKind::kStand;
    }
    TryStart(t_s, dyn);
  }

  if (mode_ == WalkMode::kWalking) {
    PlanTargets(t_s, dyn, in, t);
  } else {
    StandingTarget(t_s, t);
    t->value_sqrt.setZero();
    t->value_setpoint << t->com_pos_m, t->com_vel_mps;
  }
  com_target_ = t->com_pos_m;
  com_vel_target_ = t->com_vel_mps;
  UpdatePlacement(t_s, dyn, in);
  FootTargets(t_s, dyn, t);
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    t->joint_q_ref_rad[j] = config_.posture_joint[static_cast<std::size_t>(j)] ? config_.joint_posture_rad[j] : q(7 + j);
  }
}

}  // namespace fw::walking
