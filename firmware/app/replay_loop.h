// replay_loop.h: the one loop that feeds a tick recording to the controller alone (no plant, no
// buses): used by fw-robot --bench, fw-replay and fw-timing. Heap-free: the reader, the writer
// and the two records are members of the (statically allocated) loop object.
//
//   static ReplayLoop loop;                      // about 14 KB
//   ConfigureFromRecording(path, &controller);   // as the recording run was configured
//   loop.Run(path, out_path_or_null, &controller, options, &hooks);
//   loop.stats()  // ticks, mismatches against the recorded commands, digest of the outputs
#pragma once

#include <cstdint>

#include "firmware/app/tick_record.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "hal/status.h"

namespace fw::app {

// Reads the controller variant a recording's header stores. kOk; the reader's status for an
// unreadable file (kUnavailable, kParseError); kParseError for a variant that does not parse.
Status ReadRecordingVariant(const char* recording_path, controller::ControllerVariant* variant);
// ReadRecordingVariant, MakeControllerConfig and Configure; the first non-ok status.
Status ConfigureFromRecording(const char* recording_path, controller::Controller* controller);

struct ReplayOptions {
  std::uint64_t max_ticks = 0;  // 0: the whole recording
  // Compare each output with the commands stored in the recording (when it has them).
  bool check_recorded = true;
};

struct ReplayStats {
  std::uint64_t ticks = 0;
  std::uint64_t non_ok_steps = 0;
  std::uint64_t recorded_compared = 0;    // ticks compared with the recording's commands
  std::uint64_t recorded_mismatches = 0;  // ... that differ in any bit (status included)
  std::uint64_t first_mismatch_tick = 0;
  std::uint64_t digest = 0;               // FNV-1a 64 over every output (status, frame bits)
};

// What failed when Run does not return kOk.
enum class ReplayFailure : std::uint8_t {
  kNone = 0,
  kOpenInput,      // the recording cannot be opened or its header is bad (status: the reader's)
  kNoSensors,      // the recording holds no sensor frames (kInvalidInput)
  kOpenOutput,     // the output cannot be created (the writer's status)
  kBadRecord,      // a record after stats().ticks ticks is truncated or out of range
  kWriteOutput,    // writing the output failed
};
const char* ReplayFailureName(ReplayFailure failure);

// Called around every Step; may be null. Hooks must not touch the controller's state (a probe
// sink on it is fine): the replay must give the same outputs with and without them.
class ReplayHooks {
 public:
  virtual void BeforeTick(const TickRecord& input) = 0;
  virtual void AfterTick(const TickRecord& input, Status status, const hal::CommandFrame& output) = 0;

 protected:
  ReplayHooks() = default;
  ReplayHooks(const ReplayHooks&) = default;
  ReplayHooks& operator=(const ReplayHooks&) = default;
  ~ReplayHooks() = default;
};

class ReplayLoop {
 public:
  // Replays `recording_path` through `controller` (configured by the caller; Reset first), one
  // Step per record at the record's t_ns, then (after the AfterTick hook) the controller's
  // RunPlannerWork, as the robot runtime runs it after its send; writes the outputs to
  // `output_path` (a tick file with commands only, the recording's variant in its header;
  // nullptr: none). kOk, or the status of what failed (failure() says what).
  Status Run(const char* recording_path, const char* output_path, controller::Controller* controller,
             const ReplayOptions& options, ReplayHooks* hooks);

  const ReplayStats& stats() const { return stats_; }
  ReplayFailure failure() const { return failure_; }
  const TickFileHeader& header() const { return reader_.header(); }
  // The recording reader's reason for a kOpenInput / kBadRecord failure ("" otherwise).
  const char* reader_error() const { return reader_.error(); }

 private:
  Status Fail(ReplayFailure failure, Status status);

  TickReader reader_;
  TickWriter writer_;
  TickRecord in_;
  TickRecord out_;
  ReplayStats stats_;
  ReplayFailure failure_ = ReplayFailure::kNone;
};

// Bitwise equality of two command frames over the joints in use, and of the statuses.
bool SameCommands(Status a_status, const hal::CommandFrame& a, Status b_status, const hal::CommandFrame& b);

}  // namespace fw::app
