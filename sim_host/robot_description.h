// robot_description.h: the robot as the simulation reads it from a URDF (urdfdom): links with
// mass, inertia and collision primitives, the joint tree, and forward kinematics.
#pragma once

#include <string>
#include <vector>

#include "firmware/core/types.h"

namespace fw::sim {

struct CollisionShape {
  enum class Type { kBox, kSphere, kCapsule, kCylinder };
  Type type = Type::kBox;
  std::string name;
  Iso3 pose_in_link = Iso3::Identity();  // shape frame in the link frame (cylinders/capsules along z)
  Vec3 box_size_m = Vec3::Zero();        // full edge lengths
  double radius_m = 0.0;
  double length_m = 0.0;                 // capsule: distance between the cap centres
};

struct LinkDesc {
  std::string name;
  double mass_kg = 0.0;
  Vec3 com_in_link_m = Vec3::Zero();
  Mat3 inertia_in_link = Mat3::Zero();  // about the CoM, link axes, kg m^2
  std::vector<CollisionShape> shapes;
  int parent_joint = -1;                // index into joints, -1 for the root
  std::vector<int> child_joints;
};

struct JointDesc {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Iso3 origin = Iso3::Identity();  // joint frame (= child link frame at q = 0) in the parent link frame
  Vec3 axis = Vec3::UnitZ();       // unit, joint frame
  double lower = 0.0, upper = 0.0; // rad or m (+-inf for continuous)
  double effort = 0.0;             // N m or N (inf when absent)
  double velocity = 0.0;
  double damping = 0.0;            // N m s/rad
  double friction = 0.0;           // N m
  bool moving() const { return type != Type::kFixed; }
};

class RobotDescription {
 public:
  // Reads a URDF. Collisions whose name ends in "capsule" with cylinder geometry are capsules
  // (the project URDF's convention, firmware/robot/atlas_v5.urdf); meshes are rejected.
  // Returns false with *error set on failure (file, parse, floating/planar joints, meshes).
  static bool Load(const std::string& path, RobotDescription* out, std::string* error);

  const std::vector<LinkDesc>& links() const { return links_; }
  const std::vector<JointDesc>& joints() const { return joints_; }
  int root_link() const { return root_; }
  // Links in parent-before-child order (root first).
  const std::vector<int>& link_order() const { return link_order_; }
  int FindLink(const std::string& name) const;
  int FindJoint(const std::string& name) const;
  double total_mass_kg() const;

  // Multiplies a link's mass and inertia by factor (model mismatch); false for an unknown link,
  // a link without mass (a frame such as a sole: scaling it would change nothing) or factor <= 0.
  bool ScaleLinkMass(const std::string& link, double factor);

  // World poses of every link for a base (root link) pose and joint positions indexed like
  // joints() (entries of fixed joints are ignored).
  void LinkPoses(const Iso3& base, const std::vector<double>& q_by_joint, std::vector<Iso3>* poses) const;

 private:
  std::vector<LinkDesc> links_;
  std::vector<JointDesc> joints_;
  std::vector<int> link_order_;
  int root_ = -1;
};

// Transform of a joint at position q: origin * motion(q).
Iso3 JointTransform(const JointDesc& joint, double q);

}  // namespace fw::sim
