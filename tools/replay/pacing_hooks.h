// pacing_hooks.h: fw-replay's wall-clock pacing between ticks (the replay must not depend on
// it): a fixed pause, plus a pseudo-random extra pause in [0, jitter_us] drawn from the seed.
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

#include "firmware/app/replay_loop.h"

namespace fw::replay {

class PacingHooks final : public app::ReplayHooks {
 public:
  PacingHooks(std::uint32_t pace_us, std::uint32_t jitter_us, std::uint64_t seed)
      : pace_us_(pace_us), jitter_us_(jitter_us), rng_(seed) {}
  void BeforeTick(const app::TickRecord&) override {}
  void AfterTick(const app::TickRecord&, Status, const hal::CommandFrame&) override {
    std::uint64_t us = pace_us_;
    if (jitter_us_ > 0) us += SplitMix() % (static_cast<std::uint64_t>(jitter_us_) + 1);
    if (us > 0) std::this_thread::sleep_for(std::chrono::microseconds(us));
  }

 private:
  std::uint64_t SplitMix() {
    std::uint64_t z = (rng_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint32_t pace_us_, jitter_us_;
  std::uint64_t rng_;
};

}  // namespace fw::replay
