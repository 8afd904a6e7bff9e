// inverse_kinematics.cc: assembly, solution and integration of the QP inverse kinematics
// (thesis 3.6).
#include "firmware/ik/inverse_kinematics.h"

#include <cmath>

#include "firmware/model/configuration.h"
#include "firmware/wbc/so3_error.h"

namespace fw::ik {
namespace {

using Model = RobotModel;

bool TargetsFinite(const IkTargets& t) {
  bool ok = t.com_pos_m.allFinite() && t.com_vel_mps.allFinite() && std::isfinite(t.com_weight_scale) &&
            t.pelvis_rot.allFinite() && t.pelvis_angvel_radps.allFinite() && t.torso_rot.allFinite() &&
            t.torso_angvel_radps.allFinite() && std::isfinite(t.orientation_weight_scale) &&
            t.joint_q_ref_rad.allFinite() && t.joint_qd_ref_radps.allFinite() && std::isfinite(t.joint_weight_scale);
  for (const HandTarget& h : t.hand) {
    ok = ok && h.pos_m.allFinite() && h.rot.allFinite() && h.vel_mps.allFinite() && h.angvel_radps.allFinite() &&
         std::isfinite(h.weight_scale);
  }
  return ok;
}

bool ContactsFinite(const IkContactMeasurement& c) {
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (c.in_contact[k] && (!c.sole_pos_m[k].allFinite() || !c.sole_rot[k].allFinite())) return false;
  }
  return true;
}

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// v scaled down to length at most max_norm.
Vec3 Saturate(const Vec3& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vec3(v * (max_norm / n)) : v;
}

// Each component of v clamped to [-max_abs, max_abs] (a blocked axis, e.g. a hand held by a
// Cartesian limit, does not slow the others as a norm saturation would).
Vec3 ClampComponents(const Vec3& v, double max_abs) { return v.cwiseMax(-max_abs).cwiseMin(max_abs); }
double NonNegative(double x) { return x > 0.0 ? x : 0.0; }

// The frame queries below cannot fail: ValidateIkParams checked every frame id in Configure.
constexpr const char* kFramesChecked = "frame ids checked by ValidateIkParams";

}  // namespace

InverseKinematicsQp::InverseKinematicsQp() {
  jac_.setZero();
  jcom_.setZero();
  for (Mat<6, kNv>& j : body_jac_) j.setZero();
  body_jac_valid_.fill(false);
  problem_.Clear(kNumVariables, 0, kNumInequalities);
}

Status InverseKinematicsQp::Configure(const IkParams& params) {
  configured_ = false;
  started_ = false;
  const Status s = ValidateIkParams(params);
  if (!Ok(s)) return s;
  params_ = params;
  configured_ = true;
  total_failures_ = 0;
  consecutive_failures_ = 0;
  solver_.Reset();
  return Status::kOk;
}

Status InverseKinematicsQp::Reset(const ConfigVec& q) {
  if (!configured_) return Status::kNotReady;
  const double qn = model::BaseQuaternion(q).norm();
  if (!q.allFinite() || !(std::fabs(qn - 1.0) <= RobotDynamics::kQuaternionNormTolerance)) {
    return Status::kInvalidInput;
  }
  q_ = q;
  const Quat quat = model::BaseQuaternion(q).normalized();
  q_(3) = quat.w();
  q_(4) = quat.x();
  q_(5) = quat.y();
  q_(6) = quat.z();
  for (int j = 0; j < kNumJoints; ++j) q_(7 + j) = Clamp(q_(7 + j), params_.q_min_rad[j], params_.q_max_rad[j]);
  v_.setZero();
  v_prev_.setZero();
  ComputeKinematicsAtState();
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    IgnoreStatus(dyn_.FramePlacement(params_.sole_frames[k], &anchor_rot_[k], &anchor_pos_[k]),
                 kFramesChecked);
  }
  consecutive_failures_ = 0;
  solver_.Reset();
  started_ = true;
  assembled_ok_ = false;
  return Status::kOk;
}

void InverseKinematicsQp::ComputeKinematicsAtState() {
  IgnoreStatus(dyn_.ComputeKinematics(q_),
               "q_ is finite and normalised: checked in Reset, integrated after");
  dyn_.ComputeCentroidalMatrix();
  body_jac_valid_.fill(false);
  // Capsule pair distances at q_ (the next tick's constraint rows and this tick's report).
  std::array<WorldCapsule, kNumCapsules> caps{};
  std::array<bool, kNumCapsules> have{};
  min_pair_distance_ = kInfinity;
  min_pair_ = -1;
  const int n = static_cast<int>(params_.collision_pairs.size());
  for (int i = 0; i < n; ++i) {
    const CapsulePair& p = params_.collision_pairs[static_cast<std::size_t>(i)];
    for (int c : {p.capsule_a, p.capsule_b}) {
      const std::size_t k = static_cast<std::size_t>(c);
      if (!have[k]) {
        IgnoreStatus(CapsuleInWorld(dyn_, c, &caps[k]), "capsule ids checked by ValidateIkParams");
        have[k] = true;
      }
    }
    const std::size_t k = static_cast<std::size_t>(i);
    const WorldCapsule& ca = caps[static_cast<std::size_t>(p.capsule_a)];
    const WorldCapsule& cb = caps[static_cast<std::size_t>(p.capsule_b)];
    PairGeometry& g = pair_geom_[k];
    g = CapsuleDistance(ca, cb);
    has_second_[k] = SecondWitness(ca, cb, g, &pair_geom2_[k]);
    if (g.distance_m < min_pair_distance_) {
      min_pair_distance_ = g.distance_m;
      min_pair_ = i;
    }
  }
}

const Mat<6, kNv>& InverseKinematicsQp::BodyJacobian(int body) {
  const std::size_t b = static_cast<std::size_t>(body);
  if (!body_jac_valid_[b]) {
    // Frame index == body index for body frames; the bodies come from the capsule table.
    IgnoreStatus(dyn_.FrameJacobian(body, &body_jac_[b]), "body ids of the model's capsules");
    body_jac_valid_[b] = true;
  }
  return body_jac_[b];
}

void InverseKinematicsQp::AdaptAnchors(const IkContactMeasurement& contacts) {
  if (!ContactsFinite(contacts)) return;
  const double a = params_.anchor_alpha;
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    if (!contacts.in_contact[k]) continue;
    // Eq. 3.33; the orientation moves the same fraction along the geodesic.
    anchor_pos_[k] = a * contacts.sole_pos_m[k] + (1.0 - a) * anchor_pos_[k];
    const Quat from(anchor_rot_[k]);
    const Quat to(contacts.sole_rot[k]);
    anchor_rot_[k] = from.normalized().slerp(a, to.normalized()).toRotationMatrix();
  }
}

Status InverseKinematicsQp::Assemble(const IkTargets& targets) {
  assembled_ok_ = false;
  if (!configured_ || !started_) return assemble_status_ = Status::kNotReady;
  if (!TargetsFinite(targets)) return assemble_status_ = Status::kInvalidInput;
  problem_.n = kNumVariables;
  problem_.me = 0;
  problem_.mi = kNumInequalities;
  const Status costs = AddCosts(targets);  // a term over the cost's capacity (a build error)
  if (!Ok(costs)) return assemble_status_ = costs;
  AddBounds();
  AddCollisionRows();
  AddCartesianLimitRows();
  AddComLimitRows();
  if (!problem_.G.allFinite() || !problem_.g.allFinite() || !problem_.CI.allFinite() || !problem_.ci.allFinite()) {
    return assemble_status_ = Status::kInvalidInput;
  }
  assembled_ok_ = true;
  return assemble_status_ = Status::kOk;
}

Status InverseKinematicsQp::AddCosts(const IkTargets& t) {
  Status status = Status::kOk;
  const IkWeights& w = params_.weights;
  const IkGains& g = params_.gains;
  cost_.Reset(kNumVariables);
  Mat3 r;
  Vec3 p;

  // Contact anchors (3.6.1): Eq. 3.37-3.38 with x_d* = x_anchor*, xd_d* = 0.
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    IgnoreStatus(dyn_.FramePlacement(params_.sole_frames[k], &r, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.sole_frames[k], &jac_), kFramesChecked);
    Vec6 xd;
    xd.head<3>() = g.foot_kp * (anchor_pos_[k] - p);
    xd.tail<3>() = g.foot_kp * wbc::RotationError(anchor_rot_[k], r);
    KeepFirstError(&status, cost_.Add(c == 0 ? "left_foot" : "right_foot", w.foot, jac_, xd));
  }
  // Hands: palm pose, Eq. 3.37-3.38.
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const HandTarget& h = t.hand[k];
    if (!h.active) continue;
    const double scale = NonNegative(h.weight_scale);
    IgnoreStatus(dyn_.FramePlacement(params_.hand_frames[k], &r, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.hand_frames[k], &jac_), kFramesChecked);
    const Vec3 xd = ClampComponents(g.hand_kp_linear * (h.pos_m - p), g.hand_max_speed_mps) + h.vel_mps;
    KeepFirstError(&status, cost_.Add(c == 0 ? "left_hand" : "right_hand", w.hand_linear * scale,
                                      jac_.topRows<3>(), xd));
    if (h.track_orientation) {
      const Vec3 wd =
          Saturate(g.hand_kp_angular * wbc::RotationError(h.rot, r), g.hand_max_angular_speed_radps) + h.angvel_radps;
      KeepFirstError(&status, cost_.Add(c == 0 ? "left_hand_orientation" : "right_hand_orientation",
                                        w.hand_angular * scale, jac_.bottomRows<3>(), wd));
    }
  }
  // CoM velocity (Eq. 3.37 with J_com): horizontal rows, height optional.
  {
    dyn_.CoMJacobian(&jcom_);
    const Vec3 cd = g.com_kp * (t.com_pos_m - dyn_.CoM()) + t.com_vel_mps;
    const double wc = w.com * NonNegative(t.com_weight_scale);
    if (t.track_com_height) {
      KeepFirstError(&status, cost_.Add("com", wc, jcom_, cd));
    } else {
      KeepFirstError(&status, cost_.Add("com", wc, jcom_.topRows<2>(), cd.head<2>()));
    }
  }
  // Pelvis and torso orientation: angular rows of Eq. 3.37.
  const double wo = NonNegative(t.orientation_weight_scale);
  {
    IgnoreStatus(dyn_.FramePlacement(params_.pelvis_frame, &r, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.pelvis_frame, &jac_), kFramesChecked);
    const Vec3 wd = g.pelvis_kp * wbc::RotationError(t.pelvis_rot, r) + t.pelvis_angvel_radps;
    KeepFirstError(&status, cost_.Add("pelvis", w.pelvis * wo, jac_.bottomRows<3>(), wd));
  }
  if (params_.torso_frame >= 0) {
    IgnoreStatus(dyn_.FramePlacement(params_.torso_frame, &r, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.torso_frame, &jac_), kFramesChecked);
    const Vec3 wd = g.torso_kp * wbc::RotationError(t.torso_rot, r) + t.torso_angvel_radps;
    KeepFirstError(&status, cost_.Add("torso", w.torso * wo, jac_.bottomRows<3>(), wd));
  }
  // Eq. 3.39: qd* = K_p (q_ref - q_ik) + qd_ref on the joints, zero (regularisation) on the base.
  {
    TangentVec target = TangentVec::Zero();
    target.tail<kNumJoints>() =
        g.joint_kp * (t.joint_q_ref_rad - q_.tail<kNumJoints>()) + t.joint_qd_ref_radps;
    KeepFirstError(&status,
                   cost_.AddIdentity("joint", w.joint * NonNegative(t.joint_weight_scale), target));
  }
  // Eq. 3.40: change in velocity.
  KeepFirstError(&status, cost_.AddIdentity("velocity_change", w.velocity_change, v_prev_));
  // Floor.
  KeepFirstError(&status, cost_.AddIdentity("floor", w.floor, TangentVec::Zero()));
  KeepFirstError(&status, cost_.CopyTo(&problem_));
  return status;
}

void InverseKinematicsQp::AddBounds() {
  const double dt = params_.dt_s;
  for (int i = 0; i < 6; ++i) {
    problem_.lower[i] = -kInfinity;
    problem_.upper[i] = kInfinity;
  }
  // Eq. 3.41, q_min <= q + qd dt <= q_max, intersected with |qd| <= qd_max; clamping both ends
  // into [-qd_max, qd_max] keeps lower <= upper even if q_ik sits outside its limits.
  for (int j = 0; j < kNumJoints; ++j) {
    const double vmax = params_.qd_max_radps[j];
    const double qj = q_(7 + j);
    problem_.lower[6 + j] = Clamp((params_.q_min_rad[j] - qj) / dt, -vmax, vmax);
    problem_.upper[6 + j] = Clamp((params_.q_max_rad[j] - qj) / dt, -vmax, vmax);
  }
}

void InverseKinematicsQp::AddCollisionRows() {
  collision_rows_ = 0;
  const int n = static_cast<int>(params_.collision_pairs.size());
  Mat<1, kNv> row;
  for (int r = 0; r < kNumCollisionRows; ++r) {
    problem_.CI.row(r).setZero();
    problem_.ci[r] = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const CapsulePair& pair = params_.collision_pairs[k];
    const int ba = RobotModel::kCapsules[static_cast<std::size_t>(pair.capsule_a)].body;
    const int bb = RobotModel::kCapsules[static_cast<std::size_t>(pair.capsule_b)].body;
    for (int witness = 0; witness < 2; ++witness) {
      if (witness == 1 && !has_second_[k]) continue;
      const PairGeometry& geom = witness == 0 ? pair_geom_[k] : pair_geom2_[k];
      if (geom.distance_m > params_.collision_influence_m) continue;
      // Velocity damper (Eq. 3.36 with gain k instead of 1/dt): d_dot + k (d - eps) >= 0, the
      // demanded separation speed capped when already inside the margin.
      DistanceJacobianRow(geom, BodyJacobian(ba), dyn_.BodyPosition(ba), BodyJacobian(bb), dyn_.BodyPosition(bb),
                          &row);
      const int r = witness == 0 ? i : kFirstSecondWitnessRow + i;
      problem_.CI.row(r) = row;
      problem_.ci[r] = std::fmax(params_.collision_gain_per_s * (geom.distance_m - pair.margin_m),
                                 -params_.max_recovery_speed_mps);
      ++collision_rows_;
    }
  }
}

void InverseKinematicsQp::AddCartesianLimitRows() {
  const double dt = params_.dt_s;
  const double vrec = params_.max_recovery_speed_mps;
  const int n = static_cast<int>(params_.cartesian_limits.size());
  for (int l = 0; l < kMaxCartesianLimits; ++l) {
    const int r0 = kFirstLimitRow + 6 * l;
    for (int r = r0; r < r0 + 6; ++r) {
      problem_.CI.row(r).setZero();
      problem_.ci[r] = 0.0;
    }
    if (l >= n) continue;
    const CartesianLimit& lim = params_.cartesian_limits[static_cast<std::size_t>(l)];
    Mat3 rot;
    Vec3 p;
    IgnoreStatus(dyn_.FramePlacement(lim.frame, &rot, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(lim.frame, &jac_), kFramesChecked);
    // Eq. 3.42 divided by dt: J_k qd + (x_k - x_k^-) / dt >= 0 and -J_k qd + (x_k^+ - x_k) / dt >= 0.
    for (int k = 0; k < 3; ++k) {
      if (std::isfinite(lim.lower_m[k])) {
        problem_.CI.row(r0 + 2 * k) = jac_.row(k);
        problem_.ci[r0 + 2 * k] = std::fmax((p[k] - lim.lower_m[k]) / dt, -vrec);
      }
      if (std::isfinite(lim.upper_m[k])) {
        problem_.CI.row(r0 + 2 * k + 1) = -jac_.row(k);
        problem_.ci[r0 + 2 * k + 1] = std::fmax((lim.upper_m[k] - p[k]) / dt, -vrec);
      }
    }
  }
}

void InverseKinematicsQp::AddComLimitRows() {
  const double dt = params_.dt_s;
  const double vrec = params_.max_recovery_speed_mps;
  const int r0 = kFirstComLimitRow;
  for (int r = r0; r < r0 + 4; ++r) {
    problem_.CI.row(r).setZero();
    problem_.ci[r] = 0.0;
  }
  if (!params_.enable_com_limit) return;
  // jcom_ holds J_com at q_ik (AddCosts). Rows as Eq. 3.42 divided by dt.
  const Vec2 centre = 0.5 * (anchor_pos_[0] + anchor_pos_[1]).head<2>();
  const Vec2 c = dyn_.CoM().head<2>() - centre;
  for (int k = 0; k < 2; ++k) {
    problem_.CI.row(r0 + 2 * k) = jcom_.row(k);
    problem_.ci[r0 + 2 * k] = std::fmax((c[k] - params_.com_limit_lower_m[k]) / dt, -vrec);
    problem_.CI.row(r0 + 2 * k + 1) = -jcom_.row(k);
    problem_.ci[r0 + 2 * k + 1] = std::fmax((params_.com_limit_upper_m[k] - c[k]) / dt, -vrec);
  }
}

Status InverseKinematicsQp::SolveAssembled() {
  if (!assembled_ok_) {
    solve_status_ = assemble_status_;
  } else {
    options_.max_iterations = params_.max_qp_iterations;
    options_.warm_start = true;
    const Status s = solver_.Solve(problem_, options_, &result_);
    solve_status_ = (s == Status::kOk && !result_.x.allFinite()) ? Status::kNumericalFailure : s;
  }
  if (Ok(solve_status_)) {
    v_ = result_.x;
    consecutive_failures_ = 0;
  } else {
    v_.setZero();  // safe output: the desired state holds still
    ++consecutive_failures_;
    ++total_failures_;
  }
  return solve_status_;
}

void InverseKinematicsQp::Advance(IkOutput* out) {
  if (started_) {
    ConfigVec next;
    if (Ok(model::Integrate<Model>(q_, v_, params_.dt_s, &next))) {
      // The bounds of Eq. 3.41 hold up to the solver's tolerance: clamp the rest.
      for (int j = 0; j < kNumJoints; ++j) next(7 + j) = Clamp(next(7 + j), params_.q_min_rad[j], params_.q_max_rad[j]);
      q_ = next;
    } else {
      v_.setZero();
    }
    v_prev_ = v_;
    ComputeKinematicsAtState();
  }
  WriteOutput(out);
}

void InverseKinematicsQp::WriteOutput(IkOutput* out) const {
  out->status = started_ ? solve_status_ : Status::kNotReady;
  out->used_fallback = !Ok(out->status);
  out->q = q_;
  out->v = v_;
  out->com_pos_m = dyn_.CoM();
  Mat<3, kNv> jcom;
  dyn_.CoMJacobian(&jcom);
  out->com_vel_mps = jcom * v_;
  Mat<6, kNv> j;
  Vec3 p;
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    IgnoreStatus(
        dyn_.FramePlacement(params_.hand_frames[k], &out->hand_rot[k], &out->hand_pos_m[k]),
        kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.hand_frames[k], &j), kFramesChecked);
    out->hand_vel[k] = j * v_;
    out->anchor_pos_m[k] = anchor_pos_[k];
    out->anchor_rot[k] = anchor_rot_[k];
  }
  IgnoreStatus(dyn_.FramePlacement(params_.pelvis_frame, &out->pelvis_rot, &p), kFramesChecked);
  IgnoreStatus(dyn_.FrameJacobian(params_.pelvis_frame, &j), kFramesChecked);
  out->pelvis_angvel_radps = j.bottomRows<3>() * v_;
  if (params_.torso_frame >= 0) {
    IgnoreStatus(dyn_.FramePlacement(params_.torso_frame, &out->torso_rot, &p), kFramesChecked);
    IgnoreStatus(dyn_.FrameJacobian(params_.torso_frame, &j), kFramesChecked);
    out->torso_angvel_radps = j.bottomRows<3>() * v_;
  }
  out->min_pair_distance_m = min_pair_distance_;
  out->min_pair = min_pair_;
  out->collision_rows = collision_rows_;
  int active_rows = 0, active_bounds = 0;
  if (Ok(solve_status_)) {
    for (const qp::ActiveConstraint& a : result_.active) {
      if (a.kind == qp::ConstraintKind::kInequality && a.index < kNumCollisionRows) ++active_rows;
      if (a.kind == qp::ConstraintKind::kLowerBound || a.kind == qp::ConstraintKind::kUpperBound) ++active_bounds;
    }
  }
  out->active_collision_rows = active_rows;
  out->active_joint_bounds = active_bounds;
  out->qp_iterations = result_.iterations;
  out->consecutive_failures = consecutive_failures_;
  out->total_failures = total_failures_;
}

Status InverseKinematicsQp::Step(const IkTargets& targets, const IkContactMeasurement& contacts, IkOutput* out) {
  if (!configured_ || !started_) {
    solve_status_ = Status::kNotReady;
    WriteOutput(out);
    return out->status;
  }
  if (!ContactsFinite(contacts)) {
    assembled_ok_ = false;
    assemble_status_ = Status::kInvalidInput;
  } else {
    AdaptAnchors(contacts);
    IgnoreStatus(Assemble(targets), "kept in assemble_status_, which SolveAssembled reports");
  }
  IgnoreStatus(SolveAssembled(), "kept in solve_status_, reported through out->status");
  Advance(out);
  return out->status;
}

}  // namespace fw::ik

// The solver at the IK's sizes (one instantiation, so the embedded checks see its code).
namespace fw::qp {
template class Solver<ik::kNumVariables, 0, ik::kNumInequalities>;
}  // namespace fw::qp
