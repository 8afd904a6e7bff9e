// socket_api.cc: the system call table of the SocketCAN back end, forwarding to glibc.
#include "hal/socketcan/socket_api.h"

#include <sys/ioctl.h>
#include <unistd.h>

namespace fw::hal::socketcan {
namespace {

int SysSocket(int domain, int type, int protocol) { return ::socket(domain, type, protocol); }
int SysClose(int fd) { return ::close(fd); }
int SysBind(int fd, const sockaddr* addr, socklen_t len) { return ::bind(fd, addr, len); }
int SysSetsockopt(int fd, int level, int name, const void* value, socklen_t len) {
  return ::setsockopt(fd, level, name, value, len);
}
int SysGetsockopt(int fd, int level, int name, void* value, socklen_t* len) {
  return ::getsockopt(fd, level, name, value, len);
}
int SysIoctl(int fd, unsigned long request, void* arg) { return ::ioctl(fd, request, arg); }
int SysSendmmsg(int fd, mmsghdr* msgs, unsigned int count, int flags) {
  return ::sendmmsg(fd, msgs, count, flags);
}
int SysRecvmmsg(int fd, mmsghdr* msgs, unsigned int count, int flags, timespec* timeout) {
  return ::recvmmsg(fd, msgs, count, flags, timeout);
}
int SysPpoll(pollfd* fds, nfds_t count, const timespec* timeout, const sigset_t* sigmask) {
  return ::ppoll(fds, count, timeout, sigmask);
}
int SysClockGettime(clockid_t clock, timespec* out) { return ::clock_gettime(clock, out); }

constexpr SocketApi kSystemApi = {SysSocket,  SysClose,    SysBind,     SysSetsockopt,
                                  SysGetsockopt, SysIoctl, SysSendmmsg, SysRecvmmsg,
                                  SysPpoll,   SysClockGettime};

}  // namespace

const SocketApi& SystemSocketApi() { return kSystemApi; }

}  // namespace fw::hal::socketcan
