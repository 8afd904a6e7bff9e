// urdf_tree.h: reads and checks a floating-base URDF tree into the generator's model (host tool).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace model_gen {

// A rejected robot description; what() names the offending element.
class GenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Body 0 is the floating base; body k >= 1 is moved by joints[k - 1].
struct GenBody {
  std::string name;
  int parent = -1;
  double mass = 0.0;                                    // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        // m, body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    // kg*m^2 about the CoM, body axes
};

struct GenJoint {
  std::string name;
  std::string type;                                     // revolute, continuous, prismatic
  int parent_body = 0;
  Eigen::Matrix3d origin_rot = Eigen::Matrix3d::Identity();  // joint frame in parent body frame
  Eigen::Vector3d origin_pos = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, joint frame
  double lower = 0.0, upper = 0.0;                     // rad or m, +-inf for none
  double velocity = 0.0, effort = 0.0;                 // inf when not given
  double damping = 0.0, friction = 0.0;
};

struct GenFrame {
  std::string name;
  int body = 0;
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();   // frame axes in the body frame
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       // m, body frame
  bool is_body = false;
  std::string parent_link;                              // link it is fixed to (empty for bodies)
};

struct GenCapsule {
  std::string name;
  int body = 0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();        // m, body frame
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;                                  // m
};

struct GenSole {
  int frame = 0;
  std::vector<int> contacts;                            // frame indices
};

struct GenModel {
  std::string robot_name;
  std::vector<GenBody> bodies;
  std::vector<GenJoint> joints;
  std::vector<GenFrame> frames;
  std::vector<GenCapsule> capsules;
  std::vector<GenSole> soles;
  std::vector<int> hands;                               // frame indices of *_palm frames
  std::vector<std::string> warnings;
};

// Parses URDF text (label names the file in messages). Throws GenError for: XML errors, mimic
// joints, closed loops, more than one root, missing inertials on moving links, non-positive
// definite inertias, unsupported joint types, and anything urdfdom rejects.
GenModel ReadUrdf(const std::string& xml_text, const std::string& label);

}  // namespace model_gen
