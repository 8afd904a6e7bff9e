// model_types.h: plain constexpr records a generated robot model header is made of.
//
// tools/model_gen writes one header per robot (`struct Model` in namespace fw::robot::<name>)
// whose static constexpr std::array tables use these records. The dynamics
// (firmware/model/dynamics.h) is a template over such a Model type, so several robots can be
// compiled into one binary. Conventions are written at the top of every generated header.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

namespace fw::model {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

enum class JointType : std::uint8_t {
  kRevolute,    // rotation about `axis`, position limits apply
  kContinuous,  // rotation about `axis`, no position limits (lower/upper are -inf/+inf)
  kPrismatic,   // translation along `axis`, position in m
};

// A moving joint. Body k >= 1 of the model is moved by joint k - 1.
struct JointInfo {
  const char* name;
  JointType type;
  int parent_body;         // index of the body the joint is mounted on (< its own body)
  // Pose of the joint frame (= the child body frame at q = 0) in the parent body frame:
  // rotation row-major, translation in m. Fixed URDF joints between bodies are folded in.
  double origin_rot[9];
  double origin_pos_m[3];
  bool origin_rot_identity;  // origin_rot is exactly the identity (lets the dynamics skip it)
  double axis[3];            // unit axis in the joint (child body) frame
  int axis_index;            // 0/1/2 when axis == axis_sign * unit x/y/z exactly, else -1
  double axis_sign;          // +1 or -1 (meaningful when axis_index >= 0)
  double lower;              // position limits, rad (m for prismatic); +-kInfinity if none
  double upper;
  double velocity_limit;     // rad/s (m/s); kInfinity if the URDF gives none
  double effort_limit;       // N*m (N); kInfinity if the URDF gives none
  double damping;            // N*m*s/rad (URDF <dynamics>), 0 if absent
  double friction;           // N*m, 0 if absent
};

// A rigid body after merging every link attached by fixed joints into its moving ancestor.
struct BodyInfo {
  const char* name;       // the moving link's name
  int parent;             // parent body index, -1 for the floating base (body 0)
  double mass_kg;
  double com_m[3];        // centre of mass in the body frame
  double inertia[6];      // about the CoM, body axes, kg*m^2: xx, xy, xz, yy, yz, zz
};

// A named frame: every URDF link (moving links first, in body order, then the links on fixed
// joints in file order) as a pose fixed on a body.
struct FrameInfo {
  const char* name;
  int body;
  double rot[9];          // frame axes in the body frame, row-major
  double pos_m[3];        // frame origin in the body frame
  bool is_body;           // the frame is the body's own link frame (identity pose)
};

// A collision capsule (thesis Fig. 3.2): segment p0-p1 in the body frame, radius in m.
struct CapsuleInfo {
  const char* name;
  int body;
  double p0_m[3];
  double p1_m[3];
  double radius_m;
};

// A foot sole frame (name ends in "_sole") and its contact points, which are the frames fixed to
// the sole link: kContactFrames[first_contact .. first_contact + num_contacts - 1].
struct SoleInfo {
  int frame;
  int first_contact;
  int num_contacts;
};

// Index of the frame called `name` in Model::kFrames, or -1. Usable at compile time.
template <class Model>
constexpr int FindFrame(std::string_view name) {
  for (int i = 0; i < Model::kNumFrames; ++i) {
    if (name == Model::kFrames[static_cast<std::size_t>(i)].name) return i;
  }
  return -1;
}

// Index of the joint called `name` in Model::kJoints (velocity index 6 + index), or -1.
template <class Model>
constexpr int FindJoint(std::string_view name) {
  for (int i = 0; i < Model::kNumJoints; ++i) {
    if (name == Model::kJoints[static_cast<std::size_t>(i)].name) return i;
  }
  return -1;
}

}  // namespace fw::model
