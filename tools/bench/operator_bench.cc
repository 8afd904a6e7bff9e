// operator_bench.cc: the operator channel's cost per control cycle (OperatorChannel::Poll with an
// in-memory link and a do-nothing target): idle (no datagram), one heartbeat, and the flood bound
// (kMaxDatagramsPerCycle largest datagrams with a bad tag, each a full HMAC-SHA256 over 808 bytes),
// next to BM_BaselineCholesky48 so the ratio can be read from one run.
#include <benchmark/benchmark.h>

#include <array>

#include "firmware/operator/operator_channel.h"
#include "tools/bench/baseline_cholesky48.h"

namespace {

using fw::op::Command;
using fw::op::MessageType;

class BenchLink final : public fw::hal::OperatorLink {
 public:
  fw::Status Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) override {
    if (pending == 0 || len > cap) return fw::Status::kWouldBlock;
    --pending;
    for (std::size_t i = 0; i < len; ++i) buf[i] = bytes[i];
    *n = len;
    return fw::Status::kOk;
  }
  fw::Status Send(const std::uint8_t*, std::size_t) override { return fw::Status::kOk; }
  fw::hal::OperatorLinkCounters Counters() const override { return {}; }
  std::array<std::uint8_t, fw::op::kMaxMessageBytes> bytes{};
  std::size_t len = 0;
  int pending = 0;
};

class NullTarget final : public fw::op::OperatorTarget {
 public:
  fw::Status Walk(const fw::walking::MotionCommand&, fw::walking::CommandCheck*) override { return fw::Status::kOk; }
  fw::Status Reach(const fw::op::ReachTarget&, double) override { return fw::Status::kOk; }
  fw::Status HoldStill(double) override { return fw::Status::kOk; }
  void Restart() override {}
  void Summarise(fw::op::StatusReport*) const override {}
};

fw::op::HmacKey Key(std::uint8_t fill) {
  std::array<std::uint8_t, 32> k{};
  k.fill(fill);
  fw::op::HmacKey key;
  fw::IgnoreStatus(key.Set(k.data(), k.size()), "32 bytes");
  return key;
}

// mode 0: idle; 1: one valid heartbeat per cycle; 2: the flood bound (8 bad-tag footstep lists).
void Run(benchmark::State& state, int mode) {
  static BenchLink link;
  static NullTarget target;
  static fw::op::OperatorChannel ch;
  fw::op::ChannelConfig c;
  c.key = Key(1);
  c.status_period_cycles = 0;  // the status is timed apart: it is sent once per period, not per cycle
  fw::IgnoreStatus(ch.Configure(c, &link, &target), "valid");
  Command cmd;
  cmd.type = mode == 2 ? MessageType::kFootsteps : MessageType::kHeartbeat;
  cmd.num_steps = 16;
  std::uint64_t cycle = 1;
  for (auto _ : state) {
    if (mode == 1) {
      state.PauseTiming();  // the encoding is the operator's work, not the robot's
      cmd.seq = cycle;
      fw::IgnoreStatus(fw::op::EncodeCommand(cmd, c.key, link.bytes.data(), link.bytes.size(), &link.len), "valid");
      link.pending = 1;
      state.ResumeTiming();
    } else if (mode == 2) {
      state.PauseTiming();
      cmd.seq = cycle;
      fw::IgnoreStatus(fw::op::EncodeCommand(cmd, Key(2), link.bytes.data(), link.bytes.size(), &link.len), "valid");
      link.pending = static_cast<int>(fw::op::kMaxDatagramsPerCycle) + 1;
      state.ResumeTiming();
    }
    ch.Poll(cycle, static_cast<fw::hal::TimeNs>(cycle) * 1000000, {});
    ++cycle;
  }
  state.counters["datagrams_per_cycle"] =
      benchmark::Counter(static_cast<double>(ch.stats().datagrams) / static_cast<double>(cycle - 1));
}

void BM_OperatorPollIdle(benchmark::State& s) { Run(s, 0); }
void BM_OperatorPollHeartbeat(benchmark::State& s) { Run(s, 1); }
void BM_OperatorPollFloodBound(benchmark::State& s) { Run(s, 2); }

}  // namespace

BENCHMARK(BM_OperatorPollIdle);
BENCHMARK(BM_OperatorPollHeartbeat);
BENCHMARK(BM_OperatorPollFloodBound);
BENCHMARK(BM_BaselineCholesky48);
BENCHMARK_MAIN();
