// delay_predictor.h: fixed-delay compensation (thesis 6.2.4): the estimated state forward-
// simulated T ticks with the T commands still in flight, through the QR-based contact-consistent
// forward dynamics of Eq. 6.5-6.7 (firmware/model/contact_forward_dynamics.h).
//
//   static fw::estimation::DelayPredictor predictor;   // ~60 KB, static storage, no heap
//   predictor.Configure(config);                       // T = config.delay_ticks in [0, 8]
//   every tick: predictor.Predict(est, &predicted);    // before the ID, from the estimate
//               ... the ID and the joint stage use `predicted` ...
//               predictor.Record(sent);                // the command frame actually sent
//
// Timing (sim_host/devices/mit_actuator.h, hal/command_frame.h): with a command latency of T
// ticks, the command sent at tick k acts over [t_{k+T}, t_{k+T+1}). At tick t the commands of
// ticks t-T .. t-1 (the ring, oldest first) act over [t, t + T dt): the state this tick's
// command meets is x(t + T dt). Each predicted tick evaluates the actuator's impedance law
// tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff of that tick's command (saturated at the URDF
// effort limit), with the law implicit at the end of the step as the simulated actuators do
// (implicit_law: the (kd + dt kp) dt part goes into the mass matrix), solves Eq. 6.7 with the
// contacts of the estimate (a contact = its sole held flat: zero sole acceleration), and
// integrates semi-implicit Euler: v+ = v + dt qdd, q+ = q (+) dt v+ (configuration.h).
// A joint whose law saturates is re-solved once with its torque at the limit.
//
// Failures are never silent: Predict returns the status, leaves the uncompensated estimate in
// *out (a copy of the input), and counts the tick in stats().fallbacks; kNotReady until T
// commands have been recorded since Reset (start-up) is counted as not_ready. T = 0 copies
// the estimate (kOk).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/types.h"
#include "firmware/estimation/estimator_output.h"
#include "firmware/model/contact_forward_dynamics.h"
#include "firmware/model/robot.h"
#include "hal/command_frame.h"
#include "hal/status.h"

namespace fw::estimation {

// Largest delay the ring holds, ticks (issue 21: 8 ms at 1 kHz covers any bus we expect).
inline constexpr int kMaxDelayTicks = 8;

struct DelayPredictorConfig {
  int delay_ticks = 0;      // T, [0, kMaxDelayTicks]
  double dt_s = 1e-3;       // the tick, s (> 0)
  std::array<int, hal::kNumFeet> sole_frames{{-1, -1}};  // model frames of the 6-D contacts
  bool implicit_law = true;  // the actuators' law at the end of each step (the simulation's default)
  // Inertia added on every joint's diagonal of M, kg m^2 (>= 0): rotor / armature inertia the
  // rigid-body model lacks.
  double armature_kgm2 = 0.0;
};

// Defaults for fw::RobotModel: T = 0, dt 1 ms, soles l_sole / r_sole. kInvalidInput when the
// model lacks them.
Status MakeDefaultDelayPredictorConfig(DelayPredictorConfig* config);

struct DelayPredictorStats {
  std::uint64_t predictions = 0;     // Predict calls that returned kOk with T > 0
  std::uint64_t fallbacks = 0;       // Predict calls that failed (uncompensated estimate used)
  std::uint64_t not_ready = 0;       // of those, calls before T commands were recorded
  std::uint64_t saturated_steps = 0; // predicted ticks in which some joint law saturated
  Status last_status = Status::kNotReady;
};

class DelayPredictor {
 public:
  static constexpr int kNq = RobotModel::kNq;
  static constexpr int kNv = RobotModel::kNv;
  static constexpr int kNumJoints = RobotModel::kNumJoints;
  using ForwardDynamics = model::ContactForwardDynamics<RobotModel>;

  DelayPredictor();

  // kOk, or kInvalidInput (T outside [0, kMaxDelayTicks], dt not finite and > 0, a sole frame
  // out of range); then unconfigured (Predict returns kNotReady). Resets.
  Status Configure(const DelayPredictorConfig& config);
  // Empties the ring and zeroes the counters.
  void Reset();

  // The command frame sent this tick (after the joint stage and any blend or override).
  void Record(const hal::CommandFrame& sent);

  // *out = est with the state T ticks ahead: q, v, the pelvis's world-axes fields and the sole
  // placements replaced (measurement-derived fields are kept). kOk; kNotReady (unconfigured, or
  // fewer than T commands recorded), kInvalidInput (non-finite state), or the forward dynamics'
  // status: then *out = est (see the top).
  Status Predict(const EstimatorOutput& est, EstimatorOutput* out);

  // The same on a bare state, for tests: (q, v) advanced T ticks with the recorded commands.
  Status PredictState(const Vec<kNq>& q, const Vec<kNv>& v, ContactState contact, Vec<kNq>* q_pred,
                      Vec<kNv>* v_pred);

  const DelayPredictorConfig& config() const { return config_; }
  const DelayPredictorStats& stats() const { return stats_; }
  int recorded() const { return count_; }

 private:
  Status StepOnce(const hal::CommandFrame& cmd, ContactState contact);

  DelayPredictorConfig config_;
  bool configured_ = false;
  DelayPredictorStats stats_;
  std::array<hal::CommandFrame, kMaxDelayTicks> ring_{};
  int head_ = 0;   // next slot to write
  int count_ = 0;  // commands recorded, capped at T
  Vec<kNumJoints> effort_limit_Nm_ = Vec<kNumJoints>::Zero();
  RobotDynamics dyn_;
  ForwardDynamics fd_;
  Vec<kNq> q_ = Vec<kNq>::Zero();
  Vec<kNv> v_ = Vec<kNv>::Zero();
};

}  // namespace fw::estimation
