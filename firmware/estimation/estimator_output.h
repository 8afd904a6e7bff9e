// estimator_output.h: what the state estimator hands the controller every tick (public, stable).
//
// Conventions are the model's (gen/robot_model.h): q = [pelvis position (world, m); pelvis
// quaternion (w, x, y, z), base -> world; joints (rad)], v = [pelvis linear velocity (BASE axes,
// m/s); pelvis angular velocity (BASE axes, rad/s); joint rates (rad/s)]. The base is the pelvis
// (body 0). World frame z up; its origin is fixed at start-up (EstimatorConfig::initial_*).
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/contact_state.h"
#include "firmware/estimation/gyro_bias.h"
#include "firmware/model/robot.h"
#include "hal/robot_io_limits.h"
#include "hal/time.h"

namespace fw::estimation {

// Reasons the estimate may be degraded; bits of EstimatorHealth::flags.
enum EstimatorFlag : std::uint32_t {
  kFlagNotInitialised = 1u << 0,  // no valid IMU + joint frame seen yet: q is neutral, v zero
  kFlagImuInvalid = 1u << 1,      // IMU never reported, or reported a non-finite / zero quaternion
  kFlagImuStale = 1u << 2,        // IMU data older than EstimatorConfig::imu_max_missed_cycles
  kFlagJointInvalid = 1u << 3,    // a joint never reported or reported non-finite values
  kFlagJointStale = 1u << 4,      // a joint's data is stale this cycle (last good value used)
  kFlagFootInvalid = 1u << 5,     // a foot F/T sensor never reported, reported non-finite, or its
                                  // sample is older than EstimatorConfig::foot_max_missed_cycles
  kFlagNoContact = 1u << 6,       // no foot in contact: prediction only (position drifts)
  kFlagBadTimeStep = 1u << 7,     // t_ns did not advance by a plausible step: nominal dt used
  kFlagFrameMismatch = 1u << 8,   // SensorFrame::num_joints differs from the model
  kFlagComOffsetSettling = 1u << 9,  // the CoM offset filter has not yet run for its settle time
  // Finite but physically impossible samples (plausibility.h), rejected like non-finite ones:
  kFlagJointImplausible = 1u << 10,  // a joint angle far beyond its limits or a rate far beyond its limit
                                     // (kFlagJointInvalid is set too)
  kFlagImuImplausible = 1u << 11,    // quaternion norm, rate, specific force or an orientation jump the
                                     // gyro cannot explain (kFlagImuInvalid is set too)
  kFlagTimeNotAdvancing = 1u << 12,  // t_ns equal to or before the previous tick's (kFlagBadTimeStep too)
  // Stuck sensors (frozen_sensor.h): the sample repeats while a witness says it changed; rejected
  // like a non-finite sample until its value changes.
  kFlagImuFrozen = 1u << 13,   // kFlagImuInvalid is set too
  kFlagFootFrozen = 1u << 14,  // a foot F/T; kFlagFootInvalid is set too
};

struct EstimatorHealth {
  // kOk: every input fresh and finite. kNotReady: not configured or not initialised.
  // kInvalidInput: some input was non-finite, implausible or missing (last good values used;
  // see flags), or the time did not advance.
  // kStale: some input is stale (IMU beyond its limit or a joint this cycle).
  Status status = Status::kNotReady;
  std::uint32_t flags = kFlagNotInitialised;
  // True when q and v may be used for control: initialised, IMU usable (valid, finite,
  // plausible, not stale beyond the limit), every joint valid, finite and plausible, and the time
  // advancing. Single stale ticks of joints or a missing contact do not clear it (they are flagged).
  bool valid = false;
  std::uint64_t invalid_input_ticks = 0;  // ticks with status kInvalidInput since Configure
  std::uint64_t stale_ticks = 0;          // ticks with status kStale since Configure
  // Plausibility outcomes since Configure (EstimatorConfig::plausibility): rejected samples.
  std::uint64_t implausible_joint_samples = 0;  // one per joint and tick
  std::uint64_t implausible_imu_samples = 0;
  std::uint64_t time_not_advancing_ticks = 0;
  // Stuck-sensor outcomes since Configure: rejected frozen samples (one per sensor and tick).
  std::uint64_t frozen_imu_samples = 0;
  std::uint64_t frozen_foot_samples = 0;
};

// The CoM offset / external force estimate (thesis Eq. 3.43-3.44). Everything in world axes.
struct ComOffsetOutput {
  Vec3 offset_world_m = Vec3::Zero();    // x_err = x_com_true - x_com_fk, z component 0
  Vec3 force_world_N = Vec3::Zero();     // F_err = m g / z * x_err (apply at the model CoM; Eq. 3.45)
  double lipm_height_m = 0.0;            // z: model CoM height above the support (mean stance sole height)
  Vec3 com_fk_world_m = Vec3::Zero();    // model CoM from the estimated state
  Vec3 com_vel_fk_world_mps = Vec3::Zero();
  Vec2 cop_world_m = Vec2::Zero();       // measured CoP (both feet), on the support plane
  bool cop_valid = false;                // a foot in contact with positive normal force
  bool valid = false;                    // the filter has run in contact for its settle time
};

struct EstimatorOutput {
  static constexpr int kNq = RobotModel::kNq;
  static constexpr int kNv = RobotModel::kNv;
  static constexpr int kNumJoints = RobotModel::kNumJoints;

  hal::TimeNs t_ns = 0;     // SensorFrame::t_ns the estimate is for
  std::uint64_t tick = 0;   // Step calls since Configure/Reset

  Vec<kNq> q = model::NeutralConfiguration<RobotModel>();   // model convention (see top)
  Vec<kNv> v = Vec<kNv>::Zero();                           // model convention; joint rates filtered

  // The same pelvis state in world axes, for convenience.
  Vec3 base_pos_world_m = Vec3::Zero();
  Vec3 base_vel_world_mps = Vec3::Zero();
  Mat3 base_rot_world = Mat3::Identity();      // base axes in the world (from the IMU)
  Vec3 base_angvel_world_radps = Vec3::Zero();
  Vec3 base_acc_world_mps2 = Vec3::Zero();     // pelvis origin acceleration (IMU, gravity removed)

  // Joint measurements after compensation: measured q minus elasticity (Eq. 3.56, zero unless
  // configured), raw finite-difference rates as reported, Butterworth-filtered rates (= v[6:]).
  Vec<kNumJoints> joint_q_rad = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> joint_qd_raw_radps = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> joint_tau_Nm = Vec<kNumJoints>::Zero();

  // Contact (foot-force hysteresis, or the override), index hal::kLeftFoot / hal::kRightFoot.
  ContactState contact = ContactState::kNone;
  std::array<double, hal::kNumFeet> foot_fz_N{};           // sole-frame normal force (0 when not usable)
  // The foot's F/T sample was usable this tick (valid, finite, not frozen, not too old).
  std::array<bool, hal::kNumFeet> foot_ft_usable{};
  std::array<Vec3, hal::kNumFeet> sole_pos_world_m{};      // from the estimated state
  std::array<Mat3, hal::kNumFeet> sole_rot_world{};
  std::array<Vec3, hal::kNumFeet> sole_anchor_world_m{};   // touchdown position (valid in contact)

  ComOffsetOutput com_offset;
  GyroBiasOutput gyro_bias;   // estimated while standing (gyro_bias.h); not subtracted from v
  EstimatorHealth health;
};

}  // namespace fw::estimation
