// inverse_dynamics.cc: assembly and solution of the whole-body inverse dynamics QP (thesis 3.5).
#include "firmware/wbc/inverse_dynamics.h"

#include <cmath>

#include "firmware/wbc/so3_error.h"

namespace fw::wbc {
namespace {

using Model = RobotModel;
constexpr double kMass_kg = Model::kTotalMass_kg;
// The frame queries cannot fail: Assemble runs only on IdParams that ValidateIdParams accepted,
// which checks every frame id.
constexpr const char* kFramesChecked = "frame ids checked by ValidateIdParams";
// A support factor this close to its target snaps onto it (the low-pass never gets there).
constexpr double kSupportSnap = 1e-3;
// Below this normal force (N) a sole's CoP is reported as 0.
constexpr double kCopMinForce_N = 1.0;
// The QP is solved in x~ = D^-1 X with D = diag(1 (qdd), kWrenchScale_N (lambda)), so that the
// wrench columns (N) have the size of the acceleration columns (rad/s^2): without it the
// Hessian's condition number reaches 1e15 when few terms are on (measured in the isolation
// tests) and the solver's Cholesky factor loses every digit.
constexpr double kWrenchScale_N = 100.0;

double Clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

bool TargetsFinite(const IdTargets& t) {
  auto frame_ok = [](const FrameTarget& f) {
    return f.pos_m.allFinite() && f.rot.allFinite() && f.vel_mps.allFinite() && f.angvel_radps.allFinite() &&
           f.acc_mps2.allFinite() && f.angacc_radps2.allFinite();
  };
  bool ok = t.com_pos_m.allFinite() && t.com_vel_mps.allFinite() && t.com_acc_mps2.allFinite() &&
            t.angular_momentum_rate_Nm.allFinite() && frame_ok(t.pelvis) && frame_ok(t.torso) &&
            std::isfinite(t.weight_left) && t.joint_q_ref_rad.allFinite() && t.joint_qd_ref_radps.allFinite() &&
            t.joint_qdd_ref_radps2.allFinite() && t.tau_ref_Nm.allFinite() && t.value_sqrt.allFinite() &&
            t.value_setpoint.allFinite() && t.external_force_N.allFinite();
  for (int c = 0; c < kNumContacts; ++c) {
    ok = ok && frame_ok(t.foot[static_cast<std::size_t>(c)]) && t.cop_sole_m[static_cast<std::size_t>(c)].allFinite();
  }
  return ok;
}

}  // namespace

InverseDynamicsQp::InverseDynamicsQp() {
  Jc_.setZero();
  jdv_c_.setZero();
  h_mod_.setZero();
  T_.setZero();
  t0_.setZero();
  jcom_.setZero();
  jframe_.setZero();
  a6_.setZero();
  a_wrench_.setZero();
  tau_prev_.setZero();
  wrench_prev_.setZero();
  problem_.Clear(kNumVariables, kNumEqualities, kNumInequalities);
}

Status InverseDynamicsQp::Configure(const IdParams& params) {
  configured_ = false;
  const Status s = ValidateIdParams(params);
  if (!Ok(s)) return s;
  params_ = params;
  configured_ = true;
  total_failures_ = 0;
  Reset();
  return Status::kOk;
}

void InverseDynamicsQp::Reset() {
  support_init_ = false;
  support_.fill(0.0);
  plan_prev_.fill(false);
  for (Vec6& w : wrench_release_) w.setZero();
  tau_prev_.setZero();
  wrench_prev_.setZero();
  consecutive_failures_ = 0;
  assembled_ok_ = false;
  assemble_status_ = Status::kNotReady;
  solver_.Reset();
  problem_.Clear(kNumVariables, kNumEqualities, kNumInequalities);
}

void InverseDynamicsQp::Seed(const JointVec& tau_prev_Nm, const WrenchVec& wrench_prev,
                             const std::array<double, kNumContacts>& support) {
  tau_prev_ = tau_prev_Nm.allFinite() ? tau_prev_Nm : JointVec::Zero();
  wrench_prev_ = wrench_prev.allFinite() ? wrench_prev : WrenchVec::Zero();
  for (int c = 0; c < kNumContacts; ++c) {
    const double s = support[static_cast<std::size_t>(c)];
    support_[static_cast<std::size_t>(c)] = std::isfinite(s) ? Clamp01(s) : 0.0;
  }
  support_init_ = true;
  for (int c = 0; c < kNumContacts; ++c) {
    plan_prev_[static_cast<std::size_t>(c)] = support_[static_cast<std::size_t>(c)] > 0.5;
    wrench_release_[static_cast<std::size_t>(c)] = wrench_prev_.segment<6>(6 * c);
  }
}

void InverseDynamicsQp::UpdateSupport(const IdTargets& targets) {
  const double alpha = 1.0 - std::exp(-params_.dt_s / params_.contact_blend_tau_s);
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const bool plan = targets.in_contact[k];
    // The plan releases the contact: remember its wrench, which the blend term scales down.
    if (!plan && (plan_prev_[k] || !support_init_)) {
      wrench_release_[k] = wrench_prev_.segment<6>(6 * c);
      if (!support_init_) wrench_release_[k].setZero();
    }
    plan_prev_[k] = plan;
    const double target = plan ? 1.0 : 0.0;
    double s = support_init_ ? support_[k] + alpha * (target - support_[k]) : target;
    if (std::fabs(s - target) < kSupportSnap) s = target;
    support_[k] = s;
  }
  support_init_ = true;
}

// Share of the weight each sole should carry: w* for the left foot (given, or from the CoM
// target projected on the segment between the soles), then scaled by the support factors.
void InverseDynamicsQp::ComputeWeightShares(const IdTargets& t, std::array<double, kNumContacts>* share) const {
  double w_left = t.weight_left;
  if (!(w_left >= 0.0 && w_left <= 1.0)) {
    const Vec2 pl = pos_c_[0].head<2>(), pr = pos_c_[1].head<2>();
    const Vec2 d = pl - pr;
    const double dd = d.squaredNorm();
    w_left = dd > 1e-9 ? Clamp01((t.com_pos_m.head<2>() - pr).dot(d) / dd) : 0.5;
  }
  const double a = support_[0] * w_left, b = support_[1] * (1.0 - w_left);
  const double sum = a + b;
  if (sum > 1e-9) {
    (*share)[0] = a / sum;
    (*share)[1] = b / sum;
  } else {
    // Only one supporting foot and a w* of exactly 0 or 1 for the other: all on the supporter.
    const double ss = support_[0] + support_[1];
    (*share)[0] = ss > 1e-9 ? support_[0] / ss : 0.0;
    (*share)[1] = ss > 1e-9 ? support_[1] / ss : 0.0;
  }
}

template <typename DA, typename DB>
void InverseDynamicsQp::AddTerm(IdTerm term, double weight, const Eigen::MatrixBase<DA>& a,
                                const Eigen::MatrixBase<DB>& b, int col) {
  if (!(weight > 0.0)) return;
  if (Ok(cost_.Add(IdTermName(term), weight, a, b, col))) term_weight_[static_cast<std::size_t>(term)] = weight;
}

template <typename DB>
void InverseDynamicsQp::AddIdentityTerm(IdTerm term, double weight, const Eigen::MatrixBase<DB>& target, int col) {
  if (!(weight > 0.0)) return;
  if (Ok(cost_.AddIdentity(IdTermName(term), weight, target, col))) {
    term_weight_[static_cast<std::size_t>(term)] = weight;
  }
}

Status InverseDynamicsQp::Assemble(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v,
                                   const IdTargets& targets) {
  assembled_ok_ = false;
  if (!configured_) return assemble_status_ = Status::kNotReady;
  if (!q.allFinite() || !v.allFinite() || !TargetsFinite(targets) || !Ok(ValidateIdParams(params_))) {
    return assemble_status_ = Status::kInvalidInput;
  }
  UpdateSupport(targets);

  // Model terms: sole Jacobians, h' (Eq. 3.45), torque map (Eq. 3.15).
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const int frame = params_.contacts[k].frame;
    Mat<6, kNv> j;
    IgnoreStatus(dyn.FrameJacobian(frame, &j), kFramesChecked);
    Jc_.middleRows<6>(6 * c) = j;
    Vec6 jdv;
    IgnoreStatus(dyn.FrameJdotV(frame, &jdv), kFramesChecked);
    jdv_c_.segment<6>(6 * c) = jdv;
    IgnoreStatus(dyn.FramePlacement(frame, &rot_c_[k], &pos_c_[k]), kFramesChecked);
    IgnoreStatus(dyn.FrameVelocity(frame, &vel_c_[k]), kFramesChecked);
  }
  dyn.CoMJacobian(&jcom_);
  h_mod_ = dyn.h();
  h_mod_.noalias() -= jcom_.transpose() * targets.external_force_N;
  T_.leftCols<kNv>() = dyn.M().bottomRows<kNumJoints>();
  T_.rightCols<kNumWrench>() = -Jc_.rightCols<kNumJoints>().transpose();
  t0_ = h_mod_.tail<kNumJoints>();

  AddCosts(dyn, q, v, targets);
  AddConstraints(dyn);
  ScaleProblem();
  if (!problem_.G.allFinite() || !problem_.g.allFinite()) return assemble_status_ = Status::kInvalidInput;
  assembled_ok_ = true;
  return assemble_status_ = Status::kOk;
}

void InverseDynamicsQp::AddCosts(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v,
                                 const IdTargets& t) {
  const IdWeights& w = params_.weights;
  const IdGains& g = params_.gains;
  cost_.Reset(kNumVariables);
  term_weight_.fill(0.0);

  // CoM: linear rows of Eq. 3.20 divided by the mass, i.e. J_com qdd + Jdot_com v = comdd*.
  {
    const Vec3 comdd = LinearPd(t.com_pos_m, dyn.CoM(), t.com_vel_mps, dyn.CoMVelocity(), t.com_acc_mps2, g.com_kp,
                                g.com_kd);
    AddTerm(IdTerm::kCom, w.com, jcom_, comdd - dyn.CoMJdotV(), 0);
  }
  // Angular momentum about the CoM: angular rows of Eq. 3.20.
  {
    const Vec3 l = dyn.CentroidalMomentum().tail<3>();
    const Vec3 ldot = -g.angular_momentum_kd * l + t.angular_momentum_rate_Nm;
    AddTerm(IdTerm::kAngularMomentum, w.angular_momentum, dyn.Cmm().bottomRows<3>(), ldot - dyn.CmmDotV().tail<3>(), 0);
  }
  // Pelvis and torso orientation: angular rows of Eq. 3.18 with Eq. 3.19.
  auto orientation = [&](IdTerm term, double weight, int frame, const FrameTarget& ft, const Vec3& kp, const Vec3& kd) {
    if (!(weight > 0.0) || frame < 0) return;
    Mat3 r;
    Vec3 p;
    Vec6 vel, jdv;
    IgnoreStatus(dyn.FramePlacement(frame, &r, &p), kFramesChecked);
    IgnoreStatus(dyn.FrameVelocity(frame, &vel), kFramesChecked);
    IgnoreStatus(dyn.FrameJdotV(frame, &jdv), kFramesChecked);
    IgnoreStatus(dyn.FrameJacobian(frame, &jframe_), kFramesChecked);
    const Vec3 alpha = AngularPd(ft.rot, r, ft.angvel_radps, vel.tail<3>(), ft.angacc_radps2, kp, kd);
    AddTerm(term, weight, jframe_.bottomRows<3>(), alpha - jdv.tail<3>(), 0);
  };
  orientation(IdTerm::kPelvis, w.pelvis, params_.pelvis_frame, t.pelvis, g.pelvis_kp, g.pelvis_kd);
  orientation(IdTerm::kTorso, w.torso, params_.torso_frame, t.torso, g.torso_kp, g.torso_kd);

  // Feet: Eq. 3.18; a supporting foot is a high-weight soft constraint with xdd* = 0, a swing
  // foot tracks its target; the support factor blends weight and target (3.5.1).
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const double s = support_[k];
    const double weight = w.foot * (1.0 + (w.stance_foot_factor - 1.0) * s);
    const FrameTarget& ft = t.foot[k];
    Vec6 xdd;
    xdd.head<3>() = LinearPd(ft.pos_m, pos_c_[k], ft.vel_mps, vel_c_[k].head<3>(), ft.acc_mps2, g.swing_kp_lin,
                             g.swing_kd_lin);
    xdd.tail<3>() = AngularPd(ft.rot, rot_c_[k], ft.angvel_radps, vel_c_[k].tail<3>(), ft.angacc_radps2,
                              g.swing_kp_ang, g.swing_kd_ang);
    xdd *= (1.0 - s);
    AddTerm(c == 0 ? IdTerm::kLeftFoot : IdTerm::kRightFoot, weight, Jc_.middleRows<6>(6 * c),
            xdd - jdv_c_.segment<6>(6 * c), 0);
  }

  // CoP of each foot (Eq. 3.25): rows [0 0 px 0 1 0; 0 0 py -1 0 0] diag(R', R') on lambda_i.
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const Mat3& r = rot_c_[k];
    const Vec2& p = t.cop_sole_m[k];
    Mat<2, 6> a;
    a.block<1, 3>(0, 0) = p.x() * r.col(2).transpose();
    a.block<1, 3>(0, 3) = r.col(1).transpose();
    a.block<1, 3>(1, 0) = p.y() * r.col(2).transpose();
    a.block<1, 3>(1, 3) = -r.col(0).transpose();
    AddTerm(c == 0 ? IdTerm::kLeftCop : IdTerm::kRightCop, w.cop * support_[k], a, Vec2::Zero(),
            kFirstLambda + 6 * c);
  }

  // Weight distribution (Eq. 3.26), double support only: (1 - w*) Fz_L - w* Fz_R = 0.
  std::array<double, kNumContacts> share{};
  ComputeWeightShares(t, &share);
  {
    const double wl = share[0];
    Mat<1, kNumWrench> a = Mat<1, kNumWrench>::Zero();
    a(0, 2) = 1.0 - wl;
    a(0, 8) = -wl;
    const double both = std::fmin(support_[0], support_[1]);
    AddTerm(IdTerm::kWeightDistribution, w.weight_distribution * both, a, Vec<1>::Zero(), kFirstLambda);
  }

  // Direct tracking (Eq. 3.27): joint accelerations with the 3.5.4 joint gains.
  {
    const JointVec qdd = g.joint_kp * (t.joint_q_ref_rad - q.tail<kNumJoints>()) +
                         g.joint_kd * (t.joint_qd_ref_radps - v.tail<kNumJoints>()) + t.joint_qdd_ref_radps2;
    AddIdentityTerm(IdTerm::kJointAcceleration, w.qdd, qdd, 6);
  }
  // Wrench regularisation (Eq. 3.27): zero except the vertical forces, m g times the share.
  {
    WrenchVec target = WrenchVec::Zero();
    for (int c = 0; c < kNumContacts; ++c) target(6 * c + 2) = share[static_cast<std::size_t>(c)] * kMass_kg * -dyn.gravity().z();
    AddIdentityTerm(IdTerm::kWrenchRegularisation, w.reg_force, target, kFirstLambda);
  }
  // 3.5.1 contact blend: wrench towards s lambda_ref with weight (1 - s) w_unloaded.
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const double s = support_[k];
    Vec6 ref = Vec6::Zero();
    if (t.in_contact[k]) {
      ref(2) = share[k] * kMass_kg * -dyn.gravity().z();
    } else {
      ref = wrench_release_[k];
    }
    AddIdentityTerm(c == 0 ? IdTerm::kLeftBlend : IdTerm::kRightBlend, w.unloaded_contact * (1.0 - s), s * ref,
                    kFirstLambda + 6 * c);
  }
  // Torque target (Eq. 3.27): T X + t0 = tau*.
  AddTerm(IdTerm::kTorqueRegularisation, w.reg_torque, T_, t.tau_ref_Nm - t0_, 0);
  // Change in wrench and torque (Eq. 3.28).
  AddIdentityTerm(IdTerm::kWrenchChange, w.d_force, wrench_prev_, kFirstLambda);
  AddTerm(IdTerm::kTorqueChange, w.d_torque, T_, tau_prev_ - t0_, 0);

  // Value function of the CoM (Eq. 3.21-3.23): |V' (B J_com qdd + X0 - X*)|, B = [dt^2/2; dt].
  if (w.value_function > 0.0) {
    const double dt = params_.dt_s;
    const Vec3 c = dyn.CoM(), cd = dyn.CoMVelocity(), jdv = dyn.CoMJdotV();
    a6_.topRows<3>() = (0.5 * dt * dt) * jcom_;
    a6_.bottomRows<3>() = dt * jcom_;
    Vec6 x0;
    x0.head<3>() = c + cd * dt + 0.5 * jdv * dt * dt;
    x0.tail<3>() = cd + jdv * dt;
    jframe_.noalias() = t.value_sqrt * a6_;
    const Vec6 b = t.value_sqrt * (t.value_setpoint - x0);
    AddTerm(IdTerm::kValueFunction, w.value_function, jframe_, b, 0);
  }

  // Floor: keeps G positive definite whatever the weights.
  AddIdentityTerm(IdTerm::kFloorQdd, w.floor_qdd, TangentVec::Zero(), 0);
  AddIdentityTerm(IdTerm::kFloorWrench, w.floor_wrench, WrenchVec::Zero(), kFirstLambda);

  IgnoreStatus(cost_.CopyTo(&problem_),
               "cost_ was Reset to kNumVariables columns, the size of problem_");
}

void InverseDynamicsQp::AddConstraints(const RobotDynamics& dyn) {
  IdProblem& p = problem_;
  p.n = kNumVariables;
  p.me = kNumEqualities;
  p.mi = kNumInequalities;
  // Eq. 3.16: M_u qdd - J_u' lambda + h'_u = 0 (base rows: base-frame force and torque).
  p.CE.block<kNumEqualities, kNv>(0, 0) = dyn.M().topRows<6>();
  p.CE.block<kNumEqualities, kNumWrench>(0, kFirstLambda) = -Jc_.leftCols<6>().transpose();
  p.ce.head<kNumEqualities>() = h_mod_.head<6>();

  // Per sole: rows on lambda_i only. F^b = R' F, M^b = R' M (Eq. 3.29), so the sole-frame
  // component k of F is R.col(k)' F.
  const double mu = params_.mu;
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const Vec3 ex = rot_c_[k].col(0), ey = rot_c_[k].col(1), ez = rot_c_[k].col(2);
    const ContactParams& cp = params_.contacts[k];
    const int r0 = kRowsPerContact * c;
    const int col = kFirstLambda + 6 * c;
    for (int r = r0; r < r0 + kRowsPerContact; ++r) {
      p.CI.row(r).setZero();
      p.ci[r] = 0.0;
    }
    auto set = [&](int row, const Vec3& f, const Vec3& m) {
      p.CI.block<1, 3>(row, col) = f.transpose();
      p.CI.block<1, 3>(row, col + 3) = m.transpose();
    };
    // Friction pyramid (Eq. 3.30): mu Fz^b -+ Fx^b >= 0, mu Fz^b -+ Fy^b >= 0.
    set(r0 + 0, mu * ez - ex, Vec3::Zero());
    set(r0 + 1, mu * ez + ex, Vec3::Zero());
    set(r0 + 2, mu * ez - ey, Vec3::Zero());
    set(r0 + 3, mu * ez + ey, Vec3::Zero());
    // CoP (Eq. 3.31): d_x^- <= -My^b / Fz^b <= d_x^+, d_y^- <= Mx^b / Fz^b <= d_y^+.
    set(r0 + 4, -cp.x_min_m * ez, -ey);
    set(r0 + 5, cp.x_max_m * ez, ey);
    set(r0 + 6, -cp.y_min_m * ez, ex);
    set(r0 + 7, cp.y_max_m * ez, -ex);
    // Fz^b >= 0 (Eq. 3.32) and the blended cap s Fz_max - Fz^b >= 0 (3.5.1).
    set(r0 + 8, ez, Vec3::Zero());
    set(r0 + 9, -ez, Vec3::Zero());
    p.ci[r0 + 9] = support_[k] * params_.fz_max_N;
  }
  // Joint torque limits through Eq. 3.15: -tau_max <= T X + t0 <= tau_max.
  const int rt = kRowsPerContact * kNumContacts;
  for (int j = 0; j < kNumJoints; ++j) {
    const double tmax = params_.tau_max_Nm[j];
    if (std::isfinite(tmax)) {
      p.CI.row(rt + 2 * j) = -T_.row(j);
      p.ci[rt + 2 * j] = tmax - t0_[j];
      p.CI.row(rt + 2 * j + 1) = T_.row(j);
      p.ci[rt + 2 * j + 1] = tmax + t0_[j];
    } else {
      p.CI.row(rt + 2 * j).setZero();
      p.ci[rt + 2 * j] = 0.0;
      p.CI.row(rt + 2 * j + 1).setZero();
      p.ci[rt + 2 * j + 1] = 0.0;
    }
  }
}

double InverseDynamicsQp::wrench_scale() { return kWrenchScale_N; }

void InverseDynamicsQp::ScaleProblem() {
  IdProblem& p = problem_;
  p.G.rightCols<kNumWrench>() *= kWrenchScale_N;
  p.G.bottomRows<kNumWrench>() *= kWrenchScale_N;
  p.g.tail<kNumWrench>() *= kWrenchScale_N;
  p.CE.rightCols<kNumWrench>() *= kWrenchScale_N;
  p.CI.rightCols<kNumWrench>() *= kWrenchScale_N;
}

void InverseDynamicsQp::Fallback(Status status, IdOutput* out) {
  ++total_failures_;
  ++consecutive_failures_;
  out->status = status;
  out->used_fallback = true;
  out->qdd.setZero();
  out->tau_Nm = tau_prev_;
  out->wrench_world = wrench_prev_;
  out->qp_iterations = result_.iterations;
  out->objective = 0.0;
}

Status InverseDynamicsQp::SolveAssembled(IdOutput* out) {
  out->support = support_;
  if (!assembled_ok_) {
    Fallback(assemble_status_, out);
  } else {
    options_.max_iterations = params_.max_qp_iterations;
    options_.warm_start = true;
    const Status s = solver_.Solve(problem_, options_, &result_);
    VariableVec x = result_.x;
    x.tail<kNumWrench>() *= kWrenchScale_N;
    JointVec tau = T_ * x + t0_;
    if (s == Status::kOk && x.allFinite() && tau.allFinite()) {
      // Eq. 3.15 reproduces the limits up to the solver's feasibility tolerance; clamp the rest.
      for (int j = 0; j < kNumJoints; ++j) {
        const double m = params_.tau_max_Nm[j];
        tau[j] = tau[j] > m ? m : (tau[j] < -m ? -m : tau[j]);
      }
      out->status = Status::kOk;
      out->used_fallback = false;
      out->qdd = x.head<kNv>();
      out->wrench_world = x.tail<kNumWrench>();
      out->tau_Nm = tau;
      out->qp_iterations = result_.iterations;
      out->objective = result_.objective;
      tau_prev_ = tau;
      wrench_prev_ = out->wrench_world;
      consecutive_failures_ = 0;
    } else {
      Fallback(s == Status::kOk ? Status::kNumericalFailure : s, out);
    }
  }
  for (int c = 0; c < kNumContacts; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    const Mat3& r = rot_c_[k];
    Vec6& ws = out->wrench_sole[k];
    ws.head<3>() = r.transpose() * out->wrench_world.segment<3>(6 * c);
    ws.tail<3>() = r.transpose() * out->wrench_world.segment<3>(6 * c + 3);
    out->cop_sole_m[k] = ws(2) > kCopMinForce_N ? Vec2(-ws(4) / ws(2), ws(3) / ws(2)) : Vec2::Zero();
  }
  out->consecutive_failures = consecutive_failures_;
  out->total_failures = total_failures_;
  return out->status;
}

Status InverseDynamicsQp::Solve(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v,
                                const IdTargets& targets, IdOutput* out) {
  IgnoreStatus(Assemble(dyn, q, v, targets),
               "kept in assemble_status_, which SolveAssembled reports");
  return SolveAssembled(out);
}

}  // namespace fw::wbc
