// fw_robot_main.cc: fw-robot, the onboard computer's main: configuration, real-time set-up,
// SocketCAN buses, drivers, hold-posture controller and safety monitor in one loop.
//
//   fw-robot --config FILE [--free-run] [--cycles N] [--fault-free-cycles N] [--report FILE]
//            [--no-rt]
// Exit status: 0 after the requested cycles (or SIGINT/SIGTERM), 2 for a bad command line or
// configuration (nothing is opened), 3 when a bus cannot be opened, 4 when start-up fails.
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/app/hold_posture_controller.h"
#include "firmware/app/monotonic_clock.h"
#include "firmware/app/realtime_setup.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/app/run_report.h"
#include "firmware/app/socketcan_waiter.h"
#include "gen/robot_model.h"
#include "hal/socketcan/socketcan_bus.h"

namespace {

using fw::app::RobotConfig;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// Everything lives in static storage (no heap, no large stack objects).
RobotConfig g_config;
std::array<fw::hal::socketcan::SocketCanBus, fw::hal::kMaxBuses> g_buses;
fw::app::MonotonicClock g_clock;
fw::app::SocketCanWaiter g_waiter;
fw::app::HoldPostureController g_controller;
fw::app::RobotRuntime g_runtime;
std::array<const char*, fw::RobotModel::kNumJoints> g_joint_names{};

struct Args {
  const char* config = nullptr;
  const char* report = nullptr;
  bool free_run = false;
  bool rt = true;
  unsigned long long cycles = 0;  // 0: until a signal
  unsigned long long fault_free_cycles = 0;
};

void Usage() {
  std::fprintf(stderr,
               "usage: fw-robot --config FILE [--free-run] [--cycles N] [--fault-free-cycles N] [--report FILE] "
               "[--no-rt]\n");
}

bool ParseCount(const char* s, unsigned long long* out) {
  char* end = nullptr;
  *out = std::strtoull(s, &end, 10);
  return end != s && *end == '\0';
}

bool ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const char* k = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(k, "--config") == 0 && has_value) {
      a->config = argv[++i];
    } else if (std::strcmp(k, "--report") == 0 && has_value) {
      a->report = argv[++i];
    } else if (std::strcmp(k, "--cycles") == 0 && has_value) {
      if (!ParseCount(argv[++i], &a->cycles)) return false;
    } else if (std::strcmp(k, "--fault-free-cycles") == 0 && has_value) {
      if (!ParseCount(argv[++i], &a->fault_free_cycles)) return false;
    } else if (std::strcmp(k, "--free-run") == 0) {
      a->free_run = true;
    } else if (std::strcmp(k, "--no-rt") == 0) {
      a->rt = false;
    } else {
      std::fprintf(stderr, "fw-robot: unknown or incomplete option %s\n", k);
      return false;
    }
  }
  return a->config != nullptr;
}

// Opens bus b with receive filters for the ids the drivers expect on it: the actuator reply id
// and each sensor streaming there.
int OpenBus(std::size_t b) {
  std::array<fw::hal::socketcan::IdFilter, fw::hal::socketcan::kMaxFilters> filters{};
  std::size_t n = 0;
  filters[n++] = fw::hal::socketcan::IdFilter{g_config.reply_id, fw::hal::kCanStdIdMask, false};
  for (std::size_t k = 0; k < g_config.num_devices && n < filters.size(); ++k) {
    const fw::drivers::DeviceWiring& d = g_config.devices[k];
    if (d.bus == b && d.kind != fw::drivers::DeviceKind::kActuator) {
      filters[n++] = fw::hal::socketcan::IdFilter{d.can_id, fw::hal::kCanStdIdMask, false};
    }
  }
  fw::hal::socketcan::SocketCanOptions o;
  o.ifname = g_config.bus_names[b].ifname.data();
  o.fd = g_config.buses[b].fd;
  o.filters = std::span<const fw::hal::socketcan::IdFilter>(filters.data(), n);
  const fw::hal::HalStatus s = g_buses[b].Open(o);
  if (s == fw::hal::HalStatus::kOk) {
    std::fprintf(stderr, "fw-robot: bus %zu %s on %s: open, %s, %zu filters, rcvbuf %d bytes\n", b,
                 g_config.bus_names[b].label.data(), o.ifname, g_buses[b].fd_enabled() ? "CAN FD" : "classic", n,
                 g_buses[b].stats().rcvbuf_bytes);
    return 0;
  }
  const int err = g_buses[b].stats().last_errno;
  if (g_buses[b].configured()) {
    std::fprintf(stderr, "fw-robot: bus %zu %s: %s missing (%s); retrying while running\n", b,
                 g_config.bus_names[b].label.data(), o.ifname, std::strerror(err));
    return 0;
  }
  std::fprintf(stderr, "fw-robot: bus %zu %s: cannot open %s: %s%s\n", b, g_config.bus_names[b].label.data(), o.ifname,
               std::strerror(err), o.fd ? " (CAN FD required: is the interface MTU 72?)" : "");
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!ParseArgs(argc, argv, &args)) {
    Usage();
    return 2;
  }
  fw::app::ConfigError error;
  if (fw::app::LoadRobotConfigFile(args.config, &g_config, &error) != fw::Status::kOk) {
    if (error.line > 0) {
      std::fprintf(stderr, "fw-robot: %s:%d: %s\n", args.config, error.line, error.message.data());
    } else {
      std::fprintf(stderr, "fw-robot: %s: %s\n", args.config, error.message.data());
    }
    std::fprintf(stderr, "fw-robot: not starting\n");
    return 2;
  }
  for (std::size_t i = 0; i < g_joint_names.size(); ++i) g_joint_names[i] = fw::RobotModel::kJoints[i].name;
  if (fw::app::CheckConfigCoversJoints(g_config, g_joint_names, &error) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: %s: %s\nfw-robot: not starting\n", args.config, error.message.data());
    return 2;
  }
  if (g_controller.Configure() != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: the hold-posture controller rejects the robot model\n");
    return 4;
  }

  fw::app::RtReport rt;
  if (args.rt) {
    rt = fw::app::ApplyRealtimeSetup(g_config.rt);
    fw::app::PrintRtReport(rt);
  }

  for (std::size_t b = 0; b < g_config.num_buses; ++b) {
    const int rc = OpenBus(b);
    if (rc != 0) return rc;
    g_waiter.Add(&g_buses[b]);
  }
  std::array<fw::hal::CanBus*, fw::hal::kMaxBuses> bus_ptrs{};
  std::array<const fw::hal::socketcan::SocketCanBus*, fw::hal::kMaxBuses> sc_ptrs{};
  for (std::size_t b = 0; b < g_config.num_buses; ++b) {
    bus_ptrs[b] = &g_buses[b];
    sc_ptrs[b] = &g_buses[b];
  }
  fw::app::RuntimeOptions options;
  options.free_run = args.free_run;
  options.fault_free_cycles = args.fault_free_cycles;
  const fw::Status init = g_runtime.Init(g_config, g_joint_names,
                                         std::span<fw::hal::CanBus* const>(bus_ptrs.data(), g_config.num_buses),
                                         &g_clock, &g_waiter, &g_controller, options);
  if (init != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: start-up failed: %s\n", fw::StatusName(init));
    return 4;
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "fw-robot: running %s at %.0f Hz, %zu buses, %zu joints%s\n",
               args.free_run ? "free-running" : "on an absolute-time schedule", g_config.loop.rate_hz,
               g_config.num_buses, g_joint_names.size(), args.cycles > 0 ? "" : " until SIGINT/SIGTERM");
  bool reported_start = false;
  bool reported_trip = false;
  for (unsigned long long k = 0; (args.cycles == 0 || k < args.cycles) && g_stop == 0; ++k) {
    g_runtime.Cycle();
    if (!reported_start && g_runtime.stats().started) {
      reported_start = true;
      std::fprintf(stderr, "fw-robot: cycle %llu: every actuator answered; motors enabled\n",
                   static_cast<unsigned long long>(g_runtime.stats().start_cycle));
    }
    if (!reported_trip && g_runtime.safety().tripped()) {
      reported_trip = true;
      const fw::app::TripInfo& t = g_runtime.safety().trip();
      const char* what = t.reason == fw::app::TripReason::kBusOff && t.index >= 0
                             ? g_config.bus_names[static_cast<std::size_t>(t.index)].label.data()
                             : (t.index >= 0 && static_cast<std::size_t>(t.index) < g_joint_names.size()
                                    ? g_joint_names[static_cast<std::size_t>(t.index)]
                                    : "sensor");
      std::fprintf(stderr, "fw-robot: cycle %llu: safety trip: %s (%s): %s\n", static_cast<unsigned long long>(t.cycle),
                   fw::app::TripReasonName(t.reason), what,
                   g_runtime.startup_state() == fw::app::StartupState::kRunning ? "all actuators damping"
                                                                                 : "motors stay disabled");
    }
  }
  g_runtime.Settle(50 * fw::hal::kNsPerMs);  // count the replies to the last commands
  const std::span<const fw::hal::socketcan::SocketCanBus* const> sc(sc_ptrs.data(), g_config.num_buses);
  fw::app::WriteRunReport(stdout, g_config, g_runtime, g_joint_names, sc, args.rt ? &rt : nullptr);
  if (args.report != nullptr) {
    std::FILE* f = std::fopen(args.report, "w");
    if (f == nullptr) {
      std::fprintf(stderr, "fw-robot: cannot write %s\n", args.report);
    } else {
      fw::app::WriteRunReport(f, g_config, g_runtime, g_joint_names, sc, args.rt ? &rt : nullptr);
      std::fclose(f);
    }
  }
  return 0;
}
