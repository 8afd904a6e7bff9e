// estimator_accuracy.cc: the estimator-in-the-loop harness against the ODE ground truth.
#include "tests/sim_host/estimation/estimator_accuracy.h"

#include <cmath>
#include <memory>

#include "firmware/model/robot.h"

namespace fw::estimation::testing {

bool RunEstimatorAgainstTruth(const sim::SimOptions& options, const EstimatorConfig& config, double settle_s,
                              AccuracyFigures* figures, std::string* error, double trace_every_s) {
  *figures = AccuracyFigures{};
  auto runner = std::make_unique<sim::LockstepRunner>();
  if (!runner->Init(options, error)) return false;
  // The estimator's world origin is put where the plant's soles start, so absolute errors mean
  // something (the estimator cannot observe its horizontal placement).
  EstimatorConfig placed = config;
  {
    const Vec3 l = runner->world().LinkPose(runner->robot().FindLink("l_sole")).translation();
    const Vec3 r = runner->world().LinkPose(runner->robot().FindLink("r_sole")).translation();
    placed.initial_soles_xy_m = 0.5 * (l + r).head<2>();
    placed.initial_ground_z_m = 0.5 * (l.z() + r.z());
  }
  auto est = std::make_unique<StateEstimator>();
  if (est->Configure(placed) != Status::kOk) {
    *error = "estimator configuration rejected";
    return false;
  }
  auto model_dyn = std::make_unique<RobotDynamics>();
  const int pelvis = runner->robot().root_link();
  const int soles[2] = {runner->robot().FindLink("l_sole"), runner->robot().FindLink("r_sole")};
  Vec3 sole0[2] = {Vec3::Zero(), Vec3::Zero()};
  Vec2 cop_err_sum = Vec2::Zero(), com_err_sum = Vec2::Zero();
  int cop_n = 0;
  bool settled = false;
  Vec3 err0 = Vec3::Zero(), p_true0 = Vec3::Zero();
  Vec3 vel_sq = Vec3::Zero(), true_sq = Vec3::Zero();
  double norm_sq = 0.0;
  ContactState last_contact = ContactState::kNone;
  EstimatorOutput out;
  while (!runner->finished()) {
    // Ground truth at the instant the sensors of this tick were sampled (end of the last tick).
    const Iso3 pose = runner->world().LinkPose(pelvis);
    const Vec3 p_true = pose.translation();
    const Vec3 v_true = runner->world().LinkOriginVelocity(pelvis);
    Vec<RobotModel::kNq> q_true;
    q_true.head<3>() = p_true;
    Quat qt(pose.linear());
    q_true.segment<4>(3) << qt.w(), qt.x(), qt.y(), qt.z();
    for (std::size_t j = 0; j < runner->num_joints(); ++j) {
      q_true(7 + static_cast<int>(j)) = runner->world().JointPosition(runner->plant_joint(j));
    }
    const Vec3 com_true = runner->world().CenterOfMass();
    Vec2 cop_true;
    double fz_true = 0.0;
    const bool have_cop = runner->world().CenterOfPressure(&cop_true, &fz_true);
    const Vec3 sole_now[2] = {runner->world().LinkPose(soles[0]).translation(),
                              runner->world().LinkPose(soles[1]).translation()};
    const double t = runner->time_s();
    runner->Tick();
    fw::IgnoreStatus(est->Step(runner->last_sensors(), &out), "the accuracy against the plant's truth is what this measures; degraded ticks show in it");
    if (trace_every_s > 0.0 && std::fmod(t + 1e-9, trace_every_s) < 1e-6 + 1e-9) {
      std::printf("t %6.3f contact %-6s p_err %+.4f %+.4f %+.4f v_err %+.4f %+.4f %+.4f v_true %+.4f %+.4f %+.4f "
                  "off %+.4f %+.4f cop-com %+.4f %+.4f\n",
                  t, ContactStateName(out.contact), out.base_pos_world_m.x() - p_true.x(),
                  out.base_pos_world_m.y() - p_true.y(), out.base_pos_world_m.z() - p_true.z(),
                  out.base_vel_world_mps.x() - v_true.x(), out.base_vel_world_mps.y() - v_true.y(),
                  out.base_vel_world_mps.z() - v_true.z(), v_true.x(), v_true.y(), v_true.z(),
                  out.com_offset.offset_world_m.x(), out.com_offset.offset_world_m.y(),
                  out.com_offset.cop_world_m.x() - out.com_offset.com_fk_world_m.x(),
                  out.com_offset.cop_world_m.y() - out.com_offset.com_fk_world_m.y());
    }
    if (t < settle_s) continue;
    if (settled && out.contact != last_contact) ++figures->contact_changes;
    last_contact = out.contact;
    const Vec3 err = out.base_pos_world_m - p_true;
    if (!settled) {
      settled = true;
      err0 = err;
      p_true0 = p_true;
      figures->pos_error_start_m = err;
      sole0[0] = sole_now[0];
      sole0[1] = sole_now[1];
    }
    for (int f = 0; f < 2; ++f) {
      figures->sole_travel_max_m = std::max(figures->sole_travel_max_m, (sole_now[f] - sole0[f]).head<2>().norm());
    }
    if (have_cop && out.com_offset.cop_valid) {
      cop_err_sum += out.com_offset.cop_world_m - cop_true;
      com_err_sum += (out.com_offset.com_fk_world_m - com_true).head<2>();
      ++cop_n;
    }
    const Vec3 ev = out.base_vel_world_mps - v_true;
    vel_sq += ev.cwiseProduct(ev);
    true_sq += v_true.cwiseProduct(v_true);
    norm_sq += ev.squaredNorm();
    ++figures->samples;
    figures->pos_drift_end_m = err - err0;
    figures->pos_drift_max_m = std::max(figures->pos_drift_max_m, (err - err0).norm());
    figures->true_travel_max_m = std::max(figures->true_travel_max_m, (p_true - p_true0).norm());
    if (!out.health.valid) ++figures->invalid_ticks;
    if (runner->finished()) {
      (void)model_dyn->ComputeKinematics(q_true);
      figures->com_offset_true_end_m = com_true - model_dyn->CoM();
      figures->com_offset_true_end_m.z() = 0.0;
      figures->com_offset_end_m = out.com_offset.offset_world_m;
      figures->com_force_end_N = out.com_offset.force_world_N;
    }
  }
  figures->cop_error_mean_m = cop_err_sum / std::max(1, cop_n);
  figures->com_fk_error_mean_m = com_err_sum / std::max(1, cop_n);
  const double n = std::max(1, figures->samples);
  figures->vel_rms_mps = (vel_sq / n).cwiseSqrt();
  figures->true_vel_rms_mps = (true_sq / n).cwiseSqrt();
  figures->vel_rms_norm_mps = std::sqrt(norm_sq / n);
  return true;
}

void PrintFigures(const char* label, const AccuracyFigures& f) {
  std::printf("[%s] samples %d, contact changes %d, invalid ticks %d\n", label, f.samples, f.contact_changes,
              f.invalid_ticks);
  std::printf("[%s] pelvis velocity RMS error (x y z) %.4f %.4f %.4f m/s, |e| %.4f m/s (true velocity RMS %.4f %.4f %.4f)\n",
              label, f.vel_rms_mps.x(), f.vel_rms_mps.y(), f.vel_rms_mps.z(), f.vel_rms_norm_mps,
              f.true_vel_rms_mps.x(), f.true_vel_rms_mps.y(), f.true_vel_rms_mps.z());
  std::printf("[%s] position error at settle (x y z) %.4f %.4f %.4f m; drift at end %.4f %.4f %.4f m; max drift %.4f m; "
              "true travel max %.4f m\n",
              label, f.pos_error_start_m.x(), f.pos_error_start_m.y(), f.pos_error_start_m.z(), f.pos_drift_end_m.x(),
              f.pos_drift_end_m.y(), f.pos_drift_end_m.z(), f.pos_drift_max_m, f.true_travel_max_m);
  std::printf("[%s] CoM offset est (x y) %.4f %.4f m, true %.4f %.4f m, F_err %.2f %.2f N\n", label,
              f.com_offset_end_m.x(), f.com_offset_end_m.y(), f.com_offset_true_end_m.x(), f.com_offset_true_end_m.y(),
              f.com_force_end_N.x(), f.com_force_end_N.y());
  std::printf("[%s] CoP error mean %.4f %.4f m, model CoM error mean %.4f %.4f m, plant sole slide max %.4f m\n", label,
              f.cop_error_mean_m.x(), f.cop_error_mean_m.y(), f.com_fk_error_mean_m.x(), f.com_fk_error_mean_m.y(),
              f.sole_travel_max_m);
}

}  // namespace fw::estimation::testing
