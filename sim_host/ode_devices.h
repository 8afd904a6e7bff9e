// ode_devices.h: the ODE plant behind the simulated devices (sim_host/devices/): a robot joint
// with its friction for an actuator, the IMU's link, the contact wrench on a foot, and every
// device of a wiring built on them (the simulation's device side).
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <string>

#include "drivers/wiring.h"
#include "sim_host/devices/device_set.h"
#include "sim_host/devices/plant.h"
#include "sim_host/ode_world.h"
#include "sim_host/robot_description.h"
#include "sim_host/sim_options.h"

namespace fw::sim {

struct JointFriction {
  double coulomb_Nm = 0.0;  // an implicit ODE row (OdeWorld::SetJointFriction), set at construction
  double viscous_Nms = 0.0;  // -b qd, explicit, added to every step's torque
};

// Joint `joint` of the world. The implicit law is the joint's ODE motor row (OdeWorld::
// SetJointMotor: velocity target, CFM 1 / gain, FMax); a torque is a hinge torque. The applied
// torque is the actuator's (without friction): for the motor row gain (v_target - qd_end),
// saturated.
class OdeJoint final : public devices::JointPlant {
 public:
  OdeJoint(OdeWorld* world, int joint, const JointFriction& friction);
  double position_rad() const override { return world_->JointPosition(joint_); }
  double velocity_radps() const override { return world_->JointVelocity(joint_); }
  void DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) override;
  void DriveTorque(double tau_Nm) override;
  double applied_torque_Nm() const override;
  int joint() const { return joint_; }

 private:
  void AddFriction(double tau_Nm);

  OdeWorld* world_;
  int joint_;
  JointFriction friction_;
  bool implicit_ = false;
  double v_target_radps_ = 0.0, gain_Nms_ = 0.0, max_Nm_ = 0.0, tau_Nm_ = 0.0;
};

// The IMU on `link` (its link frame is the IMU frame): orientation, body-frame rate, and the
// specific force from the finite difference of the link origin's velocity over the tick.
class OdeImuSource final : public devices::ImuSource {
 public:
  OdeImuSource(const OdeWorld* world, int link, double gravity_mps2)
      : world_(world), link_(link), gravity_mps2_(gravity_mps2) {}
  void BeginTick() override { v_prev_ = world_->LinkOriginVelocity(link_); }
  devices::ImuTruth Sample(double tick_dt_s) override;

 private:
  const OdeWorld* world_;
  int link_;
  double gravity_mps2_;
  Vec3 v_prev_ = Vec3::Zero();
};

// The contact wrench on the body carrying `sole_link`, averaged over the tick's physics steps,
// about the sole origin and in its axes. Keeps the last sample as ground truth for the log.
class OdeFootWrench final : public devices::FootWrenchSource {
 public:
  OdeFootWrench(const OdeWorld* world, int sole_link) : world_(world), sole_link_(sole_link) {}
  void BeginTick() override;
  void AfterStep() override;
  devices::SoleWrench Sample() override;
  int sole_link() const { return sole_link_; }
  const Vec3& true_force_world_N() const { return force_world_; }
  const devices::SoleWrench& true_wrench() const { return wrench_; }

 private:
  const OdeWorld* world_;
  int sole_link_;
  Vec3 force_sum_ = Vec3::Zero(), torque_sum_ = Vec3::Zero();  // world axes, about the world origin
  int steps_ = 0;
  Vec3 force_world_ = Vec3::Zero();
  devices::SoleWrench wrench_;
};

// The devices of `wiring` on the world: an actuator for every wired joint the robot has (law,
// latency, encoder, friction and torque offsets from the options, effort limit from the URDF), the IMU on
// `imu_link`, an F/T sensor under each sole, with per-device seeds derived from options.seed.
class OdeDevices {
 public:
  // false with *error when a device cannot be set up. `world` must outlive this.
  bool Build(const drivers::Wiring& wiring, const RobotDescription& robot,
             const SimOptions& options, OdeWorld* world, int imu_link,
             const std::array<int, hal::kNumFeet>& sole_links, std::string* error);
  devices::DeviceSet& set() { return *set_; }
  const devices::DeviceSet& set() const { return *set_; }
  // Index into set().actuators() of the actuator on plant joint `joint`, or -1.
  int ActuatorOfJoint(int joint) const;
  // Ground truth of the last F/T sample under this sole: the contact force, world axes, N.
  Vec3 TrueFootForceWorld(int sole_link) const;

 private:
  std::unique_ptr<devices::DeviceSet> set_;
  std::deque<OdeJoint> joints_;  // like set().actuators()
  std::unique_ptr<OdeImuSource> imu_;
  std::deque<OdeFootWrench> feet_;  // like set().feet()
};

}  // namespace fw::sim
