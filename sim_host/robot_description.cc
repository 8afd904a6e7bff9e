// robot_description.cc: URDF reading (urdfdom) and forward kinematics for the simulation.
#include "sim_host/robot_description.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <urdf_parser/urdf_parser.h>

namespace fw::sim {
namespace {

Iso3 ToIso(const urdf::Pose& p) {
  Iso3 t = Iso3::Identity();
  t.linear() = Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return t;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Iso3 JointTransform(const JointDesc& j, double q) {
  Iso3 motion = Iso3::Identity();
  if (j.type == JointDesc::Type::kRevolute || j.type == JointDesc::Type::kContinuous) {
    motion.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  } else if (j.type == JointDesc::Type::kPrismatic) {
    motion.translation() = q * j.axis;
  }
  return j.origin * motion;
}

bool RobotDescription::Load(const std::string& path, RobotDescription* out, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = "URDF " + path + ": " +
             (std::filesystem::exists(path, ec) ? "not a regular file (a directory?)" : "no such file");
    return false;
  }
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) {
    *error = "cannot read or parse URDF " + path;
    return false;
  }
  RobotDescription d;
  std::map<std::string, int> link_index;
  // Links: urdfdom keeps them in a name-sorted map, which gives a stable order.
  for (const auto& [name, link] : model->links_) {
    LinkDesc l;
    l.name = name;
    if (link->inertial) {
      const Iso3 origin = ToIso(link->inertial->origin);
      const urdf::Inertial& in = *link->inertial;
      Mat3 inertia;
      inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      l.mass_kg = in.mass;
      l.com_in_link_m = origin.translation();
      l.inertia_in_link = origin.linear() * inertia * origin.linear().transpose();
    }
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.name = c->name;
      s.pose_in_link = ToIso(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto* b = static_cast<const urdf::Box*>(c->geometry.get());
          s.type = CollisionShape::Type::kBox;
          s.box_size_m = Vec3(b->dim.x, b->dim.y, b->dim.z);
          break;
        }
        case urdf::Geometry::SPHERE:
          s.type = CollisionShape::Type::kSphere;
          s.radius_m = static_cast<const urdf::Sphere*>(c->geometry.get())->radius;
          break;
        case urdf::Geometry::CYLINDER: {
          const auto* cy = static_cast<const urdf::Cylinder*>(c->geometry.get());
          s.type = EndsWith(c->name, "capsule") ? CollisionShape::Type::kCapsule : CollisionShape::Type::kCylinder;
          s.radius_m = cy->radius;
          s.length_m = cy->length;
          break;
        }
        default:
          *error = "link " + name + ": mesh collision geometry is not supported (use primitives)";
          return false;
      }
      l.shapes.push_back(s);
    }
    link_index[name] = static_cast<int>(d.links_.size());
    d.links_.push_back(l);
  }
  for (const auto& [name, joint] : model->joints_) {
    JointDesc j;
    j.name = name;
    switch (joint->type) {
      case urdf::Joint::FIXED: j.type = JointDesc::Type::kFixed; break;
      case urdf::Joint::REVOLUTE: j.type = JointDesc::Type::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointDesc::Type::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointDesc::Type::kPrismatic; break;
      default:
        *error = "joint " + name + ": floating/planar joints are not supported inside the tree";
        return false;
    }
    j.parent_link = link_index.at(joint->parent_link_name);
    j.child_link = link_index.at(joint->child_link_name);
    j.origin = ToIso(joint->parent_to_joint_origin_transform);
    j.axis = Vec3(joint->axis.x, joint->axis.y, joint->axis.z);
    if (j.moving()) {
      if (j.axis.norm() < 1e-12) {
        *error = "joint " + name + ": zero axis";
        return false;
      }
      j.axis.normalize();
    }
    const double inf = std::numeric_limits<double>::infinity();
    j.lower = -inf;
    j.upper = inf;
    j.effort = inf;
    j.velocity = inf;
    if (joint->limits && j.type != JointDesc::Type::kContinuous) {
      j.lower = joint->limits->lower;
      j.upper = joint->limits->upper;
    }
    if (joint->limits) {
      if (joint->limits->effort > 0) j.effort = joint->limits->effort;
      if (joint->limits->velocity > 0) j.velocity = joint->limits->velocity;
    }
    if (joint->dynamics) {
      j.damping = joint->dynamics->damping;
      j.friction = joint->dynamics->friction;
    }
    const int index = static_cast<int>(d.joints_.size());
    d.links_[j.child_link].parent_joint = index;
    d.links_[j.parent_link].child_joints.push_back(index);
    d.joints_.push_back(j);
  }
  d.root_ = link_index.at(model->getRoot()->name);
  // Parent-before-child order by a bounded breadth-first walk from the root.
  d.link_order_.push_back(d.root_);
  for (std::size_t k = 0; k < d.link_order_.size() && k < d.links_.size(); ++k) {
    for (int jc : d.links_[d.link_order_[k]].child_joints) d.link_order_.push_back(d.joints_[jc].child_link);
  }
  *out = std::move(d);
  return true;
}

int RobotDescription::FindLink(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::FindJoint(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double RobotDescription::total_mass_kg() const {
  double m = 0.0;
  for (const LinkDesc& l : links_) m += l.mass_kg;
  return m;
}

bool RobotDescription::ScaleLinkMass(const std::string& link, double factor) {
  const int i = FindLink(link);
  if (i < 0 || !(factor > 0.0) || !std::isfinite(factor) || !(links_[i].mass_kg > 0.0)) return false;
  links_[i].mass_kg *= factor;
  links_[i].inertia_in_link *= factor;
  return true;
}

void RobotDescription::LinkPoses(const Iso3& base, const std::vector<double>& q, std::vector<Iso3>* poses) const {
  poses->assign(links_.size(), Iso3::Identity());
  (*poses)[root_] = base;
  for (int link : link_order_) {
    for (int jc : links_[link].child_joints) {
      const JointDesc& j = joints_[jc];
      (*poses)[j.child_link] = (*poses)[link] * JointTransform(j, j.moving() ? q[jc] : 0.0);
    }
  }
}

}  // namespace fw::sim
