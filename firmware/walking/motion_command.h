// motion_command.h: what a user asks the walking controller for (stand, walk with a velocity,
// walk a footstep list, stop), the robot's limits, and the checks every command passes before
// anything is executed: a non-finite or malformed command is rejected with a status (the robot
// keeps doing what it did); values beyond the limits are saturated to them and counted.
//
//   MotionCommand cmd;  cmd.kind = MotionKind::kWalkVelocity;  cmd.velocity.vx_mps = 0.4;
//   CommandCheck check;
//   Status s = CheckVelocityCommand(cmd.velocity, limits, &cmd.velocity, &check);
//   // s == kOk: cmd.velocity is within the limits; check.saturated says what was clamped.
//
// Footstep lists are checked step by step in the frame of the foot each step is taken from
// (the previous footstep of the other side, or the current foot for the first): forward/back
// reach, lateral width, height change and relative yaw are boxed, and the swing foot's sole
// rectangle is pushed sideways until it clears the stance sole by the collision margin, so the
// feet never cross or touch. The chain continues from the saturated step.
#pragma once

#include <cstdint>

#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/walking/foot_pose.h"

namespace fw::walking {

enum class MotionKind : std::uint8_t {
  kNone = 0,       // no command (the controller stands)
  kStand,          // stand (as kStop when walking)
  kWalkVelocity,   // walk with VelocityCommand until told otherwise (or distance_m)
  kWalkFootsteps,  // walk the footstep list, then stand
  kStop,           // finish the step in progress, close the feet, stand
};
const char* MotionKindName(MotionKind kind);

// Walking velocity in the frame of the robot's heading: forward vx, left vy, turn wz (left
// positive). step_time_s: the time of one step (touchdown to touchdown); 0 = the default.
struct VelocityCommand {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double wz_radps = 0.0;
  double step_time_s = 0.0;
};

// One footstep of a list: sole centre (world, m; z = ground height), heading, which foot, and the
// step time up to its touchdown (0 = the default).
struct FootstepTarget {
  FootPose pose;
  FootSide side = FootSide::kLeft;
  double duration_s = 0.0;
};

inline constexpr std::size_t kMaxCommandFootsteps = 64;
using FootstepList = FixedVector<FootstepTarget, kMaxCommandFootsteps>;

struct MotionCommand {
  MotionKind kind = MotionKind::kNone;
  VelocityCommand velocity;       // kWalkVelocity
  double distance_m = 0.0;        // kWalkVelocity: stop after this distance (m); 0 = no limit
  FootstepList footsteps;         // kWalkFootsteps
};

// The robot's limits (defaults for the Atlas-class model, fw::RobotModel; evidence in
// firmware/walking/README.md: the thesis's 0.8 m / 0.7 s steps and 0.2 m stairs, the hip-yaw
// joint range -0.17..0.79 rad, the foot 0.26 x 0.134 m).
struct WalkLimits {
  // Velocity commands.
  double max_forward_mps = 1.5;
  double max_backward_mps = 0.3;
  double max_lateral_mps = 0.3;
  double max_turn_radps = 0.6;
  // Step time (touchdown to touchdown), s.
  double min_step_time_s = 0.5;
  double max_step_time_s = 2.0;
  // One step relative to the stance foot (its frame: x forward, y towards the swing side).
  double max_step_forward_m = 0.85;
  double max_step_backward_m = 0.35;
  double max_step_width_m = 0.55;     // lateral distance of the sole centres
  double max_step_up_m = 0.25;
  double max_step_down_m = 0.25;
  double max_yaw_outward_rad = 0.50;  // swing toe turned away from the stance foot
  double max_yaw_inward_rad = 0.25;   // ... towards it
  // Foot-to-foot collision: sole half sizes (m) and the gap kept between the soles.
  double sole_half_length_m = 0.13;
  double sole_half_width_m = 0.067;
  double collision_margin_m = 0.03;
};

// kOk when every limit is finite, positive and consistent (min < max).
Status ValidateWalkLimits(const WalkLimits& limits);

// What a check clamped, bits of CommandCheck::saturated.
enum SaturationFlag : std::uint32_t {
  kSatForwardSpeed = 1u << 0,
  kSatLateralSpeed = 1u << 1,
  kSatTurnRate = 1u << 2,
  kSatStepTime = 1u << 3,
  kSatStepForward = 1u << 4,   // reach forward or backward
  kSatStepWidth = 1u << 5,     // too wide
  kSatCollision = 1u << 6,     // too narrow: pushed out to clear the stance foot
  kSatStepHeight = 1u << 7,
  kSatStepYaw = 1u << 8,
};
// Comma-separated names of the set flags into buf (never overflows; "none" for 0).
void FormatSaturation(std::uint32_t flags, char* buf, std::size_t size);

// Why a command was rejected (kInvalidInput), for messages.
enum class CommandError : std::uint8_t {
  kNone = 0,
  kNonFinite,         // a NaN or infinity
  kNegativeTime,      // a step time below zero
  kEmptyList,         // a footstep list without steps
  kSameSideTwice,     // two consecutive steps of one foot
  kBadSide,           // a side that is neither left nor right
  kBadLimits,         // the limits themselves are invalid
};
const char* CommandErrorName(CommandError e);

struct CommandCheck {
  Status status = Status::kNotReady;
  CommandError error = CommandError::kNone;
  int error_index = -1;           // footstep index of the error (-1: not a footstep)
  std::uint32_t saturated = 0;    // SaturationFlag bits
  int saturated_values = 0;       // how many values were clamped
};

// Step time: 0 means default_step_time_s; otherwise clamped into the limits.
// Returns the time used; flags kSatStepTime when clamped.
double SaturateStepTime(double step_time_s, double default_step_time_s, const WalkLimits& limits, CommandCheck* check);

// Velocity command. kOk and *out the saturated command (step_time_s resolved against
// default_step_time_s); kInvalidInput (non-finite or negative step time, or invalid limits) and
// *out untouched. out may alias in.
Status CheckVelocityCommand(const VelocityCommand& in, const WalkLimits& limits, double default_step_time_s,
                            VelocityCommand* out, CommandCheck* check);

// One step of `swing` side taken from the stance foot pose: saturated in the stance frame as the
// file comment says. Returns the saturated pose and adds to *check.
FootPose SaturateStep(const FootPose& stance, FootSide swing, const FootPose& step, const WalkLimits& limits,
                      CommandCheck* check);

// Footstep list walked from the current feet (left, right). The first step may be of either
// foot; sides must alternate. kOk and *out the saturated list (durations resolved against
// default_step_time_s); kInvalidInput with check->error / error_index and *out untouched.
// out must not alias in.
Status CheckFootstepList(const FootstepList& in, const FootPose& left, const FootPose& right, const WalkLimits& limits,
                         double default_step_time_s, FootstepList* out, CommandCheck* check);

}  // namespace fw::walking
