// frozen_sensor.h: detects a stuck sensor, one whose fresh samples repeat bit for bit while an
// independent measurement says the quantity it measures has changed (the IMU, the foot F/T).
//
// A plain repeat counter cannot tell a stuck sensor from a still robot with an ideal sensor (the
// simulation's --sensor-noise 0 repeats quantised samples for seconds), so each detector also asks
// a second witness:
// - IMU: the pelvis rotation relative to the soles that stayed in contact since the sample last
//   changed (each from its landing), from the legs' joint angles alone (R_sb(t0)' R_sb(t), as in
//   gyro_bias.h); the smallest over the soles in contact counts. A flat stance sole does not turn,
//   so a pelvis that turned by imu_rotation_rad relative to every stance sole turned in the world,
//   and a working IMU would have shown it (quaternion LSB 3e-5, far below 0.02 rad).
// - Foot F/T: the other foot's normal force. Both feet carry the weight together (m (g + z'') with
//   a small z''), so when the other foot's load changed by ft_other_change_N a working sensor
//   under this foot changed too. Both sensors stuck at once are not detected.
// A frozen verdict holds while the sample stays the frozen one and ends when the sample changes.
// Stale samples (not new this cycle) are not repeats: a sensor that stopped sending is the
// freshness check's case. Fixed size, no loops beyond the two feet.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/types.h"
#include "firmware/estimation/contact_state.h"
#include "hal/robot_io_limits.h"
#include "hal/sensor_frame.h"

namespace fw::estimation {

struct FrozenSensorLimits {
  // Fresh samples bit-identical to the previous one before a freeze may be declared (20 ms at
  // 1 kHz; a noisy sensor never repeats this long, an ideal one may, hence the witnesses).
  int min_repeats = 20;
  // Pelvis rotation relative to a sole in contact that a working IMU would have shown [rad].
  // Above the legs' joint-angle quantisation (16-bit MIT position: 3.8e-4 rad per joint, six in
  // a chain) by a factor of 10; a pushed robot turns its pelvis by this within 50-100 ms.
  double imu_rotation_rad = 0.02;
  // Change in the other foot's normal force that a working F/T under this foot would share [N].
  // 300 N: above the swing of a single stance foot's load with the CoM's vertical acceleration
  // while walking (174 kg x 0.5-1 m/s^2 = 90-175 N); a weight transfer moves 700-900 N.
  double ft_other_change_N = 300.0;
};

class FrozenSensorDetector {
 public:
  void Reset();

  // One tick, after the relative kinematics. sole_in_base[f]: sole f's orientation in the pelvis
  // axes from the joint angles (IMU-free); contact: the estimator's contact state this tick.
  void Update(const hal::ImuMeasurement& imu, const std::array<hal::WrenchMeasurement, hal::kNumFeet>& feet,
              const std::array<Mat3, hal::kNumFeet>& sole_in_base, ContactState contact,
              const FrozenSensorLimits& limits);

  // True while the IMU (foot f's F/T) is declared frozen and `sample` is still the frozen sample:
  // the estimator rejects it like a non-finite one.
  bool ImuSampleFrozen(const hal::ImuMeasurement& sample) const;
  bool FootSampleFrozen(std::size_t f, const hal::WrenchMeasurement& sample) const;

  bool imu_frozen() const { return imu_.frozen; }
  bool foot_frozen(std::size_t f) const { return foot_[f].frozen; }
  std::uint32_t imu_freezes() const { return imu_.freezes; }       // verdicts since Reset
  std::uint32_t foot_freezes(std::size_t f) const { return foot_[f].freezes; }

 private:
  struct ImuTrack {
    hal::ImuMeasurement last;
    bool seen = false;
    int repeats = 0;
    bool frozen = false;
    std::uint32_t freezes = 0;
    std::array<bool, hal::kNumFeet> sole_ref_valid{};  // the sole has been in contact since ref
    std::array<Mat3, hal::kNumFeet> sole_ref{};
  };
  struct FootTrack {
    hal::WrenchMeasurement last;
    bool seen = false;
    int repeats = 0;
    bool frozen = false;
    std::uint32_t freezes = 0;
    bool other_ref_valid = false;
    double other_ref_fz_N = 0.0;  // the other foot's normal force when this sample first came
  };
  ImuTrack imu_;
  std::array<FootTrack, hal::kNumFeet> foot_{};
};

// Every channel equal to the other sample's (NaN never equals: a NaN sample is the finite check's).
bool SameImuSample(const hal::ImuMeasurement& a, const hal::ImuMeasurement& b);
bool SameWrenchSample(const hal::WrenchMeasurement& a, const hal::WrenchMeasurement& b);

}  // namespace fw::estimation
