// plan_handoff.h: the deterministic hand-off between the 1 kHz tick and the slower CoM planner
// (DESIGN.md section 2; thesis 4.1: the planner in its own thread, the tick never waits for it).
//
//   PlanHandoff<LipmPlanner> h;  h.Configure({.latency_ticks = 20, .synchronous = true});
//   tick k:   h.Request(k, request, x0);      // kOk, or kWouldBlock while one is in flight
//   worker:   h.RunPending();                 // solves into the back buffer (synchronous: inside Request)
//   each tick: const Plan* p = h.Update(k);   // from tick k + L the new plan, if it was ready
//
// A plan requested at tick k is published at tick k + L, L = latency_ticks fixed, never earlier
// and never later: if the solve has not finished by then, the deadline is missed (counted), the
// previous plan stays active and the late result is discarded. Synchronous mode solves inside
// Request, so a run (simulation, replay) repeats bit for bit and equals a threaded run whose
// solves all met their deadline. The two plan buffers live in this object: the tick reads the
// front one, the solve writes the back one, and a publication swaps them. Cross-thread state is
// one atomic (release/acquire), no locks; the caller's worker thread (firmware/app) runs
// RunPending when WorkPending() is true. No heap; the planner workspace is a member.
#pragma once

#include <atomic>
#include <cstdint>

#include "hal/status.h"
#include "firmware/planner/com_planner.h"

namespace fw::walking {

struct HandoffConfig {
  int latency_ticks = 20;   // L: ticks from request to use (>= 1)
  bool synchronous = true;  // solve inside Request (simulation, replay)
};

struct HandoffStats {
  std::uint64_t requests = 0;      // accepted requests
  std::uint64_t published = 0;     // plans that became active
  std::uint64_t missed = 0;        // deadlines missed (previous plan kept)
  std::uint64_t failed = 0;        // solves that returned no valid plan (previous plan kept)
  std::uint64_t rejected_busy = 0; // requests refused because one was in flight
  Status last_solve_status = Status::kNotReady;
  int last_iterations = 0;
};

template <class Planner>
class PlanHandoff {
 public:
  using Plan = typename Planner::Plan;
  using State = typename decltype(Planner::model)::State;

  // kOk; kInvalidInput for latency < 1. Forgets any plan.
  Status Configure(const HandoffConfig& config) {
    if (config.latency_ticks < 1) return Status::kInvalidInput;
    config_ = config;
    Reset();
    return Status::kOk;
  }
  // No active plan, nothing in flight (call only when no worker is inside RunPending).
  void Reset() {
    state_.store(kIdle, std::memory_order_relaxed);
    front_ = 0;
    plans_[0].valid = false;
    plans_[1].valid = false;
    stats_ = HandoffStats{};
  }

  Planner& planner() { return planner_; }
  const Planner& planner() const { return planner_; }

  // Requests a plan at tick k from `request` and the initial state x0 (copied). kOk;
  // kWouldBlock when a request is still in flight or its late result not yet discarded.
  Status Request(std::uint64_t tick, const planner::PlanRequest& request, const State& x0) {
    if (state_.load(std::memory_order_acquire) != kIdle) {
      ++stats_.rejected_busy;
      return Status::kWouldBlock;
    }
    request_ = request;
    x0_ = x0;
    due_tick_ = tick + static_cast<std::uint64_t>(config_.latency_ticks);
    ++stats_.requests;
    state_.store(kRequested, std::memory_order_release);
    if (config_.synchronous) RunPending();
    return Status::kOk;
  }

  bool WorkPending() const { return state_.load(std::memory_order_acquire) == kRequested; }

  // Worker side: solves the pending request into the back buffer. Does nothing when none.
  void RunPending() {
    int expected = kRequested;
    if (!state_.compare_exchange_strong(expected, kSolving, std::memory_order_acq_rel)) return;
    planner::DdpReport report;
    solve_status_ = planner_.MakePlan(request_, x0_, plans_[1 - front_], &report);
    iterations_ = report.iterations;
    expected = kSolving;
    // Abandoned meanwhile (deadline passed): back to idle, the result is dropped.
    if (!state_.compare_exchange_strong(expected, kDone, std::memory_order_acq_rel)) {
      state_.store(kIdle, std::memory_order_release);
    }
  }

  // Tick side, once per tick: publishes a finished plan at its due tick; returns the active plan
  // (nullptr before the first).
  const Plan* Update(std::uint64_t tick) {
    const int s = state_.load(std::memory_order_acquire);
    if ((s == kRequested || s == kSolving || s == kDone) && tick >= due_tick_) {
      if (s == kDone) {
        stats_.last_solve_status = solve_status_;
        stats_.last_iterations = iterations_;
        const bool usable = (solve_status_ == Status::kOk || solve_status_ == Status::kIterationLimit) &&
                            plans_[1 - front_].valid;
        if (usable) {
          front_ = 1 - front_;
          ++stats_.published;
        } else {
          ++stats_.failed;
        }
        state_.store(kIdle, std::memory_order_release);
      } else {
        ++stats_.missed;
        // A worker that has not started never will (idle); one that is solving finds kAbandoned
        // and drops its result; one that finished just now is too late anyway. Each failed
        // exchange means the worker moved one state on, so three attempts settle it.
        int expected = s;
        for (int attempt = 0; attempt < 3; ++attempt) {
          const int next = expected == kRequested ? kIdle : (expected == kSolving ? kAbandoned : kIdle);
          if (expected == kIdle || expected == kAbandoned) break;
          if (state_.compare_exchange_strong(expected, next, std::memory_order_acq_rel)) break;
        }
      }
    }
    return active();
  }

  const Plan* active() const { return plans_[front_].valid ? &plans_[front_] : nullptr; }
  bool in_flight() const { return state_.load(std::memory_order_acquire) != kIdle; }
  // DDP iterations of the last solve (also when it is not published yet).
  int last_iterations() const { return iterations_; }
  // A solve has finished and waits for its due tick.
  bool result_ready() const { return state_.load(std::memory_order_acquire) == kDone; }
  std::uint64_t due_tick() const { return due_tick_; }
  const HandoffStats& stats() const { return stats_; }
  const HandoffConfig& config() const { return config_; }

 private:
  enum : int { kIdle = 0, kRequested, kSolving, kDone, kAbandoned };

  HandoffConfig config_;
  Planner planner_;
  Plan plans_[2];
  int front_ = 0;
  planner::PlanRequest request_;
  State x0_ = State::Zero();
  std::uint64_t due_tick_ = 0;
  Status solve_status_ = Status::kNotReady;
  int iterations_ = 0;
  std::atomic<int> state_{kIdle};
  HandoffStats stats_;
};

}  // namespace fw::walking
