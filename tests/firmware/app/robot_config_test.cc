// robot_config_test.cc: the configuration file: the robot's file equals the drivers' default
// wiring and covers the model's joints; every kind of bad line is refused with its line number
// and a clear message; parsing allocates nothing.
#include "firmware/app/robot_config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "gen/robot_model.h"
#include "tests/support/alloc_counter.h"

namespace fw::app {
namespace {

constexpr const char* kConfigPath = "firmware/app/config/atlas_v5.conf";

std::string ReadFile(const char* path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small valid file the error cases below break one line at a time.
const char* kMinimal =
    "loop rate_hz=500 reply_deadline_us=1500 stale_cycles=3\n"
    "rt lock_memory=no priority=0 cpu=1 prefault_stack_kib=64\n"
    "reply_id 0x000\n"
    "bus a if=vcan0 fd=yes nominal_bps=1000000 data_bps=5000000\n"
    "bus b if=vcan1 nominal_bps=500000\n"
    "actuator j1 bus=a id=1 q=-12.5:12.5 qd=-30:30 kp_max=500 kd_max=5 tau=-18:18 damping_kd=1\n"
    "actuator j2 bus=b id=0x02 q=-1:1 qd=-10:10 kp_max=100 kd_max=2 tau=-5:5 damping_kd=0.5  # comment\n"
    "imu pelvis bus=a id=0x010\n"
    "ft lf bus=a id=0x020 foot=left\n";

TEST(RobotConfig, TheRobotFileIsTheDefaultWiring) {
  RobotConfig c;
  ConfigError e;
  ASSERT_EQ(LoadRobotConfigFile(kConfigPath, &c, &e), Status::kOk) << e.line << ": " << e.message.data();
  const drivers::Wiring& w = drivers::DefaultWiring();
  ASSERT_EQ(c.num_buses, w.buses.size());
  for (std::size_t b = 0; b < c.num_buses; ++b) {
    EXPECT_STREQ(c.buses[b].name, w.buses[b].name);
    EXPECT_EQ(c.buses[b].fd, w.buses[b].fd);
    EXPECT_EQ(c.buses[b].rates.nominal_bps, w.buses[b].rates.nominal_bps);
    EXPECT_EQ(c.buses[b].rates.data_bps, w.buses[b].rates.data_bps);
    EXPECT_EQ(std::string(c.bus_names[b].ifname.data()), "can" + std::to_string(b));
  }
  EXPECT_EQ(c.reply_id, w.reply_id);
  ASSERT_EQ(c.num_devices, w.devices.size());
  for (const drivers::DeviceWiring& d : w.devices) {
    const int k = drivers::FindDevice(c.wiring(), d.name, d.kind);
    ASSERT_GE(k, 0) << d.name;
    const drivers::DeviceWiring& x = c.devices[static_cast<std::size_t>(k)];
    EXPECT_EQ(x.bus, d.bus) << d.name;
    EXPECT_EQ(x.can_id, d.can_id) << d.name;
    if (d.kind == drivers::DeviceKind::kFootFt) {
      EXPECT_EQ(x.foot, d.foot) << d.name;
    }
    if (d.kind != drivers::DeviceKind::kActuator) continue;
    EXPECT_EQ(x.ranges.q_min_rad, d.ranges.q_min_rad) << d.name;
    EXPECT_EQ(x.ranges.q_max_rad, d.ranges.q_max_rad) << d.name;
    EXPECT_EQ(x.ranges.qd_min_radps, d.ranges.qd_min_radps) << d.name;
    EXPECT_EQ(x.ranges.qd_max_radps, d.ranges.qd_max_radps) << d.name;
    EXPECT_EQ(x.ranges.kp_max_Nm_per_rad, d.ranges.kp_max_Nm_per_rad) << d.name;
    EXPECT_EQ(x.ranges.kd_max_Nms_per_rad, d.ranges.kd_max_Nms_per_rad) << d.name;
    EXPECT_EQ(x.ranges.tau_min_Nm, d.ranges.tau_min_Nm) << d.name;
    EXPECT_EQ(x.ranges.tau_max_Nm, d.ranges.tau_max_Nm) << d.name;
    // Damping: 0.1 s x the class peak torque (the file's comment), inside kd_max.
    EXPECT_DOUBLE_EQ(c.damping_kd[static_cast<std::size_t>(k)], 0.1 * d.ranges.tau_max_Nm) << d.name;
  }
  std::array<const char*, RobotModel::kNumJoints> joints{};
  for (std::size_t i = 0; i < joints.size(); ++i) joints[i] = RobotModel::kJoints[i].name;
  EXPECT_EQ(CheckConfigCoversJoints(c, joints, &e), Status::kOk) << e.message.data();
}

TEST(RobotConfig, ValuesAndDefaultsAreParsed) {
  RobotConfig c;
  ConfigError e;
  ASSERT_EQ(ParseRobotConfig(kMinimal, &c, &e), Status::kOk) << e.line << ": " << e.message.data();
  EXPECT_EQ(c.loop.rate_hz, 500.0);
  EXPECT_EQ(c.loop.reply_deadline_ns, 1500 * hal::kNsPerUs);
  EXPECT_EQ(c.loop.stale_limit_cycles, 3);
  EXPECT_FALSE(c.rt.lock_memory);
  EXPECT_EQ(c.rt.priority, 0);
  EXPECT_EQ(c.rt.cpu, 1);
  EXPECT_EQ(c.rt.prefault_stack_kib, 64u);
  EXPECT_TRUE(c.buses[0].fd);
  EXPECT_EQ(c.buses[0].rates.data_bps, 5000000u);
  EXPECT_FALSE(c.buses[1].fd);
  EXPECT_EQ(c.buses[1].rates.data_bps, 500000u) << "data_bps defaults to nominal_bps";
  EXPECT_EQ(c.devices[1].can_id, 2);
  EXPECT_EQ(c.devices[1].ranges.q_min_rad, -1.0);
  EXPECT_EQ(c.damping_kd[1], 0.5);
  EXPECT_EQ(c.devices[3].foot, hal::kLeftFoot);
  EXPECT_EQ(c.FindActuator("j2"), 1);
  EXPECT_EQ(c.FindActuator("pelvis"), -1) << "an IMU is no actuator";

  RobotConfig d;
  ASSERT_EQ(ParseRobotConfig("bus a if=x nominal_bps=1000000\n"
                             "actuator j bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1",
                             &d, &e),
            Status::kOk)
      << e.message.data();
  EXPECT_EQ(d.loop.rate_hz, 1000.0);
  EXPECT_EQ(d.loop.stale_limit_cycles, 5);
  EXPECT_TRUE(d.rt.lock_memory);
  EXPECT_EQ(d.rt.priority, 80);
}

struct BadCase {
  const char* replace;  // the line of kMinimal to replace (its start) ...
  const char* with;     // ... by this
  int line;             // expected error line (0: whole file)
  const char* message;  // expected part of the message
};

std::string Replace(const std::string& text, const std::string& start, const std::string& with) {
  std::istringstream in(text);
  std::string line, out;
  bool done = false;
  while (std::getline(in, line)) {
    if (!done && line.rfind(start, 0) == 0) {
      line = with;
      done = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(done) << start;
  return out;
}

TEST(RobotConfig, BadLinesAreRefusedWithTheLineAndAReason) {
  const BadCase cases[] = {
      {"loop", "loop rate_hz=fast", 1, "rate_hz: 'fast' is not a finite number"},
      {"loop", "loop rate_hz=0.5", 1, "rate_hz must lie in [1, 10000]"},
      {"loop", "loop stale_cycles=0", 1, "stale_cycles=0 out of range"},
      {"loop", "loop speed=3", 1, "unknown attribute 'speed'"},
      {"rt", "rt priority=120", 2, "priority=120 out of range [0, 99]"},
      {"rt", "rt lock_memory=maybe", 2, "expected yes or no"},
      {"reply_id", "reply_id 0x800", 3, "out of range"},
      {"bus a", "bus a fd=yes nominal_bps=1000000", 4, "missing if="},
      {"bus a", "bus a if=vcan0 nominal_bps=1000000 nominal_bps=1000000", 4, "given twice"},
      {"bus b", "bus a if=vcan1 nominal_bps=500000", 5, "bus 'a' declared twice"},
      {"bus b", "bus b if=vcan0 nominal_bps=500000", 5, "interface vcan0 already used by bus 'a'"},
      {"bus b", "bus b if=vcan1 nominal_bps=500000 data_bps=2000000", 5, "differs from nominal_bps on a classic bus"},
      {"bus b", "bus b if=a_very_long_name_x nominal_bps=500000", 5, "interface name"},
      {"actuator j1", "actuator j1 bus=c id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "unknown bus 'c'"},
      {"actuator j1", "actuator j1 bus=a id=0 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "id=0 out of range [1, 255]"},
      {"actuator j1", "actuator j1 bus=a id=1 q=1:-1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "q: MIN must be below MAX"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "expected MIN:MAX"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1", 6, "missing damping_kd="},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=2", 6,
       "damping_kd must lie in (0, kd_max=1]"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=0", 6,
       "damping_kd must lie"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:nan qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "not a finite number"},
      {"actuator j2", "actuator j1 bus=b id=2 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 7,
       "actuator 'j1' declared twice"},
      {"imu", "imu pelvis bus=a id=0x001", 8, "id 0x001 on bus a is taken by j1"},
      {"imu", "imu pelvis bus=b id=0x010", 8, "sensor frames need a CAN FD bus; b is classic"},
      {"imu", "imu pelvis bus=a id=0x000", 8, "is the reply id"},
      {"ft", "ft lf bus=a id=0x020 foot=middle", 9, "foot must be left or right"},
      {"ft", "gyro lf bus=a id=0x020", 9, "unknown line kind 'gyro'"},
      {"ft", "ft lf bus=a id=0x020 foot=left a b c d e f g h i j k l m", 9, "more than 16 tokens"},
      {"ft", "bus c if=vcan9 nominal_bps=500000", 9, "bus lines must come before the devices"},
      {"ft", "actuator j3 bus=a id=3 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1 x", 9,
       "expected key=value, got 'x'"},
      // Issue 17 item 4 (each was accepted before): torque ranges that turn the damping and limp
      // commands' zero torque into +500 N m, and ranges whose codes decode to NaN.
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=500:900 damping_kd=1", 6,
       "tau=500:900 must contain 0: the damping and limp commands send zero torque, which this range turns into "
       "500 N m at the actuator"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1e308:1e308 damping_kd=1", 6,
       "a range spans more than a double holds"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1e308:1e308 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "a range spans more than a double holds"},
      {"actuator j1", "actuator j1 bus=a id=1 q=-1:1 qd=1:30 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "qd=1:30 must contain 0"},
      // One sign only, and none after 0x (read as 1 and -1 before).
      {"actuator j1", "actuator j1 bus=a id=--1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "id: '--1' is not an integer"},
      {"actuator j1", "actuator j1 bus=a id=+-1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "id: '+-1' is not an integer"},
      {"actuator j1", "actuator j1 bus=a id=1 q=--1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1", 6,
       "q: '--1' is not a finite number"},
      {"rt", "rt cpu=0x-1", 2, "cpu: '0x-1' is not an integer"},
      {"rt", "rt cpu=99999999999999999999", 2, "cpu=99999999999999999999 out of range [-1, 1023]"},
      // The silence before the safety monitor trips: 20 s, 52 ms at 500 Hz; 3 x 1 s free-running.
      {"loop", "loop rate_hz=500 stale_cycles=10000", 1,
       "stale_cycles=10000 at rate_hz=500 lets an actuator stay silent for 20 s before the safety monitor trips; "
       "at most 0.05 s (25 cycles) is allowed"},
      {"loop", "loop rate_hz=500 stale_cycles=26", 1, "stay silent for 0.052 s"},
      {"loop", "loop rate_hz=500 reply_deadline_us=1000000 stale_cycles=3", 1,
       "reply_deadline_us=1000000 with stale_cycles=3: a free-running loop would take 3 s to trip"},
  };
  for (const BadCase& bad : cases) {
    RobotConfig c;
    ConfigError e;
    const std::string text = Replace(kMinimal, bad.replace, bad.with);
    EXPECT_EQ(ParseRobotConfig(text, &c, &e), Status::kParseError) << bad.with;
    EXPECT_EQ(e.line, bad.line) << bad.with << ": " << e.message.data();
    EXPECT_NE(std::string(e.message.data()).find(bad.message), std::string::npos)
        << bad.with << "\n  got: " << e.message.data() << "\n  want: " << bad.message;
  }
  RobotConfig c;
  ConfigError e;
  EXPECT_EQ(ParseRobotConfig("# nothing\n\n", &c, &e), Status::kParseError);
  EXPECT_STREQ(e.message.data(), "no bus lines");
  EXPECT_EQ(ParseRobotConfig("bus a if=x nominal_bps=1000000\n", &c, &e), Status::kParseError);
  EXPECT_STREQ(e.message.data(), "no actuator lines");
}

TEST(RobotConfig, TheSilenceBoundsAcceptTheirLimits) {
  RobotConfig c;
  ConfigError e;
  EXPECT_EQ(ParseRobotConfig(Replace(kMinimal, "loop", "loop rate_hz=500 stale_cycles=25"), &c, &e), Status::kOk)
      << e.message.data();
  // The vcan bench's slow kernel: 5 cycles x 300 ms (tools/vcan_bench/vcan_bench.sh).
  EXPECT_EQ(ParseRobotConfig(Replace(kMinimal, "loop", "loop reply_deadline_us=300000 stale_cycles=5"), &c, &e),
            Status::kOk)
      << e.message.data();
}

// A NUL byte (binary file, or a NUL after bus=a that made the message say "unknown bus 'a'") or
// another control character is refused with its line and column.
TEST(RobotConfig, NulAndControlBytesAreRefused) {
  const struct {
    std::string line;
    const char* message;
  } cases[] = {
      {std::string("actuator j1 bus=a") + '\0' + " id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1",
       "NUL byte 0x00 in column 18 (not a text file?)"},
      {std::string("actuator j") + '\0' + "1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1",
       "NUL byte 0x00 in column 11"},
      {"actuator j1 bus=a id=1 q=-1:1 qd=-1:1 kp_max=1 kd_max=1 tau=-1:1 damping_kd=1 # \x01", "control byte 0x01"},
  };
  for (const auto& k : cases) {
    RobotConfig c;
    ConfigError e;
    EXPECT_EQ(ParseRobotConfig(Replace(kMinimal, "actuator j1", k.line), &c, &e), Status::kParseError);
    EXPECT_EQ(e.line, 6);
    EXPECT_NE(std::string(e.message.data()).find(k.message), std::string::npos) << e.message.data();
  }
}

TEST(RobotConfig, RangesMustAgreeWithTheRobotModelsLimits) {
  RobotConfig c;
  ConfigError e;
  ASSERT_EQ(ParseRobotConfig(kMinimal, &c, &e), Status::kOk);
  const double inf = std::numeric_limits<double>::infinity();
  // j1: q +-12.5, qd +-30, tau +-18; j2: q +-1, qd +-10, tau +-5.
  std::array<JointLimits, 2> limits = {JointLimits{"j1", -2.0, 2.0, 20.0, 18.0}, JointLimits{"j2", -1.0, 1.0, 10.0, 5.0}};
  EXPECT_EQ(CheckConfigAgainstJointLimits(c, limits, &e), Status::kOk) << e.message.data();
  limits[0] = JointLimits{"j1", -inf, inf, inf, inf};  // continuous, no limits given
  EXPECT_EQ(CheckConfigAgainstJointLimits(c, limits, &e), Status::kOk) << e.message.data();
  const struct {
    JointLimits j2;
    const char* message;
  } cases[] = {
      {{"j2", -1.0, 1.0, 10.0, 900.0}, "actuator j2: tau=-5:5 does not cover the robot model's effort limit +-900 N m"},
      {{"j2", -1.0, 1.0, 10.0, 1.0},
       "actuator j2: tau=-5:5 reaches 5.0 x the robot model's effort limit 1 N m (at most 4 x"},
      {{"j2", -1.0, 1.5, 10.0, 5.0}, "actuator j2: q=-1:1 does not cover the robot model's position limits [-1, 1.5] rad"},
      {{"j2", -1.0, 1.0, 12.0, 5.0}, "actuator j2: qd=-10:10 does not cover the robot model's velocity limit +-12 rad/s"},
  };
  for (const auto& k : cases) {
    limits[1] = k.j2;
    EXPECT_EQ(CheckConfigAgainstJointLimits(c, limits, &e), Status::kOutOfRange) << k.message;
    EXPECT_EQ(e.line, 7) << "the actuator's line";
    EXPECT_NE(std::string(e.message.data()).find(k.message), std::string::npos) << e.message.data();
  }
  limits[1] = JointLimits{"j3", -1.0, 1.0, 1.0, 1.0};
  EXPECT_EQ(CheckConfigAgainstJointLimits(c, limits, &e), Status::kNotFound);
}

TEST(RobotConfig, TheRobotFileAgreesWithTheUrdfLimits) {
  RobotConfig c;
  ConfigError e;
  ASSERT_EQ(LoadRobotConfigFile(kConfigPath, &c, &e), Status::kOk) << e.message.data();
  std::array<JointLimits, RobotModel::kNumJoints> limits{};
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const model::JointInfo& j = RobotModel::kJoints[i];
    limits[i] = JointLimits{j.name, j.lower, j.upper, j.velocity_limit, j.effort_limit};
  }
  EXPECT_EQ(CheckConfigAgainstJointLimits(c, limits, &e), Status::kOk) << e.line << ": " << e.message.data();
}

TEST(RobotConfig, MissingAndUnknownJointsAreNamed) {
  RobotConfig c;
  ConfigError e;
  ASSERT_EQ(ParseRobotConfig(kMinimal, &c, &e), Status::kOk);
  const char* joints_missing[] = {"j1", "j2", "j3"};
  EXPECT_EQ(CheckConfigCoversJoints(c, joints_missing, &e), Status::kNotFound);
  EXPECT_STREQ(e.message.data(), "joint j3 of the robot model has no actuator line");
  const char* joints_fewer[] = {"j1"};
  EXPECT_EQ(CheckConfigCoversJoints(c, joints_fewer, &e), Status::kNotFound);
  EXPECT_STREQ(e.message.data(), "actuator j2 names no joint of the robot model");
}

TEST(RobotConfig, FilesThatCannotBeReadOrAreTooLongAreRefused) {
  RobotConfig c;
  ConfigError e;
  EXPECT_EQ(LoadRobotConfigFile("/nonexistent/fw.conf", &c, &e), Status::kNotFound);
  EXPECT_NE(std::string(e.message.data()).find("cannot open /nonexistent/fw.conf"), std::string::npos);
  const std::string path = ::testing::TempDir() + "fw_robot_config_too_long.conf";
  {
    std::ofstream out(path);
    for (std::size_t i = 0; i < kMaxConfigFileBytes / 10 + 10; ++i) out << "#########\n";
  }
  EXPECT_EQ(LoadRobotConfigFile(path.c_str(), &c, &e), Status::kCapacityExceeded);
  std::remove(path.c_str());
  // A directory said "no bus lines" before.
  EXPECT_EQ(LoadRobotConfigFile("firmware/app", &c, &e), Status::kNotFound);
  EXPECT_STREQ(e.message.data(), "a directory, not a configuration file");
}

TEST(RobotConfig, ParsingAllocatesNothing) {
  const std::string text = ReadFile(kConfigPath);
  ASSERT_FALSE(text.empty());
  RobotConfig c;
  ConfigError e;
  test_support::AllocationCounter counter;
  const Status s = ParseRobotConfig(text, &c, &e);
  const Status bad = ParseRobotConfig("bus a if=x nominal_bps=nope\n", &c, &e);
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(s, Status::kOk);
  EXPECT_EQ(bad, Status::kParseError);
}

}  // namespace
}  // namespace fw::app
