// socketcan_bus.h: one CAN bus over a Linux raw AF_CAN socket (classic and FD frames, batch
// non-blocking I/O, id filters, error frames, overflow counting, reopen after a vanished link).
#pragma once

#include <linux/can.h>
#include <sys/socket.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_bus.h"
#include "hal/socketcan/error_frame.h"
#include "hal/socketcan/socket_api.h"

namespace fw::hal::socketcan {

// Interface names hold at most 15 characters (IFNAMSIZ = 16 with the terminator).
inline constexpr std::size_t kIfNameCapacity = 16;
// Receive filters a bus keeps (the kernel takes any number; the default wiring needs <= 4 per
// bus: the reply id and the sensors on that bus).
inline constexpr std::size_t kMaxFilters = 32;
// Frames moved per sendmmsg/recvmmsg call; a Send/Receive of more uses several calls.
inline constexpr std::size_t kSocketBatch = 32;
// Bound on the recvmmsg calls one Receive makes (error-frame floods cannot keep it busy):
// at most kMaxReceiveRounds * kSocketBatch frames are read per call.
inline constexpr std::size_t kMaxReceiveRounds = 16;
inline constexpr std::uint32_t kOffsetRefreshReceives = 64;
// Tries per offset read; the one with the shortest monotonic bracket is kept.
inline constexpr int kOffsetReadAttempts = 3;

// Receive filter: a frame passes when (frame id & mask) == (id & mask) and its format
// (11/29-bit) matches `extended`. Remote requests do not pass.
struct IdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = kCanStdIdMask;
  bool extended = false;
};

struct SocketCanOptions {
  const char* ifname = "";                 // e.g. "can0", "vcan3"
  bool fd = false;                         // require CAN FD (interface MTU 72); else classic only
  std::span<const IdFilter> filters = {};  // empty: every data frame
  std::uint32_t error_mask = kAllErrorClasses;  // CAN_ERR_* classes to subscribe to; 0: none
  int rcvbuf_bytes = 0;                    // SO_RCVBUF (0 keeps the system default)
  // While the interface is missing, one reopen attempt every this many Send/Receive calls
  // (at 1 kHz with one call per direction: 100 -> 20 attempts per second).
  std::uint32_t reopen_interval_calls = 100;
};

// Counts beyond hal::BusCounters, for reports and tests.
struct SocketCanStats {
  ErrorCounts errors;
  std::uint64_t malformed_frames = 0;     // received frames of a size or length the HAL rejects
  std::uint64_t would_block_calls = 0;    // Send calls cut short by EAGAIN/ENOBUFS
  std::uint64_t link_down_events = 0;     // ENETDOWN (interface down, socket kept)
  std::uint64_t vanished_events = 0;      // ENODEV/ENXIO (interface gone, socket closed)
  std::uint64_t reopen_attempts = 0;
  std::uint64_t reopens = 0;              // successful reopens after a vanish
  std::uint64_t other_errors = 0;         // any other errno from the socket
  int last_errno = 0;
  int rcvbuf_bytes = 0;                   // SO_RCVBUF as the kernel reports it after open
  std::uint8_t last_tx_error_count = 0;   // from the last error frame carrying counters
  std::uint8_t last_rx_error_count = 0;
};

// One bus. Not thread-safe (one owner, as every CanBus). Open() is a start-up call; Send and
// Receive never block and never allocate. Statuses (on top of the CanBus contract):
//   Send: {kWouldBlock, k} when the socket's transmit queue is full (EAGAIN/ENOBUFS): frames
//     from k on are dropped, counted in tx_refused; the caller sends fresh data next tick.
//     {kBusOff, 0} while the controller is bus-off (from error frames, until a restart/active
//     report). {kInvalidInput, k} for an invalid frame, or an FD frame on a classic socket.
//   Receive: error frames are consumed here (counted, state updated), never returned.
//     {kOverflow, n} when the kernel dropped frames for this socket since the last call
//     (SO_RXQ_OVFL; the number lost is added to rx_overflow). {kBusOff, n} while bus-off.
//   Both: {kUnavailable, 0} when the interface is down (ENETDOWN) or gone (ENODEV/ENXIO, the
//     socket is then closed and reopened by a later call once the interface exists again).
// Receive timestamps are the kernel's software receive time (SO_TIMESTAMPNS, CLOCK_REALTIME),
// converted to CLOCK_MONOTONIC ns with an offset read every kOffsetRefreshReceives receives that
// got frames (two clock reads; NTP slewing, at most 500 ppm, moves the offset by <= 32 us
// between refreshes at 1 kHz).
class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(const SocketApi& api = SystemSocketApi()) : api_(&api) {}
  ~SocketCanBus() { Close(); }
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Opens and binds the socket. kInvalidInput: empty or too long name, too many filters, an
  // invalid filter; kUnavailable: no CAN support, no such interface (the options are kept, so
  // later calls retry), or FD required on a classic interface (options not kept). On kOk, or
  // kUnavailable for a missing interface, the bus is configured and counts from zero.
  Status Open(const SocketCanOptions& options);
  void Close();

  IoResult Send(std::span<const CanFrame> frames) override;
  IoResult Receive(std::span<CanFrame> out) override;
  BusCounters Counters() const override { return counters_; }

  const SocketCanStats& stats() const { return stats_; }
  const char* ifname() const { return ifname_.data(); }
  // The socket, or -1 while closed (for poll; see bus_waiter.h).
  int socket_fd() const { return fd_; }
  bool fd_enabled() const { return fd_enabled_; }
  bool configured() const { return configured_; }
  // Interface index the socket is bound to (0 while closed).
  int ifindex() const { return ifindex_; }

 private:
  struct RxSlot {
    canfd_frame wire;
    alignas(cmsghdr) std::array<unsigned char, 64> control;
  };
  Status OpenSocket();
  void CloseSocket();
  void NoteReopenTick();
  Status OnSocketError(int err);
  void HandleErrorFrame(const canfd_frame& wire);
  // Monotonic minus realtime clock, ns (re-read every kOffsetRefreshReceives receives).
  std::int64_t MonoMinusRealNs();

  const SocketApi* api_;
  int fd_ = -1;
  int ifindex_ = 0;
  bool configured_ = false;
  bool fd_enabled_ = false;
  bool require_fd_ = false;
  bool link_down_ = false;
  std::array<char, kIfNameCapacity> ifname_{};
  std::array<can_filter, kMaxFilters> filters_{};
  std::size_t num_filters_ = 0;
  bool receive_all_ = true;
  std::uint32_t error_mask_ = kAllErrorClasses;
  int rcvbuf_bytes_ = 0;
  std::uint32_t reopen_interval_ = 100;
  std::uint32_t calls_since_reopen_ = 0;
  std::uint32_t last_drop_count_ = 0;
  BusCounters counters_;
  SocketCanStats stats_;
  bool overflow_pending_ = false;
  std::int64_t mono_minus_real_ns_ = 0;
  std::uint32_t receives_since_offset_ = 0;
  bool offset_valid_ = false;

  // Batch buffers (members: no large stack locals, no heap).
  std::array<canfd_frame, kSocketBatch> tx_wire_{};
  std::array<iovec, kSocketBatch> tx_iov_{};
  std::array<mmsghdr, kSocketBatch> tx_msgs_{};
  std::array<RxSlot, kSocketBatch> rx_slots_{};
  std::array<iovec, kSocketBatch> rx_iov_{};
  std::array<mmsghdr, kSocketBatch> rx_msgs_{};
};

}  // namespace fw::hal::socketcan
