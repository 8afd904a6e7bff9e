// value_samples.h: nominal CoM states and value Hessians sampled from a DDP plan along the next
// stance, the terminal information the foot placement and step timing QPs track (Eq. 5.3, 6.1).
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/planner/lipm_model.h"
#include "firmware/planner/nominal_plan.h"
#include "firmware/planner/point_mass_model.h"

namespace fw::middle {

// Thesis 5.2.1: "five equally timed X* and V are sampled in Eq. 5.3".
inline constexpr int kNumValueSamples = 5;

// Horizontal CoM state order everywhere in the middle level: (x, y, xd, yd) [m, m/s], world.
struct ValueSamples {
  std::array<double, kNumValueSamples> t_after_liftoff_s{};  // T_i = i T / 5, i = 1..5
  std::array<Vec4, kNumValueSamples> x_nom{};                // X*_{T_i}: nominal (x, y, xd, yd)
  std::array<Mat4, kNumValueSamples> vxx{};                  // V_{T_i}: value Hessian, that order
};

// Samples a LIPM plan at liftoff_s + i stance_s / 5 (absolute plan times). Returns kOk,
// kNotReady (invalid plan) or kInvalidInput (non-finite times, stance_s <= 0; out untouched).
Status SampleLipmPlan(const planner::NominalPlan<planner::LipmModel>& plan, double liftoff_s,
                      double stance_s, ValueSamples& out);
// Same from a 3D point-mass plan: its (x, y, xd, yd) sub-state (indices 0, 1, 3, 4) and the
// matching 4x4 block of V_xx (the height and vertical velocity are taken as nominal).
Status SamplePointMassPlan(const planner::NominalPlan<planner::PointMassModel>& plan,
                           double liftoff_s, double stance_s, ValueSamples& out);

}  // namespace fw::middle
