// footstep_generator.h: footsteps from a velocity command (thesis 5.2.4: the next steps are
// placed relative to the current stance foot), with turning, sidestepping and the feet never
// crossing.
//
// A walking frame C sits between the feet: C0 is the stance foot moved half the nominal width
// towards the other side. Each step advances C by the command over one step time (rotation wz T
// and translation R(theta + wz T / 2) (vx, vy) T: the chord of the arc), and the swing foot goes
// to C moved half the width to its side, heading with C. Lateral motion and turning are led by
// the foot on their side: it goes half a step's worth (vy T / 2, wz T / 2) further, the other
// foot half a step less, so the trailing foot comes back to the nominal width, parallel to the
// leading one, and the leading foot opens by a full stride (2 vy T, 2 wz T); the feet never
// close beyond parallel. Start with the leading foot (PreferredFirstSwing). Every step is then
// saturated against the foot it is taken from (SaturateStep: reach, width, height, yaw,
// collision). A closing step (stop) puts the swing foot beside the stance foot at the nominal
// width.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/walking/motion_command.h"

namespace fw::walking {

struct GeneratorInput {
  VelocityCommand velocity;            // already checked (CheckVelocityCommand)
  FootPose left, right;                // current soles (world)
  FootSide first_swing = FootSide::kLeft;
  double width_m = 0.22;               // nominal lateral distance of the sole centres
  int count = 3;                       // steps wanted (1..kMaxCommandFootsteps)
  // Translation of the walking frame still allowed (m); the step that reaches it is shortened
  // and followed by a closing step, after which no more steps come. < 0: no limit.
  double remaining_distance_m = -1.0;
  bool close_after = false;            // end the list with a closing step (stop requested)
};

struct GeneratorOutput {
  FootstepList steps;
  bool closes = false;                 // the list ends with a closing step: the walk ends
  double distance_m = 0.0;             // translation of the walking frame over the steps
  std::array<double, kMaxCommandFootsteps> step_distance_m{};  // ... per step
};

// kOk; kInvalidInput (non-finite input, count out of range, width not positive, invalid limits;
// out cleared). Saturation goes to *check (its status is set to kOk).
Status GenerateFootsteps(const GeneratorInput& in, const WalkLimits& limits, GeneratorOutput* out,
                         CommandCheck* check);

// The foot that should take the first step: the one on the side of the lateral motion, else
// of the turn, else the left.
FootSide PreferredFirstSwing(const VelocityCommand& v);

// The walking frame after one step of the command (see the file comment).
FootPose AdvanceFrame(const FootPose& c, const VelocityCommand& v);

}  // namespace fw::walking
