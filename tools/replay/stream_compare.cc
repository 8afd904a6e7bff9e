// stream_compare.cc: value-by-value comparison of two command streams.
#include "tools/replay/stream_compare.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "firmware/app/tick_record.h"

namespace fw::replay {
namespace {

// Maps a double's bits onto a monotonic unsigned line (negative numbers below positive ones).
std::uint64_t Ordered(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(b));
  return (b & 0x8000000000000000ull) != 0 ? ~b : (b | 0x8000000000000000ull);
}

}  // namespace

std::uint64_t UlpDistance(double a, double b) {
  const std::uint64_t x = Ordered(a), y = Ordered(b);
  return x > y ? x - y : y - x;
}

bool CompareStreams(const std::string& a_path, const std::string& b_path, StreamDiff* d, std::string* error) {
  *d = StreamDiff{};
  app::TickReader a, b;
  for (auto [r, path] : {std::pair<app::TickReader*, const std::string*>{&a, &a_path}, {&b, &b_path}}) {
    if (r->Open(path->c_str()) != Status::kOk) {
      *error = *path + ": not a command stream: " + r->error();
      return false;
    }
    if ((r->header().contents & app::kTickHasCommands) == 0) {
      *error = *path + ": not a command stream (it holds no commands)";
      return false;
    }
  }
  if (a.header().num_joints != b.header().num_joints) {
    *error = "the streams have different joint counts";
    return false;
  }
  auto ra = std::make_unique<app::TickRecord>();
  auto rb = std::make_unique<app::TickRecord>();
  static const char* const kField[5] = {"q", "qd", "kp", "kd", "tau_ff"};
  for (;;) {
    const Status sa = a.Next(ra.get());
    const Status sb = b.Next(rb.get());
    if (sa == Status::kNotFound || sb == Status::kNotFound) {
      d->same_length = sa == sb;
      break;
    }
    if (sa != Status::kOk || sb != Status::kOk) {
      *error = sa != Status::kOk ? a_path + ": " + a.error() : b_path + ": " + b.error();
      return false;
    }
    ++d->ticks;
    bool differs = ra->tick != rb->tick || ra->t_ns != rb->t_ns || ra->commands.motors_enabled != rb->commands.motors_enabled ||
                   ra->commands.num_joints != rb->commands.num_joints;
    if (ra->status != rb->status) {
      ++d->status_mismatches;
      differs = true;
    }
    const std::size_t n = std::min(ra->commands.num_joints, rb->commands.num_joints);
    for (std::size_t i = 0; i < n; ++i) {
      const hal::JointCommand& x = ra->commands.joints[i];
      const hal::JointCommand& y = rb->commands.joints[i];
      const double xs[5] = {x.q_rad, x.qd_radps, x.kp_Nm_per_rad, x.kd_Nms_per_rad, x.tau_ff_Nm};
      const double ys[5] = {y.q_rad, y.qd_radps, y.kp_Nm_per_rad, y.kd_Nms_per_rad, y.tau_ff_Nm};
      for (int f = 0; f < 5; ++f) {
        if (std::memcmp(&xs[f], &ys[f], sizeof(double)) == 0) continue;
        differs = true;
        ++d->differing_values;
        const double abs_diff = std::fabs(xs[f] - ys[f]);
        if (!(abs_diff <= d->max_abs_diff)) d->max_abs_diff = abs_diff;  // NaN propagates
        const std::uint64_t ulp = UlpDistance(xs[f], ys[f]);
        if (ulp > d->max_ulp_diff) {
          d->max_ulp_diff = ulp;
          d->max_field = "j" + std::to_string(i) + "." + kField[f];
        }
      }
    }
    if (differs) {
      if (d->differing_ticks == 0) d->first_differing_tick = ra->tick;
      ++d->differing_ticks;
    }
  }
  return true;
}

}  // namespace fw::replay
