// replay_loop.cc: the replay of a tick recording through the controller.
#include "firmware/app/replay_loop.h"

#include <cstring>

namespace fw::app {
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

void Digest(Status st, const hal::CommandFrame& c, std::uint64_t* h) {
  Fnv d;
  d.h = *h;
  d.Bytes(&st, sizeof(st));
  d.Bytes(&c.motors_enabled, sizeof(bool));
  d.Bytes(&c.num_joints, sizeof(c.num_joints));
  for (std::size_t i = 0; i < c.num_joints && i < c.joints.size(); ++i) {
    const hal::JointCommand& j = c.joints[i];
    d.Double(j.q_rad);
    d.Double(j.qd_radps);
    d.Double(j.kp_Nm_per_rad);
    d.Double(j.kd_Nms_per_rad);
    d.Double(j.tau_ff_Nm);
  }
  *h = d.h;
}

}  // namespace

const char* ReplayFailureName(ReplayFailure failure) {
  switch (failure) {
    case ReplayFailure::kNone: return "none";
    case ReplayFailure::kOpenInput: return "cannot read the recording";
    case ReplayFailure::kNoSensors: return "the recording holds no sensor frames";
    case ReplayFailure::kOpenOutput: return "cannot write the output";
    case ReplayFailure::kBadRecord: return "bad record";
    case ReplayFailure::kWriteOutput: return "writing the output failed";
  }
  return "unknown";
}

Status ReadRecordingVariant(const char* recording_path, controller::ControllerVariant* variant) {
  TickReader reader;
  const Status r = reader.Open(recording_path);
  if (r != Status::kOk) return r;
  return controller::ParseControllerVariant(reader.header().controller.data(), variant);
}

Status ConfigureFromRecording(const char* recording_path, controller::Controller* controller) {
  controller::ControllerVariant v;
  Status s = ReadRecordingVariant(recording_path, &v);
  controller::ControllerConfig config;
  if (Ok(s)) s = controller::MakeControllerConfig(v, &config);
  if (Ok(s)) s = controller->Configure(config);
  return s;
}

bool SameCommands(Status sa, const hal::CommandFrame& a, Status sb, const hal::CommandFrame& b) {
  if (sa != sb || a.motors_enabled != b.motors_enabled || a.num_joints != b.num_joints) return false;
  for (std::size_t i = 0; i < a.num_joints && i < a.joints.size(); ++i) {
    const hal::JointCommand& x = a.joints[i];
    const hal::JointCommand& y = b.joints[i];
    if (!SameBits(x.q_rad, y.q_rad) || !SameBits(x.qd_radps, y.qd_radps) || !SameBits(x.kp_Nm_per_rad, y.kp_Nm_per_rad) ||
        !SameBits(x.kd_Nms_per_rad, y.kd_Nms_per_rad) || !SameBits(x.tau_ff_Nm, y.tau_ff_Nm)) {
      return false;
    }
  }
  return true;
}

Status ReplayLoop::Fail(ReplayFailure failure, Status status) {
  failure_ = failure;
  reader_.Close();
  IgnoreStatus(writer_.Close(), "the replay already failed; that failure is reported");
  return status;
}

Status ReplayLoop::Run(const char* recording_path, const char* output_path, controller::Controller* controller,
                       const ReplayOptions& options, ReplayHooks* hooks) {
  stats_ = ReplayStats{};
  failure_ = ReplayFailure::kNone;
  if (controller == nullptr || recording_path == nullptr) return Fail(ReplayFailure::kOpenInput, Status::kInvalidInput);
  const Status open = reader_.Open(recording_path);
  if (open != Status::kOk) return Fail(ReplayFailure::kOpenInput, open);
  if ((reader_.header().contents & kTickHasSensors) == 0) return Fail(ReplayFailure::kNoSensors, Status::kInvalidInput);
  const bool have_recorded = (reader_.header().contents & kTickHasCommands) != 0;
  if (output_path != nullptr) {
    TickFileHeader h;
    h.contents = kTickHasCommands;
    h.num_joints = reader_.header().num_joints;
    h.period_ns = reader_.header().period_ns;
    std::memcpy(h.source.data(), "fw-replay", sizeof("fw-replay"));
    h.controller = reader_.header().controller;
    const Status w = writer_.Open(output_path, h);
    if (w != Status::kOk) return Fail(ReplayFailure::kOpenOutput, w);
  }
  std::uint64_t digest = Fnv{}.h;
  controller->Reset();
  for (;;) {
    if (options.max_ticks > 0 && stats_.ticks >= options.max_ticks) break;
    const Status rs = reader_.Next(&in_);
    if (rs == Status::kNotFound) break;
    if (rs != Status::kOk) return Fail(ReplayFailure::kBadRecord, rs);
    out_.tick = in_.tick;
    out_.t_ns = in_.t_ns;
    out_.commands = hal::CommandFrame{};
    if (hooks != nullptr) hooks->BeforeTick(in_);
    const Status st = controller->Step(in_.sensors, in_.t_ns, &out_.commands);
    if (hooks != nullptr) hooks->AfterTick(in_, st, out_.commands);
    // The controller's slower task after the tick, as the robot runtime runs it after its send.
    static_cast<void>(controller->RunPlannerWork());
    out_.status = st;
    ++stats_.ticks;
    if (st != Status::kOk) ++stats_.non_ok_steps;
    Digest(st, out_.commands, &digest);
    if (options.check_recorded && have_recorded) {
      ++stats_.recorded_compared;
      if (!SameCommands(st, out_.commands, in_.status, in_.commands)) {
        if (stats_.recorded_mismatches == 0) stats_.first_mismatch_tick = in_.tick;
        ++stats_.recorded_mismatches;
      }
    }
    if (writer_.is_open() && writer_.Write(out_) != Status::kOk) return Fail(ReplayFailure::kWriteOutput, Status::kUnavailable);
  }
  stats_.digest = digest;
  reader_.Close();
  if (writer_.Close() != Status::kOk) return Fail(ReplayFailure::kWriteOutput, Status::kUnavailable);
  return Status::kOk;
}

}  // namespace fw::app
