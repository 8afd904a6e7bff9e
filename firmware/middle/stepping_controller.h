// stepping_controller.h: the combined middle level for walking: stance CoP from the DDP policy
// bounded by the foot, plus the next foothold and touchdown time (thesis 5.2, 6.1.1).
#pragma once

#include <cstdint>

#include "firmware/robot/robot_constants.h"
#include "hal/status.h"
#include "firmware/middle/step_timing.h"
#include "firmware/middle/value_samples.h"
#include "firmware/planner/footstep.h"
#include "firmware/planner/lipm_model.h"
#include "firmware/planner/nominal_plan.h"

namespace fw::middle {

enum class SteppingStrategy : std::uint8_t {
  kPlacementOnly,       // Ch. 5: fixed timing, foot placement QP
  kTimingOnly,          // 6.1.1: touchdown time only, foothold p* (projected into the region)
  kPlacementAndTiming,  // 6.1.1: both
};

struct SteppingConfig {
  SteppingStrategy strategy = SteppingStrategy::kPlacementAndTiming;
  SteppingRegion region{};
  double placement_weight = 1.0;        // w of Eq. 5.3 / 6.1
  double timing_window_s = 0.05;        // 6.1.1: t in [t_prev - 0.05, t_prev + 0.05]
  double timing_cap_s = 2.0;            // 6.1.1: ... and within [0, 2] s
  Vec2 foot_half_size_m = Vec2(0.12, 0.04);  // stance CoP bounds (5.2.2), foot frame
  double double_support_s = 0.0;
  double omega_radps = robot::kNominalOmega_radps;  // sqrt(9.81 / 0.88)
};

struct SteppingInput {
  double now_s = 0.0;
  Vec4 com = Vec4::Zero();               // (x, y, xd, yd) estimate [m, m/s]
  planner::Footstep stance{};            // the actual stance foot
  Vec2 planned_next_xy_m = Vec2::Zero(); // p*: the plan's next foothold
  double planned_touchdown_s = 0.0;      // the plan's touchdown time of the current swing [s]
  double next_stance_s = 0.5;            // the plan's duration of the next stance [s]
  const planner::NominalPlan<planner::LipmModel>* plan = nullptr;  // replanned at touchdowns
};

struct SteppingCommand {
  Vec2 cop_xy_m = Vec2::Zero();       // stance CoP command (DDP policy, clamped to the foot;
                                      // past the planned touchdown: the policy at its instant)
  bool cop_saturated = false;         // the policy's CoP was outside the foot
  Vec2 foot_xy_m = Vec2::Zero();      // next foothold
  double time_to_touchdown_s = 0.0;   // remaining swing time
  double touchdown_s = 0.0;           // absolute touchdown time
  FootPlacementOutput placement;      // details of the chosen foothold
};

// Statuses: kOk; kNotReady (no or invalid plan, no swing begun); kInvalidInput (non-finite
// input); statuses of the step timing search. Safe command on failure: the CoP at the foot
// centre, p* projected into the region, the nominal touchdown time.
class SteppingController {
 public:
  SteppingConfig config{};

  // Starts a swing at now_s whose nominal remaining duration is time_to_touchdown_s (t_prev of
  // 6.1.1 at the beginning of the swing is the nominal cycle time).
  void BeginSwing(double now_s, double time_to_touchdown_s);
  Status Update(const SteppingInput& in, SteppingCommand& out);

 private:
  StepTimingOptimizer timing_;
  ValueSamples samples_{};
  StepTimingInput timing_in_{};
  StepTimingOutput timing_out_{};
  double touchdown_prev_s_ = 0.0;  // absolute touchdown time of the previous optimum
  bool swing_started_ = false;
};

}  // namespace fw::middle
