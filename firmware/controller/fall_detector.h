// fall_detector.h: detects that the robot is falling or has fallen, from the estimate alone:
// the pelvis tilted far from upright, the pelvis low over the feet, the support lost while the
// plan says a foot supports, or the capture point far outside the feet. A check must hold for
// confirm_ticks ticks in a row; the first confirmed reason latches until Reset.
//
// The controller runs it in every whole-body tick and, on a detection, stops (damping) and
// reports the reason; it never resumes by itself (the runtime's safety monitor latches too).
#pragma once

#include <cstdint>

#include "firmware/core/types.h"
#include "firmware/estimation/estimator_output.h"
#include "firmware/model/robot.h"
#include "firmware/robot/robot_constants.h"
#include "firmware/wbc/id_params.h"
#include "hal/status.h"

namespace fw::controller {

enum class FallReason : std::uint8_t { kNone = 0, kTilt, kLowPelvis, kSupportLost, kCapturePoint };
const char* FallReasonName(FallReason reason);

struct FallDetectorConfig {
  bool enabled = true;  // false: never detects (tests that feed synthetic falling data to the QP)
  // Pelvis z axis from the world vertical. Standing, squatting and walking stay below about
  // 0.25 rad (the simulated stand/one_foot/push runs: < 0.1 rad); 0.7 rad is 40 degrees.
  double max_tilt_rad = 0.7;
  // Pelvis height above the lower sole, as a fraction of its height when whole-body control
  // started (standing: about 0.85 m; the 10 cm squat is 0.88 of it).
  double min_height_ratio = 0.6;
  // Both feet unloaded (estimated contact: none) while the plan has a foot supporting.
  int max_unsupported_ticks = 100;  // 0.1 s at 1 kHz
  // Capture point (CoM + CoM velocity / omega, on the ground) farther than this outside the
  // box around both soles' corners (a step can still catch 0.1-0.2 m; this is far beyond).
  double max_capture_outside_m = 0.35;
  int confirm_ticks = 5;  // consecutive ticks a check must hold
  double gravity_mps2 = robot::kGravity_mps2;
};

class FallDetector {
 public:
  // kOk; kInvalidInput for non-finite or non-positive limits.
  Status Configure(const FallDetectorConfig& config, const wbc::IdParams& id_params);
  // Forgets the detection and takes the pelvis height of the next Update as the reference.
  void Reset();
  // One whole-body tick: dyn at the estimated state; support_planned when the behaviour has a
  // foot in contact. Returns the latched reason (kNone while none was confirmed).
  FallReason Update(const estimation::EstimatorOutput& est, const RobotDynamics& dyn, bool support_planned);

  FallReason reason() const { return reason_; }
  double reference_height_m() const { return reference_height_m_; }
  // The quantities of the last Update (for logs and tests).
  double tilt_rad() const { return tilt_rad_; }
  double height_m() const { return height_m_; }
  double capture_outside_m() const { return capture_outside_m_; }

 private:
  bool Confirm(bool condition, int* run) const;

  FallDetectorConfig config_;
  wbc::IdParams id_params_;
  bool configured_ = false;
  FallReason reason_ = FallReason::kNone;
  double reference_height_m_ = -1.0;
  int tilt_run_ = 0, low_run_ = 0, support_run_ = 0, capture_run_ = 0, unsupported_ticks_ = 0;
  double tilt_rad_ = 0.0, height_m_ = 0.0, capture_outside_m_ = 0.0;
};

}  // namespace fw::controller
