// elasticity.h: joint elasticity compensation q_c = q - K_e tau (thesis Eq. 3.56, Table 3.6).
#pragma once

namespace fw::joint {

// Corrected joint angle from the measured angle (rad) and torque (N m), compliance K_e (rad/N m).
inline double CompensateElasticity(double q_rad, double tau_Nm, double ke_rad_per_Nm) {
  return q_rad - ke_rad_per_Nm * tau_Nm;
}

// Table 3.6 compliance for the Atlas leg joints by name suffix (hip z 1/7000, hip x 1/6000, hip y,
// knee, ankle y, ankle x 1e-4 rad/N m); 0 for every other joint. The thesis applies it to the
// legs only. Not enabled by default here: the simulated plant has rigid transmissions, so the
// correction would add error (EstimatorConfig::joint_compliance_rad_per_Nm switches it on).
double ThesisLegCompliance_rad_per_Nm(const char* joint_name);

}  // namespace fw::joint
