// state_estimator.h: the floating-base state estimator (thesis 3.2, 3.7, 3.8.2): one call per tick
// turns a hal::SensorFrame into the model-convention state q, v, the contact state and the CoM
// offset / external force estimate, with a validity status.
//
//   static fw::estimation::StateEstimator est;     // large: static storage, no heap
//   fw::estimation::EstimatorConfig cfg;
//   fw::estimation::MakeDefaultEstimatorConfig(&cfg);
//   est.Configure(cfg);                            // designs the Kalman gains (Riccati), once
//   est.Step(sensors, &out);                       // every tick
//
// Per tick: joints (last good value for missing, non-finite or implausible ones, elasticity compensation,
// Butterworth rate filters) -> IMU orientation and rate -> kinematics of both soles relative to
// the pelvis (model FK, base at the origin with the IMU orientation) -> contact detector ->
// prediction with the IMU acceleration -> anchor feet that just touched down -> measurement
// update with the stance feet (gain of the contact state) -> CoM offset filter with the
// measured CoP -> stuck-sensor witnesses (a frozen IMU or F/T sample is rejected from the next
// tick on). No heap, bounded work, every output finite.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/butterworth.h"
#include "firmware/estimation/com_offset_estimator.h"
#include "firmware/estimation/contact_state.h"
#include "firmware/estimation/estimator_config.h"
#include "firmware/estimation/estimator_output.h"
#include "firmware/estimation/frozen_sensor.h"
#include "firmware/estimation/pelvis_kalman_filter.h"
#include "firmware/model/robot.h"
#include "hal/sensor_frame.h"

namespace fw::estimation {

class StateEstimator {
 public:
  static constexpr int kNumJoints = RobotModel::kNumJoints;

  StateEstimator();

  // Validates the configuration, designs the three pelvis gains and the CoM offset gain, and
  // resets. kOk; kInvalidInput for a non-finite or non-positive parameter, a cut-off at or above
  // Nyquist or on_N <= off_N; kCapacityExceeded when the model has more joints than
  // hal::kMaxJoints; a Riccati status (kIterationLimit, kNotPositiveDefinite). On error the
  // estimator is unconfigured and Step returns kNotReady.
  Status Configure(const EstimatorConfig& config);
  // Forgets the state: the next usable frame re-initialises (same configuration).
  void Reset();

  // Contact state from the controller instead of the foot forces (thesis 3.2: "specified by
  // the controller or estimated"); ClearContactOverride returns to the detector.
  void SetContactOverride(ContactState contact);
  void ClearContactOverride();
  // The controller's planned contacts (left, right), used from the next Step on for a foot whose
  // F/T sample cannot be used (missing, non-finite or frozen) instead of its last detected state
  // (a blind stance foot would otherwise stay "in the air" after a touchdown, or the reverse).
  // Until the first call such a foot keeps its last detected state.
  void SetPlannedContact(const std::array<bool, hal::kNumFeet>& in_contact);

  // One tick. Returns out->health.status (see EstimatorHealth): kOk, kStale, kInvalidInput, or
  // kNotReady (unconfigured, or no usable IMU + joint frame yet: out holds the neutral
  // configuration, zero velocity, valid = false). *out is always fully written and finite.
  Status Step(const hal::SensorFrame& sensors, EstimatorOutput* out);

  const EstimatorOutput& last() const { return out_; }
  const EstimatorConfig& config() const { return config_; }
  bool configured() const { return configured_; }
  const PelvisKalmanFilter& pelvis_filter() const { return pelvis_; }
  const ComOffsetEstimator& com_filter() const { return com_; }
  // The kinematics workspace after the last Step: base at the ORIGIN with the estimated
  // orientation and the compensated joint angles, velocity terms for v with zero base linear
  // velocity (so frame positions are relative to the pelvis origin, world axes).
  const RobotDynamics& relative_kinematics() const { return dyn_; }

 private:
  void ReadJoints(const hal::SensorFrame& s, std::uint32_t* flags);
  bool ReadImu(const hal::SensorFrame& s, std::uint32_t* flags);
  void ComputeRelativeKinematics();
  void Initialise();
  void UpdateComOffset(double dt_s);
  void WriteOutput(const hal::SensorFrame& s, std::uint32_t flags);

  EstimatorConfig config_;
  bool configured_ = false;
  bool initialised_ = false;
  bool override_active_ = false;
  ContactState override_contact_ = ContactState::kNone;
  bool planned_contact_set_ = false;
  std::array<bool, hal::kNumFeet> planned_contact_{};

  RobotDynamics dyn_;
  PelvisKalmanFilter pelvis_;
  ComOffsetEstimator com_;
  GyroBiasEstimator gyro_bias_;
  ContactDetector detector_;
  FrozenSensorDetector frozen_;
  // This tick's foot wrenches as the estimator uses them: a frozen sample is marked invalid.
  std::array<hal::WrenchMeasurement, hal::kNumFeet> feet_{};
  std::array<Butterworth2, kNumJoints> rate_filters_{};
  std::array<int, hal::kNumFeet> sole_frame_{{-1, -1}};

  // Last good inputs.
  Vec<kNumJoints> q_rad_ = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> qd_raw_ = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> qd_filt_ = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> tau_Nm_ = Vec<kNumJoints>::Zero();
  std::array<bool, kNumJoints> joint_seen_{};
  Quat base_quat_ = Quat::Identity();
  Mat3 base_rot_ = Mat3::Identity();
  Vec3 omega_base_ = Vec3::Zero();       // base axes
  Vec3 omega_prev_world_ = Vec3::Zero();
  Vec3 acc_world_ = Vec3::Zero();
  bool imu_seen_ = false;
  std::uint64_t imu_accept_tick_ = 0;  // tick_ of the last IMU sample that passed the checks

  // Relative kinematics (world axes, relative to the pelvis origin).
  std::array<Vec3, hal::kNumFeet> sole_rel_pos_{};
  std::array<Mat3, hal::kNumFeet> sole_rot_{};
  std::array<Vec3, hal::kNumFeet> sole_rel_vel_{};
  Vec3 com_rel_ = Vec3::Zero();
  Vec3 com_rel_vel_ = Vec3::Zero();

  ContactState contact_ = ContactState::kNone;
  std::array<Vec3, hal::kNumFeet> anchor_{};
  hal::TimeNs last_t_ns_ = 0;
  double contact_time_s_ = 0.0;
  std::uint64_t tick_ = 0;
  EstimatorOutput out_;
  std::uint64_t invalid_ticks_ = 0, stale_ticks_ = 0;
  std::uint64_t implausible_joint_samples_ = 0, implausible_imu_samples_ = 0, time_not_advancing_ticks_ = 0;
  std::uint64_t frozen_imu_samples_ = 0, frozen_foot_samples_ = 0;
};

}  // namespace fw::estimation
