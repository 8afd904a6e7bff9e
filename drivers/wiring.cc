// wiring.cc: wiring validation and the default Atlas-class wiring table.
#include "drivers/wiring.h"

#include <array>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "hal/robot_io_limits.h"

namespace fw::drivers {
namespace {

// Actuator classes by peak torque (covering the URDF effort limits of the Atlas v5 joints:
// 25, 63-112, 106-300, 360-445, 530-890 Nm). Position +-12.5 rad (16 bit: 0.38 mrad), velocity
// +-30 rad/s (12 bit: 14.7 mrad/s; URDF limits are 6.3-12 rad/s), gains sized so the hold and
// walking gains fit with margin. Torque LSB = 2 * tau_max / 4095 (0.012 .. 0.44 Nm).
constexpr MitRanges Ranges(double tau_max_Nm, double kp_max, double kd_max) {
  MitRanges r;
  r.q_min_rad = -12.5;
  r.q_max_rad = 12.5;
  r.qd_min_radps = -30.0;
  r.qd_max_radps = 30.0;
  r.kp_max_Nm_per_rad = kp_max;
  r.kd_max_Nms_per_rad = kd_max;
  r.tau_min_Nm = -tau_max_Nm;
  r.tau_max_Nm = tau_max_Nm;
  return r;
}
constexpr MitRanges kT25 = Ranges(25.0, 500.0, 20.0);
constexpr MitRanges kT120 = Ranges(120.0, 2000.0, 50.0);
constexpr MitRanges kT300 = Ranges(300.0, 4000.0, 100.0);
constexpr MitRanges kT450 = Ranges(450.0, 6000.0, 150.0);
constexpr MitRanges kT900 = Ranges(900.0, 10000.0, 300.0);

constexpr DeviceWiring Act(const char* joint, hal::BusId bus, std::uint16_t id, const MitRanges& r) {
  DeviceWiring d;
  d.name = joint;
  d.kind = DeviceKind::kActuator;
  d.bus = bus;
  d.can_id = id;
  d.ranges = r;
  return d;
}
constexpr DeviceWiring Sensor(const char* name, DeviceKind kind, hal::BusId bus, std::uint16_t id,
                              std::uint8_t foot) {
  DeviceWiring d;
  d.name = name;
  d.kind = kind;
  d.bus = bus;
  d.can_id = id;
  d.foot = foot;
  return d;
}

constexpr hal::BusBitRates kFd1M8M{1000000, 8000000};
constexpr std::array<BusConfig, 5> kBuses = {{
    {"left_leg", true, kFd1M8M},
    {"right_leg", true, kFd1M8M},
    {"left_arm", true, kFd1M8M},
    {"right_arm", true, kFd1M8M},
    {"torso", true, kFd1M8M},
}};

constexpr std::array<DeviceWiring, 33> kDevices = {{
    Act("l_leg_hpz", 0, 1, kT300), Act("l_leg_hpx", 0, 2, kT900), Act("l_leg_hpy", 0, 3, kT900),
    Act("l_leg_kny", 0, 4, kT900), Act("l_leg_aky", 0, 5, kT900), Act("l_leg_akx", 0, 6, kT450),
    Sensor("l_foot_ft", DeviceKind::kFootFt, 0, 0x020, hal::kLeftFoot),
    Act("r_leg_hpz", 1, 1, kT300), Act("r_leg_hpx", 1, 2, kT900), Act("r_leg_hpy", 1, 3, kT900),
    Act("r_leg_kny", 1, 4, kT900), Act("r_leg_aky", 1, 5, kT900), Act("r_leg_akx", 1, 6, kT450),
    Sensor("r_foot_ft", DeviceKind::kFootFt, 1, 0x021, hal::kRightFoot),
    Act("l_arm_shz", 2, 1, kT120), Act("l_arm_shx", 2, 2, kT120), Act("l_arm_ely", 2, 3, kT120),
    Act("l_arm_elx", 2, 4, kT120), Act("l_arm_wry", 2, 5, kT25), Act("l_arm_wrx", 2, 6, kT25),
    Act("l_arm_wry2", 2, 7, kT25),
    Act("r_arm_shz", 3, 1, kT120), Act("r_arm_shx", 3, 2, kT120), Act("r_arm_ely", 3, 3, kT120),
    Act("r_arm_elx", 3, 4, kT120), Act("r_arm_wry", 3, 5, kT25), Act("r_arm_wrx", 3, 6, kT25),
    Act("r_arm_wry2", 3, 7, kT25),
    Act("back_bkz", 4, 1, kT120), Act("back_bky", 4, 2, kT450), Act("back_bkx", 4, 3, kT300),
    Act("neck_ry", 4, 4, kT25),
    Sensor("imu", DeviceKind::kImu, 4, 0x010, 0),
}};

constexpr Wiring kDefaultWiring{kBuses, kDevices, 0};

std::uint8_t FrameLen(const DeviceWiring& d) {
  switch (d.kind) {
    case DeviceKind::kActuator: return kMitCommandLen;
    case DeviceKind::kImu: return kImuFrameLen;
    case DeviceKind::kFootFt: return kFootFtFrameLen;
  }
  return 0;
}

}  // namespace

const Wiring& DefaultWiring() { return kDefaultWiring; }

Status ValidateWiring(const Wiring& w) {
  if (w.buses.size() == 0 || w.buses.size() > hal::kMaxBuses) return Status::kInvalidInput;
  if (w.reply_id > hal::kCanStdIdMask) return Status::kInvalidInput;
  for (const BusConfig& b : w.buses) {
    if (b.rates.nominal_bps == 0 || b.rates.data_bps == 0) return Status::kInvalidInput;
  }
  for (std::size_t i = 0; i < w.devices.size(); ++i) {
    const DeviceWiring& d = w.devices[i];
    if (d.bus >= w.buses.size() || d.can_id > hal::kCanStdIdMask) return Status::kInvalidInput;
    if (d.kind == DeviceKind::kActuator && (d.can_id == 0 || d.can_id > 255 || d.can_id == w.reply_id)) {
      return Status::kInvalidInput;
    }
    if (d.kind != DeviceKind::kActuator && (!w.buses[d.bus].fd || d.can_id == w.reply_id)) {
      return Status::kInvalidInput;
    }
    if (d.kind == DeviceKind::kFootFt && d.foot >= hal::kNumFeet) return Status::kInvalidInput;
    if (FrameLen(d) > (w.buses[d.bus].fd ? hal::kCanFdMaxLen : hal::kCanClassicMaxLen)) {
      return Status::kInvalidInput;
    }
    for (std::size_t j = 0; j < i; ++j) {
      const DeviceWiring& e = w.devices[j];
      if (e.bus == d.bus && e.can_id == d.can_id) return Status::kInvalidInput;
    }
  }
  return Status::kOk;
}

int FindDevice(const Wiring& w, const char* name, DeviceKind kind) {
  for (std::size_t i = 0; i < w.devices.size(); ++i) {
    if (w.devices[i].kind == kind && std::strcmp(w.devices[i].name, name) == 0) return static_cast<int>(i);
  }
  return -1;
}

hal::CanFrame FrameForBus(const BusConfig& bus, std::uint32_t id, std::uint8_t len) {
  hal::CanFrame f;
  f.id = id;
  f.len = len;
  if (bus.fd) {
    f.flags = hal::kCanFlagFd;
    if (bus.rates.data_bps > bus.rates.nominal_bps) f.flags |= hal::kCanFlagBrs;
  }
  return f;
}

}  // namespace fw::drivers
