// bench_check.cc: vcan-bench-check, the independent verdict on a vcan bench run: the reports of
// fw-robot and the emulator against each other and against a candump capture of one bus.
//
//   vcan-bench-check --config FILE --fw FILE --emu FILE --candump FILE --candump-bus N
//                    --cycles N --silence JOINT@C --malformed BUS@C --bus-off BUS@C
//                    [--restart-after N] [--hold-tol-rad X]
// Prints one "check:" line per check, one "vcan-bench: bus=..." line per bus and the final
// "vcan-bench: cycles=N tx=N rx=N lost=N stale_events=N damping_after_fault_cycles=N
// result=PASS|FAIL" line; exit status 0 on PASS, 1 on FAIL, 2 for unusable input.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/mit_protocol.h"
#include "firmware/app/robot_config.h"

namespace {

using KeyValues = std::map<std::string, std::string>;

// "prefix: kind k=v k=v" lines of a report, by their first key (e.g. "bus=2", "run").
std::map<std::string, KeyValues> ReadReport(const std::string& path, const std::string& prefix) {
  std::map<std::string, KeyValues> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream ss(line.substr(prefix.size()));
    std::string tok, kind;
    KeyValues kv;
    while (ss >> tok) {
      if (kind.empty()) kind = tok;
      const std::size_t eq = tok.find('=');
      if (eq != std::string::npos) kv[tok.substr(0, eq)] = tok.substr(eq + 1);
    }
    if (!kind.empty()) out[kind] = kv;
  }
  return out;
}

long long Num(const KeyValues& kv, const std::string& key) {
  auto it = kv.find(key);
  return it == kv.end() ? -1 : std::atoll(it->second.c_str());
}
std::string Str(const KeyValues& kv, const std::string& key) {
  auto it = kv.find(key);
  return it == kv.end() ? "" : it->second;
}

struct DumpFrame {
  unsigned id = 0;
  bool extended = false;
  bool fd = false;
  bool rtr = false;
  std::vector<std::uint8_t> data;
};

// candump -L lines: "(sec.usec) IF ID#DATA", "ID##F DATA" (FD, F = flags nibble), "ID#R[len]".
bool ParseDumpLine(const std::string& line, DumpFrame* f) {
  std::istringstream ss(line);
  std::string ts, itf, frame;
  if (!(ss >> ts >> itf >> frame) || ts.empty() || ts[0] != '(') return false;
  const std::size_t hash = frame.find('#');
  if (hash == std::string::npos) return false;
  const std::string id = frame.substr(0, hash);
  f->id = static_cast<unsigned>(std::strtoul(id.c_str(), nullptr, 16));
  f->extended = id.size() == 8;
  std::string rest = frame.substr(hash + 1);
  if (!rest.empty() && rest[0] == '#') {
    f->fd = true;
    rest = rest.substr(2);  // skip '#' and the flags nibble
  } else if (!rest.empty() && rest[0] == 'R') {
    f->rtr = true;
    return true;
  }
  for (std::size_t i = 0; i + 1 < rest.size(); i += 2) {
    f->data.push_back(static_cast<std::uint8_t>(std::strtoul(rest.substr(i, 2).c_str(), nullptr, 16)));
  }
  return true;
}

bool SplitAt(const std::string& s, std::string* name, long long* n) {
  const std::size_t at = s.rfind('@');
  if (at == std::string::npos) return false;
  *name = s.substr(0, at);
  *n = std::atoll(s.c_str() + at + 1);
  return true;
}

fw::app::RobotConfig g_config;
int g_failures = 0;

void Check(bool ok, const std::string& name, const std::string& detail) {
  std::printf("check: %-34s %s  %s\n", name.c_str(), ok ? "ok  " : "FAIL", detail.c_str());
  if (!ok) ++g_failures;
}
std::string Fmt(const char* f, long long a, long long b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2) a[argv[i]] = argv[i + 1];
  for (const char* k : {"--config", "--fw", "--emu", "--candump", "--candump-bus", "--cycles", "--silence", "--malformed",
                        "--bus-off"}) {
    if (a.count(k) == 0) {
      std::fprintf(stderr, "vcan-bench-check: missing %s (see the header of bench_check.cc)\n", k);
      return 2;
    }
  }
  fw::app::ConfigError error;
  if (fw::app::LoadRobotConfigFile(a["--config"].c_str(), &g_config, &error) != fw::Status::kOk) {
    std::fprintf(stderr, "vcan-bench-check: %s:%d: %s\n", a["--config"].c_str(), error.line, error.message.data());
    return 2;
  }
  const auto fw = ReadReport(a["--fw"], "fw-robot: ");
  const auto emu = ReadReport(a["--emu"], "vcan-emulator: ");
  if (fw.count("run") == 0 || emu.count("run") == 0) {
    std::fprintf(stderr, "vcan-bench-check: a report is missing or incomplete (%s, %s)\n", a["--fw"].c_str(),
                 a["--emu"].c_str());
    std::printf("vcan-bench: cycles=0 tx=0 rx=0 lost=0 stale_events=0 damping_after_fault_cycles=0 result=FAIL\n");
    return 1;
  }
  const KeyValues& run = fw.at("run");
  const KeyValues& drv = fw.at("drivers");
  const long long cycles = std::atoll(a["--cycles"].c_str());
  const long long stale_limit = g_config.loop.stale_limit_cycles;
  std::string silence_joint, malformed_label, bus_off_label;
  long long silence_at = 0, malformed_at = 0, bus_off_at = 0;
  SplitAt(a["--silence"], &silence_joint, &silence_at);
  SplitAt(a["--malformed"], &malformed_label, &malformed_at);
  SplitAt(a["--bus-off"], &bus_off_label, &bus_off_at);
  const long long restart_after = a.count("--restart-after") ? std::atoll(a["--restart-after"].c_str()) : 0;
  const double hold_tol = a.count("--hold-tol-rad") ? std::atof(a["--hold-tol-rad"].c_str()) : 0.05;
  int bus_off_bus = -1;
  for (std::size_t b = 0; b < g_config.num_buses; ++b) {
    if (bus_off_label == g_config.bus_names[b].label.data()) bus_off_bus = static_cast<int>(b);
  }
  const std::size_t nb = g_config.num_buses;

  // --- run and start-up
  Check(Num(run, "cycles") == cycles, "fw-robot ran every cycle", Fmt("%lld of %lld", Num(run, "cycles"), cycles));
  Check(Num(run, "started") == 1 && Num(run, "start_cycle") <= 5, "motors enabled after all answered",
        Fmt("start_cycle=%lld (<= 5), started=%lld", Num(run, "start_cycle"), Num(run, "started")));

  // --- nothing lost: every frame one side sent, the other received (the kernel filters drop
  // only the unknown ids of the malformed burst), no queue overflowed or refused a frame.
  long long overflow = 0, refused = 0, tx = 0, rx = 0, lost = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const KeyValues& f = fw.at("bus=" + std::to_string(b));
    const KeyValues& e = emu.at("bus=" + std::to_string(b));
    overflow += Num(f, "rx_overflow");
    refused += Num(f, "tx_refused");
    tx += Num(f, "tx");
    rx += Num(f, "rx");
    lost += std::llabs(Num(f, "tx") - Num(e, "rx")) + std::llabs(Num(e, "tx") - Num(e, "malformed_unknown") - Num(f, "rx"));
  }
  lost += overflow + refused;
  Check(lost == 0, "zero lost frames", Fmt("lost=%lld (unmatched frames + rx overflow + tx refused; overflow+refused=%lld)", lost, overflow + refused));
  const long long late = Num(run, "missed_replies_fault_free");
  std::printf("info:  %lld replies came after the %lld ms reply deadline before the faults (the bench kernel's speed)\n",
              late, static_cast<long long>(g_config.loop.reply_deadline_ns / 1000000));
  Check(Num(run, "trip_cycle") > silence_at, "no safety trip before the faults",
        Fmt("first trip in cycle %lld, first fault (silence) in cycle %lld", Num(run, "trip_cycle"), silence_at));

  // --- malformed burst: counted by the drivers, filtered by the kernel, no effect on safety
  long long passing = 0, unknown = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    passing += Num(emu.at("bus=" + std::to_string(b)), "malformed_passing");
    unknown += Num(emu.at("bus=" + std::to_string(b)), "malformed_unknown");
  }
  const long long counted = Num(drv, "unknown_frames") + Num(drv, "sensor_parse_errors") + Num(drv, "sensor_invalid");
  Check(passing > 0 && counted == passing, "malformed frames counted by drivers",
        Fmt("drivers counted %lld, emulator sent %lld with listened-to ids", counted, passing));
  Check(Num(run, "trip_cycle") > malformed_at, "malformed frames ignored (no trip)",
        Fmt("first trip at cycle %lld, burst at %lld", Num(run, "trip_cycle"), malformed_at));

  // --- stale actuator -> damping within the configured count
  Check(Str(run, "trip") == "stale_actuator" && Str(run, "trip_name") == silence_joint, "stale actuator tripped safety",
        "trip=" + Str(run, "trip") + " joint=" + Str(run, "trip_name") + " (expected " + silence_joint + ")");
  const long long onset = Num(run, "fault_onset_cycle");
  Check(onset >= silence_at && onset <= silence_at + 2, "fault onset seen when injected",
        Fmt("first missed reply in cycle %lld, silenced from cycle %lld", onset, silence_at));
  const long long latency = Num(run, "damping_after_fault_cycles");
  Check(latency >= 1 && latency <= stale_limit + 1, "damping within the stale limit",
        Fmt("damping in the %lld-th cycle without a reply (limit: stale for more than %lld)", latency, stale_limit));
  long long on_bus_off_bus = 0;
  for (std::size_t k = 0; k < g_config.num_devices; ++k) {
    if (g_config.devices[k].kind == fw::drivers::DeviceKind::kActuator && static_cast<int>(g_config.devices[k].bus) == bus_off_bus) {
      ++on_bus_off_bus;
    }
  }
  const long long stale_events = Num(run, "stale_events");
  Check(stale_events == 1 + on_bus_off_bus, "stale events: silenced + bus-off bus",
        Fmt("%lld stale onsets, expected %lld", stale_events, 1 + on_bus_off_bus));

  // --- bus-off reported (and restart)
  if (bus_off_bus >= 0) {
    const KeyValues& kv = fw.at("bus=" + std::to_string(bus_off_bus));
    const long long first = Num(kv, "first_bus_off_cycle");
    Check(Num(kv, "bus_off_events") == 1 && first >= bus_off_at && first <= bus_off_at + 2, "bus-off reported",
          "bus " + bus_off_label + ": " + Fmt("bus_off_events=%lld, first seen in cycle %lld", Num(kv, "bus_off_events"), first) +
              Fmt(", injected in cycle %lld%.0lld", bus_off_at, 0));
    if (restart_after > 0) {
      Check(Str(kv, "state") == "error_active" && Num(kv, "restarted") == 1, "restart reported, bus back",
            "state=" + Str(kv, "state") + " restarted=" + Str(kv, "restarted"));
    }
  }

  // --- both sides' counts agree on every bus (nothing lost in either direction)
  for (std::size_t b = 0; b < nb; ++b) {
    const KeyValues& f = fw.at("bus=" + std::to_string(b));
    const KeyValues& e = emu.at("bus=" + std::to_string(b));
    const bool ok = Num(f, "tx") == Num(e, "rx") && Num(f, "rx") == Num(e, "tx") - Num(e, "malformed_unknown");
    Check(ok, "fw and emulator agree on bus " + std::to_string(b),
          Fmt("fw tx %lld = emu rx %lld", Num(f, "tx"), Num(e, "rx")) +
              Fmt(", fw rx %lld = emu tx - filtered %lld", Num(f, "rx"), Num(e, "tx") - Num(e, "malformed_unknown")));
  }

  // --- candump capture of one bus, checked independently
  const std::size_t cb = static_cast<std::size_t>(std::atoi(a["--candump-bus"].c_str()));
  std::ifstream dump(a["--candump"]);
  std::string line;
  long long total = 0, commands = 0, listened = 0, others = 0, drops = 0;
  std::map<unsigned, int> actuator_of_id;  // can id -> device index on the captured bus
  for (std::size_t k = 0; k < g_config.num_devices; ++k) {
    const auto& d = g_config.devices[k];
    if (d.bus == cb && d.kind == fw::drivers::DeviceKind::kActuator) actuator_of_id[d.can_id] = static_cast<int>(k);
  }
  std::map<unsigned, bool> listened_ids = {{g_config.reply_id, true}};
  for (std::size_t k = 0; k < g_config.num_devices; ++k) {
    const auto& d = g_config.devices[k];
    if (d.bus == cb && d.kind != fw::drivers::DeviceKind::kActuator) listened_ids[d.can_id] = true;
  }
  const long long damping_cycle = Num(run, "first_damping_cycle");
  std::map<unsigned, long long> frame_index;   // per actuator: frames seen so far
  long long damping_frames_ok = 0, damping_frames_bad = 0, first_damping_index_mismatch = 0;
  while (std::getline(dump, line)) {
    if (line.find("DROPCOUNT") != std::string::npos) {
      ++drops;
      continue;
    }
    DumpFrame f;
    if (!ParseDumpLine(line, &f)) continue;
    ++total;
    if (!f.extended && !f.rtr && actuator_of_id.count(f.id)) {
      ++commands;
      const long long index = frame_index[f.id]++;  // == firmware cycle of this command
      const auto& dev = g_config.devices[static_cast<std::size_t>(actuator_of_id[f.id])];
      fw::drivers::MitDecodedCommand cmd;
      const bool decoded = fw::drivers::DecodeMitCommand(f.data.data(), static_cast<std::uint8_t>(f.data.size()),
                                                         dev.ranges, &cmd) == fw::Status::kOk;
      const bool damping = decoded && cmd.kind == fw::drivers::MitFrameKind::kCommand && cmd.cmd.kp_Nm_per_rad == 0.0 &&
                           cmd.cmd.kd_Nms_per_rad > 0.0;
      if (damping_cycle > 0 && index >= damping_cycle) {
        const double kd_lsb = dev.ranges.kd_max_Nms_per_rad / 4095.0;
        const double tau_lsb = (dev.ranges.tau_max_Nm - dev.ranges.tau_min_Nm) / 4095.0;
        const double kd_want = g_config.damping_kd[static_cast<std::size_t>(actuator_of_id[f.id])];
        const bool exact = damping && std::fabs(cmd.cmd.kd_Nms_per_rad - kd_want) <= kd_lsb &&
                           std::fabs(cmd.cmd.tau_ff_Nm) <= tau_lsb;
        (exact ? damping_frames_ok : damping_frames_bad)++;
      } else if (damping) {
        ++first_damping_index_mismatch;  // damping before the cycle fw-robot reports
      }
    } else if (!f.extended && !f.rtr && listened_ids.count(f.id)) {
      ++listened;
    } else {
      ++others;
    }
  }
  const KeyValues& fcb = fw.at("bus=" + std::to_string(cb));
  const KeyValues& ecb = emu.at("bus=" + std::to_string(cb));
  Check(drops == 0 && total > 0, "candump captured without drops", Fmt("%lld frames, %lld drop reports", total, drops));
  Check(commands == Num(fcb, "tx"), "candump commands = fw-robot tx", Fmt("%lld vs %lld", commands, Num(fcb, "tx")));
  Check(listened == Num(fcb, "rx"), "candump listened ids = fw-robot rx", Fmt("%lld vs %lld", listened, Num(fcb, "rx")));
  Check(others == Num(ecb, "malformed_unknown"), "candump other ids = injected unknown",
        Fmt("%lld vs %lld", others, Num(ecb, "malformed_unknown")));
  Check(total == Num(fcb, "tx") + Num(ecb, "tx"), "candump total = fw tx + emulator tx",
        Fmt("%lld vs %lld", total, Num(fcb, "tx") + Num(ecb, "tx")));
  const long long damping_expected = (cycles - damping_cycle) * static_cast<long long>(actuator_of_id.size());
  Check(damping_cycle > 0 && damping_frames_bad == 0 && first_damping_index_mismatch == 0 && damping_frames_ok == damping_expected,
        "damping frames on the wire",
        Fmt("%lld damping commands from cycle on (kp=0, kd=config, tau=0), %lld wrong", damping_frames_ok,
            damping_frames_bad + first_damping_index_mismatch));

  // --- the posture was held before the fault
  const double hold_err = std::atof(Str(emu.at("run"), "hold_max_err_rad").c_str());
  char hold[96];
  std::snprintf(hold, sizeof(hold), "max |q - q_d| %.4f rad at the last stiff command (tol %.3f)", hold_err, hold_tol);
  Check(hold_err < hold_tol, "posture held", hold);

  for (std::size_t b = 0; b < nb; ++b) {
    const KeyValues& f = fw.at("bus=" + std::to_string(b));
    const KeyValues& e = emu.at("bus=" + std::to_string(b));
    std::printf("vcan-bench: bus=%zu if=%s label=%s fw_tx=%lld fw_rx=%lld emu_tx=%lld emu_rx=%lld rx_overflow=%lld "
                "tx_refused=%lld error_frames=%lld bus_off_events=%lld state=%s%s\n",
                b, Str(f, "if").c_str(), Str(f, "label").c_str(), Num(f, "tx"), Num(f, "rx"), Num(e, "tx"), Num(e, "rx"),
                Num(f, "rx_overflow"), Num(f, "tx_refused"), Num(f, "error_frames"), Num(f, "bus_off_events"),
                Str(f, "state").c_str(), b == cb ? (" candump=" + std::to_string(total)).c_str() : "");
  }
  std::printf("vcan-bench: cycles=%lld tx=%lld rx=%lld lost=%lld stale_events=%lld damping_after_fault_cycles=%lld result=%s\n",
              Num(run, "cycles"), tx, rx, lost, stale_events, latency, g_failures == 0 ? "PASS" : "FAIL");
  return g_failures == 0 ? 0 : 1;
}
