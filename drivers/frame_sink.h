// frame_sink.h: a receiver of frames that a bus owner hands on (sensors sharing actuator buses).
#pragma once

#include "hal/can_frame.h"

namespace fw::drivers {

class FrameSink {
 public:
  // Offers one received frame from `bus`; returns true when it was this sink's frame.
  virtual bool Consume(hal::BusId bus, const hal::CanFrame& frame) = 0;

 protected:
  FrameSink() = default;
  FrameSink(const FrameSink&) = default;
  FrameSink& operator=(const FrameSink&) = default;
  ~FrameSink() = default;
};

}  // namespace fw::drivers
