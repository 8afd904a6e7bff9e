// bus_pairs.cc: the back ends the bus conformance suite runs against (sim, fake kernel, vcan).
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/sim/sim_can_network.h"
#include "hal/sim/stepped_clock.h"
#include "hal/socketcan/bus_waiter.h"
#include "hal/socketcan/socketcan_bus.h"
#include "gtest/gtest.h"
#include "tests/hal/conformance/bus_pair.h"
#include "tests/hal/socketcan/fake_can_kernel.h"

namespace fw::conformance {
namespace {

using hal::socketcan::SocketCanBus;
using hal::socketcan::SocketCanOptions;

class SimPair final : public BusPair {
 public:
  SimPair() : clock_(7 * hal::kNsPerMs), net_(2, &clock_) {}
  hal::CanBus& a() override { return *net_.Port(0, hal::sim::Side::kController); }
  hal::CanBus& b() override { return *net_.Port(0, hal::sim::Side::kDevices); }
  bool supports_fd() const override { return true; }
  hal::TimeNs Now() override { return clock_.Now(); }
  void Settle(hal::CanBus&) override {}
  void InjectBusOff() override { EXPECT_EQ(net_.SetBusOff(0, true), fw::Status::kOk); }
  void InjectRecovery() override { EXPECT_EQ(net_.SetBusOff(0, false), fw::Status::kOk); }

 private:
  hal::sim::SteppedClock clock_;
  hal::sim::SimCanNetwork net_;
};

canfd_frame ErrorFrame(canid_t classes) {
  canfd_frame f;
  std::memset(&f, 0, sizeof(f));
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  return f;
}

class FakeSocketCanPair final : public BusPair {
 public:
  explicit FakeSocketCanPair(bool fd)
      : fd_(fd), a_(test_support::FakeCanKernel::Api()), b_(test_support::FakeCanKernel::Api()) {}
  bool Open() {
    test_support::FakeCanKernel& k = test_support::FakeCanKernel::Instance();
    k.Reset();
    k.AddInterface("fcan0", fd_ ? CANFD_MTU : CAN_MTU);
    SocketCanOptions o;
    o.ifname = "fcan0";
    o.fd = fd_;
    return a_.Open(o) == Status::kOk && b_.Open(o) == Status::kOk;
  }
  hal::CanBus& a() override { return a_; }
  hal::CanBus& b() override { return b_; }
  bool supports_fd() const override { return fd_; }
  hal::TimeNs Now() override { return test_support::FakeCanKernel::Instance().mono_ns(); }
  void Settle(hal::CanBus&) override {}
  void InjectBusOff() override { Inject(ErrorFrame(CAN_ERR_BUSOFF)); }
  void InjectRecovery() override { Inject(ErrorFrame(CAN_ERR_RESTARTED)); }
  bool allocation_free() const override { return false; }

 private:
  void Inject(const canfd_frame& f) { test_support::FakeCanKernel::Instance().Inject("fcan0", f, CAN_MTU); }
  bool fd_;
  SocketCanBus a_;
  SocketCanBus b_;
};

// SocketCAN on a real interface (vcan in the user-mode Linux bench). A third, receive-nothing
// raw socket plays the CAN controller's driver reporting bus-off and restart as error frames.
class VcanPair final : public BusPair {
 public:
  VcanPair(std::string ifname, bool require_fd) : ifname_(std::move(ifname)), require_fd_(require_fd) {}
  ~VcanPair() override {
    if (injector_ >= 0) ::close(injector_);
  }
  bool Open() {
    SocketCanOptions o;
    o.ifname = ifname_.c_str();
    o.fd = require_fd_;
    if (a_.Open(o) != Status::kOk || b_.Open(o) != Status::kOk) {
      std::fprintf(stderr, "vcan pair: cannot open %s (errno %d)\n", ifname_.c_str(), a_.stats().last_errno);
      return false;
    }
    injector_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (injector_ < 0) return false;
    ::setsockopt(injector_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);  // receive nothing
    sockaddr_can addr;
    std::memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(ifname_.c_str()));
    return ::bind(injector_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  hal::CanBus& a() override { return a_; }
  hal::CanBus& b() override { return b_; }
  bool supports_fd() const override { return a_.fd_enabled(); }
  hal::TimeNs Now() override { return hal::socketcan::MonotonicNowNs(); }
  void Settle(hal::CanBus& rx) override {
    const hal::socketcan::SocketCanBus* bus = &rx == &a_ ? &a_ : &b_;
    std::uint32_t mask = 0;
    fw::IgnoreStatus(hal::socketcan::WaitReadable(std::span<const SocketCanBus* const>(&bus, 1), Now() + 500 * hal::kNsPerMs, &mask),
                     "a timeout is fine: the caller pulls whatever arrived");
  }
  void InjectBusOff() override { Inject(ErrorFrame(CAN_ERR_BUSOFF)); }
  void InjectRecovery() override { Inject(ErrorFrame(CAN_ERR_RESTARTED)); }

 private:
  void Inject(const canfd_frame& f) {
    if (::write(injector_, &f, CAN_MTU) != static_cast<ssize_t>(CAN_MTU)) {
      std::fprintf(stderr, "vcan pair: error frame injection failed\n");
    }
    // Both nodes must have the report before the test looks.
    Settle(a_);
    Settle(b_);
  }
  std::string ifname_;
  bool require_fd_;
  SocketCanBus a_;
  SocketCanBus b_;
  int injector_ = -1;
};

}  // namespace

std::vector<BackendSpec> AllBackends() {
  std::vector<BackendSpec> specs;
  specs.push_back({"Sim", [] { return std::unique_ptr<BusPair>(new SimPair()); }});
  specs.push_back({"SocketCanFakeKernelFd", []() -> std::unique_ptr<BusPair> {
                     auto p = std::make_unique<FakeSocketCanPair>(true);
                     if (!p->Open()) return nullptr;
                     return p;
                   }});
  specs.push_back({"SocketCanFakeKernelClassic", []() -> std::unique_ptr<BusPair> {
                     auto p = std::make_unique<FakeSocketCanPair>(false);
                     if (!p->Open()) return nullptr;
                     return p;
                   }});
  const struct {
    const char* var;
    const char* name;
    bool fd;
  } kVcan[] = {{"FW_CONFORMANCE_VCAN", "SocketCanVcanFd", true},
               {"FW_CONFORMANCE_VCAN_CLASSIC", "SocketCanVcanClassic", false}};
  for (const auto& v : kVcan) {
    const char* ifname = std::getenv(v.var);
    if (ifname == nullptr || ifname[0] == '\0') continue;
    const std::string itf = ifname;
    const bool fd = v.fd;
    specs.push_back({v.name, [itf, fd]() -> std::unique_ptr<BusPair> {
                       auto p = std::make_unique<VcanPair>(itf, fd);
                       if (!p->Open()) return nullptr;
                       return p;
                     }});
  }
  return specs;
}

}  // namespace fw::conformance
