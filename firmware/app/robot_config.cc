// robot_config.cc: the configuration file parser (fixed storage, line-numbered errors).
#include "firmware/app/robot_config.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "drivers/mit_protocol.h"
#include "firmware/core/number_parse.h"

namespace fw::app {
namespace {

constexpr std::size_t kMaxTokens = 16;
// Longest silence of an actuator before the safety monitor trips, stale_cycles / rate_hz: a
// sixth of the LIPM time constant sqrt(z / g) = 0.29 s of a 0.85 m CoM (thesis Ch. 5), so a
// dead actuator is damped before a fall develops; the default is 5 ms.
constexpr double kMaxSilence_s = 0.05;
// Free-running loop (the vcan bench): every cycle with a silent actuator waits the whole reply
// deadline, so the trip comes after stale_cycles x deadline; the bench needs 5 x 300 ms.
constexpr double kMaxFreeRunSilence_s = 2.0;

struct Line {
  int number = 0;
  std::size_t count = 0;
  std::array<std::string_view, kMaxTokens> tokens{};
};

class Parser {
 public:
  Parser(RobotConfig* out, ConfigError* error) : out_(out), error_(error) {}

  bool Fail(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    error_->line = line_;
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(error_->message.data(), error_->message.size(), fmt, args);
    va_end(args);
    return false;
  }

  bool ParseLine(const Line& l);
  bool Finish();
  void set_line(int line) { line_ = line; }

 private:
  // The key=value attributes of a line, with the keys a line kind allows.
  struct Attrs {
    std::size_t count = 0;
    std::array<std::string_view, kMaxTokens> keys{};
    std::array<std::string_view, kMaxTokens> values{};
    std::array<bool, kMaxTokens> used{};
  };
  bool SplitAttrs(const Line& l, std::size_t first, Attrs* a);
  // Finds `key`; returns false (and fails) when required and missing.
  bool Get(Attrs& a, std::string_view key, bool required, std::string_view* value);
  bool Leftover(const Attrs& a);

  bool Int(std::string_view key, std::string_view v, std::int64_t lo, std::int64_t hi, std::int64_t* out);
  bool Real(std::string_view key, std::string_view v, double* out);
  bool Range(std::string_view key, std::string_view v, double* lo, double* hi);
  bool Bool(std::string_view key, std::string_view v, bool* out);
  bool Name(std::string_view what, std::string_view v, char* dst, std::size_t cap);
  int FindBus(std::string_view label) const;
  // Zero velocity and torque inside the ranges, and the damping and limp commands and the replies
  // round-trip through the codec to finite values (the actuator decodes what is sent).
  bool ActuatorRangesSafe(const char* name, const drivers::MitRanges& r, double damping_kd);

  bool Loop(const Line& l);
  bool Rt(const Line& l);
  bool ReplyId(const Line& l);
  bool Bus(const Line& l);
  bool Device(const Line& l, drivers::DeviceKind kind);
  bool OperatorLine(const Line& l);

  RobotConfig* out_;
  ConfigError* error_;
  int line_ = 0;
  bool seen_loop_ = false;
  bool seen_rt_ = false;
  bool seen_reply_id_ = false;
  bool seen_operator_ = false;
};

// std::string_view::substr may throw (out_of_range); this never does (pos is clamped).
std::string_view Sub(std::string_view s, std::size_t pos, std::size_t n = std::string_view::npos) {
  if (pos > s.size()) pos = s.size();
  const std::size_t left = s.size() - pos;
  return std::string_view(s.data() + pos, n < left ? n : left);
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool Parser::SplitAttrs(const Line& l, std::size_t first, Attrs* a) {
  for (std::size_t i = first; i < l.count; ++i) {
    const std::string_view t = l.tokens[i];
    const std::size_t eq = t.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      return Fail("%.*s: expected key=value, got '%.*s'", static_cast<int>(l.tokens[0].size()), l.tokens[0].data(),
                  static_cast<int>(t.size()), t.data());
    }
    const std::string_view key = Sub(t, 0, eq);
    for (std::size_t k = 0; k < a->count; ++k) {
      if (a->keys[k] == key) return Fail("'%.*s' given twice", static_cast<int>(key.size()), key.data());
    }
    a->keys[a->count] = key;
    a->values[a->count] = Sub(t, eq + 1);
    ++a->count;
  }
  return true;
}

bool Parser::Get(Attrs& a, std::string_view key, bool required, std::string_view* value) {
  for (std::size_t k = 0; k < a.count; ++k) {
    if (a.keys[k] == key) {
      a.used[k] = true;
      *value = a.values[k];
      return true;
    }
  }
  *value = std::string_view();
  if (required) return Fail("missing %.*s=", static_cast<int>(key.size()), key.data());
  return true;
}

bool Parser::Leftover(const Attrs& a) {
  for (std::size_t k = 0; k < a.count; ++k) {
    if (!a.used[k]) return Fail("unknown attribute '%.*s'", static_cast<int>(a.keys[k].size()), a.keys[k].data());
  }
  return true;
}

bool Parser::Int(std::string_view key, std::string_view v, std::int64_t lo, std::int64_t hi, std::int64_t* out) {
  const Status s = ParseInteger(v, lo, hi, /*allow_hex=*/true, out);
  if (s == Status::kOutOfRange) {
    return Fail("%.*s=%.*s out of range [%lld, %lld]", static_cast<int>(key.size()), key.data(),
                static_cast<int>(v.size()), v.data(), static_cast<long long>(lo), static_cast<long long>(hi));
  }
  if (s != Status::kOk) {
    return Fail("%.*s: '%.*s' is not an integer", static_cast<int>(key.size()), key.data(),
                static_cast<int>(v.size()), v.data());
  }
  return true;
}

bool Parser::Real(std::string_view key, std::string_view v, double* out) {
  if (ParseFiniteReal(v, out) != Status::kOk) {
    return Fail("%.*s: '%.*s' is not a finite number", static_cast<int>(key.size()), key.data(),
                static_cast<int>(v.size()), v.data());
  }
  return true;
}

bool Parser::Range(std::string_view key, std::string_view v, double* lo, double* hi) {
  const std::size_t colon = v.find(':');
  if (colon == std::string_view::npos) {
    return Fail("%.*s: expected MIN:MAX, got '%.*s'", static_cast<int>(key.size()), key.data(),
                static_cast<int>(v.size()), v.data());
  }
  if (!Real(key, Sub(v, 0, colon), lo) || !Real(key, Sub(v, colon + 1), hi)) return false;
  if (!(*lo < *hi)) return Fail("%.*s: MIN must be below MAX", static_cast<int>(key.size()), key.data());
  return true;
}

bool Parser::Bool(std::string_view key, std::string_view v, bool* out) {
  if (v == "yes" || v == "true" || v == "1") {
    *out = true;
  } else if (v == "no" || v == "false" || v == "0") {
    *out = false;
  } else {
    return Fail("%.*s: expected yes or no, got '%.*s'", static_cast<int>(key.size()), key.data(),
                static_cast<int>(v.size()), v.data());
  }
  return true;
}

bool Parser::Name(std::string_view what, std::string_view v, char* dst, std::size_t cap) {
  if (v.empty() || v.size() >= cap) {
    return Fail("%.*s name '%.*s' must have 1..%zu characters", static_cast<int>(what.size()), what.data(),
                static_cast<int>(v.size()), v.data(), cap - 1);
  }
  std::memcpy(dst, v.data(), v.size());
  dst[v.size()] = '\0';
  return true;
}

bool Parser::ActuatorRangesSafe(const char* name, const drivers::MitRanges& r, double damping_kd) {
  const double tau_lsb = (r.tau_max_Nm - r.tau_min_Nm) / 4095.0;  // 12-bit fields
  const double qd_lsb = (r.qd_max_radps - r.qd_min_radps) / 4095.0;
  const double kd_lsb = r.kd_max_Nms_per_rad / 4095.0;
  const double q_span = r.q_max_rad - r.q_min_rad;
  if (!std::isfinite(tau_lsb) || !std::isfinite(qd_lsb) || !std::isfinite(q_span)) {
    return Fail("actuator %s: a range spans more than a double holds (q=%g:%g qd=%g:%g tau=%g:%g): the codes "
                "would decode to non-finite values",
                name, r.q_min_rad, r.q_max_rad, r.qd_min_radps, r.qd_max_radps, r.tau_min_Nm, r.tau_max_Nm);
  }
  drivers::MitDecodedCommand limp;
  const drivers::MitPayload limp_bytes = drivers::EncodeMitSpecial(drivers::MitFrameKind::kCommand, r);
  IgnoreStatus(drivers::DecodeMitCommand(limp_bytes.data(), drivers::kMitCommandLen, r, &limp),
               "an 8-byte frame always decodes; its values are checked below");
  if (!(r.tau_min_Nm < 0.0 && r.tau_max_Nm > 0.0)) {
    return Fail("actuator %s: tau=%g:%g must contain 0: the damping and limp commands send zero torque, which "
                "this range turns into %g N m at the actuator",
                name, r.tau_min_Nm, r.tau_max_Nm, limp.cmd.tau_ff_Nm);
  }
  if (!(r.qd_min_radps < 0.0 && r.qd_max_radps > 0.0)) {
    return Fail("actuator %s: qd=%g:%g must contain 0 (the damping command asks for zero velocity)", name,
                r.qd_min_radps, r.qd_max_radps);
  }
  // What the safety monitor sends (kp = 0, kd = damping_kd, zero velocity and torque), decoded
  // as the actuator decodes it.
  hal::JointCommand damping;
  damping.q_rad = 0.5 * (r.q_min_rad + r.q_max_rad);
  damping.kd_Nms_per_rad = damping_kd;
  drivers::MitPayload bytes;
  drivers::MitDecodedCommand got;
  const bool encoded = drivers::EncodeMitCommand(damping, r, &bytes) == Status::kOk;
  IgnoreStatus(drivers::DecodeMitCommand(bytes.data(), drivers::kMitCommandLen, r, &got),
               "an 8-byte frame always decodes; its values are checked below");
  std::array<std::uint8_t, drivers::kMitReplyLen> reply{};
  drivers::MitReply back;
  bool reply_finite = true;
  for (double q : {r.q_min_rad, r.q_max_rad}) {
    IgnoreStatus(drivers::EncodeMitReply(drivers::MitReply{1, q, r.qd_max_radps, r.tau_min_Nm}, r, &reply),
                 "the inputs are finite (range ends)");
    IgnoreStatus(drivers::DecodeMitReply(reply.data(), drivers::kMitReplyLen, r, &back),
                 "a 6-byte reply always decodes; its values are checked below");
    reply_finite = reply_finite && std::isfinite(back.q_rad) && std::isfinite(back.qd_radps) && std::isfinite(back.tau_Nm);
  }
  const bool damping_ok = encoded && got.kind == drivers::MitFrameKind::kCommand && std::isfinite(got.cmd.q_rad) &&
                          got.cmd.kp_Nm_per_rad == 0.0 && std::abs(got.cmd.kd_Nms_per_rad - damping_kd) <= kd_lsb &&
                          std::abs(got.cmd.qd_radps) <= qd_lsb && std::abs(got.cmd.tau_ff_Nm) <= tau_lsb;
  const bool limp_ok = limp.cmd.kp_Nm_per_rad == 0.0 && limp.cmd.kd_Nms_per_rad == 0.0 &&
                       std::abs(limp.cmd.tau_ff_Nm) <= tau_lsb;
  if (!damping_ok || !limp_ok || !reply_finite) {
    return Fail("actuator %s: the ranges do not round-trip: the damping command decodes to kp=%g kd=%g qd=%g tau=%g, "
                "the limp command to tau=%g%s",
                name, got.cmd.kp_Nm_per_rad, got.cmd.kd_Nms_per_rad, got.cmd.qd_radps, got.cmd.tau_ff_Nm,
                limp.cmd.tau_ff_Nm, reply_finite ? "" : ", replies to non-finite values");
  }
  return true;
}

int Parser::FindBus(std::string_view label) const {
  for (std::size_t b = 0; b < out_->num_buses; ++b) {
    if (label == std::string_view(out_->bus_names[b].label.data())) return static_cast<int>(b);
  }
  return -1;
}

bool Parser::Loop(const Line& l) {
  if (seen_loop_) return Fail("second 'loop' line");
  seen_loop_ = true;
  Attrs a;
  if (!SplitAttrs(l, 1, &a)) return false;
  std::string_view v;
  LoopConfig& c = out_->loop;
  if (!Get(a, "rate_hz", false, &v)) return false;
  if (!v.empty()) {
    if (!Real("rate_hz", v, &c.rate_hz)) return false;
    if (c.rate_hz < 1.0 || c.rate_hz > 10000.0) return Fail("rate_hz must lie in [1, 10000]");
  }
  std::int64_t n = 0;
  if (!Get(a, "reply_deadline_us", false, &v)) return false;
  if (!v.empty()) {
    if (!Int("reply_deadline_us", v, 1, 1000000, &n)) return false;
    c.reply_deadline_ns = n * hal::kNsPerUs;
  }
  if (!Get(a, "stale_cycles", false, &v)) return false;
  if (!v.empty()) {
    if (!Int("stale_cycles", v, 1, 10000, &n)) return false;
    c.stale_limit_cycles = static_cast<std::uint16_t>(n);
  }
  if (!Leftover(a)) return false;
  const double silence_s = c.stale_limit_cycles / c.rate_hz;
  if (silence_s > kMaxSilence_s) {
    return Fail("stale_cycles=%u at rate_hz=%g lets an actuator stay silent for %g s before the safety monitor "
                "trips; at most %g s (%.0f cycles) is allowed",
                static_cast<unsigned>(c.stale_limit_cycles), c.rate_hz, silence_s, kMaxSilence_s,
                std::floor(kMaxSilence_s * c.rate_hz));
  }
  const double free_run_s = c.stale_limit_cycles * (static_cast<double>(c.reply_deadline_ns) * 1e-9);
  if (free_run_s > kMaxFreeRunSilence_s) {
    return Fail("reply_deadline_us=%lld with stale_cycles=%u: a free-running loop would take %g s to trip on a "
                "silent actuator; stale_cycles x reply_deadline must be at most %g s",
                static_cast<long long>(c.reply_deadline_ns / hal::kNsPerUs), static_cast<unsigned>(c.stale_limit_cycles),
                free_run_s, kMaxFreeRunSilence_s);
  }
  return true;
}

bool Parser::Rt(const Line& l) {
  if (seen_rt_) return Fail("second 'rt' line");
  seen_rt_ = true;
  Attrs a;
  if (!SplitAttrs(l, 1, &a)) return false;
  std::string_view v;
  RtConfig& c = out_->rt;
  std::int64_t n = 0;
  if (!Get(a, "lock_memory", false, &v)) return false;
  if (!v.empty() && !Bool("lock_memory", v, &c.lock_memory)) return false;
  if (!Get(a, "priority", false, &v)) return false;
  if (!v.empty()) {
    if (!Int("priority", v, 0, 99, &n)) return false;
    c.priority = static_cast<int>(n);
  }
  if (!Get(a, "cpu", false, &v)) return false;
  if (!v.empty()) {
    if (!Int("cpu", v, -1, 1023, &n)) return false;
    c.cpu = static_cast<int>(n);
  }
  if (!Get(a, "prefault_stack_kib", false, &v)) return false;
  if (!v.empty()) {
    if (!Int("prefault_stack_kib", v, 0, 4096, &n)) return false;
    c.prefault_stack_kib = static_cast<std::uint32_t>(n);
  }
  return Leftover(a);
}

bool Parser::ReplyId(const Line& l) {
  if (seen_reply_id_) return Fail("second 'reply_id' line");
  seen_reply_id_ = true;
  if (l.count != 2) return Fail("expected: reply_id ID");
  std::int64_t n = 0;
  if (!Int("reply_id", l.tokens[1], 0, hal::kCanStdIdMask, &n)) return false;
  out_->reply_id = static_cast<std::uint16_t>(n);
  return true;
}

bool Parser::Bus(const Line& l) {
  if (out_->num_devices > 0) return Fail("bus lines must come before the devices");
  if (l.count < 2 || l.tokens[1].find('=') != std::string_view::npos) return Fail("expected: bus LABEL if=IFNAME ...");
  if (out_->num_buses == hal::kMaxBuses) return Fail("more than %zu buses", hal::kMaxBuses);
  if (FindBus(l.tokens[1]) >= 0) {
    return Fail("bus '%.*s' declared twice", static_cast<int>(l.tokens[1].size()), l.tokens[1].data());
  }
  const std::size_t b = out_->num_buses;
  BusNames& names = out_->bus_names[b];
  if (!Name("bus", l.tokens[1], names.label.data(), names.label.size())) return false;
  Attrs a;
  if (!SplitAttrs(l, 2, &a)) return false;
  std::string_view v;
  if (!Get(a, "if", true, &v)) return false;
  if (!Name("interface", v, names.ifname.data(), names.ifname.size())) return false;
  for (std::size_t k = 0; k < b; ++k) {
    if (std::strcmp(out_->bus_names[k].ifname.data(), names.ifname.data()) == 0) {
      return Fail("interface %s already used by bus '%s'", names.ifname.data(), out_->bus_names[k].label.data());
    }
  }
  drivers::BusConfig& bus = out_->buses[b];
  bus = drivers::BusConfig{};
  bus.name = names.label.data();
  if (!Get(a, "fd", false, &v)) return false;
  if (!v.empty() && !Bool("fd", v, &bus.fd)) return false;
  std::int64_t n = 0;
  if (!Get(a, "nominal_bps", true, &v) || !Int("nominal_bps", v, 10000, 1000000, &n)) return false;
  bus.rates.nominal_bps = static_cast<std::uint32_t>(n);
  if (!Get(a, "data_bps", false, &v)) return false;
  bus.rates.data_bps = bus.rates.nominal_bps;
  if (!v.empty()) {
    if (!Int("data_bps", v, 10000, 16000000, &n)) return false;
    if (!bus.fd && n != bus.rates.nominal_bps) return Fail("data_bps differs from nominal_bps on a classic bus");
    if (n < bus.rates.nominal_bps) return Fail("data_bps below nominal_bps");
    bus.rates.data_bps = static_cast<std::uint32_t>(n);
  }
  if (!Leftover(a)) return false;
  ++out_->num_buses;
  return true;
}

bool Parser::Device(const Line& l, drivers::DeviceKind kind) {
  const char* what = kind == drivers::DeviceKind::kActuator ? "actuator" : (kind == drivers::DeviceKind::kImu ? "imu" : "ft");
  if (l.count < 2 || l.tokens[1].find('=') != std::string_view::npos) return Fail("expected: %s NAME key=value ...", what);
  if (out_->num_devices == kMaxConfigDevices) return Fail("more than %zu devices", kMaxConfigDevices);
  const std::size_t i = out_->num_devices;
  if (!Name(what, l.tokens[1], out_->device_names[i].data(), out_->device_names[i].size())) return false;
  for (std::size_t k = 0; k < i; ++k) {
    if (out_->devices[k].kind == kind && std::strcmp(out_->devices[k].name, out_->device_names[i].data()) == 0) {
      return Fail("%s '%s' declared twice", what, out_->device_names[i].data());
    }
  }
  drivers::DeviceWiring& d = out_->devices[i];
  d = drivers::DeviceWiring{};
  d.name = out_->device_names[i].data();
  d.kind = kind;
  out_->device_lines[i] = line_;
  Attrs a;
  if (!SplitAttrs(l, 2, &a)) return false;
  std::string_view v;
  if (!Get(a, "bus", true, &v)) return false;
  const int bus = FindBus(v);
  if (bus < 0) return Fail("%s %s: unknown bus '%.*s'", what, d.name, static_cast<int>(v.size()), v.data());
  d.bus = static_cast<hal::BusId>(bus);
  std::int64_t n = 0;
  const std::int64_t id_lo = kind == drivers::DeviceKind::kActuator ? 1 : 0;
  const std::int64_t id_hi = kind == drivers::DeviceKind::kActuator ? 255 : hal::kCanStdIdMask;
  if (!Get(a, "id", true, &v) || !Int("id", v, id_lo, id_hi, &n)) return false;
  d.can_id = static_cast<std::uint16_t>(n);
  if (d.can_id == out_->reply_id) return Fail("%s %s: id 0x%03x is the reply id", what, d.name, d.can_id);
  for (std::size_t k = 0; k < i; ++k) {
    if (out_->devices[k].bus == d.bus && out_->devices[k].can_id == d.can_id) {
      return Fail("%s %s: id 0x%03x on bus %s is taken by %s", what, d.name, d.can_id,
                  out_->bus_names[d.bus].label.data(), out_->devices[k].name);
    }
  }
  if (kind != drivers::DeviceKind::kActuator && !out_->buses[d.bus].fd) {
    return Fail("%s %s: sensor frames need a CAN FD bus; %s is classic", what, d.name, out_->bus_names[d.bus].label.data());
  }
  if (kind == drivers::DeviceKind::kActuator) {
    drivers::MitRanges& r = d.ranges;
    if (!Get(a, "q", true, &v) || !Range("q", v, &r.q_min_rad, &r.q_max_rad)) return false;
    if (!Get(a, "qd", true, &v) || !Range("qd", v, &r.qd_min_radps, &r.qd_max_radps)) return false;
    if (!Get(a, "tau", true, &v) || !Range("tau", v, &r.tau_min_Nm, &r.tau_max_Nm)) return false;
    if (!Get(a, "kp_max", true, &v) || !Real("kp_max", v, &r.kp_max_Nm_per_rad)) return false;
    if (!Get(a, "kd_max", true, &v) || !Real("kd_max", v, &r.kd_max_Nms_per_rad)) return false;
    if (r.kp_max_Nm_per_rad <= 0.0 || r.kd_max_Nms_per_rad <= 0.0) return Fail("kp_max and kd_max must be positive");
    double kd = 0.0;
    if (!Get(a, "damping_kd", true, &v) || !Real("damping_kd", v, &kd)) return false;
    if (!(kd > 0.0) || kd > r.kd_max_Nms_per_rad) {
      return Fail("actuator %s: damping_kd must lie in (0, kd_max=%g]", d.name, r.kd_max_Nms_per_rad);
    }
    if (!ActuatorRangesSafe(d.name, r, kd)) return false;
    out_->damping_kd[i] = kd;
  } else if (kind == drivers::DeviceKind::kFootFt) {
    if (!Get(a, "foot", true, &v)) return false;
    if (v == "left") {
      d.foot = static_cast<std::uint8_t>(hal::kLeftFoot);
    } else if (v == "right") {
      d.foot = static_cast<std::uint8_t>(hal::kRightFoot);
    } else {
      return Fail("foot must be left or right, got '%.*s'", static_cast<int>(v.size()), v.data());
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (out_->devices[k].kind == kind && out_->devices[k].foot == d.foot) {
        return Fail("ft %s: the %s foot already has %s", d.name, v == "left" ? "left" : "right", out_->devices[k].name);
      }
    }
  } else {
    for (std::size_t k = 0; k < i; ++k) {
      if (out_->devices[k].kind == kind) return Fail("imu %s: only one IMU (%s is one)", d.name, out_->devices[k].name);
    }
  }
  if (!Leftover(a)) return false;
  ++out_->num_devices;
  return true;
}

bool Parser::OperatorLine(const Line& l) {
  if (seen_operator_) return Fail("second 'operator' line");
  seen_operator_ = true;
  Attrs a;
  if (!SplitAttrs(l, 1, &a)) return false;
  OperatorLinkConfig& c = out_->operator_link;
  c.enabled = true;
  std::string_view v;
  for (const char* key : {"bind", "peer"}) {
    if (!Get(a, key, false, &v)) return false;
    hal::udp::UdpEndpoint& e = key[0] == 'b' ? c.bind : c.peer;
    if (!v.empty() && hal::udp::ParseUdpEndpoint(v, &e) != Status::kOk) {
      return Fail("operator %s: expected A.B.C.D:PORT (port 1..65535), got '%.*s'", key, static_cast<int>(v.size()),
                  v.data());
    }
  }
  if (!Get(a, "key_file", true, &v)) return false;
  if (!Name("operator key_file", v, c.key_file.data(), c.key_file.size())) return false;
  if (!Get(a, "heartbeat_ms", false, &v)) return false;
  if (!v.empty()) {
    if (!Real("heartbeat_ms", v, &c.heartbeat_ms)) return false;
    if (c.heartbeat_ms < 10.0 || c.heartbeat_ms > 10000.0) return Fail("heartbeat_ms must lie in [10, 10000]");
  }
  if (!Get(a, "status_hz", false, &v)) return false;
  if (!v.empty()) {
    if (!Real("status_hz", v, &c.status_hz)) return false;
    if (c.status_hz < 0.0 || c.status_hz > 1000.0) return Fail("status_hz must lie in [0, 1000]");
  }
  return Leftover(a);
}

bool Parser::ParseLine(const Line& l) {
  const std::string_view k = l.tokens[0];
  if (k == "loop") return Loop(l);
  if (k == "rt") return Rt(l);
  if (k == "reply_id") {
    if (out_->num_devices > 0) return Fail("reply_id must come before the devices");
    return ReplyId(l);
  }
  if (k == "bus") return Bus(l);
  if (k == "actuator") return Device(l, drivers::DeviceKind::kActuator);
  if (k == "imu") return Device(l, drivers::DeviceKind::kImu);
  if (k == "ft") return Device(l, drivers::DeviceKind::kFootFt);
  if (k == "operator") return OperatorLine(l);
  return Fail("unknown line kind '%.*s' (loop, rt, reply_id, bus, actuator, imu, ft, operator)",
              static_cast<int>(k.size()), k.data());
}

bool Parser::Finish() {
  line_ = 0;
  if (out_->num_buses == 0) return Fail("no bus lines");
  std::size_t actuators = 0;
  for (std::size_t i = 0; i < out_->num_devices; ++i) {
    actuators += out_->devices[i].kind == drivers::DeviceKind::kActuator ? 1 : 0;
  }
  if (actuators == 0) return Fail("no actuator lines");
  if (actuators > hal::kMaxJoints) return Fail("more than %zu actuators", hal::kMaxJoints);
  if (drivers::ValidateWiring(out_->wiring()) != Status::kOk) return Fail("the wiring does not validate");
  return true;
}

void Reset(RobotConfig* c) {
  c->loop = LoopConfig{};
  c->rt = RtConfig{};
  c->operator_link = OperatorLinkConfig{};
  c->reply_id = 0;
  c->num_buses = 0;
  c->num_devices = 0;
  c->buses = {};
  c->bus_names = {};
  c->devices = {};
  c->device_names = {};
  c->device_lines = {};
  c->damping_kd = {};
}

// The file buffer (static storage; the parser keeps views into it only while parsing).
std::array<char, kMaxConfigFileBytes> g_file_buffer;

}  // namespace

int RobotConfig::FindActuator(const char* joint) const {
  for (std::size_t i = 0; i < num_devices; ++i) {
    if (devices[i].kind == drivers::DeviceKind::kActuator && std::strcmp(devices[i].name, joint) == 0) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

Status ParseRobotConfig(std::string_view text, RobotConfig* out, ConfigError* error) {
  Reset(out);
  *error = ConfigError{};
  Parser parser(out, error);
  int number = 0;
  std::size_t pos = 0;
  // Bounded: every round consumes at least one character (the newline) or ends the text.
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view raw = Sub(text, pos, end - pos);
    ++number;
    parser.set_line(number);
    // Text only: a NUL or another control character (tab and the CR of CRLF aside) means a binary
    // file or a damaged line; names must not hide one either.
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const unsigned char c = static_cast<unsigned char>(raw[k]);
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
        parser.Fail("%s byte 0x%02x in column %zu (not a text file?)", c == 0 ? "NUL" : "control", c, k + 1);
        return Status::kParseError;
      }
    }
    const std::size_t hash = raw.find('#');
    if (hash != std::string_view::npos) raw = Sub(raw, 0, hash);
    raw = Trim(raw);
    if (!raw.empty()) {
      Line l;
      l.number = number;
      while (!raw.empty()) {
        std::size_t cut = 0;
        while (cut < raw.size() && raw[cut] != ' ' && raw[cut] != '\t') ++cut;
        if (l.count == kMaxTokens) {
          parser.Fail("more than %zu tokens", kMaxTokens);
          return Status::kParseError;
        }
        l.tokens[l.count++] = Sub(raw, 0, cut);
        raw = Trim(Sub(raw, cut));
      }
      if (!parser.ParseLine(l)) return Status::kParseError;
    }
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  return parser.Finish() ? Status::kOk : Status::kParseError;
}

Status LoadRobotConfigFile(const char* path, RobotConfig* out, ConfigError* error) {
  *error = ConfigError{};
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::snprintf(error->message.data(), error->message.size(), "cannot open %s: %s", path, std::strerror(errno));
    return Status::kNotFound;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    std::snprintf(error->message.data(), error->message.size(), "a directory, not a configuration file");
    return Status::kNotFound;
  }
  std::size_t used = 0;
  bool too_long = false;
  int read_errno = 0;
  for (int rounds = 0; rounds < 1024; ++rounds) {
    if (used == g_file_buffer.size()) {
      char probe = 0;
      too_long = ::read(fd, &probe, 1) > 0;
      break;
    }
    const ssize_t n = ::read(fd, g_file_buffer.data() + used, g_file_buffer.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) read_errno = errno;
    if (n <= 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (read_errno != 0) {
    std::snprintf(error->message.data(), error->message.size(), "cannot read %s: %s", path, std::strerror(read_errno));
    return Status::kNotFound;
  }
  if (too_long) {
    std::snprintf(error->message.data(), error->message.size(), "%s is longer than %zu bytes", path,
                  kMaxConfigFileBytes);
    return Status::kCapacityExceeded;
  }
  return ParseRobotConfig(std::string_view(g_file_buffer.data(), used), out, error);
}

Status CheckConfigCoversJoints(const RobotConfig& config, std::span<const char* const> joint_names,
                               ConfigError* error) {
  *error = ConfigError{};
  for (const char* joint : joint_names) {
    if (config.FindActuator(joint) < 0) {
      std::snprintf(error->message.data(), error->message.size(), "joint %s of the robot model has no actuator line", joint);
      return Status::kNotFound;
    }
  }
  for (std::size_t i = 0; i < config.num_devices; ++i) {
    const drivers::DeviceWiring& d = config.devices[i];
    if (d.kind != drivers::DeviceKind::kActuator) continue;
    bool known = false;
    for (const char* joint : joint_names) known = known || std::strcmp(joint, d.name) == 0;
    if (!known) {
      std::snprintf(error->message.data(), error->message.size(), "actuator %s names no joint of the robot model", d.name);
      return Status::kNotFound;
    }
  }
  return Status::kOk;
}

Status CheckConfigAgainstJointLimits(const RobotConfig& config, std::span<const JointLimits> joints,
                                     ConfigError* error) {
  *error = ConfigError{};
  for (const JointLimits& j : joints) {
    const int k = config.FindActuator(j.name);
    if (k < 0) {
      std::snprintf(error->message.data(), error->message.size(), "joint %s of the robot model has no actuator line",
                    j.name);
      return Status::kNotFound;
    }
    const drivers::MitRanges& r = config.devices[static_cast<std::size_t>(k)].ranges;
    error->line = config.device_lines[static_cast<std::size_t>(k)];
    const auto fail = [&](const char* what, double lo, double hi, const char* limit, double value, const char* unit) {
      std::snprintf(error->message.data(), error->message.size(),
                    "actuator %s: %s=%g:%g does not cover the robot model's %s +-%g %s", j.name, what, lo, hi, limit,
                    value, unit);
      return Status::kOutOfRange;
    };
    if ((std::isfinite(j.lower_rad) && r.q_min_rad > j.lower_rad) ||
        (std::isfinite(j.upper_rad) && r.q_max_rad < j.upper_rad)) {
      std::snprintf(error->message.data(), error->message.size(),
                    "actuator %s: q=%g:%g does not cover the robot model's position limits [%g, %g] rad", j.name,
                    r.q_min_rad, r.q_max_rad, j.lower_rad, j.upper_rad);
      return Status::kOutOfRange;
    }
    if (std::isfinite(j.velocity_radps) && (r.qd_min_radps > -j.velocity_radps || r.qd_max_radps < j.velocity_radps)) {
      return fail("qd", r.qd_min_radps, r.qd_max_radps, "velocity limit", j.velocity_radps, "rad/s");
    }
    if (std::isfinite(j.effort_Nm)) {
      if (r.tau_min_Nm > -j.effort_Nm || r.tau_max_Nm < j.effort_Nm) {
        return fail("tau", r.tau_min_Nm, r.tau_max_Nm, "effort limit", j.effort_Nm, "N m");
      }
      const double reach = std::fmax(-r.tau_min_Nm, r.tau_max_Nm);
      if (reach > kMaxTorqueRangeOverEffort * j.effort_Nm) {
        std::snprintf(error->message.data(), error->message.size(),
                      "actuator %s: tau=%g:%g reaches %.1f x the robot model's effort limit %g N m (at most %g x: "
                      "zero torque would be sent %g N m off)",
                      j.name, r.tau_min_Nm, r.tau_max_Nm, reach / j.effort_Nm, j.effort_Nm, kMaxTorqueRangeOverEffort,
                      0.5 * (r.tau_max_Nm - r.tau_min_Nm) / 4095.0);
        return Status::kOutOfRange;
      }
    }
  }
  error->line = 0;
  return Status::kOk;
}

}  // namespace fw::app
