// fake_can_kernel.h: an in-memory model of the Linux raw CAN socket layer behind a SocketApi
// table, so the SocketCAN back end runs on hosts whose kernel has no CAN (test support).
//
// What it models (after net/can/af_can.c and raw.c): interfaces with an index, an MTU (16 classic,
// 72 FD) and an up flag; raw sockets bound to one interface; id/mask filters (default: all data
// frames), the error-class mask, CAN_RAW_FD_FRAMES (FD frames are not delivered to sockets
// without it), no reception of one's own frames; a receive queue of limited frames per socket
// whose drops are counted and reported in the SO_RXQ_OVFL control message of the next frame
// queued after them (the kernel stores the count in the skb at enqueue time); SO_TIMESTAMPNS in
// CLOCK_REALTIME; socket errors (ENETDOWN when the interface goes down, ENODEV when it is
// removed, after which the socket is unbound and sends fail with ENXIO). What it adds for
// tests: a transmit queue that can be made to refuse (EAGAIN/ENOBUFS) after n frames, and a
// fake clock that only moves when told (ppoll with nothing ready jumps it to the deadline).
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "hal/socketcan/socket_api.h"

namespace fw::test_support {

class FakeCanKernel {
 public:
  // The single instance (the table's functions are plain function pointers).
  static FakeCanKernel& Instance();
  // The SocketApi table that calls this kernel.
  static const hal::socketcan::SocketApi& Api();

  // Forgets every interface and socket, resets the clock and fault settings.
  void Reset();
  // Adds an interface (mtu CAN_MTU or CANFD_MTU); returns its index.
  int AddInterface(const std::string& name, int mtu);
  // Removes it: bound sockets get ENODEV once and are unbound.
  void RemoveInterface(const std::string& name);
  // Down: bound sockets get ENETDOWN once, sends fail with ENETDOWN until up again.
  void SetInterfaceUp(const std::string& name, bool up);
  // Receive queue capacity, frames, of sockets created from now on (default 256).
  void SetRxCapacity(std::size_t frames) { rx_capacity_ = frames; }
  // After `frames` more frames are sent by any socket, sendmmsg fails with `err` (EAGAIN or
  // ENOBUFS) until ClearSendRefusal().
  void RefuseSendsAfter(std::uint64_t frames, int err);
  void ClearSendRefusal() { refuse_after_ = -1; }
  // Puts a frame on interface `name` as if another node had sent it (error frames too).
  void Inject(const std::string& name, const canfd_frame& frame, std::size_t nbytes);
  // Moves the fake clock forward.
  void Advance(std::int64_t ns) { mono_ns_ += ns; }
  std::int64_t mono_ns() const { return mono_ns_; }
  // Frames sent on an interface since Reset (after filters: every successful send).
  std::uint64_t frames_sent(const std::string& name) const;
  int open_sockets() const { return static_cast<int>(sockets_.size()); }

  // The system calls (public so the table can forward to them).
  int Socket(int domain, int type, int protocol);
  int Close(int fd);
  int Bind(int fd, const sockaddr* addr, socklen_t len);
  int Setsockopt(int fd, int level, int name, const void* value, socklen_t len);
  int Getsockopt(int fd, int level, int name, void* value, socklen_t* len);
  int Ioctl(int fd, unsigned long request, void* arg);
  int Sendmmsg(int fd, mmsghdr* msgs, unsigned int count, int flags);
  int Recvmmsg(int fd, mmsghdr* msgs, unsigned int count, int flags, timespec* timeout);
  int Ppoll(pollfd* fds, nfds_t count, const timespec* timeout, const sigset_t* sigmask);
  int ClockGettime(clockid_t clock, timespec* out);

 private:
  struct Interface {
    int index = 0;
    int mtu = CAN_MTU;
    bool up = true;
    std::uint64_t frames_sent = 0;
  };
  struct Queued {
    canfd_frame frame;
    std::size_t nbytes;
    std::int64_t real_ns;
    std::uint32_t drops_at_queue;  // sk_drops when queued: what SO_RXQ_OVFL reports with it
  };
  struct Sock {
    int ifindex = 0;
    bool bound = false;
    std::vector<can_filter> filters{can_filter{0, 0}};
    can_err_mask_t err_mask = 0;
    bool fd_frames = false;
    bool rxq_ovfl = false;
    bool timestamps = false;
    int rcvbuf = 212992;
    std::size_t capacity = 256;
    std::deque<Queued> queue;
    std::uint32_t drops = 0;
    int pending_error = 0;
  };
  Interface* FindInterface(const std::string& name);
  Interface* FindInterface(int index);
  Sock* FindSocket(int fd);
  // Delivers to every socket bound to `ifindex` except `from` (-1: none excluded).
  void Deliver(int ifindex, int from, const canfd_frame& frame, std::size_t nbytes);

  std::map<std::string, Interface> interfaces_;
  std::map<int, Sock> sockets_;
  int next_fd_ = 1000;
  int next_ifindex_ = 1;
  std::size_t rx_capacity_ = 256;
  std::int64_t refuse_after_ = -1;
  int refuse_errno_ = 0;
  std::int64_t mono_ns_ = 0;
};

}  // namespace fw::test_support
