// servo_law.cc: Eq. 3.46 onto the actuator command, Eq. 4.1 desired-velocity integration.
#include "firmware/joint/servo_law.h"

#include <cmath>

namespace fw::joint {

Status ServoCommand(const ServoGains& g, const ServoTarget& t, const ServoMeasurement& m, hal::JointCommand* out) {
  const double vals[] = {g.kqp_Nm_per_rad, g.kqd_Nms_per_rad, g.fqd_Nms_per_rad, g.fqdd_Nms_per_rad, g.ktaup,
                         g.ftaud,          g.fconst_Nm,       t.q_rad,           t.qd_radps,         t.tau_Nm,
                         m.q_rad,          m.qd_radps,        m.tau_Nm};
  bool finite = true;
  for (double v : vals) finite = finite && std::isfinite(v);
  if (!finite || g.kqp_Nm_per_rad < 0.0 || g.kqd_Nms_per_rad < 0.0) {
    *out = hal::JointCommand{};
    out->q_rad = std::isfinite(m.q_rad) ? m.q_rad : 0.0;
    return Status::kInvalidInput;
  }
  out->q_rad = t.q_rad;
  out->qd_radps = t.qd_radps;
  out->kp_Nm_per_rad = g.kqp_Nm_per_rad;
  out->kd_Nms_per_rad = g.kqd_Nms_per_rad;
  out->tau_ff_Nm = g.fqd_Nms_per_rad * m.qd_radps + g.fqdd_Nms_per_rad * t.qd_radps +
                   g.ktaup * (t.tau_Nm - m.tau_Nm) + g.ftaud * t.tau_Nm + g.fconst_Nm;
  return Status::kOk;
}

Status DesiredVelocityIntegrator::Step(double qdd_d, double qd_meas, double dt_s, double alpha) {
  if (!std::isfinite(qdd_d) || !std::isfinite(qd_meas) || !std::isfinite(dt_s) || !std::isfinite(alpha) ||
      alpha < 0.0 || alpha > 1.0) {
    return Status::kInvalidInput;
  }
  qd_d_ = alpha * (qd_d_ + qdd_d * dt_s) + (1.0 - alpha) * qd_meas;
  return Status::kOk;
}

}  // namespace fw::joint
