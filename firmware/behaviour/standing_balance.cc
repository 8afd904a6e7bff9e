// standing_balance.cc: the standing balance behaviour and the scenario scripts.
#include "firmware/behaviour/standing_balance.h"

#include <algorithm>
#include <cmath>

#include "firmware/behaviour/min_jerk.h"
#include "firmware/behaviour/standing_posture.h"

namespace fw::behaviour {
namespace {

// Scenario figures (the issue): squat 10 cm, stand on one foot for 5 s. The lift height of the
// free foot (5 cm) and the move times (2 s for a CoM shift of 11 cm, so the CoM acceleration
// stays under 0.2 m/s^2) are chosen here.
constexpr double kSquatDepth_m = 0.10;
constexpr double kFootLift_m = 0.05;
constexpr double kSingleSupport_s = 5.0;
// The lowered foot aims 3 mm below its start pose, so it is surely on the ground when the plan
// loads it again.
constexpr double kTouchdownDepth_m = 0.003;

BalanceKeyframe Frame(double duration_s, ComAnchor anchor, double height_m = 0.0, bool left = true,
                      bool right = true, double lift_right_m = 0.0) {
  BalanceKeyframe k;
  k.duration_s = duration_s;
  k.com_anchor = anchor;
  k.com_height_offset_m = height_m;
  k.in_contact = {left, right};
  k.foot_lift_m = {0.0, lift_right_m};
  return k;
}

}  // namespace

const char* BalanceTaskName(BalanceTask task) {
  switch (task) {
    case BalanceTask::kStand: return "stand";
    case BalanceTask::kShiftLeft: return "shift_left";
    case BalanceTask::kSquat: return "squat";
    case BalanceTask::kStandOnLeft: return "stand_on_left";
  }
  return "unknown";
}

Status MakeBalanceScript(BalanceTask task, BalanceScript* script) {
  script->Clear();
  using A = ComAnchor;
  Status s = script->PushBack(Frame(1.0, A::kSupportCentre));  // from the hand-over CoM to the centre
  auto add = [&](const BalanceKeyframe& k) {
    if (Ok(s)) s = script->PushBack(k);
  };
  switch (task) {
    case BalanceTask::kStand:
      break;
    case BalanceTask::kShiftLeft:
      add(Frame(0.5, A::kSupportCentre));
      add(Frame(2.0, A::kLeftSole));
      add(Frame(2.0, A::kLeftSole));
      add(Frame(2.0, A::kSupportCentre));
      break;
    case BalanceTask::kSquat:
      add(Frame(0.5, A::kSupportCentre));
      add(Frame(2.0, A::kSupportCentre, -kSquatDepth_m));
      add(Frame(1.0, A::kSupportCentre, -kSquatDepth_m));
      add(Frame(2.0, A::kSupportCentre));
      break;
    case BalanceTask::kStandOnLeft:
      add(Frame(0.5, A::kSupportCentre));
      add(Frame(2.0, A::kLeftSole));
      add(Frame(0.5, A::kLeftSole, 0.0, true, false));               // unload the right foot
      add(Frame(1.0, A::kLeftSole, 0.0, true, false, kFootLift_m));   // lift it
      add(Frame(kSingleSupport_s, A::kLeftSole, 0.0, true, false, kFootLift_m));
      add(Frame(1.0, A::kLeftSole, 0.0, true, false, -kTouchdownDepth_m));  // put it down
      add(Frame(0.5, A::kLeftSole, 0.0, true, true, -kTouchdownDepth_m));   // load it
      add(Frame(2.0, A::kSupportCentre));
      break;
  }
  return s;
}

Status MakeDefaultBalanceConfig(BalanceTask task, BalanceConfig* config) {
  BalanceConfig c;
  Status s = MakeBalanceScript(task, &c.script);
  if (!Ok(s)) return s;
  s = MakeStandingPostureTask(&c.joint_posture_rad, &c.posture_joint);
  if (!Ok(s)) return s;
  *config = c;
  return Status::kOk;
}

Status StandingBalance::Configure(const BalanceConfig& config, const wbc::IdParams& id_params) {
  configured_ = false;
  started_ = false;
  keyframe_ = -1;
  if (!config.joint_posture_rad.allFinite()) return Status::kInvalidInput;
  for (const BalanceKeyframe& k : config.script) {
    if (!std::isfinite(k.duration_s) || !(k.duration_s > 0.0) || !std::isfinite(k.com_height_offset_m) ||
        !std::isfinite(k.foot_lift_m[0]) || !std::isfinite(k.foot_lift_m[1])) {
      return Status::kInvalidInput;
    }
  }
  if (!Ok(wbc::ValidateIdParams(id_params))) return Status::kInvalidInput;
  if (config.flywheel.enabled) {
    const Status fs = flywheel_.Configure(config.flywheel, RobotDynamics::Mass(), config.flywheel.com_height_m,
                                          robot::kGravity_mps2);
    if (!Ok(fs)) return fs;
  }
  config_ = config;
  id_params_ = id_params;
  configured_ = true;
  return Status::kOk;
}

Status StandingBalance::Start(const BehaviourContext& ctx) {
  if (!configured_) return Status::kNotReady;
  const RobotDynamics& dyn = ctx.dyn;
  started_ = true;
  keyframe_ = 0;
  t_start_s_ = ctx.t_s;
  com_start_ = dyn.CoM();
  // The frames were validated with the ID parameters in Configure: placements cannot fail.
  Status s = Status::kOk;
  for (std::size_t c = 0; c < 2; ++c) {
    if (Ok(s)) s = dyn.FramePlacement(id_params_.contacts[c].frame, &sole_rot_[c], &sole_pos_[c]);
  }
  Vec3 p;
  if (Ok(s)) s = dyn.FramePlacement(id_params_.pelvis_frame, &pelvis_rot_, &p);
  if (Ok(s) && id_params_.torso_frame >= 0) s = dyn.FramePlacement(id_params_.torso_frame, &torso_rot_, &p);
  com_target_ = com_start_;
  flywheel_.Reset();
  flywheel_last_t_s_ = -1.0;
  flywheel_out_ = FlywheelBalanceOutput{};
  flywheel_status_ = Status::kOk;
  return s;
}

Vec3 StandingBalance::AnchorPoint(ComAnchor a) const {
  switch (a) {
    case ComAnchor::kLeftSole: return sole_pos_[0];
    case ComAnchor::kRightSole: return sole_pos_[1];
    case ComAnchor::kSupportCentre: break;
  }
  return 0.5 * (sole_pos_[0] + sole_pos_[1]);
}

Status StandingBalance::Step(const BehaviourContext& ctx, wbc::IdTargets* t) {
  const RobotDynamics& dyn = ctx.dyn;
  const wbc::ConfigVec& q = ctx.est.q;
  const double t_s = ctx.t_s;
  *t = wbc::IdTargets{};
  if (!started_) {
    t->com_pos_m = dyn.CoM();
    Vec3 p;
    Status s = dyn.FramePlacement(id_params_.pelvis_frame, &t->pelvis.rot, &p);
    if (Ok(s) && id_params_.torso_frame >= 0) s = dyn.FramePlacement(id_params_.torso_frame, &t->torso.rot, &p);
    for (std::size_t c = 0; c < 2; ++c) {
      wbc::FrameTarget& f = t->foot[c];
      if (Ok(s)) s = dyn.FramePlacement(id_params_.contacts[c].frame, &f.rot, &f.pos_m);
    }
    t->joint_q_ref_rad = q.tail<wbc::kNumJoints>();
    com_target_ = t->com_pos_m;
    return Ok(s) ? Status::kNotReady : s;
  }
  // The keyframe playing and the state the previous one ended in.
  const int n = static_cast<int>(config_.script.size());
  double t_in = t_s - t_start_s_;
  int k = 0;
  while (k < n && t_in >= config_.script[static_cast<std::size_t>(k)].duration_s) {
    t_in -= config_.script[static_cast<std::size_t>(k)].duration_s;
    ++k;
  }
  keyframe_ = k;
  Vec2 from_xy = com_start_.head<2>();
  double from_h = 0.0;
  std::array<double, 2> from_lift{{0.0, 0.0}};
  if (k > 0) {
    const BalanceKeyframe& prev = config_.script[static_cast<std::size_t>(k - 1)];
    from_xy = AnchorPoint(prev.com_anchor).head<2>();
    from_h = prev.com_height_offset_m;
    from_lift = prev.foot_lift_m;
  }
  BalanceKeyframe cur;
  MinJerk m;
  if (k < n) {
    cur = config_.script[static_cast<std::size_t>(k)];
    m = MinJerkAt(t_in, cur.duration_s);
  } else {
    // Finished: hold the last keyframe's state.
    if (n > 0) cur = config_.script[static_cast<std::size_t>(n - 1)];
    from_xy = n > 0 ? AnchorPoint(cur.com_anchor).head<2>() : com_start_.head<2>();
    from_h = cur.com_height_offset_m;
    from_lift = cur.foot_lift_m;
    m.s = 1.0;
  }
  const Vec2 to_xy = n > 0 ? AnchorPoint(cur.com_anchor).head<2>() : from_xy;
  const Vec2 d_xy = to_xy - from_xy;
  const double d_h = cur.com_height_offset_m - from_h;
  t->com_pos_m.head<2>() = from_xy + m.s * d_xy;
  t->com_pos_m.z() = com_start_.z() + from_h + m.s * d_h;
  t->com_vel_mps << m.ds * d_xy, m.ds * d_h;
  t->com_acc_mps2 << m.dds * d_xy, m.dds * d_h;
  com_target_ = t->com_pos_m;

  t->pelvis.rot = pelvis_rot_;
  t->torso.rot = torso_rot_;
  t->in_contact = cur.in_contact;
  for (int c = 0; c < 2; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    wbc::FrameTarget& f = t->foot[i];
    const double dl = cur.foot_lift_m[i] - from_lift[i];
    f.rot = sole_rot_[i];
    f.pos_m = sole_pos_[i];
    f.pos_m.z() += from_lift[i] + m.s * dl;
    f.vel_mps.z() = m.ds * dl;
    f.acc_mps2.z() = m.dds * dl;
  }
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    t->joint_q_ref_rad[j] = config_.posture_joint[static_cast<std::size_t>(j)] ? config_.joint_posture_rad[j] : q(7 + j);
  }
  if (config_.flywheel.enabled) ApplyFlywheel(ctx, t);
  return Status::kOk;
}

void StandingBalance::ApplyFlywheel(const BehaviourContext& ctx, wbc::IdTargets* t) {
  const RobotDynamics& dyn = ctx.dyn;
  FlywheelBalanceInput& in = flywheel_in_;
  // Support box: the axis-aligned bounds of the planned supporting soles' rectangles (the ID's,
  // margin included) at their Start() poses; the soles' mean height is the LIPFM's ground.
  Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
  double ground_z_m = 0.0;
  int supporting = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    if (!t->in_contact[c]) continue;
    const wbc::ContactParams& cp = id_params_.contacts[c];
    for (int corner = 0; corner < 4; ++corner) {
      const Vec3 local((corner & 1) != 0 ? cp.x_max_m : cp.x_min_m, (corner & 2) != 0 ? cp.y_max_m : cp.y_min_m, 0.0);
      const Vec2 w = (sole_pos_[c] + sole_rot_[c] * local).head<2>();
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    ground_z_m += sole_pos_[c].z();
    ++supporting;
  }
  if (supporting == 0) {  // no support planned: nothing to balance on, keep the script's targets
    flywheel_status_ = Status::kNotReady;
    return;
  }
  ground_z_m /= supporting;
  // The CoM of the LIPFM is the true one: the model's plus the estimated offset (thesis 3.7; the
  // controller moves the CoM target by -offset and applies F_err at the CoM for the ID).
  const estimation::ComOffsetOutput& co = ctx.est.com_offset;
  const Vec3 offset = co.valid && co.offset_world_m.allFinite() ? Vec3(co.offset_world_m.x(), co.offset_world_m.y(), 0.0)
                                                                 : Vec3::Zero();
  in.com_m = dyn.CoM() + offset;
  in.com_vel_mps = dyn.CoMVelocity();
  in.angular_momentum_Nms = dyn.CentroidalMomentum().tail<3>();
  Mat3 torso_rot;
  Vec3 p;
  const int lean_frame = id_params_.torso_frame >= 0 ? id_params_.torso_frame : id_params_.pelvis_frame;
  const Mat3& lean_ref = id_params_.torso_frame >= 0 ? torso_rot_ : pelvis_rot_;
  IgnoreStatus(dyn.FramePlacement(lean_frame, &torso_rot, &p), "the frames were validated in Configure");
  in.torso_lean_rad = LeanOf(torso_rot, lean_ref);
  in.reference_xy_m = t->com_pos_m.head<2>();
  in.reference_vel_xy_mps = t->com_vel_mps.head<2>();
  in.support_min_xy_m = lo;
  in.support_max_xy_m = hi;
  in.com_height_m = in.com_m.z() - ground_z_m;
  in.dt_s = flywheel_last_t_s_ >= 0.0 ? std::clamp(ctx.t_s - flywheel_last_t_s_, 0.0, 0.1) : 0.0;
  flywheel_last_t_s_ = ctx.t_s;
  flywheel_status_ = flywheel_.Step(in, &flywheel_out_);
  const FlywheelBalanceOutput& o = flywheel_out_;
  // CoM: the LIPFM acceleration as the feedforward, no PD in the planes the QPs run (they are
  // the feedback); the others keep the script's targets (FlywheelBalanceConfig::coronal_plane).
  const int planes = config_.flywheel.coronal_plane ? 2 : 1;
  for (int a = 0; a < planes; ++a) {
    t->com_pos_m(a) = in.com_m(a);
    t->com_vel_mps(a) = in.com_vel_mps(a);
    t->com_acc_mps2(a) = o.com_acc_xy_mps2(a);
  }
  // Ldot* = -K_L L + Ldot_d in the ID: Ldot_d = tau + K_L L_planned, so in x, y the ID's damping
  // acts towards the planned momentum, Ldot* = tau - K_L (L - L_planned) (5.3.2: z stays a pure
  // damping term).
  t->angular_momentum_rate_Nm = o.angular_momentum_rate_Nm;
  t->angular_momentum_rate_Nm.head<2>() += id_params_.gains.angular_momentum_kd * o.momentum_xy_Nms;
  // Lean: the torso and the pelvis follow the flywheel's angle, rate and acceleration.
  const Vec3 w(o.lean_rate_radps.x(), o.lean_rate_radps.y(), 0.0);
  const Vec3 alpha(o.lean_acc_radps2.x(), o.lean_acc_radps2.y(), 0.0);
  t->torso.rot = LeanedRotation(torso_rot_, o.lean_rad);
  t->torso.angvel_radps = w;
  t->torso.angacc_radps2 = alpha;
  // The pelvis takes the sagittal lean only (the hip strategy); rolling it on one foot swings the
  // free leg's hip down and the free foot into the ground (ODE simulation, pushes to the right).
  t->pelvis.rot = LeanedRotation(pelvis_rot_, Vec2(0.0, o.lean_rad.y()));
  t->pelvis.angvel_radps = Vec3(0.0, w.y(), 0.0);
  t->pelvis.angacc_radps2 = Vec3(0.0, alpha.y(), 0.0);
  // CoP: each supporting sole at the desired CoP's forward position; in double support the
  // lateral position sets the weight share (Eq. 3.26).
  for (std::size_t c = 0; c < 2; ++c) {
    const Vec3 d = sole_rot_[c].transpose() * Vec3(o.cop_xy_m.x() - sole_pos_[c].x(), o.cop_xy_m.y() - sole_pos_[c].y(), 0.0);
    t->cop_sole_m[c] = supporting == 1 && planes == 2 ? Vec2(d.head<2>()) : Vec2(d.x(), 0.0);
  }
  if (supporting == 2 && planes == 2) {
    const double span = sole_pos_[0].y() - sole_pos_[1].y();
    if (std::fabs(span) > 1e-3) t->weight_left = std::clamp((o.cop_xy_m.y() - sole_pos_[1].y()) / span, 0.0, 1.0);
  }
}

}  // namespace fw::behaviour
