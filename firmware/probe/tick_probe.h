// tick_probe.h: optional timing marks at component boundaries of the controller tick (off by
// default; the timing tools and fw-robot's benchmark mode give the controller's probe a sink).
//
// The controller wraps each stage of its tick in `probe::Scope s(probe_, Component::kQpSolve);`
// and reports iteration counts with `probe_.Count(...)`; a behaviour marks its own stages
// (planner, middle level) on the probe it is handed. Without a sink a mark costs one load and
// one branch; with one, the sink sees Enter/Leave in properly nested order and the counters. A sink must not change what the controller computes:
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
  kCount
};
inline constexpr int kNumComponents = static_cast<int>(Component::kCount);

// Counted quantities of one tick (the iterative methods' iteration counts).
enum class Counter : std::uint8_t {
  kQpIterations = 0,    // active-set changes of the whole-body QP
  kDdpIterations,       // DDP iterations of a replan
  kMiddleQpIterations,  // active-set changes of the middle-level QPs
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

// The controller's probe: where its marks go (no sink: marks off, one load and one branch
// each). Owned by the controller (fw::controller::Controller::probe()), not a global; code that
// runs outside a controller (per-call planner benchmarks) holds its own.
class Probe {
 public:
  void set_sink(Sink* sink) { sink_ = sink; }
  Sink* sink() const { return sink_; }
  void Enter(Component c) const {
    if (sink_ != nullptr) sink_->Enter(c);
  }
  void Leave(Component c) const {
    if (sink_ != nullptr) sink_->Leave(c);
  }
  void Count(Counter c, int value) const {
    if (sink_ != nullptr) sink_->Count(c, value);
  }

 private:
  Sink* sink_ = nullptr;
};

// Marks [construction, destruction) as component c on `probe`.
class Scope {
 public:
  Scope(const Probe& probe, Component c) : c_(c), sink_(probe.sink()) {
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

}  // namespace fw::probe
