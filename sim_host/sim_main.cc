// sim_main.cc: the `sim` program: parses options, runs the lockstep simulation headless, prints
// progress and a summary.
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "drivers/wiring.h"
#include "firmware/app/robot_runtime.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/replay_writer.h"
#include "sim_host/run_verdict.h"
#include "sim_host/sim_options.h"
#include "sim_host/summary_kv.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of this process, s (the run is single-threaded: this is its time on one core).
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  fw::sim::SimOptions options;
  std::string error, help;
  const int parsed = fw::sim::ParseSimArgs(argc, argv, &options, &error, &help);
  if (parsed == 1) {
    std::fputs(help.c_str(), stdout);
    return 0;
  }
  if (parsed < 0) {
    std::fprintf(stderr, "sim: %s\n", error.c_str());
    return 2;
  }
  fw::sim::LockstepRunner runner;
  if (!runner.Init(options, &error)) {
    std::fprintf(stderr, "sim: %s\n", error.c_str());
    return runner.init_usage_error() ? 2 : 1;
  }
  fw::sim::ReplayWriter replay;  // --replay-out
  if (!options.replay_path.empty() && !replay.Open(options.replay_path, runner, options, &error)) {
    std::fprintf(stderr, "sim: %s\n", error.c_str());
    return 1;
  }
  std::printf("sim: scenario %s on %s, %.3g s, seed %llu, %zu joints, %.2f kg, %.0f Hz control, %d physics step%s/tick%s%s\n",
              options.scenario.c_str(), options.terrain.c_str(), runner.duration_s(), static_cast<unsigned long long>(options.seed),
              runner.num_joints(), runner.robot().total_mass_kg(), options.rate_Hz, options.substeps,
              options.substeps > 1 ? "s" : "", options.realtime ? ", real time" : "",
              options.log_path.empty() ? "" : (", log " + options.log_path).c_str());
  std::fflush(stdout);

  std::unique_ptr<fw::sim::PushRecoveryMonitor> push_monitor;  // --summary-kv with a --push
  if (options.summary_kv && !options.pushes.empty()) {
    push_monitor = std::make_unique<fw::sim::PushRecoveryMonitor>(runner, options.pushes.front().t_s);
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  const Clock::time_point start = Clock::now();
  const double cpu_start = CpuSeconds();
  double next_report_s = 1.0;
  while (!runner.finished()) {
    runner.Tick();
    replay.AfterTick(runner);
    if (push_monitor) push_monitor->Observe(runner);
    const double t = runner.time_s();
    if (options.realtime) {
      std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
    }
    if (!options.quiet && (t + 1e-9 >= next_report_s || runner.finished())) {
      const double wall = Seconds(Clock::now() - start);
      std::fprintf(stderr, "%s  sim t = %6.2f / %.2f s   real-time factor %6.1fx%s", tty ? "\r" : "", t,
                   runner.duration_s(), wall > 0 ? t / wall : 0.0, tty ? "" : "\n");
      next_report_s += 1.0;
    }
  }
  const double wall = Seconds(Clock::now() - start);
  const double cpu = CpuSeconds() - cpu_start;
  if (!options.quiet && tty) std::fputc('\n', stderr);
  if (!runner.Finish(&error) || !replay.Close(&error)) {
    std::fprintf(stderr, "sim: %s\n", error.c_str());
    return 1;
  }

  const fw::sim::RunStats& s = runner.stats();
  const double rtf = wall > 0 ? runner.time_s() / wall : 0.0;
  const double rtf_cpu = cpu > 0 ? runner.time_s() / cpu : 0.0;
  std::printf("sim: done: %.3f s simulated in %.2f s wall (%.2f s CPU), real-time factor %.1fx (%.1fx per CPU second)\n",
              runner.time_s(), wall, cpu, rtf, rtf_cpu);
  std::printf("  pelvis height: start %.4f m, min %.4f, max %.4f, max deviation %.1f mm\n", s.pelvis_z_start_m,
              s.pelvis_z_min_m, s.pelvis_z_max_m, 1e3 * s.max_pelvis_dev_m);
  if (s.limit_hit_ticks == 0) {
    std::printf("  joint limits: none reached (margin %.3f rad)\n", fw::sim::LockstepRunner::kLimitMargin_rad);
  } else {
    std::printf("  joint limits: reached in %lld ticks, first %s at t = %.3f s\n",
                static_cast<long long>(s.limit_hit_ticks), s.first_limit_joint.c_str(), s.first_limit_t_s);
  }
  const fw::app::RobotRuntime& rt = runner.runtime();
  const fw::app::RuntimeStats& rs = rt.stats();
  std::printf("  firmware: hold-posture phase %d, %lld stale joint samples; runtime %s, motors enabled at cycle %llu, "
              "%llu controller / %llu receive / %llu send errors\n",
              static_cast<int>(runner.behaviour().phase()), static_cast<long long>(s.stale_joint_samples),
              fw::app::StartupStateName(rt.startup_state()), static_cast<unsigned long long>(rs.start_cycle),
              static_cast<unsigned long long>(rs.controller_errors), static_cast<unsigned long long>(rs.receive_errors),
              static_cast<unsigned long long>(rs.send_errors));
  const fw::app::TripInfo& trip = rt.safety().trip();
  if (rt.safety().tripped()) {
    std::printf("  safety: trips=1 first_trip_t=%.3f reason=%s index=%d, damping for %llu cycles from cycle %llu\n",
                static_cast<double>(trip.cycle) / runner.config().loop.rate_hz, fw::app::TripReasonName(trip.reason),
                trip.index, static_cast<unsigned long long>(rs.damping_cycles),
                static_cast<unsigned long long>(rs.first_damping_cycle));
  } else {
    std::printf("  safety: trips=0\n");
  }
  if (!options.faults.empty()) {
    std::printf("  faults: %zu given, %d switches, %d on at the end\n", options.faults.size(), runner.faults().switches(),
                runner.faults().active());
  }
  if (fw::sim::IsBalanceScenario(options.scenario)) {
    const fw::controller::Controller& c = runner.controller();
    const fw::controller::ControllerStats& cs = c.stats();
    std::printf("  controller: mode %s (whole-body control from t = %.3f s), %llu QP ticks, %llu QP failures "
                "(max %d in a row), %u fallbacks%s, force compensation %s\n",
                fw::controller::ControllerModeName(c.mode()), cs.handover_t_s,
                static_cast<unsigned long long>(cs.wbc_ticks), static_cast<unsigned long long>(cs.qp_failure_ticks),
                cs.max_consecutive_qp_failures, cs.fallbacks,
                cs.fallbacks ? (" (first at t = " + std::to_string(cs.fallback_t_s) + " s)").c_str() : "",
                options.force_compensation ? "on" : "off");
    if (cs.stop_reason != fw::controller::FallReason::kNone) {
      std::printf("  fall detector: %s at t = %.3f s (the controller stopped into damping)\n",
                  fw::controller::FallReasonName(cs.stop_reason), cs.stop_t_s);
    }
    if (cs.foot_sensor_stop_t_s >= 0.0) {
      std::printf("  foot F/T fault: the walk was stopped at t = %.3f s\n", cs.foot_sensor_stop_t_s);
    }
    const fw::estimation::EstimatorHealth& h = c.estimate().health;
    std::printf("  estimator: %llu invalid / %llu stale ticks; samples rejected: %llu implausible joint, %llu "
                "implausible IMU, %llu frozen IMU, %llu frozen foot F/T\n",
                static_cast<unsigned long long>(h.invalid_input_ticks), static_cast<unsigned long long>(h.stale_ticks),
                static_cast<unsigned long long>(h.implausible_joint_samples),
                static_cast<unsigned long long>(h.implausible_imu_samples),
                static_cast<unsigned long long>(h.frozen_imu_samples),
                static_cast<unsigned long long>(h.frozen_foot_samples));
    if (options.delay_comp) {
      const fw::estimation::DelayPredictorStats& ds = c.delay_predictor().stats();
      std::printf("  delay compensation: T = %d ticks (actuator latency %d), %llu predictions, %llu fallbacks to the "
                  "uncompensated estimate (%llu before T commands were sent), %llu saturated predicted ticks, last %s\n",
                  options.delay_comp_ticks, options.latency_ticks, static_cast<unsigned long long>(ds.predictions),
                  static_cast<unsigned long long>(ds.fallbacks), static_cast<unsigned long long>(ds.not_ready),
                  static_cast<unsigned long long>(ds.saturated_steps), fw::StatusName(ds.last_status));
    }
  }
  if (runner.controller().config().recovery.enabled) {
    const fw::controller::RecoveryStats& r = runner.controller().recovery_stats();
    std::printf("  recovery steps: %u triggers, %u started (%u footsteps planned, %u taken), %u back to standing, "
                "%u failures (last %s), largest capture-point excursion %.3f m, now %s; last trigger at t = %.3f s, capture point (%.3f, %.3f) m, "
                "first footstep (%.3f, %.3f) m\n",
                r.triggers, r.started, r.steps_planned, runner.controller().walking().gait().counters().steps, r.completed,
                r.failures, fw::StatusName(r.last_status), r.max_excursion_m,
                runner.controller().active_behaviour().name(), r.last_trigger_t_s, r.last_capture_xy_m.x(),
                r.last_capture_xy_m.y(), r.last_first_step_xy_m.x(), r.last_first_step_xy_m.y());
  }
  if (runner.manipulation_scenario() != nullptr) std::fputs(runner.manipulation_scenario()->Summary().c_str(), stdout);
  if (const fw::app::OperatorStack* op = runner.operator_stack()) {
    fw::app::WriteOperatorReport(stdout, op->channel, op->link.Counters());
  }
  std::printf("  bus load (worst-case frame times, measured):");
  const fw::drivers::Wiring w = runner.config().wiring();
  for (std::size_t b = 0; b < s.num_buses; ++b) std::printf(" %s %.1f%%", w.buses[b].name, 100.0 * s.bus_load[b]);
  std::printf("\n");
  if (!options.pushes.empty()) {
    std::printf("  pushes: total impulse (%.3f, %.3f, %.3f) N s\n", s.push_impulse_Ns.x(), s.push_impulse_Ns.y(),
                s.push_impulse_Ns.z());
  }
  fw::sim::Verdict verdict = fw::sim::JudgeRun(options, s);
  if (const fw::sim::WalkScenario* walk = runner.walk()) {
    // Walking summary (issue 14): ground truth from the plant in the controller's world frame.
    const fw::sim::WalkFigures& f = walk->figures();
    const fw::walking::WalkingBehaviour& wb = runner.controller().walking();
    std::printf("  walking: %s; mode %s, planner %s (%llu plans, %llu deadline misses, %llu failed)\n",
                f.command_message.empty() ? "no command sent" : f.command_message.c_str(),
                fw::walking::WalkModeName(wb.mode()), fw::walking::PlannerModelName(wb.config().planner_model),
                static_cast<unsigned long long>(wb.planner().stats().published),
                static_cast<unsigned long long>(wb.planner().stats().missed),
                static_cast<unsigned long long>(wb.planner().stats().failed));
    std::printf("  distance %.3f m, average speed %.3f m/s (%.2f s from first liftoff to last touchdown), %u steps\n",
                f.distance_m, f.average_speed_mps, f.walk_end_t_s - f.walk_start_t_s, f.steps);
    std::printf("  touchdowns: %u early, %u late, %u missed; safety pauses %u; largest footstep placement error %.1f mm\n",
                f.early, f.late, f.missed, f.pauses, 1e3 * f.max_placement_error_m);
    std::printf("  CoM tracking (estimate vs target, walking): RMS %.1f mm, max %.1f mm; estimator drift %.1f mm (%.2f %% of the distance)\n",
                1e3 * f.com_tracking_rms_m, 1e3 * f.com_tracking_max_m, 1e3 * f.estimator_drift_m,
                f.distance_m > 0.0 ? 100.0 * f.estimator_drift_m / f.distance_m : 0.0);
    std::printf("  QP failures %llu, falls %d, commands rejected %u, values saturated %u\n",
                static_cast<unsigned long long>(f.qp_failures), f.fell ? 1 : 0, f.commands_rejected, f.saturated_values);
    // A walk leaves its start on purpose: drifting is its outcome; falling is not.
    if (verdict.outcome == fw::sim::Outcome::kDrifted || verdict.outcome == fw::sim::Outcome::kStanding) {
      verdict = fw::sim::Verdict{};
      if (f.fell) {
        verdict.outcome = fw::sim::Outcome::kFell;
        verdict.text = "FELL (pelvis below 0.6 m while walking)";
        verdict.exit_status = 1;
      } else {
        verdict.text = f.steps > 0 ? "walked" : "standing";
      }
    }
  }
  std::printf("  result: %s\n", verdict.text.c_str());
  if (!options.log_path.empty()) std::printf("  log: %s\n", options.log_path.c_str());
  if (replay.frames() > 0) std::printf("  replay: %s (%zu frames; tools/viewer/)\n", options.replay_path.c_str(), replay.frames());
  if (options.summary_kv) {
    std::printf("%s\n", fw::sim::SummaryKvLine(options, runner, verdict, push_monitor.get(), wall, cpu).c_str());
  }
  return verdict.exit_status;
}
