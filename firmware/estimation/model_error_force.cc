// model_error_force.cc: the Eq. 6.4 generalised modelling-error force estimator.
#include "firmware/estimation/model_error_force.h"

#include <cmath>

#include "firmware/model/model_types.h"

namespace fw::estimation {
namespace {

constexpr double kBaseForceBound_N = 150.0;     // 9 % of the 1710 N robot weight
constexpr double kBaseMomentBound_Nm = 100.0;
constexpr double kJointBound_Nm = 50.0;         // 5x the thesis's 10 N m knee error
constexpr double kJointBoundFraction = 0.3;     // of the joint's effort limit

}  // namespace

Status MakeDefaultModelErrorForceConfig(ModelErrorForceConfig* config) {
  using Model = RobotModel;
  ModelErrorForceConfig c;
  c.sole_frames = {{model::FindFrame<Model>("l_sole"), model::FindFrame<Model>("r_sole")}};
  if (c.sole_frames[0] < 0 || c.sole_frames[1] < 0) return Status::kInvalidInput;
  c.bound.head<3>().setConstant(kBaseForceBound_N);
  c.bound.segment<3>(3).setConstant(kBaseMomentBound_Nm);
  for (int j = 0; j < Model::kNumJoints; ++j) {
    const double effort = Model::kJoints[static_cast<std::size_t>(j)].effort_limit;
    c.bound[6 + j] = std::isfinite(effort) ? std::fmin(kJointBound_Nm, kJointBoundFraction * effort) : kJointBound_Nm;
  }
  *config = c;
  return Status::kOk;
}

Status ModelErrorForceEstimator::Configure(const ModelErrorForceConfig& c) {
  configured_ = false;
  const bool ok = std::isfinite(c.alpha) && c.alpha >= 0.0 && c.alpha < 1.0 && std::isfinite(c.dt_s) && c.dt_s > 0.0 &&
                  std::isfinite(c.acc_alpha) && c.acc_alpha >= 0.0 && c.acc_alpha < 1.0 &&
                  c.bound.allFinite() && (c.bound.array() >= 0.0).all() && std::isfinite(c.reject_factor) &&
                  c.reject_factor >= 1.0 && c.max_rejected_ticks >= 0 && c.min_healthy_ticks >= 0;
  if (!ok) return Status::kInvalidInput;
  for (int f : c.sole_frames) {
    if (f < 0 || f >= RobotModel::kNumFrames) return Status::kInvalidInput;
  }
  config_ = c;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void ModelErrorForceEstimator::Reset() {
  have_prev_ = have_qdd_ = false;
  t_prev_ns_ = 0;
  v_prev_.setZero();
  qdd_.setZero();
  residual_.setZero();
  tau_err_.setZero();
  healthy_ = false;
  rejected_run_ = 0;
  plausible_run_ = 0;
  stats_ = ModelErrorForceStats{};
}

Status ModelErrorForceEstimator::Update(const RobotDynamics& dyn, const EstimatorOutput& est,
                                        const hal::SensorFrame& sensors) {
  if (!configured_) return Status::kNotReady;
  residual_.setZero();
  // Inputs: a valid estimate with every joint fresh, both foot wrenches fresh and finite.
  bool inputs_ok = est.health.valid && (est.health.flags & (kFlagJointStale | kFlagJointInvalid)) == 0 &&
                   est.v.allFinite() && est.joint_tau_Nm.allFinite();
  for (const hal::WrenchMeasurement& w : sensors.foot_wrench) {
    inputs_ok = inputs_ok && w.freshness.valid && !w.freshness.stale;
    for (int i = 0; i < 3; ++i) {
      inputs_ok = inputs_ok && std::isfinite(w.force_N[static_cast<std::size_t>(i)]) &&
                  std::isfinite(w.torque_Nm[static_cast<std::size_t>(i)]);
    }
  }
  const double dt = have_prev_ ? static_cast<double>(est.t_ns - t_prev_ns_) * 1e-9 : 0.0;
  const bool step_ok = have_prev_ && dt >= 0.5 * config_.dt_s && dt <= 2.0 * config_.dt_s;
  if (!inputs_ok) {
    have_prev_ = have_qdd_ = false;
    ++stats_.skipped_ticks;
    return Status::kInvalidInput;
  }
  const bool first_difference = step_ok && !have_qdd_;
  if (step_ok) {
    // The first difference starts the acceleration filter; later ones are low-passed.
    const double beta = first_difference ? 0.0 : config_.acc_alpha;
    qdd_ = beta * qdd_ + (1.0 - beta) * (est.v - v_prev_) / dt;
    have_qdd_ = true;
  }
  v_prev_ = est.v;
  t_prev_ns_ = est.t_ns;
  have_prev_ = true;
  if (!step_ok) {
    qdd_.setZero();
    have_qdd_ = false;
    return Status::kNotReady;
  }

  // Eq. 6.4: r = -M qdd - h + S' tau + sum_c J_c' lambda_c.
  residual_.noalias() = -dyn.M() * qdd_;
  residual_ -= dyn.h();
  residual_.tail<kNumJoints>() += est.joint_tau_Nm;
  for (std::size_t c = 0; c < static_cast<std::size_t>(hal::kNumFeet); ++c) {
    Mat3 r = Mat3::Identity();
    Vec3 p = Vec3::Zero();
    const Status fs = dyn.FramePlacement(config_.sole_frames[c], &r, &p);
    const Status js = dyn.FrameJacobian(config_.sole_frames[c], &jac_);
    if (!Ok(fs) || !Ok(js)) {
      residual_.setZero();
      ++stats_.skipped_ticks;
      return Status::kInvalidInput;
    }
    const hal::WrenchMeasurement& m = sensors.foot_wrench[c];
    Vec6 lambda;
    lambda.head<3>() = r * Vec3(m.force_N[0], m.force_N[1], m.force_N[2]);
    lambda.tail<3>() = r * Vec3(m.torque_Nm[0], m.torque_Nm[1], m.torque_Nm[2]);
    residual_.noalias() += jac_.transpose() * lambda;
  }
  if (!residual_.allFinite()) {
    residual_.setZero();
    have_prev_ = have_qdd_ = false;
    ++stats_.skipped_ticks;
    return Status::kInvalidInput;
  }

  // Plausibility: an entry beyond reject_factor x its bound is a fault or a collision, not a
  // modelling error.
  const bool plausible = (residual_.cwiseAbs().array() <= config_.reject_factor * config_.bound.array()).all();
  if (!plausible) {
    ++stats_.rejected_ticks;
    plausible_run_ = 0;
    if (++rejected_run_ > config_.max_rejected_ticks && healthy_) {
      healthy_ = false;
      ++stats_.unhealthy_entries;
    }
    return Status::kOutOfRange;
  }
  rejected_run_ = 0;
  tau_err_ = config_.alpha * tau_err_ + (1.0 - config_.alpha) * residual_;
  const Vec<kNv> clamped = tau_err_.cwiseMax(-config_.bound).cwiseMin(config_.bound);
  if (clamped != tau_err_) ++stats_.clamped_ticks;
  tau_err_ = clamped;
  ++stats_.updates;
  if (!healthy_ && ++plausible_run_ >= config_.min_healthy_ticks) healthy_ = true;
  return Status::kOk;
}

}  // namespace fw::estimation
