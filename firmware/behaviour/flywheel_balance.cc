// flywheel_balance.cc: the two-plane LIPFM angular momentum controller (thesis 5.3, Eq. 5.9).
#include "firmware/behaviour/flywheel_balance.h"

#include <algorithm>
#include <cmath>

#include "firmware/planner/dare.h"
#include "firmware/wbc/so3_error.h"

namespace fw::behaviour {
namespace {

constexpr int kSagittal = 0;
constexpr int kCoronal = 1;

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

Vec2 LeanOf(const Mat3& rot, const Mat3& reference) {
  // RotationError(rd, r) is the rotation vector of rd r'; rot reference' = RotationError(rot, reference).
  return wbc::RotationError(rot, reference).head<2>();
}

Mat3 LeanedRotation(const Mat3& reference, const Vec2& lean_rad) {
  const Vec3 w(lean_rad.x(), lean_rad.y(), 0.0);
  const double a = w.norm();
  if (a < 1e-15) return reference;
  return Mat3(Eigen::AngleAxisd(a, w / a)) * reference;
}

Status FlywheelBalance::Configure(const FlywheelBalanceConfig& config, double mass_kg, double com_height_m,
                                  double gravity_mps2) {
  ready_ = false;
  Reset();
  const FlywheelBalanceConfig& c = config;
  if (!Positive(mass_kg) || !Positive(com_height_m) || !Positive(gravity_mps2) || !Positive(c.inertia_sagittal_kgm2) ||
      !Positive(c.inertia_coronal_kgm2) || !Positive(c.torque_max_Nm) || !Positive(c.angle_max_sagittal_rad) ||
      !Positive(c.angle_max_coronal_rad) || !std::isfinite(c.cop_inset_m) || c.cop_inset_m < 0.0 ||
      !c.q_diag.allFinite() || (c.q_diag.array() < 0.0).any() || !Positive(c.r_diag(0)) || !Positive(c.r_diag(1)) ||
      c.solve_period_ticks < 1 || c.solve_period_ticks > 1000) {
    return Status::kInvalidInput;
  }
  config_ = config;
  const Mat4 q = config_.q_diag.asDiagonal();
  const Mat2 r = config_.r_diag.asDiagonal();
  for (int plane = 0; plane < 2; ++plane) {
    const std::size_t i = static_cast<std::size_t>(plane);
    planner::LipFlywheelModel& m = model_[i];
    m = planner::LipFlywheelModel{};  // dt 0.01 s (5.3.2)
    m.axis = plane;
    m.mass_kg = mass_kg;
    m.com_height_m = com_height_m;
    m.gravity_mps2 = gravity_mps2;
    m.inertia_kgm2 = plane == kSagittal ? config_.inertia_sagittal_kgm2 : config_.inertia_coronal_kgm2;
    Mat<2, 4> k;
    Status s = planner::SolveDare<4, 2>(m.A(), m.B(), q, r, v_[i], k);
    if (Ok(s)) s = qp_[i].SetModel(m, r);
    if (!Ok(s)) return s;
    // Factorise the (constant) Hessian now, off the tick: a solve at rest.
    qp_in_ = middle::FlywheelQpInput{};
    qp_in_.u_ref.fill(Vec2::Zero());  // (std::array of Eigen vectors: not zeroed by {})
    qp_in_.v_terminal = v_[i];
    qp_in_.limits.cop_min_m = -0.05;
    qp_in_.limits.cop_max_m = 0.05;
    qp_in_.limits.torque_max_Nm = config_.torque_max_Nm;
    qp_in_.limits.angle_max_rad = plane == kSagittal ? config_.angle_max_sagittal_rad : config_.angle_max_coronal_rad;
    s = qp_[i].Solve(qp_in_, qp_out_);
    if (!Ok(s)) return s;
  }
  ready_ = true;
  return Status::kOk;
}

Status FlywheelBalance::Step(const FlywheelBalanceInput& in, FlywheelBalanceOutput* out) {
  *out = FlywheelBalanceOutput{};
  const bool finite = in.com_m.allFinite() && in.com_vel_mps.allFinite() && in.angular_momentum_Nms.allFinite() &&
                      in.torso_lean_rad.allFinite() && in.reference_xy_m.allFinite() &&
                      in.reference_vel_xy_mps.allFinite() &&
                      in.support_min_xy_m.allFinite() && in.support_max_xy_m.allFinite() &&
                      Positive(in.com_height_m) && std::isfinite(in.dt_s) && in.dt_s >= 0.0 && in.dt_s <= 0.1;
  const bool box_ok = finite && (in.support_min_xy_m.array() <= in.support_max_xy_m.array()).all();
  // Safe output: the CoP at the reference clamped into the box, no torque, the LIP acceleration.
  const Vec2 ref = finite ? in.reference_xy_m : Vec2::Zero();
  if (box_ok) out->cop_xy_m = ref.cwiseMax(in.support_min_xy_m).cwiseMin(in.support_max_xy_m);
  const double g = model_[0].gravity_mps2;
  if (finite) out->com_acc_xy_mps2 = g / in.com_height_m * (in.com_m.head<2>() - out->cop_xy_m);
  if (!ready_) return Status::kNotReady;
  if (!box_ok) return Status::kInvalidInput;

  const std::array<double, 2> inertia{{config_.inertia_sagittal_kgm2, config_.inertia_coronal_kgm2}};
  const std::array<double, 2> angle_max{{config_.angle_max_sagittal_rad, config_.angle_max_coronal_rad}};
  const bool solve = !have_solution_ || tick_ % static_cast<std::uint32_t>(config_.solve_period_ticks) == 0;
  ++tick_;
  Status status = Status::kOk;
  for (int plane = 0; plane < 2; ++plane) {
    const std::size_t i = static_cast<std::size_t>(plane);
    const int a = plane;  // world axis of the plane
    if (!solve || (plane == kCoronal && !config_.coronal_plane)) continue;
    qp_in_.x1 << in.com_m(a) - ref(a), flywheel_[i](0), in.com_vel_mps(a) - in.reference_vel_xy_mps(a), flywheel_[i](1);
    qp_in_.u_ref.fill(Vec2::Zero());
    qp_in_.x_terminal_ref.setZero();
    qp_in_.v_terminal = v_[i];
    double lo = in.support_min_xy_m(a) + config_.cop_inset_m - ref(a);
    double hi = in.support_max_xy_m(a) - config_.cop_inset_m - ref(a);
    if (lo > hi) lo = hi = 0.5 * (lo + hi);
    qp_in_.limits.cop_min_m = lo;
    qp_in_.limits.cop_max_m = hi;
    qp_in_.limits.torque_max_Nm = config_.torque_max_Nm;
    qp_in_.limits.angle_max_rad = angle_max[i];
    const Status s = qp_[i].Solve(qp_in_, qp_out_);
    out->qp_iterations += qp_out_.qp_iterations;
    if (Ok(s)) {
      u_[i] = qp_out_.u_now;
      max_planned_angle_rad_ = plane == 0 ? qp_out_.max_abs_angle_rad
                                          : std::max(max_planned_angle_rad_, qp_out_.max_abs_angle_rad);
    } else {
      u_[i] = Vec2(std::clamp(0.0, lo, hi), 0.0);
      if (Ok(status)) status = s;
    }
  }
  if (solve) have_solution_ = Ok(status);
  out->solved = solve;
  out->max_planned_angle_rad = max_planned_angle_rad_;
  const double mz = model_[0].mass_kg * in.com_height_m;
  for (int plane = 0; plane < 2; ++plane) {
    const std::size_t i = static_cast<std::size_t>(plane);
    const double p = ref(plane) + u_[i](0);
    const double tau = u_[i](1);
    out->cop_xy_m(plane) = p;
    out->torque_Nm(plane) = tau;
    // Eq. 5.5 in continuous form: xdd = g / z (x - p) + tau / (m z).
    out->com_acc_xy_mps2(plane) = g / in.com_height_m * (in.com_m(plane) - p) + tau / mz;
  }
  // The planned flywheel: thetadd = tau / I over this tick (semi-implicit Euler), the angle kept
  // within its limit (the QP's rows keep the plan inside; this guards the integration step).
  const double dt = in.dt_s;
  for (int plane = 0; plane < 2; ++plane) {
    const std::size_t i = static_cast<std::size_t>(plane);
    Vec2& f = flywheel_[i];
    f(1) += u_[i](1) / inertia[i] * dt;
    f(0) += f(1) * dt;
    if (std::fabs(f(0)) > angle_max[i]) {
      f(0) = std::clamp(f(0), -angle_max[i], angle_max[i]);
      f(1) = 0.0;
      out->angle_clamped = true;
    }
  }
  const Vec2& fs = flywheel_[kSagittal];
  const Vec2& fc = flywheel_[kCoronal];
  out->angular_momentum_rate_Nm = Vec3(u_[kCoronal](1), -u_[kSagittal](1), 0.0);
  out->lean_rad = Vec2(fc(0), -fs(0));
  out->lean_rate_radps = Vec2(fc(1), -fs(1));
  out->lean_acc_radps2 = Vec2(u_[kCoronal](1) / inertia[kCoronal], -u_[kSagittal](1) / inertia[kSagittal]);
  out->momentum_xy_Nms = Vec2(inertia[kCoronal] * fc(1), -inertia[kSagittal] * fs(1));
  return status;
}

}  // namespace fw::behaviour
