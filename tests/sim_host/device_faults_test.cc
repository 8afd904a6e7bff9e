// device_faults_test.cc: the device library's fault switches in a whole simulation run: set at
// run time on the runner's devices, they reach the firmware only through the wire (a silent
// actuator goes stale, a NaN IMU is rejected and goes stale, a dropping F/T sensor goes stale),
// and clearing them makes the data fresh again.
#include <gtest/gtest.h>

#include "sim_host/lockstep_runner.h"

namespace fw::sim {
namespace {

int FirmwareJoint(const LockstepRunner& r, const char* name) {
  for (std::size_t i = 0; i < r.num_joints(); ++i) {
    if (r.robot().joints()[r.plant_joint(i)].name == name) return static_cast<int>(i);
  }
  return -1;
}

void RunTicks(LockstepRunner* r, int ticks) {
  for (int k = 0; k < ticks && !r->finished(); ++k) r->Tick();
}

TEST(DeviceFaults, SwitchedAtRunTimeTheyReachTheFirmwareOnlyThroughTheWire) {
  SimOptions o;
  o.duration_s = 1.0;
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  RunTicks(&r, 300);
  const int knee = FirmwareJoint(r, "l_leg_kny");
  ASSERT_GE(knee, 0);
  ASSERT_FALSE(r.last_sensors().joints[static_cast<std::size_t>(knee)].freshness.stale);
  ASSERT_FALSE(r.last_sensors().imu.freshness.stale);
  ASSERT_FALSE(r.last_sensors().foot_wrench[hal::kRightFoot].freshness.stale);

  devices::DeviceSet& dev = r.devices();
  const int actuator = dev.FindActuator("l_leg_kny");
  ASSERT_GE(actuator, 0);
  devices::WireFaults silent;
  silent.silent = true;
  ASSERT_TRUE(dev.actuators()[static_cast<std::size_t>(actuator)].SetFaults(silent));
  devices::SensorFaults nan;
  nan.value = devices::SensorValueFault::kNaN;
  ASSERT_TRUE(dev.imus()[0].SetFaults(nan));
  devices::SensorFaults dropping;
  dropping.wire.drop_rate = 1.0;
  for (devices::FootFtDevice& ft : dev.feet()) {
    if (ft.wiring().foot == hal::kRightFoot) {
      ASSERT_TRUE(ft.SetFaults(dropping));
    }
  }
  RunTicks(&r, 20);
  const hal::SensorFrame& s = r.last_sensors();
  EXPECT_TRUE(s.joints[static_cast<std::size_t>(knee)].freshness.stale);
  EXPECT_GE(s.joints[static_cast<std::size_t>(knee)].freshness.missed_cycles, 19);
  EXPECT_FALSE(s.joints[static_cast<std::size_t>(knee) - 1].freshness.stale)
      << "only the silent one";
  EXPECT_TRUE(s.imu.freshness.stale) << "NaN frames are marked invalid and not used";
  EXPECT_TRUE(s.foot_wrench[hal::kRightFoot].freshness.stale);
  EXPECT_FALSE(s.foot_wrench[hal::kLeftFoot].freshness.stale);
  EXPECT_GE(dev.feet()[1].fault_counters().dropped + dev.feet()[0].fault_counters().dropped, 20u);

  ASSERT_TRUE(dev.actuators()[static_cast<std::size_t>(actuator)].SetFaults(devices::WireFaults{}));
  ASSERT_TRUE(dev.imus()[0].SetFaults(devices::SensorFaults{}));
  for (devices::FootFtDevice& ft : dev.feet()) ASSERT_TRUE(ft.SetFaults(devices::SensorFaults{}));
  RunTicks(&r, 20);
  EXPECT_FALSE(r.last_sensors().joints[static_cast<std::size_t>(knee)].freshness.stale);
  EXPECT_FALSE(r.last_sensors().imu.freshness.stale);
  EXPECT_FALSE(r.last_sensors().foot_wrench[hal::kRightFoot].freshness.stale);
  EXPECT_GT(r.stats().stale_joint_samples, 0);
}

}  // namespace
}  // namespace fw::sim
