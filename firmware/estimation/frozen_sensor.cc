// frozen_sensor.cc: the stuck-sensor detector (repeats plus an independent witness).
#include "firmware/estimation/frozen_sensor.h"

#include <algorithm>
#include <cmath>

namespace fw::estimation {
namespace {

bool Fresh(const hal::Freshness& f) { return f.valid && !f.stale; }

// Angle of the rotation a' b, in [0, pi].
double RotationAngle(const Mat3& a, const Mat3& b) {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

bool SameImuSample(const hal::ImuMeasurement& a, const hal::ImuMeasurement& b) {
  return a.quat_wxyz == b.quat_wxyz && a.gyro_radps == b.gyro_radps && a.accel_mps2 == b.accel_mps2;
}

bool SameWrenchSample(const hal::WrenchMeasurement& a, const hal::WrenchMeasurement& b) {
  return a.force_N == b.force_N && a.torque_Nm == b.torque_Nm;
}

void FrozenSensorDetector::Reset() {
  imu_ = ImuTrack{};
  foot_ = {};
}

void FrozenSensorDetector::Update(const hal::ImuMeasurement& imu,
                                  const std::array<hal::WrenchMeasurement, hal::kNumFeet>& feet,
                                  const std::array<Mat3, hal::kNumFeet>& sole_in_base, ContactState contact,
                                  const FrozenSensorLimits& limits) {
  // IMU: a new sample value restarts the sole references; a repeat checks them.
  if (Fresh(imu.freshness)) {
    if (imu_.seen && SameImuSample(imu, imu_.last)) {
      ++imu_.repeats;
    } else {
      imu_.last = imu;
      imu_.seen = true;
      imu_.repeats = 0;
      imu_.frozen = false;
      imu_.sole_ref_valid = {};
    }
    // Every witness must agree: the smallest turn over the soles in contact (a sole rolling onto
    // its edge turns against a still pelvis; both soles cannot).
    int witnesses = 0;
    double turn_rad = 0.0;
    for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
      if (!InContact(contact, f)) {
        imu_.sole_ref_valid[f] = false;  // the sole may turn in the air: no witness
        continue;
      }
      if (!imu_.sole_ref_valid[f]) {  // in contact from now on: the reference starts here
        imu_.sole_ref_valid[f] = true;
        imu_.sole_ref[f] = sole_in_base[f];
      }
      const double a = RotationAngle(imu_.sole_ref[f], sole_in_base[f]);
      turn_rad = witnesses == 0 ? a : std::min(turn_rad, a);
      ++witnesses;
    }
    if (!imu_.frozen && witnesses > 0 && imu_.repeats >= limits.min_repeats && turn_rad > limits.imu_rotation_rad) {
      imu_.frozen = true;
      ++imu_.freezes;
    }
  }
  // Foot F/T: the other foot's normal force is the witness.
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    FootTrack& t = foot_[f];
    const hal::WrenchMeasurement& w = feet[f];
    if (!Fresh(w.freshness)) continue;
    const hal::WrenchMeasurement& other = feet[1 - f];
    const bool other_ok = Fresh(other.freshness) && std::isfinite(other.force_N[2]);
    if (t.seen && SameWrenchSample(w, t.last)) {
      ++t.repeats;
    } else {
      t.last = w;
      t.seen = true;
      t.repeats = 0;
      t.frozen = false;
      t.other_ref_valid = false;
    }
    if (!other_ok) continue;
    if (!t.other_ref_valid) {
      t.other_ref_valid = true;
      t.other_ref_fz_N = other.force_N[2];
      continue;
    }
    if (!t.frozen && t.repeats >= limits.min_repeats &&
        std::abs(other.force_N[2] - t.other_ref_fz_N) > limits.ft_other_change_N) {
      t.frozen = true;
      ++t.freezes;
    }
  }
}

bool FrozenSensorDetector::ImuSampleFrozen(const hal::ImuMeasurement& sample) const {
  return imu_.frozen && SameImuSample(sample, imu_.last);
}

bool FrozenSensorDetector::FootSampleFrozen(std::size_t f, const hal::WrenchMeasurement& sample) const {
  return foot_[f].frozen && SameWrenchSample(sample, foot_[f].last);
}

}  // namespace fw::estimation
