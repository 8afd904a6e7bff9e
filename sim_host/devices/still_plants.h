// still_plants.h: plants that do not move: an IMU at rest, a constant foot wrench, a locked
// joint. The driver test fakes are the device library over these (tests/drivers/test_devices.h);
// the vcan bench's sensors are the first two.
#pragma once

#include "sim_host/devices/plant.h"

namespace fw::sim::devices {

// An IMU whose body does not move: a fixed orientation, rate and specific force (by default
// level, at rest, +g_mps2 along z).
class StillImu final : public ImuSource {
 public:
  explicit StillImu(double g_mps2 = 9.81) { truth_.specific_force_mps2 = Vec3(0.0, 0.0, g_mps2); }
  explicit StillImu(const ImuTruth& truth) : truth_(truth) {}
  ImuTruth Sample(double) override { return truth_; }

 private:
  ImuTruth truth_;
};

// A foot carrying a constant wrench (sole frame).
class ConstantWrench final : public FootWrenchSource {
 public:
  explicit ConstantWrench(const SoleWrench& wrench) : wrench_(wrench) {}
  SoleWrench Sample() override { return wrench_; }

 private:
  SoleWrench wrench_;
};

// A joint held at q_rad whatever torque it gets (rate 0). Reports the torque it was driven with
// (the implicit law's torque at rate 0, saturated).
class LockedJoint final : public JointPlant {
 public:
  explicit LockedJoint(double q_rad = 0.0) : q_rad_(q_rad) {}
  double position_rad() const override { return q_rad_; }
  double velocity_radps() const override { return 0.0; }
  void DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) override {
    const double tau = gain_Nms * v_target_radps;
    tau_Nm_ = tau > max_Nm ? max_Nm : (tau < -max_Nm ? -max_Nm : tau);
  }
  void DriveTorque(double tau_Nm) override { tau_Nm_ = tau_Nm; }
  double applied_torque_Nm() const override { return tau_Nm_; }

 private:
  double q_rad_;
  double tau_Nm_ = 0.0;
};

}  // namespace fw::sim::devices
