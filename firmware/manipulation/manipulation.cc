// manipulation.cc: the manipulation behaviour (thesis 4.3): commands -> IK targets -> IK ->
// ID targets (Eq. 4.4-4.5), with fall prevention (4.3.4).
#include "firmware/manipulation/manipulation.h"

#include <cmath>
#include <string_view>

namespace fw::manipulation {
namespace {

using Model = RobotModel;
// The frame queries cannot fail: Configure's IK configuration checked every frame id.
constexpr const char* kFramesChecked = "frame ids checked by ValidateIkParams";

// The outer palm loop integrates only while the IK palm is this close to its target, m.
constexpr double kServoIkTolerance_m = 0.005;

// Where Step marks the IK when it is given no probe: nowhere (no sink).
const probe::Probe kNoProbe;

bool IsRotation(const Mat3& r) {
  return r.allFinite() && (r * r.transpose() - Mat3::Identity()).norm() < 1e-6 && r.determinant() > 0.0;
}

}  // namespace

const char* ManipulationModeName(ManipulationMode mode) {
  switch (mode) {
    case ManipulationMode::kIdle: return "idle";
    case ManipulationMode::kHold: return "hold";
    case ManipulationMode::kHands: return "hands";
    case ManipulationMode::kKeyframes: return "keyframes";
    case ManipulationMode::kFrozen: return "frozen";
  }
  return "unknown";
}

Status MakeDefaultManipulationConfig(ManipulationConfig* config) {
  ManipulationConfig c;
  const Status s = ik::MakeDefaultIkParams(&c.ik);
  if (!Ok(s)) return s;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string_view name = Model::kJoints[static_cast<std::size_t>(j)].name;
    c.arm_joint[0][static_cast<std::size_t>(j)] = name.rfind("l_arm_", 0) == 0;
    c.arm_joint[1][static_cast<std::size_t>(j)] = name.rfind("r_arm_", 0) == 0;
  }
  *config = c;
  return Status::kOk;
}

Status ValidateManipulationConfig(const ManipulationConfig& c) {
  if (!Ok(ik::ValidateIkParams(c.ik)) || !Ok(ValidateForceServoConfig(c.force)) ||
      !Ok(safety::ValidateFallPreventionConfig(c.fall))) {
    return Status::kInvalidInput;
  }
  const HandMotionLimits& h = c.hand_limits;
  for (double x : {h.max_speed_mps, h.max_angular_speed_radps, h.min_duration_s, c.keyframe_limits.max_linear_momentum_kgmps,
                   c.keyframe_limits.max_angular_momentum_kgm2ps, c.keyframe_limits.min_segment_s}) {
    if (!std::isfinite(x) || !(x > 0.0)) return Status::kInvalidInput;
  }
  for (double x : {c.keyframe_hand_weight_scale, c.keyframe_joint_weight_scale, c.id_joint_kp, c.id_joint_kd,
                   c.id_joint_weight, c.hand_servo_gain_per_s, c.hand_servo_max_offset_m, c.com_offset_ramp_s}) {
    if (!std::isfinite(x) || x < 0.0) return Status::kInvalidInput;
  }
  return Status::kOk;
}

void ApplyManipulationIdParams(const ManipulationConfig& config, wbc::IdParams* id) {
  id->gains.joint_kp = config.id_joint_kp;
  id->gains.joint_kd = config.id_joint_kd;
  id->weights.qdd = config.id_joint_weight;
}

Status ManipulationBehaviour::Configure(const ManipulationConfig& config) {
  configured_ = false;
  started_ = false;
  Status s = ValidateManipulationConfig(config);
  if (Ok(s)) s = ik_.Configure(config.ik);
  if (Ok(s)) s = fall_.Configure(config.fall);
  if (!Ok(s)) return s;
  config_ = config;
  status_ = ManipulationStatus{};
  keyframes_.Clear();
  for (ForceServo& f : force_) f.Stop();
  configured_ = true;
  return Status::kOk;
}

Status ManipulationBehaviour::Start(const estimation::EstimatorOutput& est, double t_s) {
  if (!configured_) return Status::kNotReady;
  if (!std::isfinite(t_s)) return Status::kInvalidInput;
  const Status s = ik_.Reset(est.q);
  if (!Ok(s)) return s;
  ik_.Describe(&ik_out_);
  posture_rad_ = ik_.q().tail<kNumJoints>();
  Vec3 p;
  IgnoreStatus(ik_.dynamics().FramePlacement(config_.ik.pelvis_frame, &pelvis_rot_, &p),
               kFramesChecked);
  if (config_.ik.torso_frame >= 0)
    IgnoreStatus(ik_.dynamics().FramePlacement(config_.ik.torso_frame, &torso_rot_, &p),
                 kFramesChecked);
  fall_.Reset();
  status_ = ManipulationStatus{};
  for (Vec3& o : servo_offset_) o.setZero();
  offset_valid_since_s_ = -1.0;
  started_ = true;
  HoldHere(t_s);
  status_.mode = ManipulationMode::kHold;
  return Status::kOk;
}

void ManipulationBehaviour::HoldHere(double t_s) {
  (void)t_s;
  keyframes_.Clear();
  for (int h = 0; h < 2; ++h) {
    const std::size_t k = static_cast<std::size_t>(h);
    Mat3 r;
    Vec3 p;
    IgnoreStatus(ik_.dynamics().FramePlacement(config_.ik.hand_frames[k], &r, &p), kFramesChecked);
    hand_[k].Hold(p, r);
    force_[k].Stop();
  }
}

bool ManipulationBehaviour::Accepting(double t_s) {
  if (!started_ || !std::isfinite(t_s)) return false;
  if (status_.frozen) {
    ++status_.refused_commands;
    return false;
  }
  return true;
}

Status ManipulationBehaviour::MoveHand(int hand, const Vec3& pos_m, const Mat3& rot, bool track_orientation,
                                       double duration_s, double t_s) {
  if (hand != kLeftHand && hand != kRightHand) return Status::kInvalidInput;
  if (!pos_m.allFinite() || !IsRotation(rot) || std::isnan(duration_s) || !std::isfinite(t_s)) {
    return Status::kInvalidInput;
  }
  if (!Accepting(t_s)) return Status::kNotReady;
  const std::size_t k = static_cast<std::size_t>(hand);
  if (status_.mode == ManipulationMode::kKeyframes) HoldHere(t_s);
  force_[k].Stop();
  const Status s = hand_[k].MoveTo(t_s, pos_m, rot, duration_s, config_.hand_limits);
  if (Ok(s)) {
    track_orientation_[k] = track_orientation;
    status_.mode = ManipulationMode::kHands;
  }
  return s;
}

Status ManipulationBehaviour::NudgeHand(int hand, const Vec3& dp_m, const Vec3& drot_rad, double t_s) {
  if (hand != kLeftHand && hand != kRightHand) return Status::kInvalidInput;
  if (!dp_m.allFinite() || !drot_rad.allFinite() || !std::isfinite(t_s)) return Status::kInvalidInput;
  if (!Accepting(t_s)) return Status::kNotReady;
  if (status_.mode == ManipulationMode::kKeyframes) HoldHere(t_s);
  const std::size_t k = static_cast<std::size_t>(hand);
  force_[k].Stop();
  const Status s = hand_[k].Nudge(t_s, dp_m, drot_rad, config_.hand_limits);
  if (Ok(s)) status_.mode = ManipulationMode::kHands;
  return s;
}

Status ManipulationBehaviour::PlayKeyframes(const JointConfig* frames, int n, double t_s, int* bad_frame) {
  *bad_frame = -1;
  if (!std::isfinite(t_s)) return Status::kInvalidInput;
  if (!Accepting(t_s)) return Status::kNotReady;
  KeyframeFrames ids;
  ids.sole = config_.ik.sole_frames;
  ids.hand = config_.ik.hand_frames;
  ids.pelvis = config_.ik.pelvis_frame;
  ids.torso = config_.ik.torso_frame;
  const Status s = keyframes_.Plan(ik_.q(), ik_out_.anchor_pos_m, ik_out_.anchor_rot, frames, n, ids,
                                   config_.keyframe_limits, t_s, bad_frame);
  if (!Ok(s)) return s;
  for (ForceServo& f : force_) f.Stop();
  status_.mode = ManipulationMode::kKeyframes;
  return Status::kOk;
}

Status ManipulationBehaviour::PressHand(int hand, const Vec3& normal, double force_N, double t_s) {
  if (hand != kLeftHand && hand != kRightHand) return Status::kInvalidInput;
  if (!normal.allFinite() || !(normal.norm() > 0.5) || !std::isfinite(force_N) || force_N < 0.0 ||
      !std::isfinite(t_s)) {
    return Status::kInvalidInput;
  }
  if (!Accepting(t_s)) return Status::kNotReady;
  if (!config_.wrist_ft_available) return Status::kUnavailable;
  if (status_.mode == ManipulationMode::kKeyframes) HoldHere(t_s);
  const std::size_t k = static_cast<std::size_t>(hand);
  const Status s = force_[k].Start(config_.force, hand_[k].Sample(t_s).pos_m, normal.normalized(), force_N);
  if (Ok(s)) status_.mode = ManipulationMode::kHands;
  return s;
}

Status ManipulationBehaviour::Stop(double t_s) {
  if (!Accepting(t_s)) return Status::kNotReady;
  HoldHere(t_s);
  status_.mode = ManipulationMode::kHold;
  return Status::kOk;
}

void ManipulationBehaviour::ResetFallPrevention() {
  fall_.Reset();
  if (status_.frozen) {
    status_.frozen = false;
    status_.mode = ManipulationMode::kHold;
  }
}

void ManipulationBehaviour::Freeze(const estimation::EstimatorOutput& est, double t_s) {
  // Thesis 4.3.4: terminate the trajectories and keep the current posture: the IK restarts at
  // the measured configuration (so the desired state stops where the robot is, not where the
  // interrupted motion was heading) and every target holds it.
  if (Ok(ik_.Reset(est.q))) ik_.Describe(&ik_out_);
  for (Vec3& o : servo_offset_) o.setZero();
  HoldHere(t_s);
  status_.frozen = true;
  status_.frozen_t_s = t_s;
  status_.mode = ManipulationMode::kFrozen;
}

void ManipulationBehaviour::FillFallInput(const estimation::EstimatorOutput& est, const RobotDynamics& dyn, double t_s,
                                          safety::FallInput* in) const {
  in->t_s = t_s;
  in->com_m = dyn.CoM();
  in->com_vel_mps = dyn.CoMVelocity();
  in->com_offset_m = est.com_offset.valid ? Vec2(est.com_offset.offset_world_m.head<2>()) : Vec2::Zero();
  in->num_support_points = 0;
  double sole_z = 0.0;
  int feet = 0;
  for (int s = 0; s < Model::kNumSoles; ++s) {
    if (!estimation::InContact(est.contact, static_cast<std::size_t>(s))) continue;
    const model::SoleInfo& sole = Model::kSoles[static_cast<std::size_t>(s)];
    for (int c = 0; c < sole.num_contacts && in->num_support_points < safety::kMaxSupportPoints; ++c) {
      Mat3 r;
      Vec3 p;
      IgnoreStatus(
          dyn.FramePlacement(
              Model::kContactFrames[static_cast<std::size_t>(sole.first_contact + c)], &r, &p),
          kFramesChecked);
      in->support_points[static_cast<std::size_t>(in->num_support_points++)] = p.head<2>();
      sole_z += p.z();
      ++feet;
    }
  }
  in->lipm_height_m = est.com_offset.lipm_height_m > 0.0 ? est.com_offset.lipm_height_m
                                                          : in->com_m.z() - (feet > 0 ? sole_z / feet : 0.0);
}

void ManipulationBehaviour::BuildIkTargets(const RobotDynamics& dyn, const std::array<Vec3, 2>& wrist_force_world_N,
                                           const Vec3& com_offset_m, double t_s) {
  ik::IkTargets& t = ik_targets_;
  t = ik::IkTargets{};
  const Vec2 centre = 0.5 * (ik_out_.anchor_pos_m[0] + ik_out_.anchor_pos_m[1]).head<2>();
  // Thesis 3.7 / 4.3.2: the IK's CoM leans into the estimated offset, so the true CoM stays over
  // the support centre.
  t.com_pos_m.head<2>() = centre - com_offset_m.head<2>();
  t.com_pos_m.z() = ik_out_.com_pos_m.z();
  t.pelvis_rot = pelvis_rot_;
  t.torso_rot = torso_rot_;
  t.joint_q_ref_rad = posture_rad_;
  if (status_.mode == ManipulationMode::kKeyframes && keyframes_.planned()) {
    const KeyframeSample k = keyframes_.Sample(t_s);
    status_.keyframe_segment = k.segment;
    t.joint_q_ref_rad = k.q_rad;
    t.joint_qd_ref_radps = k.qd_radps;
    t.joint_weight_scale = config_.keyframe_joint_weight_scale;
    t.com_pos_m.head<2>() = k.com_m.head<2>() - com_offset_m.head<2>();
    t.com_vel_mps.head<2>() = k.com_vel_mps.head<2>();
    t.pelvis_rot = k.pelvis_rot;
    t.pelvis_angvel_radps = k.pelvis_angvel_radps;
    t.torso_rot = k.torso_rot;
    t.torso_angvel_radps = k.torso_angvel_radps;
    for (int h = 0; h < 2; ++h) {
      const std::size_t i = static_cast<std::size_t>(h);
      ik::HandTarget& ht = t.hand[i];
      ht.active = true;
      ht.pos_m = k.hand_pos_m[i];
      ht.rot = k.hand_rot[i];
      ht.vel_mps = k.hand_vel_mps[i];
      ht.angvel_radps = k.hand_angvel_radps[i];
      ht.weight_scale = config_.keyframe_hand_weight_scale;
    }
    return;
  }
  status_.keyframe_segment = -1;
  bool moving = false;
  for (int h = 0; h < 2; ++h) {
    const std::size_t i = static_cast<std::size_t>(h);
    const HandSample s = hand_[i].Sample(t_s);
    ik::HandTarget& ht = t.hand[i];
    ht.active = true;
    ht.track_orientation = track_orientation_[i];
    ht.pos_m = s.pos_m;
    ht.rot = s.rot;
    ht.vel_mps = s.vel_mps;
    ht.angvel_radps = s.angvel_radps;
    if (force_[i].active()) {
      IgnoreStatus(force_[i].Step(wrist_force_world_N[i], &ht.pos_m),
                   "a non-finite wrist force holds the servo's offset (force_servo.h)");
      ht.vel_mps.setZero();
      moving = true;
    } else if (hand_[i].Finished(t_s) && status_.mode != ManipulationMode::kFrozen) {
      // Outer palm loop while holding: integrate the goal's error on the estimated state.
      Mat3 r;
      Vec3 palm;
      IgnoreStatus(dyn.FramePlacement(config_.ik.hand_frames[i], &r, &palm), kFramesChecked);
      // Anti-windup: only while the IK itself follows its target (a goal the IK cannot reach,
      // blocked by a limit or a capsule pair, is not integrated).
      const bool ik_follows = (ik_out_.hand_pos_m[i] - (hand_[i].goal_pos() + servo_offset_[i])).norm() <
                              kServoIkTolerance_m;
      if (palm.allFinite() && ik_follows) {
        Vec3& o = servo_offset_[i];
        o += (config_.hand_servo_gain_per_s * config_.ik.dt_s) * (hand_[i].goal_pos() - palm);
        const double n = o.norm();
        if (n > config_.hand_servo_max_offset_m) o *= config_.hand_servo_max_offset_m / n;
      }
    }
    ht.pos_m += servo_offset_[i];
    moving = moving || !hand_[i].Finished(t_s);
    // The arm's joints follow the IK (qd* = 0: damping, no pull back to the start posture).
    for (int j = 0; j < kNumJoints; ++j) {
      if (config_.arm_joint[i][static_cast<std::size_t>(j)]) t.joint_q_ref_rad[j] = ik_.q()(7 + j);
    }
  }
  if (status_.mode == ManipulationMode::kHands && !moving) status_.mode = ManipulationMode::kHold;
}

void ManipulationBehaviour::WriteIdTargets(wbc::IdTargets* t) const {
  // Eq. 4.4: the Cartesian targets are the IK's internal state (positions and velocities), with
  // no feed-forward acceleration; Eq. 4.5: joints track q_ik, qd_ik.
  *t = wbc::IdTargets{};
  const ik::IkOutput& o = ik_out_;
  t->com_pos_m = o.com_pos_m;
  t->com_vel_mps = o.com_vel_mps;
  t->pelvis.rot = o.pelvis_rot;
  t->pelvis.angvel_radps = o.pelvis_angvel_radps;
  t->torso.rot = o.torso_rot;
  t->torso.angvel_radps = o.torso_angvel_radps;
  t->in_contact = {true, true};
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    t->foot[k].pos_m = o.anchor_pos_m[k];
    t->foot[k].rot = o.anchor_rot[k];
  }
  t->joint_q_ref_rad = o.q.tail<kNumJoints>();
  t->joint_qd_ref_radps = o.v.tail<kNumJoints>();
}

Status ManipulationBehaviour::Step(const estimation::EstimatorOutput& est, const RobotDynamics& dyn,
                                   const std::array<Vec3, 2>& wrist_force_world_N, const Vec3& com_offset_m, double t_s,
                                   wbc::IdTargets* targets, const probe::Probe* probe) {
  if (!started_) {
    status_.ik_status = Status::kNotReady;
    return Status::kNotReady;
  }
  // The corrected capture point is monitored always; only an enabled fall prevention acts on it.
  safety::FallInput in;
  FillFallInput(est, dyn, t_s, &in);
  IgnoreStatus(fall_.Check(in, &status_.fall),
               "on bad input status_.fall keeps reporting the latch");
  if (config_.fall_prevention_enabled && status_.fall.triggered && !status_.frozen) Freeze(est, t_s);
  const Vec3 offset = com_offset_m.allFinite() ? com_offset_m : Vec3::Zero();
  BuildIkTargets(dyn, wrist_force_world_N, offset, t_s);
  ik::IkContactMeasurement contacts;
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    contacts.in_contact[k] = estimation::InContact(est.contact, k);
    contacts.sole_pos_m[k] = est.sole_pos_world_m[k];
    contacts.sole_rot[k] = est.sole_rot_world[k];
  }
  const probe::Probe& mark_on = probe != nullptr ? *probe : kNoProbe;
  Status s;
  {
    const probe::Scope mark(mark_on, probe::Component::kInverseKinematics);
    s = ik_.Step(ik_targets_, contacts, &ik_out_);
  }
  mark_on.Count(probe::Counter::kIkQpIterations, ik_out_.qp_iterations);
  status_.ik_status = s;
  WriteIdTargets(targets);
  for (int h = 0; h < 2; ++h) {
    const std::size_t k = static_cast<std::size_t>(h);
    status_.hand_target_pos_m[k] = ik_targets_.hand[k].pos_m;
    status_.hand_target_rot[k] = ik_targets_.hand[k].rot;
    status_.hand_ik_error_m[k] = (ik_out_.hand_pos_m[k] - ik_targets_.hand[k].pos_m).norm();
    status_.hand_servo_offset_m[k] = servo_offset_[k];
  }
  status_.pressing = force_[0].active() || force_[1].active();
  const std::size_t pk = force_[1].active() ? 1 : 0;
  status_.press_force_N = force_[pk].normal_force_N();
  status_.press_depth_m = force_[pk].depth_m();
  return s;
}

Status ManipulationBehaviour::Start(const behaviour::BehaviourContext& ctx) { return Start(ctx.est, ctx.t_s); }

Status ManipulationBehaviour::Step(const behaviour::BehaviourContext& ctx, wbc::IdTargets* targets) {
  const std::array<Vec3, 2> no_wrist_force{{Vec3::Zero(), Vec3::Zero()}};
  const Vec3 offset = RampedComOffset(ctx.est, ctx.t_s);
  return Step(ctx.est, ctx.dyn, no_wrist_force, offset, ctx.t_s, targets, &ctx.probe);
}

// The controller's ramp of the thesis 3.7 compensation (controller.cc, ApplyCompensation),
// applied to the IK's CoM target instead of the ID's.
Vec3 ManipulationBehaviour::RampedComOffset(const estimation::EstimatorOutput& est, double t_s) {
  const estimation::ComOffsetOutput& co = est.com_offset;
  if (co.valid && co.force_world_N.allFinite() && co.offset_world_m.allFinite()) {
    if (offset_valid_since_s_ < 0.0) offset_valid_since_s_ = t_s;
  } else {
    offset_valid_since_s_ = -1.0;
  }
  if (!config_.lean_into_com_offset || offset_valid_since_s_ < 0.0) return Vec3::Zero();
  const double ramp =
      config_.com_offset_ramp_s > 0.0 ? std::fmin(1.0, (t_s - offset_valid_since_s_) / config_.com_offset_ramp_s) : 1.0;
  Vec3 offset = ramp * co.offset_world_m;
  offset.z() = 0.0;
  return offset;
}

}  // namespace fw::manipulation
