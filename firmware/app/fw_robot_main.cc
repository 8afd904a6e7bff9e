// fw_robot_main.cc: fw-robot, the onboard computer's main: configuration, real-time set-up,
// SocketCAN buses, drivers, hold-posture controller and safety monitor in one loop.
//
//   fw-robot --config FILE [--free-run] [--cycles N] [--fault-free-cycles N] [--report FILE]
//            [--no-rt]
//   fw-robot --bench RECORDING [--config FILE] [--bench-repeat N] [--no-rt]
// Exit status: 0 after the requested cycles (or SIGINT/SIGTERM), 1 when the report file could
// not be written completely, 2 for a bad command line, configuration or report path (nothing is
// opened), 3 when a bus cannot be opened (or this kernel has no SocketCAN), 4 when start-up
// fails (also: --cycles ended before every actuator answered), 5 when the benchmark recording
// cannot be read.
//
// The controller's static state (configuration, buses, controller, runtime) lives in the link
// section .fw_state (firmware/app/static_state.h, ld/fw_state.ld); after the real-time set-up
// the program prefaults and mlock()s exactly that region (step "lock_state").
//
// --bench: no buses; the robot's controller replays the recording's sensor frames back to back
// under the configuration's real-time set-up (defaults when no --config: SCHED_FIFO 80, locked
// memory) and prints per-component wall time per tick (firmware/app/bench_mode.h).
#include <signal.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/app/bench_mode.h"
#include "firmware/app/monotonic_clock.h"
#include "firmware/app/realtime_setup.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/replay_loop.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/app/run_report.h"
#include "firmware/app/socketcan_waiter.h"
#include "firmware/app/operator_setup.h"
#include "firmware/app/state_region.h"
#include "firmware/app/static_state.h"
#include "firmware/app/tick_record.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "firmware/core/number_parse.h"
#include "gen/robot_model.h"
#include "hal/socketcan/socketcan_bus.h"

namespace {

using fw::app::RobotConfig;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// Everything lives in static storage (no heap, no large stack objects); the controller's state
// in the .fw_state section, constructed in place before main.
using fw::app::StaticSlot;
using BusArray = std::array<fw::hal::socketcan::SocketCanBus, fw::hal::kMaxBuses>;
FW_STATE_SECTION("config") StaticSlot<RobotConfig> g_config_slot;
FW_STATE_SECTION("buffers") StaticSlot<BusArray> g_buses_slot;
FW_STATE_SECTION("controller") StaticSlot<fw::controller::Controller> g_controller_slot;
FW_STATE_SECTION("controller") StaticSlot<fw::controller::ControllerConfig> g_controller_config_slot;
FW_STATE_SECTION("buffers") StaticSlot<fw::app::RobotRuntime> g_runtime_slot;
RobotConfig& g_config = g_config_slot.Construct();
BusArray& g_buses = g_buses_slot.Construct();
fw::controller::Controller& g_controller = g_controller_slot.Construct();
fw::controller::ControllerConfig& g_controller_config = g_controller_config_slot.Construct();
fw::app::RobotRuntime& g_runtime = g_runtime_slot.Construct();
FW_STATE_SECTION("buffers") StaticSlot<fw::app::OperatorStack> g_operator_slot;
fw::app::MonotonicClock g_clock;
fw::app::SocketCanWaiter g_waiter;
std::array<const char*, fw::RobotModel::kNumJoints> g_joint_names{};

struct Args {
  const char* config = nullptr;
  const char* report = nullptr;
  const char* bench = nullptr;  // recording for the benchmark mode
  unsigned long long bench_repeat = 1;
  bool free_run = false;
  bool rt = true;
  unsigned long long cycles = 0;  // 0: until a signal
  unsigned long long fault_free_cycles = 0;
};

void Usage() {
  std::fprintf(stderr,
               "usage: fw-robot --config FILE [--free-run] [--cycles N] [--fault-free-cycles N] [--report FILE] "
               "[--no-rt]\n"
               "       fw-robot --bench RECORDING [--config FILE] [--bench-repeat N] [--no-rt]\n");
}

// A whole decimal number in [lo, hi] (fw::ParseInteger); prints why not.
bool ParseCount(const char* option, const char* s, long long lo, long long hi, unsigned long long* out) {
  std::int64_t v = 0;
  if (fw::ParseInteger(s, lo, hi, /*allow_hex=*/false, &v) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: %s: '%s' is not a whole number in [%lld, %lld]\n", option, s, lo, hi);
    return false;
  }
  *out = static_cast<unsigned long long>(v);
  return true;
}
constexpr long long kMaxCycles = 1000000000000LL;  // 1e12 cycles: 31 years at 1 kHz

bool ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const char* k = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(k, "--config") == 0 && has_value) {
      a->config = argv[++i];
    } else if (std::strcmp(k, "--report") == 0 && has_value) {
      a->report = argv[++i];
    } else if (std::strcmp(k, "--bench") == 0 && has_value) {
      a->bench = argv[++i];
    } else if (std::strcmp(k, "--bench-repeat") == 0 && has_value) {
      if (!ParseCount(k, argv[++i], 1, 1000, &a->bench_repeat)) return false;
    } else if (std::strcmp(k, "--cycles") == 0 && has_value) {
      if (!ParseCount(k, argv[++i], 1, kMaxCycles, &a->cycles)) return false;
    } else if (std::strcmp(k, "--fault-free-cycles") == 0 && has_value) {
      if (!ParseCount(k, argv[++i], 0, kMaxCycles, &a->fault_free_cycles)) return false;
    } else if (std::strcmp(k, "--free-run") == 0) {
      a->free_run = true;
    } else if (std::strcmp(k, "--no-rt") == 0) {
      a->rt = false;
    } else {
      std::fprintf(stderr, "fw-robot: unknown or incomplete option %s\n", k);
      return false;
    }
  }
  return a->config != nullptr || a->bench != nullptr;
}

// The robot's controller: the default variant (the hold posture; whole-body control is chosen
// with a variant, as the simulation's scenarios do).
fw::Status ConfigureController() {
  fw::Status s = fw::controller::MakeControllerConfig(fw::controller::ControllerVariant{}, &g_controller_config);
  if (s == fw::Status::kOk) s = g_controller.Configure(g_controller_config);
  return s;
}

// Real-time set-up, then prefault and lock the controller's state region; prints each step.
fw::app::RtReport SetUpRealtime(const fw::app::RtConfig& config) {
  fw::app::RtReport rt = fw::app::ApplyRealtimeSetup(config);
  fw::app::PrintRtReport(rt);
  const fw::app::RtStepResult state = fw::app::PrefaultAndLockState(config.lock_memory);
  fw::app::RtReport one;
  one.count = 1;
  one.steps[0] = state;
  fw::app::PrintRtReport(one);
  return rt;
}

// --bench: the controller alone over a recording, under the real-time set-up.
int RunBenchMode(const Args& args) {
  const fw::app::RtConfig rt_config = args.config != nullptr ? g_config.rt : fw::app::RtConfig{};
  if (args.rt) SetUpRealtime(rt_config);
  {
    static fw::app::TickReader probe;  // static: its 4 KB buffer stays off the stack
    if (probe.Open(args.bench) != fw::Status::kOk) {
      std::fprintf(stderr, "fw-robot: %s: %s\n", args.bench, probe.error());
      return 5;
    }
    probe.Close();
  }
  fw::controller::ControllerVariant v;
  fw::Status cs = fw::app::ReadRecordingVariant(args.bench, &v);
  if (cs == fw::Status::kOk) cs = fw::controller::MakeControllerConfig(v, &g_controller_config);
  if (cs == fw::Status::kOk) cs = g_controller.Configure(g_controller_config);
  if (cs != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: %s: cannot configure the controller from the recording (%s)\n", args.bench,
                 fw::StatusName(cs));
    return 5;
  }
  char variant[96];
  if (!fw::controller::FormatControllerVariant(v, variant, sizeof(variant))) variant[sizeof(variant) - 1] = '\0';
  fw::app::BenchOptions options;
  options.recording = args.bench;
  options.repeat = static_cast<std::uint32_t>(args.bench_repeat);
  std::fprintf(stderr, "fw-robot: benchmark of the controller (%s) over %s (%llu pass%s)%s\n", variant, args.bench, args.bench_repeat, args.bench_repeat == 1 ? "" : "es",
               args.rt ? "" : ", no real-time set-up (--no-rt)");
  const fw::app::BenchResult r = fw::app::RunBench(&g_controller, options);
  fw::app::PrintBenchResult(stdout, r);
  if (r.status != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: %s: cannot read the recording (%s)\n", args.bench, fw::StatusName(r.status));
    return 5;
  }
  return 0;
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
  const fw::Status s = g_buses[b].Open(o);
  if (s == fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: bus %zu %s on %s: open, %s, %zu filters, rcvbuf %d bytes\n", b,
                 g_config.bus_names[b].label.data(), o.ifname, g_buses[b].fd_enabled() ? "CAN FD" : "classic", n,
                 g_buses[b].stats().rcvbuf_bytes);
    return 0;
  }
  const int err = g_buses[b].stats().last_errno;
  if (err == EAFNOSUPPORT) {  // retrying cannot help: the kernel has no CAN at all
    std::fprintf(stderr,
                 "fw-robot: bus %zu %s: this kernel has no SocketCAN (socket(AF_CAN): %s); fw-robot cannot run on "
                 "this host (the vcan bench, make vcan-bench, runs it in a user-mode kernel with CAN)\n",
                 b, g_config.bus_names[b].label.data(), std::strerror(err));
    return 3;
  }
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
  if (args.config == nullptr) {  // the benchmark mode needs no configuration
    if (ConfigureController() != fw::Status::kOk) {
      std::fprintf(stderr, "fw-robot: the controller rejects the robot model\n");
      return 4;
    }
    return RunBenchMode(args);
  }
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
  std::array<fw::app::JointLimits, fw::RobotModel::kNumJoints> limits{};
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const fw::model::JointInfo& j = fw::RobotModel::kJoints[i];
    limits[i] = fw::app::JointLimits{j.name, j.lower, j.upper, j.velocity_limit, j.effort_limit};
  }
  if (fw::app::CheckConfigCoversJoints(g_config, g_joint_names, &error) != fw::Status::kOk ||
      fw::app::CheckConfigAgainstJointLimits(g_config, limits, &error) != fw::Status::kOk) {
    if (error.line > 0) {
      std::fprintf(stderr, "fw-robot: %s:%d: %s\nfw-robot: not starting\n", args.config, error.line, error.message.data());
    } else {
      std::fprintf(stderr, "fw-robot: %s: %s\nfw-robot: not starting\n", args.config, error.message.data());
    }
    return 2;
  }
  // The report file is opened before anything starts, so a bad path stops here.
  std::FILE* report = nullptr;
  if (args.report != nullptr && args.bench == nullptr) {
    report = std::fopen(args.report, "w");
    if (report == nullptr) {
      std::fprintf(stderr, "fw-robot: --report: cannot write %s: %s\nfw-robot: not starting\n", args.report,
                   std::strerror(errno));
      return 2;
    }
  }
  if (ConfigureController() != fw::Status::kOk) {
    std::fprintf(stderr, "fw-robot: the controller rejects the robot model\n");
    return 4;
  }
  if (args.bench != nullptr) return RunBenchMode(args);

  fw::app::RtReport rt;
  if (args.rt) rt = SetUpRealtime(g_config.rt);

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
  fw::app::OperatorStack* op = nullptr;
  if (g_config.operator_link.enabled) {
    op = &g_operator_slot.Construct(&g_controller);
    char why[320];
    const fw::Status os = fw::app::SetUpOperatorChannel(g_config.operator_link, g_config.loop.rate_hz, op, why, sizeof why);
    if (os != fw::Status::kOk) {
      std::fprintf(stderr, "fw-robot: %s\n", why);
      return os == fw::Status::kUnavailable ? 3 : 2;
    }
    g_runtime.set_operator(&op->channel);
    std::fprintf(stderr, "fw-robot: operator channel on UDP port %u (heartbeat %.0f ms)\n", op->link.local_port(),
                 g_config.operator_link.heartbeat_ms);
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "fw-robot: running %s at %.0f Hz, %zu buses, %zu joints%s\n",
               args.free_run ? "free-running" : "on an absolute-time schedule", g_config.loop.rate_hz,
               g_config.num_buses, g_joint_names.size(), args.cycles > 0 ? "" : " until SIGINT/SIGTERM");
  bool reported_start = false;
  bool reported_trip = false;
  for (unsigned long long k = 0; (args.cycles == 0 || k < args.cycles) && g_stop == 0; ++k) {
    if (g_runtime.Cycle() != fw::Status::kOk) {  // only before a successful Init
      std::fprintf(stderr, "fw-robot: the runtime is not initialised\n");
      return 4;
    }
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
  if (op != nullptr) fw::app::WriteOperatorReport(stdout, op->channel, op->link.Counters());
  int rc = 0;
  if (report != nullptr) {
    fw::app::WriteRunReport(report, g_config, g_runtime, g_joint_names, sc, args.rt ? &rt : nullptr);
    const bool failed = std::ferror(report) != 0;
    if (std::fclose(report) != 0 || failed) {
      std::fprintf(stderr, "fw-robot: --report: writing %s failed\n", args.report);
      rc = 1;
    }
  }
  if (!g_runtime.stats().started && g_stop == 0) {
    std::fprintf(stderr, "fw-robot: %llu cycles ran and the robot never started: not every actuator answered\n",
                 args.cycles);
    return 4;
  }
  return rc;
}
