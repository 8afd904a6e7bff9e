// summary_kv.h: the machine-readable summary of a `sim` run (`--summary-kv`): one line
// "sim-kv: key=value key=value ..." for sweeps (tools/sweep/), and the push-recovery figures
// it reports, measured on the plant's ground truth while the run ticks.
#pragma once

#include <string>

#include "sim_host/lockstep_runner.h"
#include "sim_host/run_verdict.h"
#include "sim_host/sim_options.h"

namespace fw::sim {

// Push recovery after the first --push, by the criterion of issue 6 (tools/push_sweep judges
// its trials with this class too): no fall (pelvis below 60 % of its start height), no step (a
// sole moves less than 1 cm), no fallback from whole-body control, and the pelvis back within
// 2 cm (horizontal) of its pre-push position within 3 s and staying there to the end of the
// run. tests/tools/sweep checks that the sweep and push_sweep give the same numbers.
class PushRecoveryMonitor {
 public:
  static constexpr double kBackWithin_m = 0.02;
  static constexpr double kBackBy_s = 3.0;
  static constexpr double kStepLimit_m = 0.01;
  static constexpr double kFallHeightFraction = 0.6;

  // Call after Init, before the first Tick; push_t_s is the start of the push judged.
  PushRecoveryMonitor(const LockstepRunner& runner, double push_t_s);
  // Call after every Tick.
  void Observe(const LockstepRunner& runner);

  double push_t_s() const { return push_t_s_; }
  double max_pelvis_dev_m() const { return max_dev_m_; }
  double max_sole_move_m() const { return max_sole_m_; }
  bool fell() const { return fell_; }
  bool stepped() const { return max_sole_m_ > kStepLimit_m; }
  // Time after the push start when the pelvis came back for good, s; -1 when it did not.
  double recover_time_s() const { return back_since_s_ >= 0.0 ? back_since_s_ - push_t_s_ : -1.0; }
  // The standing criterion (issue 6): no fall, no step, no fallback (the controller left
  // whole-body control), the pelvis back within kBackWithin_m by kBackBy_s after the push.
  bool RecoveredStanding(bool fallback) const {
    return !fell_ && !stepped() && !fallback && recover_time_s() >= 0.0 && recover_time_s() <= kBackBy_s;
  }

 private:
  double push_t_s_ = 0.0;
  int pelvis_ = -1;
  int soles_[2] = {-1, -1};
  double z0_m_ = 0.0;
  Vec2 pelvis0_ = Vec2::Zero();
  Vec3 sole0_[2] = {Vec3::Zero(), Vec3::Zero()};
  double max_dev_m_ = 0.0, max_sole_m_ = 0.0;
  bool fell_ = false;
  double back_since_s_ = -1.0;
};

// The outcome's one-word name: standing, floating, fell, left_the_ground, drifted (and walked
// for a walk that took steps).
const char* OutcomeKey(Outcome outcome);

// The "sim-kv: ..." line (no newline). Keys and units are listed in sim_host/README.md; wall_s
// and cpu_s are the only ones that differ between two runs of the same command. push (may be
// null) adds the push_* keys.
std::string SummaryKvLine(const SimOptions& options, const LockstepRunner& runner, const Verdict& verdict,
                          const PushRecoveryMonitor* push, double wall_s, double cpu_s);

}  // namespace fw::sim
