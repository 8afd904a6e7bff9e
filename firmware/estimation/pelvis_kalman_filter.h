// pelvis_kalman_filter.h: the pelvis position/velocity Kalman filter with contact switching
// (thesis 3.2, Eq. 3.1-3.5): IMU acceleration drives the prediction, the feet in contact measure
// the pelvis through leg kinematics, one steady-state gain per contact state.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/contact_state.h"
#include "firmware/estimation/steady_state_kalman.h"
#include "hal/robot_io_limits.h"

namespace fw::estimation {

// Noise model the three steady-state gains are designed for (standard deviations).
struct PelvisFilterNoise {
  // White acceleration noise of the prediction (IMU noise plus everything Eq. 3.1 ignores), m/s^2.
  double accel_mps2 = 1.0;
  // Random walk of the pelvis position between ticks (kinematic drift), m per sqrt(s).
  double position_walk_m_per_sqrt_s = 1e-3;
  // Random walk of the accelerometer bias (world axes), m/s^2 per sqrt(s). The bias state is an
  // addition to Eq. 3.1: without it a constant IMU bias becomes a constant velocity error.
  double accel_bias_walk_mps2_per_sqrt_s = 2e-3;
  // Leg-kinematics measurement of the pelvis from one stance foot: position (anchored foot, Eq.
  // 3.3) and velocity (zero foot velocity), m and m/s.
  double foot_position_m = 5e-3;
  double foot_velocity_mps = 0.05;
};

// State x = [p; v; b]: pelvis origin position (m), linear velocity (m/s) and the accelerometer
// bias (m/s^2), all in world axes.
//   prediction (Eq. 3.1-3.2): p += v dt, v += (a - b) dt, a = measured world acceleration of the
//   pelvis origin; b constant (random walk);
//   measurement (Eq. 3.3-3.5): each stance foot i gives p_i = c_i,anchor - (R r_i) and
//   v_i = -(foot velocity relative to the pelvis origin), so H is identity blocks:
//   double support z = [p_l; p_r; v_l; v_r] (12), single support z = [p_i; v_i] (6); the bias is
//   not measured (zero columns of H) but observed through the velocity innovations.
class PelvisKalmanFilter {
 public:
  static constexpr int kN = 9;
  using State = Vec<kN>;

  // Doubling steps (each doubles the horizon) and relative convergence tolerance.
  static constexpr int kMaxRiccatiIterations = 64;
  static constexpr double kRiccatiTolerance = 1e-13;

  // Designs the double-support and single-support gains for a tick of dt_s (the single-support
  // gain is the same for either foot). kOk; kInvalidInput for a non-positive or non-finite dt
  // or noise; otherwise the status of DesignSteadyStateKalman (gains then zero: prediction only).
  Status Design(const PelvisFilterNoise& noise, double dt_s);
  bool designed() const { return designed_; }

  void Reset(const Vec3& p_world_m, const Vec3& v_world_mps);
  // Eq. 3.1 with the measured acceleration a (world, m/s^2, gravity removed) minus the bias.
  void Predict(const Vec3& a_world_mps2, double dt_s);
  // Measurement update for `contact` with the per-foot pelvis measurements (world; entries of
  // feet not in contact are ignored). No update in ContactState::kNone.
  void Update(ContactState contact, const std::array<Vec3, hal::kNumFeet>& pelvis_pos_from_foot_m,
              const std::array<Vec3, hal::kNumFeet>& pelvis_vel_from_foot_mps);

  Vec3 position() const { return x_.head<3>(); }
  Vec3 velocity() const { return x_.segment<3>(3); }
  Vec3 accel_bias() const { return x_.tail<3>(); }
  const State& state() const { return x_; }
  const SteadyStateKalman<kN, 12>& double_support() const { return double_; }
  const SteadyStateKalman<kN, 6>& single_support() const { return single_; }
  // The model the gains were designed for (for tests and oracles).
  static Mat<kN, kN> Transition(double dt_s);
  static Mat<kN, kN> ProcessNoise(const PelvisFilterNoise& noise, double dt_s);
  static Mat<12, kN> DoubleSupportH();
  static Mat<6, kN> SingleSupportH();
  static Mat<12, 12> DoubleSupportR(const PelvisFilterNoise& noise);
  static Mat<6, 6> SingleSupportR(const PelvisFilterNoise& noise);

 private:
  SteadyStateKalman<kN, 12> double_;
  SteadyStateKalman<kN, 6> single_;
  bool designed_ = false;
  State x_ = State::Zero();
};

}  // namespace fw::estimation
