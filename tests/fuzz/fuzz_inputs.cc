// fuzz_inputs.cc: random and mutated inputs for the three file readers, built with
// AddressSanitizer and UndefinedBehaviorSanitizer (tests/fuzz/fuzz.mk: `make fuzz`, and a short
// run inside `make test`): fw-robot's configuration parser, the QPS reader and the tick-recording
// reader. A sanitizer report or crash aborts the process; on every input the documented outcome
// is checked (accepted inputs satisfy the parser's promises, refused ones carry a message).
//
//   fuzz_inputs [--target config|qps|tick|all] [--iterations N] [--seed S] [--root DIR]
// --root is the checkout (seed files: firmware/app/config/*.conf, tests/tools/qpsolve/hs/*.qps;
// tick files are written here). Prints per target "fuzz: TARGET inputs=N accepted=N refused=N
// violations=N" and exits 1 when an invariant failed, 2 for bad usage.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/wiring.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/tick_record.h"
#include "firmware/core/number_parse.h"
#include "tools/qpsolve/qps_reader.h"
#include "tools/qpsolve/qps_to_problem.h"

namespace {

// SplitMix64: deterministic for a seed.
struct Rng {
  std::uint64_t s;
  std::uint64_t Next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t Below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(Next() % n); }
};

struct Tally {
  const char* target;
  std::uint64_t inputs = 0, accepted = 0, refused = 0, violations = 0;
  void Violation(const std::string& what, const std::string& input) {
    if (violations++ < 5) {
      std::fprintf(stderr, "fuzz: %s: VIOLATION: %s (input of %zu bytes: %s)\n", target, what.c_str(), input.size(),
                   input.substr(0, 200).c_str());
    }
  }
};

// One random edit of s: bit flip, interesting byte, deletion, insertion (random bytes or a
// dictionary token), duplication of a chunk, truncation, token replacement.
void MutateOnce(std::string* s, Rng& rng, const std::vector<std::string>& dict) {
  static const char kInteresting[] = {'\0', '\n', ' ', '\t', '=', ':', '-', '+', '#', '0', '9', 'x', '.', 'e', '\x7f',
                                      '\x80', '\xff', '\r', '*', '@'};
  const std::size_t n = s->size();
  switch (rng.Below(8)) {
    case 0:
      if (n > 0) (*s)[rng.Below(n)] ^= static_cast<char>(1u << rng.Below(8));
      break;
    case 1:
      if (n > 0) (*s)[rng.Below(n)] = kInteresting[rng.Below(sizeof(kInteresting))];
      break;
    case 2:
      if (n > 0) s->erase(rng.Below(n), 1 + rng.Below(16));
      break;
    case 3: {
      std::string r;
      for (std::size_t k = 1 + rng.Below(8); k > 0; --k) r += static_cast<char>(rng.Next());
      s->insert(rng.Below(n + 1), r);
      break;
    }
    case 4:
      s->insert(rng.Below(n + 1), dict[rng.Below(dict.size())]);
      break;
    case 5:
      if (n > 0) {
        const std::size_t from = rng.Below(n);
        s->insert(rng.Below(n + 1), s->substr(from, 1 + rng.Below(64)));
      }
      break;
    case 6:
      if (n > 0) s->resize(rng.Below(n));
      break;
    default: {  // replace the token around a position (up to the next blank, '=' or ':')
      if (n == 0) break;
      std::size_t a = rng.Below(n), b = a;
      while (a > 0 && std::strchr(" \t\n=:", (*s)[a - 1]) == nullptr) --a;
      while (b < n && std::strchr(" \t\n=:", (*s)[b]) == nullptr) ++b;
      s->replace(a, b - a, dict[rng.Below(dict.size())]);
    }
  }
}

// A mutated seed (about 90 %), a token soup from the dictionary, or random bytes.
std::string Input(const std::vector<std::string>& seeds, const std::vector<std::string>& dict, Rng& rng,
                  std::size_t max_bytes) {
  std::string s;
  const std::size_t kind = rng.Below(20);
  if (kind == 0) {
    for (std::size_t k = rng.Below(512); k > 0; --k) s += static_cast<char>(rng.Next());
  } else if (kind == 1) {
    static const char* kSep[] = {" ", "\n", "=", ":", "\t", "  "};
    for (std::size_t k = rng.Below(200); k > 0; --k) s += dict[rng.Below(dict.size())] + kSep[rng.Below(6)];
  } else {
    s = seeds[rng.Below(seeds.size())];
    for (std::size_t k = 1 + rng.Below(6); k > 0; --k) MutateOnce(&s, rng, dict);
  }
  if (s.size() > max_bytes) s.resize(max_bytes);
  return s;
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool Terminated(const char* text, std::size_t cap) { return std::memchr(text, '\0', cap) != nullptr; }

// --- fw-robot's configuration: ParseRobotConfig (and LoadRobotConfigFile now and then). -------
// Accepted: the wiring validates, each actuator's qd and tau ranges contain 0 with finite
// spans, the silence bounds hold. Refused: a NUL-terminated message, a line within the text.
Tally FuzzConfig(const std::string& root, const std::string& scratch, std::uint64_t iterations, Rng& rng) {
  Tally t{"config"};
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(root + "/firmware/app/config")) seeds.push_back(ReadFile(e.path()));
  seeds.push_back(
      "bus a if=vcan0 fd=yes nominal_bps=1000000 data_bps=5000000\n"
      "actuator j1 bus=a id=1 q=-12.5:12.5 qd=-30:30 kp_max=500 kd_max=5 tau=-18:18 damping_kd=1\n"
      "imu pelvis bus=a id=0x010\nft lf bus=a id=0x020 foot=left\n");
  const std::vector<std::string> dict = {
      "loop", "rt", "reply_id", "bus", "actuator", "imu", "ft", "rate_hz=", "stale_cycles=", "reply_deadline_us=",
      "id=", "q=", "qd=", "tau=", "kp_max=", "kd_max=", "damping_kd=", "bus=", "if=", "fd=yes", "nominal_bps=",
      "data_bps=", "foot=left", "foot=right", "cpu=", "priority=", "lock_memory=", "prefault_stack_kib=", "--1", "+-1",
      "0x-1", "0x", "0x7ff", "1e308", "-1e308", "nan", "inf", "-0", "99999999999999999999", "1e-400", ":", "500:900",
      "-1e308:1e308", "-0.001:0.001", "1:-1", std::string(1, '\0'), "#", "\r\n", "255", "256", "0", "-1", "10000"};
  static fw::app::RobotConfig config;
  fw::app::ConfigError error;
  const std::string path = scratch + "/fuzz.conf";
  for (std::uint64_t i = 0; i < iterations; ++i) {
    const std::string text = Input(seeds, dict, rng, fw::app::kMaxConfigFileBytes + 16);
    ++t.inputs;
    fw::Status s;
    if (i % 64 == 0) {
      WriteFile(path, text);
      s = fw::app::LoadRobotConfigFile(path.c_str(), &config, &error);
    } else {
      s = fw::app::ParseRobotConfig(text, &config, &error);
    }
    if (!Terminated(error.message.data(), error.message.size())) t.Violation("message not terminated", text);
    if (s != fw::Status::kOk) {
      ++t.refused;
      if (error.message[0] == '\0') t.Violation("refused without a message", text);
      if (error.line < 0) t.Violation("negative line", text);
      continue;
    }
    ++t.accepted;
    if (fw::drivers::ValidateWiring(config.wiring()) != fw::Status::kOk) t.Violation("wiring invalid", text);
    for (std::size_t d = 0; d < config.num_devices; ++d) {
      const fw::drivers::DeviceWiring& w = config.devices[d];
      if (w.kind != fw::drivers::DeviceKind::kActuator) continue;
      const fw::drivers::MitRanges& r = w.ranges;
      if (!(r.tau_min_Nm < 0.0 && r.tau_max_Nm > 0.0 && r.qd_min_radps < 0.0 && r.qd_max_radps > 0.0)) {
        t.Violation("an accepted range without 0", text);
      }
      if (!std::isfinite(r.q_max_rad - r.q_min_rad) || !std::isfinite(r.tau_max_Nm - r.tau_min_Nm)) {
        t.Violation("an accepted range with a non-finite span", text);
      }
      if (!(config.damping_kd[d] > 0.0 && config.damping_kd[d] <= r.kd_max_Nms_per_rad)) t.Violation("damping_kd", text);
    }
    if (config.loop.stale_limit_cycles / config.loop.rate_hz > 0.05 + 1e-12) t.Violation("silence over 50 ms", text);
  }
  return t;
}

// --- The QPS reader: ParseQps, then ToProblem into a small instantiation. --------------------
// Accepted: as many c/lower/upper entries as columns, Q entries in the lower triangle of known
// columns, finite coefficients. Refused: a message naming the file.
Tally FuzzQps(const std::string& root, std::uint64_t iterations, Rng& rng) {
  Tally t{"qps"};
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(root + "/tests/tools/qpsolve/hs")) seeds.push_back(ReadFile(e.path()));
  const std::vector<std::string> dict = {
      "NAME", "ROWS", "COLUMNS", "RHS", "RANGES", "BOUNDS", "QUADOBJ", "QMATRIX", "OBJSENSE", "ENDATA", " N ", " E ",
      " L ", " G ", " UP ", " LO ", " FX ", " FR ", " MI ", " PL ", " BV ", " LI ", "'MARKER'", "OBJ", "C1", "C2", "X1",
      "X2", "X3", "RHS", "BND", "1e400", "1e-400", "nan", "-0", "1e308", "MAX", "MIN", "\n    ", "\n", "*", "-1e4"};
  static fw::qp::Problem<32, 32, 64> problem;
  for (std::uint64_t i = 0; i < iterations; ++i) {
    const std::string text = Input(seeds, dict, rng, 1 << 16);
    ++t.inputs;
    qps::Model m;
    std::string error, warnings;
    if (!qps::ParseQps(text, "fuzz.qps", &m, &error, &warnings)) {
      ++t.refused;
      if (error.rfind("fuzz.qps:", 0) != 0) t.Violation("message does not name the file: " + error, text);
      continue;
    }
    ++t.accepted;
    const std::size_t n = m.columns.size();
    if (m.c.size() != n || m.lower.size() != n || m.upper.size() != n) t.Violation("column arrays disagree", text);
    for (const qps::QEntry& e : m.q) {
      if (e.row < e.col || e.col < 0 || static_cast<std::size_t>(e.row) >= n || !std::isfinite(e.value)) {
        t.Violation("bad Q entry", text);
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(m.c[j]) || std::isnan(m.lower[j]) || std::isnan(m.upper[j])) t.Violation("bad column", text);
    }
    std::string why;
    if (!qps::ToProblem(m, &problem, &why) && why.empty()) t.Violation("ToProblem refused without a reason", text);
  }
  return t;
}

// --- Tick recordings: TickReader over a file of mutated bytes, with the checksums repaired for
// half of them (else nearly every mutation stops at the checksum and the field checks behind it
// go untested). Accepted records: joint counts within the header's, statuses that are statuses.
// Every failure carries a reason.
void PutU32(std::string* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
}
std::uint32_t GetU32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)])) << (8 * i);
  return v;
}
void RepairChecksums(std::string* b) {
  if (b->size() < fw::app::kTickHeaderBytes) return;
  PutU32(b, 20, 0);
  PutU32(b, 20, fw::app::TickCrc32(reinterpret_cast<const unsigned char*>(b->data()), fw::app::kTickHeaderBytes));
  fw::app::TickFileHeader h;
  h.contents = GetU32(*b, 12);
  h.num_joints = GetU32(*b, 16);
  if (h.num_joints > fw::hal::kMaxJoints || h.contents > 3) return;
  const std::size_t n = fw::app::TickRecordBytes(h);
  for (std::size_t at = fw::app::kTickHeaderBytes; at + n <= b->size(); at += n) {
    PutU32(b, at + n - 4, fw::app::TickCrc32(reinterpret_cast<const unsigned char*>(b->data() + at), n - 4));
  }
}

std::vector<std::string> TickSeeds(const std::string& scratch, Rng& rng) {
  std::vector<std::string> seeds;
  const std::uint32_t kinds[] = {fw::app::kTickHasSensors, fw::app::kTickHasCommands,
                                 fw::app::kTickHasSensors | fw::app::kTickHasCommands};
  auto rec = std::make_unique<fw::app::TickRecord>();
  for (std::uint32_t contents : kinds) {
    fw::app::TickFileHeader h;
    h.contents = contents;
    h.num_joints = 3;
    std::snprintf(h.controller.data(), h.controller.size(), "task=stand balance=on");
    const std::string path = scratch + "/seed.tick";
    fw::app::TickWriter w;
    if (w.Open(path.c_str(), h) != fw::Status::kOk) continue;
    for (int k = 0; k < 4; ++k) {
      rec->tick = static_cast<std::uint64_t>(k);
      rec->t_ns = 1000000 * k;
      rec->sensors.num_joints = 3;
      rec->commands.num_joints = 3;
      rec->sensors.joints[1].q_rad = static_cast<double>(rng.Next() % 1000) * 1e-3;
      rec->status = fw::Status::kStale;
      if (w.Write(*rec) != fw::Status::kOk) std::fprintf(stderr, "fuzz: cannot write the tick seed %s\n", path.c_str());
    }
    if (w.Close() != fw::Status::kOk) std::fprintf(stderr, "fuzz: cannot write the tick seed %s\n", path.c_str());
    seeds.push_back(ReadFile(path));
  }
  return seeds;
}

Tally FuzzTick(const std::string& scratch, std::uint64_t iterations, Rng& rng) {
  Tally t{"tick"};
  const std::vector<std::string> seeds = TickSeeds(scratch, rng);
  const std::vector<std::string> dict = {std::string(4, '\0'), std::string(4, '\xff'), std::string("\x03\0\0\0", 4),
                                         std::string("\x29\0\0\0", 4), std::string("\xc8\0\0\0", 4), "FWTICK",
                                         std::string(8, '\x7f'), std::string(1, '\x02')};
  const std::string path = scratch + "/fuzz.tick";
  auto rec = std::make_unique<fw::app::TickRecord>();
  for (std::uint64_t i = 0; i < iterations; ++i) {
    std::string bytes = Input(seeds, dict, rng, 1 << 16);
    if (rng.Below(2) == 0) RepairChecksums(&bytes);
    WriteFile(path, bytes);
    ++t.inputs;
    fw::app::TickReader r;
    const fw::Status open = r.Open(path.c_str());
    if (open != fw::Status::kOk) {
      ++t.refused;
      if (r.error()[0] == '\0') t.Violation("Open refused without a reason", bytes);
      continue;
    }
    fw::Status s = fw::Status::kOk;
    for (int k = 0; k < 1000 && s == fw::Status::kOk; ++k) {
      s = r.Next(rec.get());
      if (s != fw::Status::kOk) break;
      if (((r.header().contents & fw::app::kTickHasSensors) != 0 && rec->sensors.num_joints > r.header().num_joints) ||
          rec->commands.num_joints > r.header().num_joints) {
        t.Violation("a record with more joints than the header", bytes);
      }
      if (std::strcmp(fw::StatusName(rec->status), "unknown_status") == 0) t.Violation("not a status", bytes);
    }
    if (s == fw::Status::kNotFound) {
      ++t.accepted;
    } else {
      ++t.refused;
      if (r.error()[0] == '\0') t.Violation("Next refused without a reason", bytes);
    }
  }
  return t;
}

int Usage(const char* why) {
  std::fprintf(stderr, "fuzz_inputs: %s\nusage: fuzz_inputs [--target config|qps|tick|all] [--iterations N] "
               "[--seed S] [--root DIR]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string target = "all", root = ".";
  std::int64_t iterations = 1000, seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return Usage("every option takes a value");
    const std::string v = argv[++i];
    if (k == "--target" && (v == "config" || v == "qps" || v == "tick" || v == "all")) {
      target = v;
    } else if (k == "--iterations") {
      if (fw::ParseInteger(v, 1, 1000000000, false, &iterations) != fw::Status::kOk) return Usage("bad --iterations");
    } else if (k == "--seed") {
      if (fw::ParseInteger(v, 0, INT64_MAX, false, &seed) != fw::Status::kOk) return Usage("bad --seed");
    } else if (k == "--root") {
      root = v;
    } else {
      return Usage(("unknown or bad option " + k).c_str());
    }
  }
  const std::string scratch = std::filesystem::temp_directory_path().string() + "/fuzz_inputs." + std::to_string(::getpid());
  std::filesystem::create_directories(scratch);
  std::vector<Tally> tallies;
  const auto n = static_cast<std::uint64_t>(iterations);
  Rng rng{static_cast<std::uint64_t>(seed)};
  if (target == "all" || target == "config") tallies.push_back(FuzzConfig(root, scratch, n, rng));
  if (target == "all" || target == "qps") tallies.push_back(FuzzQps(root, n, rng));
  if (target == "all" || target == "tick") tallies.push_back(FuzzTick(scratch, n, rng));
  std::filesystem::remove_all(scratch);
  int passed = 0, failed = 0;
  for (const Tally& t : tallies) {
    std::printf("fuzz: %s inputs=%llu accepted=%llu refused=%llu violations=%llu\n", t.target,
                static_cast<unsigned long long>(t.inputs), static_cast<unsigned long long>(t.accepted),
                static_cast<unsigned long long>(t.refused), static_cast<unsigned long long>(t.violations));
    (t.violations == 0 ? passed : failed) += 1;
  }
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
