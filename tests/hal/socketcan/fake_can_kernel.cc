// fake_can_kernel.cc: an in-memory model of the Linux raw CAN socket layer (test support).
#include "tests/hal/socketcan/fake_can_kernel.h"

#include <errno.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>

#include <cstring>

namespace fw::test_support {
namespace {

constexpr std::int64_t kRealMinusMonoNs = 1700000000LL * 1000000000LL;

int FSocket(int d, int t, int p) { return FakeCanKernel::Instance().Socket(d, t, p); }
int FClose(int fd) { return FakeCanKernel::Instance().Close(fd); }
int FBind(int fd, const sockaddr* a, socklen_t l) { return FakeCanKernel::Instance().Bind(fd, a, l); }
int FSetsockopt(int fd, int level, int name, const void* v, socklen_t l) {
  return FakeCanKernel::Instance().Setsockopt(fd, level, name, v, l);
}
int FGetsockopt(int fd, int level, int name, void* v, socklen_t* l) {
  return FakeCanKernel::Instance().Getsockopt(fd, level, name, v, l);
}
int FIoctl(int fd, unsigned long r, void* a) { return FakeCanKernel::Instance().Ioctl(fd, r, a); }
int FSendmmsg(int fd, mmsghdr* m, unsigned int n, int f) {
  return FakeCanKernel::Instance().Sendmmsg(fd, m, n, f);
}
int FRecvmmsg(int fd, mmsghdr* m, unsigned int n, int f, timespec* t) {
  return FakeCanKernel::Instance().Recvmmsg(fd, m, n, f, t);
}
int FPpoll(pollfd* fds, nfds_t n, const timespec* t, const sigset_t* s) {
  return FakeCanKernel::Instance().Ppoll(fds, n, t, s);
}
int FClockGettime(clockid_t c, timespec* out) { return FakeCanKernel::Instance().ClockGettime(c, out); }

constexpr hal::socketcan::SocketApi kFakeApi = {FSocket,   FClose,    FBind,     FSetsockopt,
                                                FGetsockopt, FIoctl,  FSendmmsg, FRecvmmsg,
                                                FPpoll,    FClockGettime};

int Fail(int err) {
  errno = err;
  return -1;
}

bool FilterMatches(const std::vector<can_filter>& filters, canid_t id) {
  for (const can_filter& f : filters) {
    const bool inv = (f.can_id & CAN_INV_FILTER) != 0;
    const canid_t fid = f.can_id & ~CAN_INV_FILTER;
    const bool hit = (id & f.can_mask) == (fid & f.can_mask);
    if (hit != inv) return true;
  }
  return false;
}

}  // namespace

FakeCanKernel& FakeCanKernel::Instance() {
  static FakeCanKernel kernel;
  return kernel;
}

const hal::socketcan::SocketApi& FakeCanKernel::Api() { return kFakeApi; }

void FakeCanKernel::Reset() {
  interfaces_.clear();
  sockets_.clear();
  next_fd_ = 1000;
  next_ifindex_ = 1;
  rx_capacity_ = 256;
  refuse_after_ = -1;
  refuse_errno_ = 0;
  mono_ns_ = 1000000000;
}

int FakeCanKernel::AddInterface(const std::string& name, int mtu) {
  Interface itf;
  itf.index = next_ifindex_++;
  itf.mtu = mtu;
  interfaces_[name] = itf;
  return itf.index;
}

void FakeCanKernel::RemoveInterface(const std::string& name) {
  Interface* itf = FindInterface(name);
  if (itf == nullptr) return;
  for (auto& [fd, s] : sockets_) {
    if (s.bound && s.ifindex == itf->index) {
      s.bound = false;
      s.ifindex = 0;
      s.pending_error = ENODEV;
    }
  }
  interfaces_.erase(name);
}

void FakeCanKernel::SetInterfaceUp(const std::string& name, bool up) {
  Interface* itf = FindInterface(name);
  if (itf == nullptr) return;
  if (itf->up && !up) {
    for (auto& [fd, s] : sockets_) {
      if (s.bound && s.ifindex == itf->index) s.pending_error = ENETDOWN;
    }
  }
  itf->up = up;
}

void FakeCanKernel::RefuseSendsAfter(std::uint64_t frames, int err) {
  refuse_after_ = static_cast<std::int64_t>(frames);
  refuse_errno_ = err;
}

void FakeCanKernel::Inject(const std::string& name, const canfd_frame& frame, std::size_t nbytes) {
  Interface* itf = FindInterface(name);
  if (itf == nullptr) return;
  ++itf->frames_sent;
  Deliver(itf->index, -1, frame, nbytes);
}

std::uint64_t FakeCanKernel::frames_sent(const std::string& name) const {
  auto it = interfaces_.find(name);
  return it == interfaces_.end() ? 0 : it->second.frames_sent;
}

FakeCanKernel::Interface* FakeCanKernel::FindInterface(const std::string& name) {
  auto it = interfaces_.find(name);
  return it == interfaces_.end() ? nullptr : &it->second;
}

FakeCanKernel::Interface* FakeCanKernel::FindInterface(int index) {
  for (auto& [name, itf] : interfaces_) {
    if (itf.index == index) return &itf;
  }
  return nullptr;
}

FakeCanKernel::Sock* FakeCanKernel::FindSocket(int fd) {
  auto it = sockets_.find(fd);
  return it == sockets_.end() ? nullptr : &it->second;
}

void FakeCanKernel::Deliver(int ifindex, int from, const canfd_frame& frame, std::size_t nbytes) {
  const bool is_error = (frame.can_id & CAN_ERR_FLAG) != 0;
  for (auto& [fd, s] : sockets_) {
    if (fd == from || !s.bound || s.ifindex != ifindex) continue;
    if (nbytes == CANFD_MTU && !s.fd_frames) continue;
    if (is_error) {
      if ((frame.can_id & s.err_mask & CAN_ERR_MASK) == 0) continue;
    } else if (!FilterMatches(s.filters, frame.can_id)) {
      continue;
    }
    if (s.queue.size() >= s.capacity) {
      ++s.drops;
      continue;
    }
    s.queue.push_back(Queued{frame, nbytes, mono_ns_ + kRealMinusMonoNs, s.drops});
  }
}

int FakeCanKernel::Socket(int domain, int type, int protocol) {
  if (domain != PF_CAN || (type & 0xF) != SOCK_RAW || protocol != CAN_RAW) return Fail(EAFNOSUPPORT);
  Sock s;
  s.capacity = rx_capacity_;
  const int fd = next_fd_++;
  sockets_[fd] = s;
  return fd;
}

int FakeCanKernel::Close(int fd) {
  if (sockets_.erase(fd) == 0) return Fail(EBADF);
  return 0;
}

int FakeCanKernel::Bind(int fd, const sockaddr* addr, socklen_t len) {
  Sock* s = FindSocket(fd);
  if (s == nullptr) return Fail(EBADF);
  if (len < sizeof(sockaddr_can)) return Fail(EINVAL);
  sockaddr_can a;
  std::memcpy(&a, addr, sizeof(a));
  if (a.can_family != AF_CAN) return Fail(EINVAL);
  if (FindInterface(a.can_ifindex) == nullptr) return Fail(ENODEV);
  s->ifindex = a.can_ifindex;
  s->bound = true;
  return 0;
}

int FakeCanKernel::Setsockopt(int fd, int level, int name, const void* value, socklen_t len) {
  Sock* s = FindSocket(fd);
  if (s == nullptr) return Fail(EBADF);
  int v = 0;
  if (len >= sizeof(int)) std::memcpy(&v, value, sizeof(int));
  if (level == SOL_CAN_RAW) {
    switch (name) {
      case CAN_RAW_FILTER: {
        if (len % sizeof(can_filter) != 0) return Fail(EINVAL);
        s->filters.resize(len / sizeof(can_filter));
        if (len > 0) std::memcpy(s->filters.data(), value, len);
        return 0;
      }
      case CAN_RAW_ERR_FILTER:
        if (len != sizeof(can_err_mask_t)) return Fail(EINVAL);
        std::memcpy(&s->err_mask, value, sizeof(can_err_mask_t));
        return 0;
      case CAN_RAW_FD_FRAMES:
        s->fd_frames = v != 0;
        return 0;
      default:
        return Fail(ENOPROTOOPT);
    }
  }
  if (level == SOL_SOCKET) {
    switch (name) {
      case SO_RXQ_OVFL:
        s->rxq_ovfl = v != 0;
        return 0;
      case SO_TIMESTAMPNS:
        s->timestamps = v != 0;
        return 0;
      case SO_RCVBUF:
      case SO_RCVBUFFORCE:
        s->rcvbuf = 2 * v;  // the kernel doubles the request for bookkeeping overhead
        return 0;
      default:
        return Fail(ENOPROTOOPT);
    }
  }
  return Fail(ENOPROTOOPT);
}

int FakeCanKernel::Getsockopt(int fd, int level, int name, void* value, socklen_t* len) {
  Sock* s = FindSocket(fd);
  if (s == nullptr) return Fail(EBADF);
  if (level == SOL_SOCKET && name == SO_RCVBUF && *len >= sizeof(int)) {
    std::memcpy(value, &s->rcvbuf, sizeof(int));
    *len = sizeof(int);
    return 0;
  }
  return Fail(ENOPROTOOPT);
}

int FakeCanKernel::Ioctl(int fd, unsigned long request, void* arg) {
  if (FindSocket(fd) == nullptr) return Fail(EBADF);
  ifreq* ifr = static_cast<ifreq*>(arg);
  Interface* itf = FindInterface(std::string(ifr->ifr_name));
  if (itf == nullptr) return Fail(ENODEV);
  if (request == SIOCGIFINDEX) {
    ifr->ifr_ifindex = itf->index;
    return 0;
  }
  if (request == SIOCGIFMTU) {
    ifr->ifr_mtu = itf->mtu;
    return 0;
  }
  return Fail(EINVAL);
}

int FakeCanKernel::Sendmmsg(int fd, mmsghdr* msgs, unsigned int count, int /*flags*/) {
  Sock* s = FindSocket(fd);
  if (s == nullptr) return Fail(EBADF);
  int sent = 0;
  for (unsigned int i = 0; i < count; ++i) {
    int err = 0;
    Interface* itf = s->bound ? FindInterface(s->ifindex) : nullptr;
    const msghdr& h = msgs[i].msg_hdr;
    const std::size_t nbytes = h.msg_iovlen == 1 ? h.msg_iov[0].iov_len : 0;
    if (itf == nullptr) {
      err = ENXIO;
    } else if (!itf->up) {
      err = ENETDOWN;
    } else if (nbytes != CAN_MTU && !(nbytes == CANFD_MTU && s->fd_frames && itf->mtu == CANFD_MTU)) {
      err = EINVAL;
    } else if (refuse_after_ == 0) {
      err = refuse_errno_;
    }
    if (err != 0) {
      if (sent > 0) return sent;  // as the kernel: the error is seen by the next call
      return Fail(err);
    }
    if (refuse_after_ > 0) --refuse_after_;
    canfd_frame frame;
    std::memset(&frame, 0, sizeof(frame));
    std::memcpy(&frame, h.msg_iov[0].iov_base, nbytes);
    msgs[i].msg_len = static_cast<unsigned int>(nbytes);
    ++itf->frames_sent;
    Deliver(s->ifindex, fd, frame, nbytes);
    ++sent;
  }
  return sent;
}

int FakeCanKernel::Recvmmsg(int fd, mmsghdr* msgs, unsigned int count, int /*flags*/, timespec*) {
  Sock* s = FindSocket(fd);
  if (s == nullptr) return Fail(EBADF);
  if (s->pending_error != 0) {
    const int err = s->pending_error;
    s->pending_error = 0;
    return Fail(err);
  }
  if (s->queue.empty()) return Fail(EAGAIN);
  unsigned int n = 0;
  while (n < count && !s->queue.empty()) {
    const Queued q = s->queue.front();
    s->queue.pop_front();
    msghdr& h = msgs[n].msg_hdr;
    const std::size_t room = h.msg_iov[0].iov_len;
    const std::size_t copy = q.nbytes < room ? q.nbytes : room;
    std::memcpy(h.msg_iov[0].iov_base, &q.frame, copy);
    h.msg_flags = copy < q.nbytes ? MSG_TRUNC : 0;
    msgs[n].msg_len = static_cast<unsigned int>(copy);
    const std::size_t control_room = h.msg_controllen;
    std::size_t used = 0;
    cmsghdr* c = CMSG_FIRSTHDR(&h);
    if (s->timestamps && c != nullptr && used + CMSG_SPACE(sizeof(timespec)) <= control_room) {
      c->cmsg_level = SOL_SOCKET;
      c->cmsg_type = SO_TIMESTAMPNS;
      c->cmsg_len = CMSG_LEN(sizeof(timespec));
      const timespec ts{static_cast<time_t>(q.real_ns / 1000000000LL), static_cast<long>(q.real_ns % 1000000000LL)};
      std::memcpy(CMSG_DATA(c), &ts, sizeof(ts));
      used += CMSG_SPACE(sizeof(timespec));
      c = CMSG_NXTHDR(&h, c);
    }
    if (s->rxq_ovfl && c != nullptr && used + CMSG_SPACE(sizeof(std::uint32_t)) <= control_room) {
      c->cmsg_level = SOL_SOCKET;
      c->cmsg_type = SO_RXQ_OVFL;
      c->cmsg_len = CMSG_LEN(sizeof(std::uint32_t));
      std::memcpy(CMSG_DATA(c), &q.drops_at_queue, sizeof(std::uint32_t));
      used += CMSG_SPACE(sizeof(std::uint32_t));
    }
    h.msg_controllen = used;
    ++n;
  }
  return static_cast<int>(n);
}

int FakeCanKernel::Ppoll(pollfd* fds, nfds_t count, const timespec* timeout, const sigset_t*) {
  int ready = 0;
  for (nfds_t i = 0; i < count; ++i) {
    fds[i].revents = 0;
    Sock* s = FindSocket(fds[i].fd);
    if (s == nullptr) {
      fds[i].revents = POLLNVAL;
    } else if (s->pending_error != 0) {
      fds[i].revents = POLLERR;
    } else if (!s->queue.empty()) {
      fds[i].revents = POLLIN;
    }
    if (fds[i].revents != 0) ++ready;
  }
  if (ready == 0 && timeout != nullptr) {
    // Nothing can arrive while the test is blocked: time passes to the deadline.
    mono_ns_ += static_cast<std::int64_t>(timeout->tv_sec) * 1000000000LL + timeout->tv_nsec;
  }
  return ready;
}

int FakeCanKernel::ClockGettime(clockid_t clock, timespec* out) {
  const std::int64_t ns = clock == CLOCK_REALTIME ? mono_ns_ + kRealMinusMonoNs : mono_ns_;
  out->tv_sec = static_cast<time_t>(ns / 1000000000LL);
  out->tv_nsec = static_cast<long>(ns % 1000000000LL);
  return 0;
}

}  // namespace fw::test_support
