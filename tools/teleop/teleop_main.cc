// teleop_main.cc: fw-teleop, the operator's host tool: sends authenticated commands to fw-robot or
// the simulation over the operator channel (UDP), from the command line or a script, keeps the
// heartbeat going, and prints the robot's status stream.
//
//   fw-teleop --key FILE [--robot 127.0.0.1:47100] [--bind 127.0.0.1:47101] walk vx=0.3
//   fw-teleop --key FILE --script drive.txt          (commands and `wait S` lines)
//   fw-teleop --key FILE --print-hex --seq 7 walk vx=0.3   (the encoded datagram, nothing sent)
//   fw-teleop --key FILE --decode-hex HEX                  (verify and print a datagram)
//
// Exit status: 0 done; 2 bad command line, script or key file; 3 the socket cannot be opened;
// 4 --require-status and no authenticated status arrived, a command the robot refused while
// --require-accepted, or an `until` that timed out.
#include <CLI/CLI.hpp>

#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/operator_key.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/app/safety_monitor.h"
#include "firmware/controller/controller.h"
#include "firmware/operator/operator_channel.h"
#include "firmware/walking/walking_behaviour.h"
#include "hal/udp/udp_operator_link.h"
#include "tools/cli/cli_options.h"
#include "tools/teleop/teleop_command.h"

namespace {

using fw::op::Command;
using fw::op::MessageType;
using fw::op::StatusReport;
using fw::teleop::TeleopStep;

double WallNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Sequence numbers start at the real-time clock in microseconds, so a restarted fw-teleop keeps
// counting upwards (the robot drops anything not above the last number it accepted).
std::uint64_t FirstSeq() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

std::string Hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

bool Unhex(const std::string& h, std::vector<std::uint8_t>* out) {
  if (h.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < h.size(); i += 2) {
    unsigned v = 0;
    if (std::sscanf(h.c_str() + i, "%2x", &v) != 1) return false;
    out->push_back(static_cast<std::uint8_t>(v));
  }
  return true;
}

std::string StatusLine(const StatusReport& s) {
  char buf[1024];
  const auto mode = static_cast<fw::controller::ControllerMode>(s.controller_mode);
  const auto beh = static_cast<fw::controller::BehaviourKind>(s.behaviour);
  const auto walk = static_cast<fw::walking::WalkMode>(s.walk_mode);
  int n = std::snprintf(
      buf, sizeof buf,
      "status cycle=%llu t=%.3f mode=%s behaviour=%s walk=%s startup=%s channel=%s stop=%s trip=%s last_seq=%llu "
      "last=%s:%s(%s) estimate=%s pelvis=(%.3f,%.3f,%.3f) accepted=%u",
      static_cast<unsigned long long>(s.cycle), 1e-9 * static_cast<double>(s.t_ns), fw::controller::ControllerModeName(mode),
      fw::controller::BehaviourKindName(beh), fw::walking::WalkModeName(walk),
      fw::app::StartupStateName(static_cast<fw::app::StartupState>(s.startup)),
      fw::op::ChannelStateName(static_cast<fw::op::ChannelState>(s.channel_state)),
      fw::op::StopReasonName(static_cast<fw::op::StopReason>(s.stop_reason)),
      fw::app::TripReasonName(static_cast<fw::app::TripReason>(s.trip_reason)),
      static_cast<unsigned long long>(s.last_command_seq), fw::op::MessageTypeName(static_cast<MessageType>(s.last_command_type)),
      fw::op::CommandResultName(static_cast<fw::op::CommandResult>(s.last_command_result)),
      fw::StatusName(static_cast<fw::Status>(s.last_command_status)), s.estimate_valid ? "valid" : "invalid",
      s.pelvis_pos_m[0], s.pelvis_pos_m[1], s.pelvis_pos_m[2], s.accepted);
  for (std::size_t i = 1; i < fw::op::kNumRejectReasons && n > 0 && n < static_cast<int>(sizeof buf); ++i) {
    if (s.counters[i] != 0) {
      n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %s=%u",
                         fw::op::RejectReasonName(static_cast<fw::op::RejectReason>(i)), s.counters[i]);
    }
  }
  for (auto r : {fw::op::CommandResult::kRefusedLocked, fw::op::CommandResult::kRefusedNotReady,
                 fw::op::CommandResult::kRefusedInvalid, fw::op::CommandResult::kResetRefused}) {
    const std::uint32_t v = s.counters[fw::op::CounterSlot(r)];
    if (v != 0 && n > 0 && n < static_cast<int>(sizeof buf)) {
      n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %s=%u", fw::op::CommandResultName(r), v);
    }
  }
  if (s.counters[fw::op::kOverBudgetSlot] != 0 && n > 0 && n < static_cast<int>(sizeof buf)) {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " over_budget_cycles=%u",
                  s.counters[fw::op::kOverBudgetSlot]);
  }
  return buf;
}

struct Session {
  fw::hal::udp::UdpOperatorLink link;
  fw::op::HmacKey key;
  std::uint64_t seq = 0;
  std::uint64_t last_status_seq = 0;
  std::uint64_t statuses = 0, bad_statuses = 0, sent = 0;
  double status_every_s = 0.5;
  double last_print_s = -1e9;
  std::uint8_t last_channel_state = 255, last_mode = 255;
  StatusReport last;
  bool have_status = false;
  // Commands sent (seq, type) whose result is still to be printed.
  std::vector<std::pair<std::uint64_t, MessageType>> pending;
  int refused = 0;

  bool Send(Command c) {
    c.seq = ++seq;
    std::uint8_t buf[fw::op::kMaxMessageBytes];
    std::size_t n = 0;
    if (fw::op::EncodeCommand(c, key, buf, sizeof buf, &n) != fw::Status::kOk) {
      std::fprintf(stderr, "fw-teleop: %s: the values cannot be encoded\n", fw::op::MessageTypeName(c.type));
      return false;
    }
    if (link.Send(buf, n) != fw::Status::kOk) {
      std::fprintf(stderr, "fw-teleop: sending %s failed (errno %d)\n", fw::op::MessageTypeName(c.type), link.last_error());
      return false;
    }
    ++sent;
    if (c.type != MessageType::kHeartbeat) {
      pending.emplace_back(c.seq, c.type);
      std::printf("sent %s seq=%llu\n", fw::op::MessageTypeName(c.type), static_cast<unsigned long long>(c.seq));
      std::fflush(stdout);
    }
    return true;
  }

  void Poll() {
    std::uint8_t buf[fw::op::kMaxMessageBytes];
    for (int k = 0; k < 64; ++k) {
      std::size_t n = 0;
      const fw::Status s = link.Receive(buf, sizeof buf, &n);
      if (s == fw::Status::kWouldBlock || s == fw::Status::kUnavailable) return;
      fw::op::Frame f;
      StatusReport r;
      if (s != fw::Status::kOk || fw::op::VerifyFrame(buf, n, key, &f) != fw::op::RejectReason::kNone ||
          fw::op::DecodeStatus(f, &r) != fw::op::RejectReason::kNone || f.seq <= last_status_seq) {
        ++bad_statuses;
        continue;
      }
      last_status_seq = f.seq;
      ++statuses;
      last = r;
      have_status = true;
      for (auto it = pending.begin(); it != pending.end();) {
        if (r.last_command_seq >= it->first) {
          if (r.last_command_seq == it->first) {
            const auto res = static_cast<fw::op::CommandResult>(r.last_command_result);
            std::printf("robot: %s seq=%llu %s (%s)\n", fw::op::MessageTypeName(it->second),
                        static_cast<unsigned long long>(it->first), fw::op::CommandResultName(res),
                        fw::StatusName(static_cast<fw::Status>(r.last_command_status)));
            if (res != fw::op::CommandResult::kAccepted) ++refused;
          }
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      const double now = WallNow();
      if (now - last_print_s >= status_every_s || r.channel_state != last_channel_state || r.controller_mode != last_mode) {
        std::printf("%s\n", StatusLine(r).c_str());
        std::fflush(stdout);
        last_print_s = now;
        last_channel_state = r.channel_state;
        last_mode = r.controller_mode;
      }
    }
  }

  // Heartbeats at `hz` and status for `seconds`; with `until`, only until a status shows
  // FIELD=VALUE (*reached says whether it did).
  bool Hold(double seconds, double hz, const TeleopStep* until = nullptr, bool* reached = nullptr) {
    const double end = WallNow() + seconds;
    double next_beat = WallNow();
    const std::string want = until != nullptr ? " " + until->until_field + "=" + until->until_value + " " : "";
    const std::uint64_t first = statuses;
    while (true) {
      const double now = WallNow();
      if (until != nullptr && statuses > first && (StatusLine(last) + " ").find(want) != std::string::npos) {
        *reached = true;
        std::printf("reached %s=%s: %s\n", until->until_field.c_str(), until->until_value.c_str(), StatusLine(last).c_str());
        std::fflush(stdout);
        return true;
      }
      if (now >= end) break;
      if (hz > 0 && now >= next_beat) {
        Command hb;
        hb.type = MessageType::kHeartbeat;
        if (!Send(hb)) return false;
        next_beat = now + 1.0 / hz;
      }
      Poll();
      ::usleep(2000);
    }
    Poll();
    return true;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fw-teleop: operator commands to fw-robot or the simulation (firmware/operator/README.md)", "fw-teleop"};
  std::string key_file, robot = "127.0.0.1:47100", bind = "127.0.0.1:47101", script, decode_hex;
  std::vector<std::string> words;
  double heartbeat_hz = 20.0, hold_s = 0.5, status_every_s = 0.5;
  std::uint64_t seq0 = 0;
  bool print_hex = false, require_status = false, require_accepted = false;
  app.add_option("--key", key_file, "pre-shared key file (hex, chmod 600)")->required();
  app.add_option("--robot", robot, "the robot's operator address A.B.C.D:PORT (default 127.0.0.1:47100)");
  app.add_option("--bind", bind, "this tool's address A.B.C.D:PORT, the robot's configured peer (default 127.0.0.1:47101)");
  app.add_option("--script", script, "commands, one per line ('-': standard input)");
  app.add_option("--heartbeat-hz", heartbeat_hz, "heartbeat rate while waiting, Hz (default 20; 0: none)")
      ->check(tools_cli::Real(0.0, 1000.0));
  app.add_option("--hold", hold_s, "after the last command: heartbeats and status for this long, s (default 0.5)")
      ->check(tools_cli::Real(0.0, 3600.0));
  app.add_option("--status-every", status_every_s, "print a status line at most this often, s (default 0.5; changes of mode or channel state always)")
      ->check(tools_cli::Real(0.0, 3600.0));
  app.add_option("--seq", seq0, "first sequence number minus one (default: the real-time clock in microseconds)")
      ->check(tools_cli::Integer(0, INT64_MAX));
  app.add_flag("--print-hex", print_hex, "print each command's datagram in hex instead of sending it");
  app.add_option("--decode-hex", decode_hex, "verify and print one datagram given in hex, send nothing");
  app.add_flag("--require-status", require_status, "exit 4 unless an authenticated status arrived");
  app.add_flag("--require-accepted", require_accepted, "exit 4 when the robot refused a command");
  app.add_option("command", words, "one command (see firmware/operator/README.md), e.g. walk vx=0.3");
  app.footer(
      "commands: heartbeat | stand | stop | estop | reset | walk vx= [vy= wz= step_time= distance=] |\n"
      "  footsteps SIDE:X:Y[:YAW[:DURATION[:Z]]] ... | reach hand=left|right x= y= z= [qw= qx= qy= qz= orient=yes|no duration=] |\n"
      "  wait SECONDS | until FIELD=VALUE [TIMEOUT_S] (script only; FIELD: mode, behaviour, walk, startup, channel, stop, trip, estimate)");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;

  Session s;
  s.status_every_s = status_every_s;
  char why[320];
  if (fw::app::LoadOperatorKeyFile(key_file.c_str(), &s.key, why, sizeof why) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-teleop: --key %s\n", why);
    return 2;
  }
  if (!decode_hex.empty()) {
    std::vector<std::uint8_t> d;
    if (!Unhex(decode_hex, &d)) {
      std::fprintf(stderr, "fw-teleop: --decode-hex: not an even number of hex digits\n");
      return 2;
    }
    fw::op::Frame f;
    const fw::op::RejectReason r = fw::op::VerifyFrame(d.data(), d.size(), s.key, &f);
    if (r != fw::op::RejectReason::kNone) {
      std::printf("rejected %s\n", fw::op::RejectReasonName(r));
      return 0;
    }
    StatusReport st;
    Command c;
    if (fw::op::DecodeStatus(f, &st) == fw::op::RejectReason::kNone) {
      std::printf("seq=%llu %s\n", static_cast<unsigned long long>(f.seq), StatusLine(st).c_str());
    } else if (const fw::op::RejectReason cr = fw::op::DecodeCommand(f, &c); cr == fw::op::RejectReason::kNone) {
      std::printf("command %s seq=%llu vx=%.17g vy=%.17g wz=%.17g step_time=%.17g distance=%.17g steps=%u\n",
                  fw::op::MessageTypeName(c.type), static_cast<unsigned long long>(c.seq), c.vx_mps, c.vy_mps, c.wz_radps,
                  c.step_time_s, c.distance_m, c.num_steps);
    } else {
      std::printf("rejected %s\n", fw::op::RejectReasonName(cr));
    }
    return 0;
  }

  std::vector<TeleopStep> steps;
  std::string error;
  if (!script.empty()) {
    if (!words.empty()) {
      std::fprintf(stderr, "fw-teleop: give either --script or a command, not both\n");
      return 2;
    }
    std::stringstream text;
    if (script == "-") {
      text << std::cin.rdbuf();
    } else {
      std::ifstream in(script);
      if (!in) {
        std::fprintf(stderr, "fw-teleop: --script %s: cannot be read\n", script.c_str());
        return 2;
      }
      text << in.rdbuf();
    }
    if (!fw::teleop::ParseTeleopScript(text.str(), script, &steps, &error)) {
      std::fprintf(stderr, "fw-teleop: %s\n", error.c_str());
      return 2;
    }
  } else if (!words.empty()) {
    TeleopStep step;
    if (!fw::teleop::ParseTeleopCommand(words, &step, &error) ) {
      std::fprintf(stderr, "fw-teleop: %s\n", error.c_str());
      return 2;
    }
    if (step.is_wait || step.is_until) {
      std::fprintf(stderr, "fw-teleop: wait and until belong in a --script\n");
      return 2;
    }
    steps.push_back(step);
  }
  s.seq = seq0 != 0 ? seq0 : FirstSeq();

  if (print_hex) {
    for (const TeleopStep& st : steps) {
      if (st.is_wait || st.is_until) continue;
      Command c = st.command;
      c.seq = ++s.seq;
      std::uint8_t buf[fw::op::kMaxMessageBytes];
      std::size_t n = 0;
      if (fw::op::EncodeCommand(c, s.key, buf, sizeof buf, &n) != fw::Status::kOk) {
        std::fprintf(stderr, "fw-teleop: %s: the values cannot be encoded\n", fw::op::MessageTypeName(c.type));
        return 2;
      }
      std::printf("%s\n", Hex(buf, n).c_str());
    }
    return 0;
  }

  fw::hal::udp::UdpEndpoint robot_ep, bind_ep;
  if (fw::hal::udp::ParseUdpEndpoint(robot, &robot_ep) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-teleop: --robot: expected A.B.C.D:PORT, got '%s'\n", robot.c_str());
    return 2;
  }
  if (fw::hal::udp::ParseUdpEndpoint(bind, &bind_ep) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-teleop: --bind: expected A.B.C.D:PORT, got '%s'\n", bind.c_str());
    return 2;
  }
  int err = 0;
  if (s.link.Open(bind_ep, robot_ep, &err) != fw::Status::kOk) {
    std::fprintf(stderr, "fw-teleop: --bind %s: %s\n", bind.c_str(), std::strerror(err));
    return 3;
  }
  for (const TeleopStep& st : steps) {
    if (st.is_until) {
      bool reached = false;
      if (!s.Hold(st.wait_s, heartbeat_hz, &st, &reached)) return 3;
      if (!reached) {
        std::fprintf(stderr, "fw-teleop: line %d: until %s=%s: not reached within %g s (last: %s)\n", st.line,
                     st.until_field.c_str(), st.until_value.c_str(), st.wait_s,
                     s.have_status ? StatusLine(s.last).c_str() : "no status");
        return 4;
      }
    } else if (st.is_wait) {
      if (!s.Hold(st.wait_s, heartbeat_hz)) return 3;
    } else {
      if (!s.Send(st.command)) return 3;
      s.Poll();
    }
  }
  if (!s.Hold(hold_s, heartbeat_hz)) return 3;
  if (s.have_status) std::printf("%s\n", StatusLine(s.last).c_str());
  std::printf("fw-teleop: %llu datagrams sent, %llu statuses received, %llu datagrams rejected\n",
              static_cast<unsigned long long>(s.sent), static_cast<unsigned long long>(s.statuses),
              static_cast<unsigned long long>(s.bad_statuses));
  if (require_status && s.statuses == 0) {
    std::fprintf(stderr, "fw-teleop: no authenticated status from %s\n", robot.c_str());
    return 4;
  }
  if (require_accepted && s.refused > 0) {
    std::fprintf(stderr, "fw-teleop: the robot refused %d command(s)\n", s.refused);
    return 4;
  }
  return 0;
}
