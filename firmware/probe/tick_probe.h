// tick_probe.h: optional timing marks at component boundaries of the controller tick (off by
// default; the timing tools and fw-robot's benchmark mode install a sink).
//
// A component wraps its work in `probe::Scope s(probe::Component::kQpSolve);` (or the code that
// calls it does, from the outside) and reports iteration counts with `probe::Count(...)`.
// Without a sink a mark costs one load and one branch; with one, the sink sees Enter/Leave in
// properly nested order and the counters. A sink must not change what the controller computes:
// the marks are observation only, so a tick gives the same outputs with or without a sink.
#pragma once

#include <cstdint>

namespace fw::probe {

// Components of one tick (thesis hierarchy, DESIGN.md section 2). kTick is the whole
// Controller::Step; the others nest inside it in any order.
enum class Component : std::uint8_t {
  kTick = 0,
  kEstimator,     // state estimation (pelvis KF, contact state, filters)
  kModelTerms,    // kinematics and dynamics terms (M, h, Jacobians, CoM, CMM)
  kCostAssembly,  // whole-body QP cost and constraint assembly
  kQpSolve,       // the whole-body QP solve
  kPlanner,       // high level (DDP)
  kMiddleLevel,   // middle level QPs (foot placement, flywheel, step timing)
  kJointLaw,      // joint servo law and command conversion
  kBehaviour,     // behaviour / state machine (the hold-posture controller today)
  kInverseKinematics,  // the QP inverse kinematics of the manipulation controller (thesis 3.6)
  kCount
};
inline constexpr int kNumComponents = static_cast<int>(Component::kCount);

// Counted quantities of one tick (the iterative methods' iteration counts).
enum class Counter : std::uint8_t {
  kQpIterations = 0,    // active-set changes of the whole-body QP
  kDdpIterations,       // DDP iterations of a replan
  kMiddleQpIterations,  // active-set changes of the middle-level QPs
  kIkQpIterations,      // active-set changes of the IK QP
  kCount
};
inline constexpr int kNumCounters = static_cast<int>(Counter::kCount);

// Short names used in reports and budget files ("qp_solve", "ddp_iterations", ...).
const char* ComponentName(Component c);
const char* CounterName(Counter c);

class Sink {
 public:
  virtual void Enter(Component c) = 0;
  virtual void Leave(Component c) = 0;
  virtual void Count(Counter c, int value) = 0;

 protected:
  Sink() = default;
  Sink(const Sink&) = default;
  Sink& operator=(const Sink&) = default;
  ~Sink() = default;
};

namespace detail {
inline Sink* g_sink = nullptr;
}  // namespace detail

// Installs the sink (nullptr: marks off). Not thread-safe: install before the loop starts.
inline void SetSink(Sink* sink) { detail::g_sink = sink; }
inline Sink* CurrentSink() { return detail::g_sink; }

// Marks [construction, destruction) as component c.
class Scope {
 public:
  explicit Scope(Component c) : c_(c), sink_(detail::g_sink) {
    if (sink_ != nullptr) sink_->Enter(c_);
  }
  ~Scope() {
    if (sink_ != nullptr) sink_->Leave(c_);
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Component c_;
  Sink* sink_;
};

inline void Count(Counter c, int value) {
  if (detail::g_sink != nullptr) detail::g_sink->Count(c, value);
}

}  // namespace fw::probe
