// urdf_tree.cc: URDF -> GenModel: structure checks on the XML, values from urdfdom, fixed-joint merge.
#include "tools/model_gen/urdf_tree.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace model_gen {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct XmlJoint {
  std::string name, type, parent, child;
  int row = 0;
  bool has_mimic = false;
};

[[noreturn]] void Fail(const std::string& label, const std::string& what) {
  throw GenError(label + ": " + what);
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

struct Pose {
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Pose operator*(const Pose& o) const { return Pose{rot * o.rot, rot * o.pos + pos}; }
};

Pose FromUrdf(const urdf::Pose& p) {
  Pose out;
  // urdfdom stores the rotation as a quaternion (x, y, z, w) built from the rpy attribute.
  Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  out.rot = quat.normalized().toRotationMatrix();
  out.pos = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

bool AllFinite(const Pose& p) { return p.rot.allFinite() && p.pos.allFinite(); }

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Reads <link>/<joint> names and connections in file order and checks the tree structure, so
// every structural error names its element (urdfdom reports some of them only vaguely).
void ReadStructure(const std::string& xml_text, const std::string& label,
                   std::vector<std::string>* links, std::vector<XmlJoint>* joints) {
  TiXmlDocument doc;
  doc.Parse(xml_text.c_str());
  if (doc.Error()) {
    Fail(label, "XML error at line " + std::to_string(doc.ErrorRow()) + ": " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    Fail(label, "the root element is not <robot>");
  }
  std::set<std::string> link_set;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) Fail(label, "line " + std::to_string(e->Row()) + ": <link> without a name");
    if (!link_set.insert(name).second) Fail(label, "link " + Quote(name) + " is defined twice");
    links->push_back(name);
  }
  std::set<std::string> joint_set;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    XmlJoint j;
    j.row = e->Row();
    const char* name = e->Attribute("name");
    const char* type = e->Attribute("type");
    if (name == nullptr) Fail(label, "line " + std::to_string(j.row) + ": <joint> without a name");
    j.name = name;
    if (!joint_set.insert(j.name).second) Fail(label, "joint " + Quote(j.name) + " is defined twice");
    if (type == nullptr) Fail(label, "joint " + Quote(j.name) + " has no type");
    j.type = type;
    const TiXmlElement* parent = e->FirstChildElement("parent");
    const TiXmlElement* child = e->FirstChildElement("child");
    if (parent == nullptr || parent->Attribute("link") == nullptr) {
      Fail(label, "joint " + Quote(j.name) + " has no <parent link=...>");
    }
    if (child == nullptr || child->Attribute("link") == nullptr) {
      Fail(label, "joint " + Quote(j.name) + " has no <child link=...>");
    }
    j.parent = parent->Attribute("link");
    j.child = child->Attribute("link");
    if (!link_set.count(j.parent)) {
      Fail(label, "joint " + Quote(j.name) + ": parent link " + Quote(j.parent) + " does not exist");
    }
    if (!link_set.count(j.child)) {
      Fail(label, "joint " + Quote(j.name) + ": child link " + Quote(j.child) + " does not exist");
    }
    j.has_mimic = e->FirstChildElement("mimic") != nullptr;
    if (j.has_mimic) {
      Fail(label, "joint " + Quote(j.name) + " has a <mimic> element: mimic joints are not supported "
                  "(the model needs independent joints)");
    }
    if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" &&
        j.type != "fixed" && j.type != "floating") {
      Fail(label, "joint " + Quote(j.name) + " has type " + Quote(j.type) +
                  ": supported are revolute, continuous, prismatic, fixed (and floating at the root)");
    }
    joints->push_back(j);
  }
  // Each link has at most one parent joint; a second one closes a loop.
  std::map<std::string, std::string> parent_joint_of;
  for (const XmlJoint& j : *joints) {
    auto [it, inserted] = parent_joint_of.emplace(j.child, j.name);
    if (!inserted) {
      Fail(label, "closed loop: link " + Quote(j.child) + " is the child of joints " +
                  Quote(it->second) + " and " + Quote(j.name) + " (a URDF must be a tree)");
    }
  }
  std::vector<std::string> roots;
  for (const std::string& l : *links) {
    if (!parent_joint_of.count(l)) roots.push_back(l);
  }
  if (roots.size() > 1) {
    std::string list;
    for (const std::string& r : roots) list += (list.empty() ? "" : ", ") + Quote(r);
    Fail(label, "more than one root link: " + list + " (every link but one needs a parent joint)");
  }
  // With one parent per link, links unreachable from the root lie on cycles.
  std::set<std::string> reached;
  if (!roots.empty()) reached.insert(roots[0]);
  for (bool grew = true; grew;) {
    grew = false;
    for (const XmlJoint& j : *joints) {
      if (reached.count(j.parent) && !reached.count(j.child)) {
        reached.insert(j.child);
        grew = true;
      }
    }
  }
  for (const XmlJoint& j : *joints) {
    if (!reached.count(j.child)) {
      Fail(label, "closed loop: joint " + Quote(j.name) + " (" + Quote(j.parent) + " -> " +
                  Quote(j.child) + ") lies on a cycle of joints with no root");
    }
  }
  if (roots.empty()) Fail(label, "no root link (every link has a parent joint)");
}

Eigen::Matrix3d InertiaOf(const urdf::Inertial& in) {
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return i;
}

}  // namespace

GenModel ReadUrdf(const std::string& xml_text, const std::string& label) {
  std::vector<std::string> xml_links;
  std::vector<XmlJoint> xml_joints;
  ReadStructure(xml_text, label, &xml_links, &xml_joints);

  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(xml_text);
  } catch (const std::exception& e) {
    Fail(label, std::string("urdfdom: ") + e.what());
  }
  if (!urdf_model) Fail(label, "urdfdom rejected the file (its message is above)");

  GenModel model;
  model.robot_name = urdf_model->getName();

  std::map<std::string, const XmlJoint*> parent_joint;
  for (const XmlJoint& j : xml_joints) parent_joint[j.child] = &j;
  std::string root;
  for (const std::string& l : xml_links) {
    if (!parent_joint.count(l)) root = l;
  }

  // A massless root whose single child joint is "floating" is a world placeholder: the child is
  // the floating base. A floating joint anywhere else is not supported.
  std::string base = root;
  std::string dropped_root;
  for (const XmlJoint& j : xml_joints) {
    if (j.type != "floating") continue;
    const urdf::LinkConstSharedPtr root_link = urdf_model->getLink(root);
    int root_children = 0;
    for (const XmlJoint& k : xml_joints) root_children += (k.parent == root);
    const bool massless_root = !root_link->inertial || root_link->inertial->mass == 0.0;
    if (j.parent != root || !massless_root || root_children != 1) {
      Fail(label, "joint " + Quote(j.name) + " is floating: supported only as the single joint from "
                  "a massless root link (the model itself has a floating base)");
    }
    base = j.child;
    dropped_root = root;
  }

  // Stable topological order of the joints: file order, except that a joint waits until its
  // parent link is placed.
  std::vector<const XmlJoint*> order;
  std::set<std::string> placed = {base};
  std::set<const XmlJoint*> done;
  for (bool progress = true; progress;) {
    progress = false;
    for (const XmlJoint& j : xml_joints) {
      if (done.count(&j) || j.type == "floating" || !placed.count(j.parent)) continue;
      order.push_back(&j);
      done.insert(&j);
      placed.insert(j.child);
      progress = true;
      break;  // restart from the top of the file: keeps file order wherever it is valid
    }
  }

  // Bodies and the pose of every link in its body's frame.
  std::map<std::string, int> link_body;
  std::map<std::string, Pose> link_pose;
  std::map<std::string, std::string> moving_joint_of;
  link_body[base] = 0;
  link_pose[base] = Pose{};
  GenBody base_body;
  base_body.name = base;
  model.bodies.push_back(base_body);
  for (const XmlJoint* xj : order) {
    const urdf::JointConstSharedPtr uj = urdf_model->getJoint(xj->name);
    const Pose origin = FromUrdf(uj->parent_to_joint_origin_transform);
    if (!AllFinite(origin)) Fail(label, "joint " + Quote(xj->name) + ": non-finite origin");
    const Pose parent_pose = link_pose.at(xj->parent);
    const int parent_body = link_body.at(xj->parent);
    if (xj->type == "fixed") {
      link_body[xj->child] = parent_body;
      link_pose[xj->child] = parent_pose * origin;
      continue;
    }
    GenJoint j;
    j.name = xj->name;
    j.type = xj->type;
    j.parent_body = parent_body;
    const Pose joint_pose = parent_pose * origin;
    j.origin_rot = joint_pose.rot;
    j.origin_pos = joint_pose.pos;
    Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      Fail(label, "joint " + Quote(j.name) + ": the axis is zero or not finite");
    }
    j.axis = axis / axis.norm();
    j.lower = -kInf;
    j.upper = kInf;
    j.velocity = kInf;
    j.effort = kInf;
    if (uj->limits) {
      if (xj->type != "continuous") {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
      if (uj->limits->velocity > 0.0) j.velocity = uj->limits->velocity;
      if (uj->limits->effort > 0.0) j.effort = uj->limits->effort;
    } else if (xj->type != "continuous") {
      Fail(label, "joint " + Quote(j.name) + " (" + j.type + ") has no <limit>");
    }
    if (!(j.lower <= j.upper)) {
      Fail(label, "joint " + Quote(j.name) + ": lower limit " + std::to_string(j.lower) +
                  " is above upper limit " + std::to_string(j.upper));
    }
    if (uj->dynamics) {
      j.damping = uj->dynamics->damping;
      j.friction = uj->dynamics->friction;
    }
    GenBody body;
    body.name = xj->child;
    body.parent = parent_body;
    link_body[xj->child] = static_cast<int>(model.bodies.size());
    link_pose[xj->child] = Pose{};
    moving_joint_of[xj->child] = xj->name;
    model.bodies.push_back(body);
    model.joints.push_back(j);
  }

  // Inertias: every link's inertial merged into its body (parallel-axis theorem).
  std::vector<Eigen::Vector3d> first_moment(model.bodies.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> inertia_origin(model.bodies.size(), Eigen::Matrix3d::Zero());
  for (const std::string& name : xml_links) {
    if (name == dropped_root) continue;
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
    const int b = link_body.at(name);
    const bool moving = name == base || moving_joint_of.count(name) > 0;
    const std::string what = moving ? (b == 0 ? "the floating base link " + Quote(name)
                                              : "link " + Quote(name) + " (moved by joint " +
                                                    Quote(moving_joint_of.at(name)) + ")")
                                    : "link " + Quote(name);
    if (!link->inertial) {
      if (moving) Fail(label, what + " has no <inertial>: every moving link needs mass and inertia");
      continue;
    }
    const urdf::Inertial& in = *link->inertial;
    const Eigen::Matrix3d i_com = InertiaOf(in);
    const Pose in_pose = FromUrdf(in.origin);
    if (!std::isfinite(in.mass) || !i_com.allFinite() || !AllFinite(in_pose)) {
      Fail(label, what + ": non-finite inertial values");
    }
    if (moving && !(in.mass > 0.0)) Fail(label, what + ": mass must be positive, is " + std::to_string(in.mass));
    if (in.mass < 0.0) Fail(label, what + ": negative mass " + std::to_string(in.mass));
    Eigen::LLT<Eigen::Matrix3d> llt(i_com);
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(i_com).eigenvalues()(0);
    if (moving && (llt.info() != Eigen::Success || !(min_eig > 0.0))) {
      std::ostringstream s;
      s << what << ": inertia is not positive definite (smallest eigenvalue " << min_eig << " kg*m^2)";
      Fail(label, s.str());
    }
    if (!moving && min_eig < -1e-12 * std::max(1.0, i_com.norm())) {
      std::ostringstream s;
      s << what << ": inertia is not positive semi-definite (smallest eigenvalue " << min_eig << ")";
      Fail(label, s.str());
    }
    const Pose body_from_inertial = link_pose.at(name) * in_pose;
    const Eigen::Vector3d c = body_from_inertial.pos;
    const Eigen::Matrix3d i_rot = body_from_inertial.rot * i_com * body_from_inertial.rot.transpose();
    GenBody& body = model.bodies[static_cast<std::size_t>(b)];
    body.mass += in.mass;
    first_moment[static_cast<std::size_t>(b)] += in.mass * c;
    inertia_origin[static_cast<std::size_t>(b)] +=
        i_rot + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    GenBody& body = model.bodies[b];
    if (!(body.mass > 0.0)) Fail(label, "body " + Quote(body.name) + " has no mass");
    body.com = first_moment[b] / body.mass;
    const Eigen::Matrix3d shift =
        body.mass * (body.com.squaredNorm() * Eigen::Matrix3d::Identity() - body.com * body.com.transpose());
    body.inertia = inertia_origin[b] - shift;
    body.inertia = 0.5 * (body.inertia + body.inertia.transpose()).eval();
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(body.inertia).eigenvalues();
    if (!(ev(0) > 0.0)) Fail(label, "body " + Quote(body.name) + ": merged inertia is not positive definite");
    if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9)) {
      model.warnings.push_back("body " + Quote(body.name) +
                               ": inertia violates the triangle inequality (MuJoCo needs balanceinertia)");
    }
  }

  // Frames: bodies first, then the other links in file order.
  for (const GenBody& body : model.bodies) {
    GenFrame f;
    f.name = body.name;
    f.body = link_body.at(body.name);
    f.is_body = true;
    model.frames.push_back(f);
  }
  std::map<std::string, int> frame_of;
  for (std::size_t i = 0; i < model.frames.size(); ++i) frame_of[model.frames[i].name] = static_cast<int>(i);
  for (const std::string& name : xml_links) {
    if (name == dropped_root || frame_of.count(name)) continue;
    const XmlJoint* pj = parent_joint.at(name);
    if (pj->parent == dropped_root) {
      Fail(label, "link " + Quote(name) + " is fixed to the world placeholder " + Quote(dropped_root) +
                  ": not supported");
    }
    GenFrame f;
    f.name = name;
    f.body = link_body.at(name);
    f.rot = link_pose.at(name).rot;
    f.pos = link_pose.at(name).pos;
    f.parent_link = pj->parent;
    frame_of[name] = static_cast<int>(model.frames.size());
    model.frames.push_back(f);
  }

  // Capsules: <collision name="...capsule"> with a <cylinder> (segment along local z).
  for (const std::string& name : xml_links) {
    if (name == dropped_root) continue;
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
    for (const urdf::CollisionSharedPtr& col : link->collision_array) {
      if (!col || !EndsWith(col->name, "capsule")) continue;
      if (!col->geometry || col->geometry->type != urdf::Geometry::CYLINDER) {
        Fail(label, "link " + Quote(name) + ": collision " + Quote(col->name) +
                    " is named as a capsule but its geometry is not a <cylinder>");
      }
      const auto* cyl = static_cast<const urdf::Cylinder*>(col->geometry.get());
      if (!(cyl->radius > 0.0) || !(cyl->length >= 0.0)) {
        Fail(label, "link " + Quote(name) + ": capsule " + Quote(col->name) + " has a bad radius or length");
      }
      const Pose p = link_pose.at(name) * FromUrdf(col->origin);
      GenCapsule c;
      c.name = col->name;
      c.body = link_body.at(name);
      c.p0 = p.pos - 0.5 * cyl->length * p.rot.col(2);
      c.p1 = p.pos + 0.5 * cyl->length * p.rot.col(2);
      c.radius = cyl->radius;
      model.capsules.push_back(c);
    }
  }

  // Roles by name: *_sole frames with the frames fixed to them, *_palm hand frames.
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const GenFrame& f = model.frames[i];
    if (EndsWith(f.name, "_sole")) {
      GenSole sole;
      sole.frame = static_cast<int>(i);
      for (std::size_t k = 0; k < model.frames.size(); ++k) {
        if (!model.frames[k].is_body && model.frames[k].parent_link == f.name) {
          sole.contacts.push_back(static_cast<int>(k));
        }
      }
      model.soles.push_back(sole);
    }
    if (EndsWith(f.name, "_palm")) model.hands.push_back(static_cast<int>(i));
  }
  return model;
}

}  // namespace model_gen
