// id_terms.h: the named cost terms of the inverse dynamics QP (thesis 3.5.2), for logs, tests and
// the per-term switches.
#pragma once

#include <cstdint>

namespace fw::wbc {

enum class IdTerm : std::uint8_t {
  kCom = 0,               // CoM acceleration: linear rows of Eq. 3.20 per unit mass (w_comdd)
  kAngularMomentum,       // angular rows of Eq. 3.20, Ldot* = -K_L L + Ldot_d
  kPelvis,                // pelvis angular acceleration, Eq. 3.18-3.19 (w_pelviswd)
  kTorso,                 // upper torso angular acceleration, Eq. 3.18-3.19 (w_utorsowd)
  kLeftFoot,              // left foot 6-D acceleration, Eq. 3.18-3.19; x100 when supporting
  kRightFoot,             // right foot
  kLeftCop,               // CoP of the left foot, Eq. 3.25 (w_cop, scaled by its support)
  kRightCop,              // CoP of the right foot
  kWeightDistribution,    // Eq. 3.26 (w_w, scaled by the smaller support)
  kJointAcceleration,     // qdd* of Eq. 3.27 (w_qdd)
  kWrenchRegularisation,  // lambda* of Eq. 3.27 (w_regF)
  kLeftBlend,             // 3.5.1: left wrench towards s lambda_ref, weight (1 - s) w_unloaded
  kRightBlend,            // right
  kTorqueRegularisation,  // tau* of Eq. 3.27 (w_regTau)
  kWrenchChange,          // lambda - lambda_prev, Eq. 3.28 (w_dF)
  kTorqueChange,          // tau - tau_prev, Eq. 3.28 (w_dtau)
  kValueFunction,         // Eq. 3.21-3.23 (w_V)
  kFloorQdd,              // identity floor on qdd (keeps G positive definite)
  kFloorWrench,           // identity floor on lambda
  kCount,
};

inline constexpr int kNumIdTerms = static_cast<int>(IdTerm::kCount);

// Short stable name of a term ("com", "left_foot", ...); never null.
inline const char* IdTermName(IdTerm t) {
  switch (t) {
    case IdTerm::kCom: return "com";
    case IdTerm::kAngularMomentum: return "angular_momentum";
    case IdTerm::kPelvis: return "pelvis";
    case IdTerm::kTorso: return "torso";
    case IdTerm::kLeftFoot: return "left_foot";
    case IdTerm::kRightFoot: return "right_foot";
    case IdTerm::kLeftCop: return "left_cop";
    case IdTerm::kRightCop: return "right_cop";
    case IdTerm::kWeightDistribution: return "weight_distribution";
    case IdTerm::kJointAcceleration: return "joint_acceleration";
    case IdTerm::kWrenchRegularisation: return "wrench_regularisation";
    case IdTerm::kLeftBlend: return "left_contact_blend";
    case IdTerm::kRightBlend: return "right_contact_blend";
    case IdTerm::kTorqueRegularisation: return "torque_regularisation";
    case IdTerm::kWrenchChange: return "wrench_change";
    case IdTerm::kTorqueChange: return "torque_change";
    case IdTerm::kValueFunction: return "value_function";
    case IdTerm::kFloorQdd: return "floor_qdd";
    case IdTerm::kFloorWrench: return "floor_wrench";
    case IdTerm::kCount: break;
  }
  return "unknown";
}

}  // namespace fw::wbc
