// socketcan_bus.cc: one CAN bus over a Linux raw AF_CAN socket.
#include "hal/socketcan/socketcan_bus.h"

#include <errno.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>

#include <cstdint>
#include <cstring>

#include "hal/socketcan/frame_codec.h"

namespace fw::hal::socketcan {
namespace {

constexpr std::int64_t kNsPerSec = 1000000000;

std::int64_t ToNs(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + static_cast<std::int64_t>(ts.tv_nsec);
}

bool IsWouldBlock(int err) { return err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS; }

}  // namespace

Status SocketCanBus::Open(const SocketCanOptions& options) {
  Close();
  const std::size_t name_len = options.ifname != nullptr ? std::strlen(options.ifname) : 0;
  if (name_len == 0 || name_len >= kIfNameCapacity) return Status::kInvalidInput;
  if (options.filters.size() > kMaxFilters) return Status::kInvalidInput;
  for (std::size_t i = 0; i < options.filters.size(); ++i) {
    const IdFilter& f = options.filters[i];
    const std::uint32_t id_mask = f.extended ? kCanExtIdMask : kCanStdIdMask;
    if ((f.id & ~id_mask) != 0 || (f.mask & ~id_mask) != 0) return Status::kInvalidInput;
    // The format bit and the RTR bit take part in the match: only data frames of this format.
    filters_[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    filters_[i].can_mask = f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  std::memset(ifname_.data(), 0, ifname_.size());
  std::memcpy(ifname_.data(), options.ifname, name_len);
  num_filters_ = options.filters.size();
  receive_all_ = options.filters.empty();
  error_mask_ = options.error_mask & CAN_ERR_MASK;
  rcvbuf_bytes_ = options.rcvbuf_bytes;
  require_fd_ = options.fd;
  reopen_interval_ = options.reopen_interval_calls == 0 ? 1 : options.reopen_interval_calls;
  calls_since_reopen_ = 0;
  counters_ = BusCounters{};
  stats_ = SocketCanStats{};
  overflow_pending_ = false;
  offset_valid_ = false;
  configured_ = true;
  const Status s = OpenSocket();
  // A classic interface where FD is required is a wiring error, not a transient: give up.
  if (s == Status::kUnavailable && stats_.last_errno == EPROTONOSUPPORT) configured_ = false;
  if (s == Status::kInvalidInput) configured_ = false;
  return s;
}

void SocketCanBus::Close() {
  CloseSocket();
  configured_ = false;
}

void SocketCanBus::CloseSocket() {
  if (fd_ >= 0) api_->close(fd_);
  fd_ = -1;
  ifindex_ = 0;
  fd_enabled_ = false;
  link_down_ = false;
  last_drop_count_ = 0;
}

Status SocketCanBus::OpenSocket() {
  CloseSocket();
  const int fd = api_->socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    stats_.last_errno = errno;
    return Status::kUnavailable;  // no CAN support in this kernel (EAFNOSUPPORT)
  }
  ifreq ifr;
  std::memset(&ifr, 0, sizeof(ifr));
  std::memcpy(ifr.ifr_name, ifname_.data(), kIfNameCapacity - 1);
  auto fail = [&](int err, Status status) {
    stats_.last_errno = err;
    api_->close(fd);
    return status;
  };
  if (api_->ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return fail(errno, Status::kUnavailable);
  const int ifindex = ifr.ifr_ifindex;
  // MTU 72 (CANFD_MTU) means the interface takes FD frames; 16 (CAN_MTU) classic only.
  std::memset(&ifr, 0, sizeof(ifr));
  std::memcpy(ifr.ifr_name, ifname_.data(), kIfNameCapacity - 1);
  if (api_->ioctl(fd, SIOCGIFMTU, &ifr) != 0) return fail(errno, Status::kUnavailable);
  const bool fd_capable = ifr.ifr_mtu == static_cast<int>(CANFD_MTU);
  if (require_fd_ && !fd_capable) return fail(EPROTONOSUPPORT, Status::kUnavailable);

  const int one = 1;
  // Classic frames work on an FD socket too; without FD required a refusal is not fatal.
  const bool fd_on =
      fd_capable && api_->setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof(one)) == 0;
  if (require_fd_ && !fd_on) return fail(errno, Status::kUnavailable);
  if (!receive_all_) {
    const socklen_t len = static_cast<socklen_t>(num_filters_ * sizeof(can_filter));
    if (api_->setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters_.data(), len) != 0) {
      return fail(errno, Status::kUnavailable);
    }
  }
  const can_err_mask_t err_mask = error_mask_;
  if (api_->setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
    return fail(errno, Status::kUnavailable);
  }
  if (api_->setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one)) != 0 ||
      api_->setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one)) != 0) {
    return fail(errno, Status::kUnavailable);
  }
  if (rcvbuf_bytes_ > 0) {
    // SO_RCVBUFFORCE passes net.core.rmem_max when privileged; otherwise the capped SO_RCVBUF.
    if (api_->setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf_bytes_, sizeof(rcvbuf_bytes_)) != 0) {
      api_->setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes_, sizeof(rcvbuf_bytes_));
    }
  }
  int rcvbuf = 0;
  socklen_t rcvbuf_len = sizeof(rcvbuf);
  stats_.rcvbuf_bytes = api_->getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &rcvbuf_len) == 0 ? rcvbuf : 0;
  sockaddr_can addr;
  std::memset(&addr, 0, sizeof(addr));
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (api_->bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    return fail(errno, Status::kUnavailable);
  }
  fd_ = fd;
  ifindex_ = ifindex;
  fd_enabled_ = fd_on;
  last_drop_count_ = 0;
  counters_.state = BusState::kErrorActive;  // a (re)bound interface starts error-active
  return Status::kOk;
}

void SocketCanBus::NoteReopenTick() {
  if (!configured_ || fd_ >= 0) return;
  if (++calls_since_reopen_ < reopen_interval_) return;
  calls_since_reopen_ = 0;
  ++stats_.reopen_attempts;
  if (OpenSocket() == Status::kOk) ++stats_.reopens;
}

Status SocketCanBus::OnSocketError(int err) {
  stats_.last_errno = err;
  if (err == ENETDOWN) {
    if (!link_down_) ++stats_.link_down_events;
    link_down_ = true;
  } else if (err == ENODEV || err == ENXIO) {
    ++stats_.vanished_events;
    CloseSocket();
    calls_since_reopen_ = 0;
  } else {
    ++stats_.other_errors;
  }
  return Status::kUnavailable;
}

void SocketCanBus::HandleErrorFrame(const canfd_frame& wire) {
  const ErrorReport report = DecodeErrorFrame(wire);
  ++counters_.error_frames;
  AccumulateErrorCounts(report, &stats_.errors);
  const BusState next = NextBusState(counters_.state, report);
  if (next == BusState::kBusOff && counters_.state != BusState::kBusOff) ++counters_.bus_off_events;
  counters_.state = next;
  if (report.tx_error_count != 0 || report.rx_error_count != 0 || (wire.can_id & CAN_ERR_CNT) != 0) {
    stats_.last_tx_error_count = report.tx_error_count;
    stats_.last_rx_error_count = report.rx_error_count;
  }
}

std::int64_t SocketCanBus::MonoMinusRealNs() {
  if (!offset_valid_ || ++receives_since_offset_ >= kOffsetRefreshReceives) {
    // Bracket the realtime read between two monotonic reads and keep the tightest of a few
    // tries: a preemption between the reads (milliseconds on a loaded machine) would otherwise
    // shift every converted timestamp by its length.
    std::int64_t best_gap_ns = INT64_MAX;
    for (int attempt = 0; attempt < kOffsetReadAttempts; ++attempt) {
      timespec mono_before{};
      timespec real{};
      timespec mono_after{};
      api_->clock_gettime(CLOCK_MONOTONIC, &mono_before);
      api_->clock_gettime(CLOCK_REALTIME, &real);
      api_->clock_gettime(CLOCK_MONOTONIC, &mono_after);
      const std::int64_t gap_ns = ToNs(mono_after) - ToNs(mono_before);
      if (gap_ns < best_gap_ns) {
        best_gap_ns = gap_ns;
        mono_minus_real_ns_ = ToNs(mono_before) + gap_ns / 2 - ToNs(real);
      }
    }
    receives_since_offset_ = 0;
    offset_valid_ = true;
  }
  return mono_minus_real_ns_;
}

IoResult SocketCanBus::Send(std::span<const CanFrame> frames) {
  if (!configured_) return IoResult{Status::kUnavailable, 0};
  if (fd_ < 0) {
    NoteReopenTick();
    if (fd_ < 0) return IoResult{Status::kUnavailable, 0};
  }
  if (counters_.state == BusState::kBusOff) return IoResult{Status::kBusOff, 0};
  std::size_t valid = 0;
  while (valid < frames.size()) {
    const CanFrame& f = frames[valid];
    if ((f.flags & kCanFlagError) != 0 || !IsValidFrame(f) || (f.fd() && !fd_enabled_)) break;
    ++valid;
  }
  Status end = valid < frames.size() ? Status::kInvalidInput : Status::kOk;
  std::size_t sent = 0;
  // Each round sends at least one frame or stops; EINTR retries are bounded by the same cap.
  const std::size_t max_rounds = 2 * (valid / kSocketBatch + 1) + 2;
  for (std::size_t round = 0; sent < valid; ++round) {
    if (round == max_rounds) {
      end = Status::kWouldBlock;
      ++stats_.would_block_calls;
      counters_.tx_refused += valid - sent;
      break;
    }
    const std::size_t chunk = valid - sent < kSocketBatch ? valid - sent : kSocketBatch;
    for (std::size_t i = 0; i < chunk; ++i) {
      const std::size_t nbytes = EncodeWireFrame(frames[sent + i], &tx_wire_[i]);
      tx_iov_[i].iov_base = &tx_wire_[i];
      tx_iov_[i].iov_len = nbytes;
      std::memset(&tx_msgs_[i], 0, sizeof(mmsghdr));
      tx_msgs_[i].msg_hdr.msg_iov = &tx_iov_[i];
      tx_msgs_[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = api_->sendmmsg(fd_, tx_msgs_.data(), static_cast<unsigned int>(chunk), MSG_DONTWAIT);
    if (r < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (IsWouldBlock(err)) {
        stats_.last_errno = err;
        end = Status::kWouldBlock;
        ++stats_.would_block_calls;
        counters_.tx_refused += valid - sent;
      } else {
        end = OnSocketError(err);
      }
      break;
    }
    sent += static_cast<std::size_t>(r);
    link_down_ = false;
  }
  counters_.tx_frames += sent;
  return IoResult{end, sent};
}

IoResult SocketCanBus::Receive(std::span<CanFrame> out) {
  if (!configured_) return IoResult{Status::kUnavailable, 0};
  if (fd_ < 0) {
    NoteReopenTick();
    if (fd_ < 0) return IoResult{Status::kUnavailable, 0};
  }
  std::size_t n = 0;
  Status link = Status::kOk;
  bool have_offset = false;
  std::int64_t mono_minus_real_ns = 0;
  for (std::size_t round = 0; round < kMaxReceiveRounds && n < out.size(); ++round) {
    const std::size_t want = out.size() - n < kSocketBatch ? out.size() - n : kSocketBatch;
    for (std::size_t i = 0; i < want; ++i) {
      rx_iov_[i].iov_base = &rx_slots_[i].wire;
      rx_iov_[i].iov_len = sizeof(canfd_frame);
      std::memset(&rx_msgs_[i], 0, sizeof(mmsghdr));
      rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
      rx_msgs_[i].msg_hdr.msg_iovlen = 1;
      rx_msgs_[i].msg_hdr.msg_control = rx_slots_[i].control.data();
      rx_msgs_[i].msg_hdr.msg_controllen = rx_slots_[i].control.size();
    }
    const int r =
        api_->recvmmsg(fd_, rx_msgs_.data(), static_cast<unsigned int>(want), MSG_DONTWAIT, nullptr);
    if (r < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK) break;
      if (err == EINTR) continue;
      link = OnSocketError(err);
      break;
    }
    if (r > 0 && !have_offset) {
      mono_minus_real_ns = MonoMinusRealNs();
      have_offset = true;
    }
    for (int i = 0; i < r; ++i) {
      msghdr& hdr = rx_msgs_[static_cast<std::size_t>(i)].msg_hdr;
      const canfd_frame& wire = rx_slots_[static_cast<std::size_t>(i)].wire;
      bool have_ts = false;
      timespec ts{};
      for (cmsghdr* c = CMSG_FIRSTHDR(&hdr); c != nullptr; c = CMSG_NXTHDR(&hdr, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
          std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
          have_ts = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
          if (drops != last_drop_count_) {
            counters_.rx_overflow += drops - last_drop_count_;  // modulo 2^32, as the kernel's
            last_drop_count_ = drops;
            overflow_pending_ = true;
          }
        }
      }
      const std::size_t nbytes = (hdr.msg_flags & MSG_TRUNC) != 0 ? 0 : rx_msgs_[static_cast<std::size_t>(i)].msg_len;
      CanFrame frame;
      switch (DecodeWireFrame(wire, nbytes, &frame)) {
        case WireKind::kError:
          HandleErrorFrame(wire);
          break;
        case WireKind::kMalformed:
          ++stats_.malformed_frames;
          break;
        case WireKind::kData:
          if (have_ts) {
            frame.timestamp_ns = ToNs(ts) + mono_minus_real_ns;
          } else {
            timespec now{};
            api_->clock_gettime(CLOCK_MONOTONIC, &now);
            frame.timestamp_ns = ToNs(now);
          }
          out[n++] = frame;
          break;
      }
    }
    if (r > 0) link_down_ = false;
    if (static_cast<std::size_t>(r) < want) break;
  }
  counters_.rx_frames += n;
  if (link == Status::kOk && link_down_ && n == 0) link = Status::kUnavailable;
  if (link != Status::kOk) return IoResult{link, n};
  if (counters_.state == BusState::kBusOff) return IoResult{Status::kBusOff, n};
  if (overflow_pending_) {
    overflow_pending_ = false;
    return IoResult{Status::kOverflow, n};
  }
  return IoResult{Status::kOk, n};
}

}  // namespace fw::hal::socketcan
