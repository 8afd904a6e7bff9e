// vcan_emulator_main.cc: vcan-emulator, the bench's actuators and sensors on SocketCAN: every
// device of an fw-robot configuration answering on its bus, with scheduled faults.
//
//   vcan-emulator --config FILE [--silence JOINT@CYCLE] [--malformed BUS@CYCLE]
//                 [--bus-off BUS@CYCLE] [--restart-after N] [--mass KG] [--ready FILE]
//                 [--report FILE] [--idle-exit-ms MS]
// BUS is a bus label of the configuration. It runs until SIGTERM/SIGINT, or until no frame came
// for --idle-exit-ms (default 3000) after the first one, then writes its report (key=value
// lines, "vcan-emulator: ...") to stdout and --report.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/robot_config.h"
#include "hal/socketcan/bus_waiter.h"
#include "hal/socketcan/socketcan_bus.h"
#include "tools/vcan_bench/emulator.h"

namespace {

using fw::hal::socketcan::SocketCanBus;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// Error frames as a CAN controller's driver reports them, from a raw socket on the interface.
class SocketCanErrorInjector final : public fw::vcan_bench::ErrorInjector {
 public:
  explicit SocketCanErrorInjector(std::vector<std::string> ifnames) : ifnames_(std::move(ifnames)) {}
  bool InjectBusOff(fw::hal::BusId bus) override { return Send(bus, CAN_ERR_BUSOFF); }
  bool InjectRestarted(fw::hal::BusId bus) override { return Send(bus, CAN_ERR_RESTARTED); }

 private:
  bool Send(fw::hal::BusId bus, canid_t classes) {
    const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) return false;
    ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    sockaddr_can addr;
    std::memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(ifnames_[bus].c_str()));
    can_frame f;
    std::memset(&f, 0, sizeof(f));
    f.can_id = CAN_ERR_FLAG | classes;
    f.can_dlc = CAN_ERR_DLC;
    const bool ok = ::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
                    ::write(s, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
    ::close(s);
    return ok;
  }
  std::vector<std::string> ifnames_;
};

bool SplitAt(const std::string& s, std::string* name, unsigned long long* n) {
  const std::size_t at = s.rfind('@');
  if (at == std::string::npos || at == 0) return false;
  *name = s.substr(0, at);
  char* end = nullptr;
  *n = std::strtoull(s.c_str() + at + 1, &end, 10);
  return end != s.c_str() + at + 1 && *end == '\0';
}

int BusIndex(const fw::app::RobotConfig& c, const std::string& label) {
  for (std::size_t b = 0; b < c.num_buses; ++b) {
    if (label == c.bus_names[b].label.data()) return static_cast<int>(b);
  }
  return -1;
}

fw::app::RobotConfig g_config;

void Report(std::FILE* out, const fw::vcan_bench::Emulator& emu) {
  const auto& stats = emu.bus_stats();
  for (std::size_t b = 0; b < stats.size(); ++b) {
    const auto& s = stats[b];
    std::fprintf(out,
                 "vcan-emulator: bus=%zu if=%s rx=%llu tx=%llu replies=%llu sensor_frames=%llu "
                 "malformed_passing=%llu malformed_unknown=%llu send_errors=%llu foreign=%llu bus_off_injected=%llu "
                 "restarted_injected=%llu\n",
                 b, g_config.bus_names[b].ifname.data(), static_cast<unsigned long long>(s.rx_frames),
                 static_cast<unsigned long long>(s.tx_frames), static_cast<unsigned long long>(s.replies),
                 static_cast<unsigned long long>(s.sensor_frames), static_cast<unsigned long long>(s.malformed_passing),
                 static_cast<unsigned long long>(s.malformed_unknown), static_cast<unsigned long long>(s.send_errors),
                 static_cast<unsigned long long>(s.foreign_frames), static_cast<unsigned long long>(s.bus_off_injected),
                 static_cast<unsigned long long>(s.restarted_injected));
  }
  double max_err = 0.0;
  std::size_t motors_on = 0;
  for (const auto& a : emu.actuators()) {
    motors_on += a.motor_on() ? 1 : 0;
    if (a.hold_error_rad() > max_err) max_err = a.hold_error_rad();
  }
  std::fprintf(out, "vcan-emulator: run cycles=%lld actuators=%zu motors_on=%zu hold_max_err_rad=%.5f silenced=%s\n",
               static_cast<long long>(emu.cycle() + 1), emu.actuators().size(), motors_on, max_err,
               emu.silenced_actuator() >= 0 ? emu.actuators()[static_cast<std::size_t>(emu.silenced_actuator())].wiring().name
                                            : "-");
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path, ready_path, report_path;
  fw::vcan_bench::FaultPlan plan;
  std::string malformed_label, bus_off_label;
  double mass_kg = 175.0;
  long idle_exit_ms = 3000;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool v = i + 1 < argc;
    unsigned long long n = 0;
    std::string name;
    if (k == "--config" && v) {
      config_path = argv[++i];
    } else if (k == "--ready" && v) {
      ready_path = argv[++i];
    } else if (k == "--report" && v) {
      report_path = argv[++i];
    } else if (k == "--mass" && v) {
      mass_kg = std::atof(argv[++i]);
    } else if (k == "--idle-exit-ms" && v) {
      idle_exit_ms = std::atol(argv[++i]);
    } else if (k == "--restart-after" && v) {
      plan.restart_after = std::strtoull(argv[++i], nullptr, 10);
    } else if ((k == "--silence" || k == "--malformed" || k == "--bus-off") && v && SplitAt(argv[i + 1], &name, &n)) {
      ++i;
      if (k == "--silence") {
        plan.silence_joint = name;
        plan.silence_at = n;
      } else if (k == "--malformed") {
        malformed_label = name;
        plan.malformed_at = n;
      } else {
        bus_off_label = name;
        plan.bus_off_at = n;
      }
    } else {
      std::fprintf(stderr, "vcan-emulator: bad option %s (see the header of vcan_emulator_main.cc)\n", k.c_str());
      return 2;
    }
  }
  fw::app::ConfigError error;
  if (config_path.empty() || fw::app::LoadRobotConfigFile(config_path.c_str(), &g_config, &error) != fw::Status::kOk) {
    std::fprintf(stderr, "vcan-emulator: %s:%d: %s\n", config_path.c_str(), error.line, error.message.data());
    return 2;
  }
  if (!malformed_label.empty() && (plan.malformed_bus = BusIndex(g_config, malformed_label)) < 0) {
    std::fprintf(stderr, "vcan-emulator: no bus %s\n", malformed_label.c_str());
    return 2;
  }
  if (!bus_off_label.empty() && (plan.bus_off_bus = BusIndex(g_config, bus_off_label)) < 0) {
    std::fprintf(stderr, "vcan-emulator: no bus %s\n", bus_off_label.c_str());
    return 2;
  }

  // Device side of every bus: receive only the command ids of the actuators on it; error frames
  // are of no concern to the emulated devices.
  std::vector<std::unique_ptr<SocketCanBus>> buses;
  std::vector<fw::hal::CanBus*> bus_ptrs;
  std::vector<const SocketCanBus*> wait_ptrs;
  std::vector<std::string> ifnames;
  for (std::size_t b = 0; b < g_config.num_buses; ++b) {
    std::vector<fw::hal::socketcan::IdFilter> filters;
    for (std::size_t k = 0; k < g_config.num_devices; ++k) {
      const auto& d = g_config.devices[k];
      if (d.bus == b && d.kind == fw::drivers::DeviceKind::kActuator) {
        filters.push_back({d.can_id, fw::hal::kCanStdIdMask, false});
      }
    }
    fw::hal::socketcan::SocketCanOptions o;
    o.ifname = g_config.bus_names[b].ifname.data();
    o.fd = g_config.buses[b].fd;
    o.filters = filters;
    o.error_mask = 0;
    o.rcvbuf_bytes = 1 << 20;
    auto bus = std::make_unique<SocketCanBus>();
    if (bus->Open(o) != fw::Status::kOk) {
      std::fprintf(stderr, "vcan-emulator: cannot open %s: %s\n", o.ifname, std::strerror(bus->stats().last_errno));
      return 3;
    }
    bus_ptrs.push_back(bus.get());
    wait_ptrs.push_back(bus.get());
    ifnames.emplace_back(o.ifname);
    buses.push_back(std::move(bus));
  }
  SocketCanErrorInjector injector(ifnames);
  fw::vcan_bench::Emulator emu;
  std::string why;
  const double dt_s = 1.0 / g_config.loop.rate_hz;
  if (!emu.Init(g_config, bus_ptrs, dt_s, mass_kg, plan, &injector, &why)) {
    std::fprintf(stderr, "vcan-emulator: %s\n", why.c_str());
    return 2;
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  if (!ready_path.empty()) {
    std::FILE* f = std::fopen(ready_path.c_str(), "w");
    if (f != nullptr) std::fclose(f);
  }
  bool seen_traffic = false;
  fw::hal::TimeNs last_traffic = fw::hal::socketcan::MonotonicNowNs();
  while (g_stop == 0) {
    std::uint32_t mask = 0;
    if (fw::hal::socketcan::WaitReadable(wait_ptrs, fw::hal::socketcan::MonotonicNowNs() + 100 * fw::hal::kNsPerMs, &mask) !=
        fw::Status::kOk) {
      mask = ~0u;  // cannot tell: service every bus
    }
    const std::size_t n = mask != 0 ? emu.Service(mask) : 0;
    const fw::hal::TimeNs now = fw::hal::socketcan::MonotonicNowNs();
    if (n > 0) {
      seen_traffic = true;
      last_traffic = now;
    } else if (seen_traffic && now - last_traffic > idle_exit_ms * fw::hal::kNsPerMs) {
      break;
    }
  }
  Report(stdout, emu);
  if (!report_path.empty()) {
    std::FILE* f = std::fopen(report_path.c_str(), "w");
    if (f != nullptr) {
      Report(f, emu);
      std::fclose(f);
    }
  }
  return 0;
}
