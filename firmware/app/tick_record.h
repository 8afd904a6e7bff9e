// tick_record.h: the binary file of per-tick controller inputs and outputs (sensor recordings
// from the simulation or the robot, command streams from the replay runner).
//
// Layout (all integers and IEEE-754 doubles little-endian, no padding, fixed record size):
//   header, 128 bytes: magic "FWTICK\0\1" | u32 version (1) | u32 contents (bit 0 sensors,
//     bit 1 commands) | u32 num_joints | u32 reserved (0) | i64 period_ns | char source[32]
//     (NUL-padded free text: who wrote it) | char controller[64] (NUL-padded: the controller
//     variant the commands came from, firmware/controller/controller_variant.h)
//   record per tick: u64 tick | i64 t_ns (controller time) | sensors? | commands?
//     sensors: i64 t_ns | u16 num_joints | num_joints x (q, qd, tau doubles, freshness) |
//              imu (quat_wxyz[4], gyro[3], accel[3] doubles, freshness) |
//              2 feet x (force[3], torque[3] doubles, freshness)
//     freshness: u8 valid | u8 stale | u16 missed_cycles
//     commands: i32 status (fw::Status of the step) | u8 motors_enabled | u16 num_joints |
//              num_joints x (q, qd, kp, kd, tau_ff doubles)
// Joints beyond the header's num_joints are not stored (a frame carrying more is refused);
// frames read back have them zero. Doubles keep their exact bits, so a file compares equal
// byte for byte exactly when every value is bit-identical.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "hal/status.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"
#include "hal/time.h"

namespace fw::app {

// 2: 128-byte header with the controller variant text (version 1 had a 64-byte header).
inline constexpr std::uint32_t kTickRecordVersion = 2;
inline constexpr std::uint32_t kTickHasSensors = 1u << 0;
inline constexpr std::uint32_t kTickHasCommands = 1u << 1;
inline constexpr std::size_t kTickHeaderBytes = 128;

struct TickFileHeader {
  std::uint32_t contents = kTickHasSensors;
  std::uint32_t num_joints = 0;  // <= hal::kMaxJoints
  hal::TimeNs period_ns = 0;     // nominal tick period
  std::array<char, 32> source{};
  std::array<char, 64> controller{};  // e.g. "task=stand balance=on fcomp=on gravity=9.81"
};

// One tick: what the controller read, at which controller time, and what it answered.
struct TickRecord {
  std::uint64_t tick = 0;
  hal::TimeNs t_ns = 0;       // the controller's time argument (t_s = t_ns * 1e-9)
  hal::SensorFrame sensors;
  Status status = Status::kOk;
  hal::CommandFrame commands;
};

// Bytes of one record for a header (fixed for the whole file).
std::size_t TickRecordBytes(const TickFileHeader& header);

// Writes a tick file. Fixed buffers, no heap (the FILE's own buffer aside).
class TickWriter {
 public:
  // kOk; kInvalidInput (no contents, num_joints > kMaxJoints); kUnavailable (cannot create).
  Status Open(const char* path, const TickFileHeader& header);
  // kOk; kNotReady (not open); kInvalidInput (a frame with more joints than the header);
  // kUnavailable (write failed).
  Status Write(const TickRecord& record);
  // Flushes and closes; kUnavailable when a write failed at any point. Nothing when not open.
  Status Close();
  bool is_open() const { return file_ != nullptr; }
  std::uint64_t records() const { return records_; }

  TickWriter() = default;
  TickWriter(const TickWriter&) = delete;
  TickWriter& operator=(const TickWriter&) = delete;
  ~TickWriter() { IgnoreStatus(Close(), "a destructor cannot report: callers Close() to see write errors"); }

 private:
  std::FILE* file_ = nullptr;
  TickFileHeader header_;
  bool failed_ = false;
  std::uint64_t records_ = 0;
  std::array<unsigned char, 4096> buffer_{};
};

// Reads a tick file record by record.
class TickReader {
 public:
  // kOk; kUnavailable (cannot open); kParseError (not a tick file, wrong version, bad header).
  Status Open(const char* path);
  // kOk with *record filled (joints beyond num_joints zeroed; a part the file lacks: no joints,
  // status kOk, motors disabled); kNotFound at the clean end of the file;
  // kParseError for a truncated record or an out-of-range field; kNotReady when not open.
  Status Next(TickRecord* record);
  void Close();
  const TickFileHeader& header() const { return header_; }

  TickReader() = default;
  TickReader(const TickReader&) = delete;
  TickReader& operator=(const TickReader&) = delete;
  ~TickReader() { Close(); }

 private:
  std::FILE* file_ = nullptr;
  TickFileHeader header_;
  std::array<unsigned char, 4096> buffer_{};
};

}  // namespace fw::app
