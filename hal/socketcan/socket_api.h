// socket_api.h: the Linux calls the SocketCAN back end makes, as a table (tests substitute them).
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <time.h>

namespace fw::hal::socketcan {

// Every system call the back end makes goes through one of these. The real table
// (SystemSocketApi) calls glibc; tests install a table that injects errors the virtual CAN
// driver cannot produce (a full transmit queue: EAGAIN/ENOBUFS, a vanished interface) or a
// whole in-memory kernel on hosts without CAN support. Errors are reported as in libc: -1 and
// errno.
struct SocketApi {
  int (*socket)(int domain, int type, int protocol);
  int (*close)(int fd);
  int (*bind)(int fd, const sockaddr* addr, socklen_t len);
  int (*setsockopt)(int fd, int level, int name, const void* value, socklen_t len);
  int (*getsockopt)(int fd, int level, int name, void* value, socklen_t* len);
  // ioctl with a pointer argument (SIOCGIFINDEX, SIOCGIFMTU on a struct ifreq).
  int (*ioctl)(int fd, unsigned long request, void* arg);
  int (*sendmmsg)(int fd, mmsghdr* msgs, unsigned int count, int flags);
  int (*recvmmsg)(int fd, mmsghdr* msgs, unsigned int count, int flags, timespec* timeout);
  int (*ppoll)(pollfd* fds, nfds_t count, const timespec* timeout, const sigset_t* sigmask);
  int (*clock_gettime)(clockid_t clock, timespec* out);
};

// The table that calls the operating system.
const SocketApi& SystemSocketApi();

}  // namespace fw::hal::socketcan
