// model_error_force.h: the generalised modelling-error force of thesis 6.2.3 (Eq. 6.4): the
// residual of the equations of motion with measured acceleration, joint torques and foot
// wrenches, low-pass filtered, bounded and health-checked, for the ID QP's h.
//
//   r       = -M qdd_m - h + S' tau_m + J_l' lambda_l + J_r' lambda_r        (Eq. 6.4)
//   tau_err = alpha tau_err + (1 - alpha) r,  then |tau_err_i| <= bound_i
//
// M, h and the sole Jacobians J_c are the model's at the estimated state (RobotDynamics, Update()d
// by the caller at est.q, est.v); qdd_m is the backward difference of the estimated v over the
// tick (the Butterworth-filtered joint rates and the Kalman pelvis velocity), low-pass filtered
// with acc_alpha (filtering r with alpha is also filtering qdd_m, M changes slowly); tau_m the
// reported joint torques; lambda_c = [R_c f_c; R_c m_c] the measured sole wrenches (sole axes
// about the sole origin) in world axes, as the ID QP's lambda. All vectors in the model's
// convention (v = [pelvis linear, angular in base axes; joints]): N on the first three entries,
// N m on the rest. The true dynamics are M qdd + h + tau_err = S' tau + J' lambda up to the
// filter: the ID QP uses h' = h + tau_err (IdTargets::h_offset).
//
// Health check (bad or implausible measurements never reach the QP): a tick whose inputs are
// invalid (estimator not valid, a stale joint, a stale or invalid foot wrench, a time step
// outside [0.5, 2] dt) or non-finite skips the filter update and restarts the finite
// difference; a tick whose residual exceeds reject_factor x bound on some entry is rejected
// (not filtered, counted); more than max_rejected_ticks rejected ticks in a row make the output
// unhealthy (healthy() false: tau_err is held, the caller must not apply it) until
// min_healthy_ticks plausible ticks in a row have been filtered. The output is always finite
// and within the bounds. Fixed size, no heap, no loops beyond kNv.
#pragma once

#include <array>
#include <cstdint>

#include "hal/sensor_frame.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/estimator_output.h"
#include "firmware/model/robot.h"

namespace fw::estimation {

struct ModelErrorForceConfig {
  static constexpr int kNv = RobotModel::kNv;
  double alpha = 0.99;        // Eq. 6.4 filter coefficient per tick (thesis 6.2.3: 0.99 at 1 kHz, ~0.1 s)
  // First-order low-pass of the finite-differenced acceleration per tick (0: none). The 18-bit
  // encoders' rate quantisation differenced at 1 kHz puts ~230 N (1 sigma) into r's vertical row
  // unfiltered (standing, ideal sensors: model_error_sim_test); 0.95 (20 ms) keeps single ticks
  // below the rejection level.
  double acc_alpha = 0.95;
  double dt_s = 1e-3;         // nominal tick
  std::array<int, hal::kNumFeet> sole_frames{{-1, -1}};  // model frames of the F/T measurements (sole origins)
  // |tau_err_i| <= bound_i (N on the base's linear rows, N m else). MakeDefaultModelErrorForceConfig:
  // 150 N (9 % of the robot's weight), 100 N m on the base; joints min(50, 0.3 effort limit) N m.
  Vec<kNv> bound = Vec<kNv>::Zero();
  double reject_factor = 3.0;    // a residual entry beyond reject_factor x bound_i rejects the tick
  int max_rejected_ticks = 50;   // rejected ticks in a row before the output is unhealthy
  int min_healthy_ticks = 200;   // plausible filtered ticks in a row before it is healthy again
};

// Defaults for fw::RobotModel (sole frames l_sole / r_sole). kOk, or kInvalidInput when the model
// has no such frames.
Status MakeDefaultModelErrorForceConfig(ModelErrorForceConfig* config);

struct ModelErrorForceStats {
  std::uint64_t updates = 0;           // ticks the filter took a residual
  std::uint64_t skipped_ticks = 0;     // invalid or non-finite inputs (no update)
  std::uint64_t rejected_ticks = 0;    // implausible residuals (no update)
  std::uint64_t clamped_ticks = 0;     // ticks where a bound clipped tau_err
  std::uint32_t unhealthy_entries = 0; // healthy -> unhealthy transitions
};

class ModelErrorForceEstimator {
 public:
  static constexpr int kNv = RobotModel::kNv;
  static constexpr int kNumJoints = RobotModel::kNumJoints;

  // kOk, or kInvalidInput (alpha outside [0, 1), dt <= 0, a bound negative or non-finite, a
  // sole frame out of range, reject_factor < 1, negative tick counts). Resets on success.
  Status Configure(const ModelErrorForceConfig& config);
  // tau_err = 0, unhealthy, the finite difference restarts.
  void Reset();

  // One tick. dyn must have been Update()d at (est.q, est.v). kOk (filter updated), kNotReady
  // (unconfigured, or the first tick of a finite difference), kInvalidInput (inputs skipped),
  // kOutOfRange (residual rejected).
  Status Update(const RobotDynamics& dyn, const EstimatorOutput& est, const hal::SensorFrame& sensors);

  const Vec<kNv>& tau_err() const { return tau_err_; }   // filtered, bounded
  const Vec<kNv>& residual() const { return residual_; } // this tick's r (0 when not computed)
  const Vec<kNv>& qdd() const { return qdd_; }           // this tick's measured acceleration (filtered)
  bool healthy() const { return healthy_; }
  const ModelErrorForceStats& stats() const { return stats_; }
  const ModelErrorForceConfig& config() const { return config_; }

 private:
  ModelErrorForceConfig config_;
  bool configured_ = false;
  bool have_prev_ = false;
  bool have_qdd_ = false;
  hal::TimeNs t_prev_ns_ = 0;
  Vec<kNv> v_prev_ = Vec<kNv>::Zero();
  Vec<kNv> qdd_ = Vec<kNv>::Zero();
  Vec<kNv> residual_ = Vec<kNv>::Zero();
  Vec<kNv> tau_err_ = Vec<kNv>::Zero();
  Mat<6, kNv> jac_ = Mat<6, kNv>::Zero();
  bool healthy_ = false;
  int rejected_run_ = 0;
  int plausible_run_ = 0;
  ModelErrorForceStats stats_;
};

}  // namespace fw::estimation
