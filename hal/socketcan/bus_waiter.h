// bus_waiter.h: waits until any of several SocketCAN buses has a frame pending, or a deadline.
#pragma once

#include <cstdint>
#include <span>

#include "hal/status.h"
#include "hal/socketcan/socketcan_bus.h"
#include "hal/time.h"

namespace fw::hal::socketcan {

// Blocks (ppoll) until one of `buses` is readable (a data or error frame, or a socket error,
// is pending) or CLOCK_MONOTONIC reaches deadline_ns. *ready_mask gets bit i set for each
// readable buses[i] (0 on timeout); closed buses are skipped. This is the only blocking call of
// the back end; the free-running loop uses it to wait for replies with a deadline. Note that
// the timeout is rounded up to the kernel tick (10 ms in the user-mode Linux bench kernel).
// Returns kOk (ready or timed out), kInvalidInput for more than 32 buses or a null pointer,
// kUnavailable when ppoll fails for another reason than EINTR (EINTR restarts it, at most 8
// times).
Status WaitReadable(std::span<const SocketCanBus* const> buses, TimeNs deadline_ns,
                       std::uint32_t* ready_mask, const SocketApi& api = SystemSocketApi());

// CLOCK_MONOTONIC now, ns, through `api` (the clock the deadlines above use).
TimeNs MonotonicNowNs(const SocketApi& api = SystemSocketApi());

}  // namespace fw::hal::socketcan
