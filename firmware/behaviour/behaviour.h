// behaviour.h: the slot where whole-body behaviours (stand, walk, manipulate, ...) plug into the
// controller: each turns the estimate (and its own motion command) into the ID QP's targets.
//
// The controller (firmware/controller/controller.h) owns one statically allocated instance of
// every behaviour and a pointer to the active one; it owns the mode logic around them (start-up
// hold, hand-over into whole-body control, fallbacks) and the hand-overs between behaviours.
// A behaviour never touches the QP, the joint law or a device: it only writes IdTargets.
//
//   Start(ctx)        when it becomes active: capture references from the current estimate
//   Step(ctx, &t)     every whole-body tick while active: this tick's targets
#pragma once

#include "firmware/estimation/estimator_output.h"
#include "firmware/model/robot.h"
#include "firmware/probe/tick_probe.h"
#include "firmware/wbc/id_targets.h"
#include "hal/status.h"

namespace fw::behaviour {

// What a behaviour sees in a tick. `dyn` is updated at the estimated state (est.q, est.v);
// `probe` is the controller's, for the behaviour's own stages (planner, middle level).
struct BehaviourContext {
  const RobotDynamics& dyn;
  const estimation::EstimatorOutput& est;
  double t_s;  // controller time, s
  const probe::Probe& probe;
};

class WholeBodyBehaviour {
 public:
  // Short lower-case name for logs and summaries ("stand", "walk", ...).
  virtual const char* name() const = 0;
  // Becomes active at ctx.t_s. kOk, or the reason it cannot start (the controller then keeps
  // the previous behaviour, or the hold posture).
  virtual Status Start(const BehaviourContext& ctx) = 0;
  // Targets of this tick (always complete and finite, whatever the status). kOk, or a status
  // the controller counts and reports (it may fall back).
  virtual Status Step(const BehaviourContext& ctx, wbc::IdTargets* targets) = 0;

 protected:
  WholeBodyBehaviour() = default;
  WholeBodyBehaviour(const WholeBodyBehaviour&) = default;
  WholeBodyBehaviour& operator=(const WholeBodyBehaviour&) = default;
  ~WholeBodyBehaviour() = default;
};

}  // namespace fw::behaviour
