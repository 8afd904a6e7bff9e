// sensor_receivers.h: decodes the streamed IMU and foot F/T frames of the wiring and tracks
// their freshness per bus cycle.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/foot_ft_codec.h"
#include "drivers/frame_sink.h"
#include "drivers/imu_codec.h"
#include "drivers/wiring.h"
#include "hal/sensor_frame.h"

namespace fw::drivers {

struct SensorCounters {
  std::uint64_t frames = 0;         // sensor frames accepted
  std::uint64_t parse_errors = 0;   // wrong length or bad quaternion
  std::uint64_t invalid = 0;        // frames with the status valid bit clear (data not used)
  std::uint64_t duplicates = 0;     // same sequence number as the previous frame
};

// One IMU (the first kImu device of the wiring) and up to one F/T sensor per foot. A sensor is
// fresh in a cycle when a valid frame with a new sequence number arrived since the last
// EndCycle(); otherwise it is stale and keeps its last values.
class SensorReceivers final : public FrameSink {
 public:
  // kOk; kInvalidInput for an invalid wiring. Sensors missing from the wiring stay invalid.
  Status Init(const Wiring& wiring);
  bool Consume(hal::BusId bus, const hal::CanFrame& frame) override;
  // Closes the cycle: updates every sensor's freshness.
  void EndCycle();
  // Writes out->imu and out->foot_wrench.
  void Fill(hal::SensorFrame* out) const;

  bool has_imu() const { return imu_.present; }
  bool has_foot(std::size_t foot) const { return feet_[foot].present; }
  const SensorCounters& counters() const { return counters_; }

 private:
  struct Slot {
    bool present = false;
    hal::BusId bus = 0;
    std::uint16_t can_id = 0;
    bool got = false;        // a new frame in this cycle
    bool seen_any = false;   // a sequence number is known
    std::uint8_t last_sequence = 0;
    hal::Freshness freshness;
  };
  // True when the frame's sequence is new for this slot (updates it).
  bool Accept(Slot& slot, std::uint8_t sequence);
  static void Close(Slot& slot);

  Slot imu_;
  std::array<Slot, hal::kNumFeet> feet_{};
  hal::ImuMeasurement imu_data_;
  std::array<hal::WrenchMeasurement, hal::kNumFeet> foot_data_{};
  SensorCounters counters_;
};

}  // namespace fw::drivers
