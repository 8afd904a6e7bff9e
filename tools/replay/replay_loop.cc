// replay_loop.cc: the replay of a tick recording through the controller.
#include "tools/replay/replay_loop.h"

#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

namespace fw::replay {
namespace {

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void Bytes(const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 0x100000001b3ull;
    }
  }
  void Double(double v) { Bytes(&v, sizeof(v)); }
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

std::uint64_t SplitMix(std::uint64_t* s) {
  std::uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

bool SameCommands(Status sa, const hal::CommandFrame& a, Status sb, const hal::CommandFrame& b) {
  if (sa != sb || a.motors_enabled != b.motors_enabled || a.num_joints != b.num_joints) return false;
  for (std::size_t i = 0; i < a.num_joints; ++i) {
    const hal::JointCommand& x = a.joints[i];
    const hal::JointCommand& y = b.joints[i];
    if (!SameBits(x.q_rad, y.q_rad) || !SameBits(x.qd_radps, y.qd_radps) || !SameBits(x.kp_Nm_per_rad, y.kp_Nm_per_rad) ||
        !SameBits(x.kd_Nms_per_rad, y.kd_Nms_per_rad) || !SameBits(x.tau_ff_Nm, y.tau_ff_Nm)) {
      return false;
    }
  }
  return true;
}

bool Replay(app::Controller* controller, const std::string& recording_path, const std::string& output_path,
            const ReplayOptions& options, TickHooks* hooks, ReplayStats* stats, std::string* error) {
  *stats = ReplayStats{};
  app::TickReader reader;
  if (reader.Open(recording_path.c_str()) != Status::kOk) {
    *error = recording_path + ": not a readable tick recording: " + reader.error();
    return false;
  }
  if ((reader.header().contents & app::kTickHasSensors) == 0) {
    *error = recording_path + ": the file holds no sensor frames";
    return false;
  }
  const bool have_recorded = (reader.header().contents & app::kTickHasCommands) != 0;
  app::TickWriter writer;
  if (!output_path.empty()) {
    app::TickFileHeader h;
    h.contents = app::kTickHasCommands;
    h.num_joints = reader.header().num_joints;
    h.period_ns = reader.header().period_ns;
    std::snprintf(h.source.data(), h.source.size(), "fw-replay");
    h.controller = reader.header().controller;
    if (writer.Open(output_path.c_str(), h) != Status::kOk) {
      *error = output_path + ": cannot write";
      return false;
    }
  }
  auto in = std::make_unique<app::TickRecord>();
  auto out = std::make_unique<app::TickRecord>();
  std::uint64_t rng = options.jitter_seed;
  Fnv digest;
  controller->Reset();
  for (;;) {
    if (options.max_ticks > 0 && stats->ticks >= options.max_ticks) break;
    const Status rs = reader.Next(in.get());
    if (rs == Status::kNotFound) break;
    if (rs != Status::kOk) {
      *error = recording_path + ": bad record after tick " + std::to_string(stats->ticks) + ": " + reader.error();
      return false;
    }
    out->tick = in->tick;
    out->t_ns = in->t_ns;
    out->commands = hal::CommandFrame{};
    if (hooks != nullptr) hooks->BeforeTick(in->tick);
    Status st;
    {
      const probe::Scope mark(probe::Component::kTick);
      st = controller->Step(in->sensors, static_cast<double>(in->t_ns) * 1e-9, &out->commands);
    }
    if (hooks != nullptr) hooks->AfterTick(in->tick, st);
    out->status = st;
    ++stats->ticks;
    if (st != Status::kOk) ++stats->non_ok_steps;
    digest.Bytes(&st, sizeof(st));
    digest.Bytes(&out->commands.motors_enabled, sizeof(bool));
    digest.Bytes(&out->commands.num_joints, sizeof(out->commands.num_joints));
    for (std::size_t i = 0; i < out->commands.num_joints; ++i) {
      const hal::JointCommand& j = out->commands.joints[i];
      digest.Double(j.q_rad);
      digest.Double(j.qd_radps);
      digest.Double(j.kp_Nm_per_rad);
      digest.Double(j.kd_Nms_per_rad);
      digest.Double(j.tau_ff_Nm);
    }
    if (options.check_recorded && have_recorded) {
      ++stats->recorded_compared;
      if (!SameCommands(st, out->commands, in->status, in->commands)) {
        if (stats->recorded_mismatches == 0) stats->first_mismatch_tick = in->tick;
        ++stats->recorded_mismatches;
      }
    }
    if (writer.is_open() && writer.Write(*out) != Status::kOk) {
      *error = output_path + ": write failed";
      return false;
    }
    if (options.pace_us > 0 || options.jitter_us > 0) {
      std::uint64_t us = options.pace_us;
      if (options.jitter_us > 0) us += SplitMix(&rng) % (static_cast<std::uint64_t>(options.jitter_us) + 1);
      std::this_thread::sleep_for(std::chrono::microseconds(us));
    }
  }
  stats->digest = digest.h;
  if (writer.Close() != Status::kOk) {
    *error = output_path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace fw::replay
