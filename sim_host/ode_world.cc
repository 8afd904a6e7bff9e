// ode_world.cc: ODE bodies, joints, geoms and contacts for the robot and its terrain.
#include "sim_host/ode_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace fw::sim {
namespace {

void InitOdeOnce() {
  static bool done = false;
  if (!done) {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    done = true;
  }
}

void ToOdeRotation(const Mat3& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0.0;
  }
}

Mat3 FromOdeRotation(const dReal* r) {
  Mat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r[4 * i + j];
  }
  return m;
}

Vec3 V(const dReal* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

OdeWorld::OdeWorld() { InitOdeOnce(); }

OdeWorld::~OdeWorld() {
  if (contact_group_ != nullptr) dJointGroupDestroy(contact_group_);
  if (robot_space_ != nullptr) dSpaceDestroy(robot_space_);
  if (env_space_ != nullptr) dSpaceDestroy(env_space_);
  if (world_ != nullptr) dWorldDestroy(world_);
}

bool OdeWorld::Build(const RobotDescription& robot, const WorldOptions& options, std::string* error) {
  robot_ = &robot;
  options_ = options;
  dRandSetSeed(static_cast<unsigned long>(options.seed));
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -options.gravity_mps2);
  dWorldSetQuickStepNumIterations(world_, options.iterations);
  dWorldSetQuickStepW(world_, options.sor);
  dWorldSetERP(world_, options.erp);
  dWorldSetCFM(world_, options.cfm);
  dWorldSetAutoDisableFlag(world_, 0);
  robot_space_ = dSimpleSpaceCreate(nullptr);
  env_space_ = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(robot_space_, 1);
  dSpaceSetCleanup(env_space_, 1);
  contact_group_ = dJointGroupCreate(0);
  const double kp = options.contact_kp_Npm, kd = options.contact_kd_Nspm, dt = options.dt_s;
  soft_erp_ = dt * kp / (dt * kp + kd);
  soft_cfm_ = 1.0 / (dt * kp + kd);

  const auto& links = robot.links();
  const auto& joints = robot.joints();
  // Bodies: the root and every child of a moving joint; fixed children merge into the parent.
  link_body_.assign(links.size(), -1);
  std::vector<Iso3> link_in_main(links.size(), Iso3::Identity());
  for (int link : robot.link_order()) {
    const int pj = links[link].parent_joint;
    if (pj < 0 || joints[pj].moving()) {
      link_body_[link] = static_cast<int>(bodies_.size());
      Body b;
      b.main_link = link;
      bodies_.push_back(b);
    } else {
      const int parent = joints[pj].parent_link;
      link_body_[link] = link_body_[parent];
      link_in_main[link] = link_in_main[parent] * joints[pj].origin;
    }
  }
  // Merged mass properties in each body's main-link frame.
  std::vector<Iso3> q0_poses;
  robot.LinkPoses(Iso3::Identity(), std::vector<double>(joints.size(), 0.0), &q0_poses);
  std::vector<Mat3> inertia(bodies_.size(), Mat3::Zero());
  for (std::size_t l = 0; l < links.size(); ++l) {
    Body& b = bodies_[link_body_[l]];
    b.mass_kg += links[l].mass_kg;
    b.com_in_main_link += links[l].mass_kg * (link_in_main[l] * links[l].com_in_link_m);
  }
  for (Body& b : bodies_) {
    if (b.mass_kg > 0) b.com_in_main_link /= b.mass_kg;
  }
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Body& b = bodies_[link_body_[l]];
    const Mat3 r = link_in_main[l].linear();
    const Vec3 d = link_in_main[l] * links[l].com_in_link_m - b.com_in_main_link;
    inertia[link_body_[l]] += r * links[l].inertia_in_link * r.transpose() +
                              links[l].mass_kg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  link_in_body_frame_.resize(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Body& b = bodies_[link_body_[l]];
    link_in_body_frame_[l] = Eigen::Translation3d(-b.com_in_main_link) * link_in_main[l];
  }
  robot_mass_kg_ = 0.0;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    b.id = dBodyCreate(world_);
    dMass m;
    double mass = b.mass_kg;
    Mat3 in = inertia[i];
    if (mass <= 1e-9) {  // a massless moving link: give it a token mass so ODE accepts it
      mass = 1e-3;
      in = 1e-6 * Mat3::Identity();
    }
    if (options.min_inertia_kgm2 > 0.0) {
      const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(in).eigenvalues().minCoeff();
      if (smallest < options.min_inertia_kgm2) in += (options.min_inertia_kgm2 - smallest) * Mat3::Identity();
    }
    dMassSetParameters(&m, mass, 0, 0, 0, in(0, 0), in(1, 1), in(2, 2), in(0, 1), in(0, 2), in(1, 2));
    dBodySetMass(b.id, &m);
    robot_mass_kg_ += mass;
    const Iso3 pose = q0_poses[b.main_link] * Eigen::Translation3d(b.com_in_main_link);
    dBodySetPosition(b.id, pose.translation().x(), pose.translation().y(), pose.translation().z());
    dMatrix3 r;
    ToOdeRotation(pose.linear(), r);
    dBodySetRotation(b.id, r);
  }
  // Collision geoms.
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const CollisionShape& s : links[l].shapes) {
      dGeomID g = nullptr;
      switch (s.type) {
        case CollisionShape::Type::kBox:
          g = dCreateBox(robot_space_, s.box_size_m.x(), s.box_size_m.y(), s.box_size_m.z());
          break;
        case CollisionShape::Type::kSphere: g = dCreateSphere(robot_space_, s.radius_m); break;
        case CollisionShape::Type::kCapsule: g = dCreateCapsule(robot_space_, s.radius_m, s.length_m); break;
        case CollisionShape::Type::kCylinder: g = dCreateCylinder(robot_space_, s.radius_m, s.length_m); break;
      }
      const int body = link_body_[l];
      dGeomSetBody(g, bodies_[body].id);
      dGeomSetData(g, reinterpret_cast<void*>(static_cast<std::intptr_t>(body)));
      const Iso3 off = link_in_body_frame_[l] * s.pose_in_link;
      dGeomSetOffsetPosition(g, off.translation().x(), off.translation().y(), off.translation().z());
      dMatrix3 r;
      ToOdeRotation(off.linear(), r);
      dGeomSetOffsetRotation(g, r);
    }
  }
  // Joints, created with the bodies at q = 0 so that q = 0 is every joint's zero.
  joints_.assign(joints.size(), Joint{});
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointDesc& jd = joints[j];
    if (!jd.moving()) continue;
    const dBodyID child = bodies_[link_body_[jd.child_link]].id;
    const dBodyID parent = bodies_[link_body_[jd.parent_link]].id;
    const Iso3 frame = q0_poses[jd.child_link];
    const Vec3 axis = frame.linear() * jd.axis;
    Joint& oj = joints_[j];
    if (jd.type == JointDesc::Type::kPrismatic) {
      oj.hinge = false;
      oj.id = dJointCreateSlider(world_, nullptr);
      dJointAttach(oj.id, child, parent);  // (child, parent): URDF sign convention
      dJointSetSliderAxis(oj.id, axis.x(), axis.y(), axis.z());
      if (std::isfinite(jd.lower)) dJointSetSliderParam(oj.id, dParamLoStop, jd.lower);
      if (std::isfinite(jd.upper)) dJointSetSliderParam(oj.id, dParamHiStop, jd.upper);
    } else {
      oj.id = dJointCreateHinge(world_, nullptr);
      dJointAttach(oj.id, child, parent);  // (child, parent): URDF sign convention
      dJointSetHingeAnchor(oj.id, frame.translation().x(), frame.translation().y(), frame.translation().z());
      dJointSetHingeAxis(oj.id, axis.x(), axis.y(), axis.z());
      if (jd.type == JointDesc::Type::kRevolute && std::isfinite(jd.lower) && std::isfinite(jd.upper) &&
          jd.lower >= -M_PI && jd.upper <= M_PI) {
        dJointSetHingeParam(oj.id, dParamLoStop, jd.lower);
        dJointSetHingeParam(oj.id, dParamHiStop, jd.upper);
      }
    }
  }
  if (error != nullptr) error->clear();
  return true;
}

void OdeWorld::AddGroundPlane() { env_geoms_.push_back(dCreatePlane(env_space_, 0, 0, 1, 0)); }

void OdeWorld::AddStaticBox(const Vec3& c, const Mat3& rot, const Vec3& size) {
  dGeomID g = dCreateBox(env_space_, size.x(), size.y(), size.z());
  dGeomSetPosition(g, c.x(), c.y(), c.z());
  dMatrix3 r;
  ToOdeRotation(rot, r);
  dGeomSetRotation(g, r);
  env_geoms_.push_back(g);
}

void OdeWorld::AddDynamicBox(const Vec3& c, const Mat3& rot, const Vec3& size, double mass_kg) {
  dBodyID b = dBodyCreate(world_);
  dMass m;
  dMassSetBoxTotal(&m, mass_kg, size.x(), size.y(), size.z());
  dBodySetMass(b, &m);
  dBodySetPosition(b, c.x(), c.y(), c.z());
  dMatrix3 r;
  ToOdeRotation(rot, r);
  dBodySetRotation(b, r);
  dGeomID g = dCreateBox(env_space_, size.x(), size.y(), size.z());
  dGeomSetBody(g, b);
  env_bodies_.push_back(b);
  env_geoms_.push_back(g);
}

std::vector<TerrainPiece> OdeWorld::TerrainPieces() const {
  std::vector<TerrainPiece> pieces;
  for (dGeomID g : env_geoms_) {
    TerrainPiece p;
    p.plane = dGeomGetClass(g) == dPlaneClass;
    if (!p.plane) {
      dVector3 size;
      dGeomBoxGetLengths(g, size);
      p.box_size_m = V(size);
      p.pose.linear() = FromOdeRotation(dGeomGetRotation(g));
      p.pose.translation() = V(dGeomGetPosition(g));
      p.moving = dGeomGetBody(g) != nullptr;
    }
    pieces.push_back(p);
  }
  return pieces;
}

Iso3 OdeWorld::BodyPose(int body) const {
  Iso3 t = Iso3::Identity();
  t.linear() = FromOdeRotation(dBodyGetRotation(bodies_[body].id));
  t.translation() = V(dBodyGetPosition(bodies_[body].id));
  return t;
}

void OdeWorld::SetRobotState(const Iso3& base, const std::vector<double>& q) {
  std::vector<Iso3> poses;
  robot_->LinkPoses(base, q, &poses);
  for (const Body& b : bodies_) {
    const Iso3 pose = poses[b.main_link] * Eigen::Translation3d(b.com_in_main_link);
    dBodySetPosition(b.id, pose.translation().x(), pose.translation().y(), pose.translation().z());
    dMatrix3 r;
    ToOdeRotation(pose.linear(), r);
    dBodySetRotation(b.id, r);
    dBodySetLinearVel(b.id, 0, 0, 0);
    dBodySetAngularVel(b.id, 0, 0, 0);
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& oj = joints_[j];
    if (oj.id == nullptr || !oj.hinge) continue;
    oj.last_angle = dJointGetHingeAngle(oj.id);
    oj.turns = std::nearbyint((q[j] - oj.last_angle) / (2.0 * M_PI));
  }
  UpdateUnwrap();
}

void OdeWorld::AddJointEffort(int joint, double effort) {
  const Joint& oj = joints_[joint];
  if (oj.id == nullptr) return;
  if (oj.hinge) {
    dJointAddHingeTorque(oj.id, effort);
  } else {
    dJointAddSliderForce(oj.id, effort);
  }
}

void OdeWorld::AddLinkForce(int link, const Vec3& f) {
  dBodyAddForce(bodies_[link_body_[link]].id, f.x(), f.y(), f.z());
}

void OdeWorld::SetJointMotor(int joint, double target_velocity, double kd, double max_effort) {
  const Joint& oj = joints_[joint];
  if (oj.id == nullptr) return;
  const bool on = kd > 0.0 && max_effort > 0.0;
  if (oj.hinge) {
    dJointSetHingeParam(oj.id, dParamFMax, on ? max_effort : 0.0);
    if (on) {
      dJointSetHingeParam(oj.id, dParamVel, target_velocity);
      dJointSetHingeParam(oj.id, dParamCFM, 1.0 / kd);
    }
  } else {
    dJointSetSliderParam(oj.id, dParamFMax, on ? max_effort : 0.0);
    if (on) {
      dJointSetSliderParam(oj.id, dParamVel, target_velocity);
      dJointSetSliderParam(oj.id, dParamCFM, 1.0 / kd);
    }
  }
}

void OdeWorld::SetJointFriction(int joint, double friction_Nm) {
  Joint& oj = joints_[joint];
  if (oj.id == nullptr || !oj.hinge) return;
  if (oj.friction == nullptr) {
    if (friction_Nm <= 0.0) return;
    const JointDesc& jd = robot_->joints()[joint];
    oj.friction = dJointCreateAMotor(world_, nullptr);
    dJointAttach(oj.friction, bodies_[link_body_[jd.child_link]].id, bodies_[link_body_[jd.parent_link]].id);
    dJointSetAMotorMode(oj.friction, dAMotorUser);
    dJointSetAMotorNumAxes(oj.friction, 1);
    dVector3 axis;
    dJointGetHingeAxis(oj.id, axis);
    dJointSetAMotorAxis(oj.friction, 0, 1, axis[0], axis[1], axis[2]);  // rel = 1: on body 1
  }
  dJointSetAMotorParam(oj.friction, dParamVel, 0.0);
  dJointSetAMotorParam(oj.friction, dParamFMax, friction_Nm > 0.0 ? friction_Nm : 0.0);
}

void OdeWorld::NearCallback(void* data, dGeomID a, dGeomID b) {
  static_cast<OdeWorld*>(data)->Collide(a, b);
}

void OdeWorld::Collide(dGeomID a, dGeomID b) {
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (ba == nullptr && bb == nullptr) return;  // static against static
  const bool a_robot = dGeomGetSpace(a) == robot_space_;
  const bool b_robot = dGeomGetSpace(b) == robot_space_;
  if (a_robot && b_robot) return;  // no self-collision
  std::array<dContactGeom, kMaxContactsPerPair> geoms;
  const int n = dCollide(a, b, kMaxContactsPerPair, geoms.data(), sizeof(dContactGeom));
  for (int i = 0; i < n && num_contacts_ < kMaxContacts; ++i) {
    dContact c{};
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    c.surface.mu = options_.mu;
    c.surface.soft_erp = soft_erp_;
    c.surface.soft_cfm = soft_cfm_;
    c.geom = geoms[i];
    dJointID j = dJointCreateContact(world_, contact_group_, &c);
    dJointAttach(j, ba, bb);
    ContactRecord& rec = records_[num_contacts_];
    rec.robot_body = -1;
    if (a_robot || b_robot) {
      rec.robot_is_body1 = a_robot;
      rec.robot_body = static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(a_robot ? a : b)));
      rec.pos = V(geoms[i].pos);
    }
    dJointSetFeedback(j, &feedback_[num_contacts_]);
    ++num_contacts_;
  }
}

void OdeWorld::UpdateUnwrap() {
  for (Joint& oj : joints_) {
    if (oj.id == nullptr) continue;
    if (!oj.hinge) {
      oj.q = dJointGetSliderPosition(oj.id);
      continue;
    }
    const double a = dJointGetHingeAngle(oj.id);
    const double d = a - oj.last_angle;
    if (d > M_PI) oj.turns -= 1.0;
    if (d < -M_PI) oj.turns += 1.0;
    oj.last_angle = a;
    oj.q = a + 2.0 * M_PI * oj.turns;
  }
}

void OdeWorld::Step() {
  dJointGroupEmpty(contact_group_);
  num_contacts_ = 0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(env_space_), this,
                 &OdeWorld::NearCallback);
  if (!env_bodies_.empty()) dSpaceCollide(env_space_, this, &OdeWorld::NearCallback);
  if (options_.exact_solver) {
    dWorldStep(world_, options_.dt_s);
  } else {
    dWorldQuickStep(world_, options_.dt_s);
  }
  UpdateUnwrap();
}

double OdeWorld::JointPosition(int joint) const { return joints_[joint].q; }

double OdeWorld::JointVelocity(int joint) const {
  const Joint& oj = joints_[joint];
  if (oj.id == nullptr) return 0.0;
  return oj.hinge ? dJointGetHingeAngleRate(oj.id) : dJointGetSliderPositionRate(oj.id);
}

Iso3 OdeWorld::LinkPose(int link) const { return BodyPose(link_body_[link]) * link_in_body_frame_[link]; }

Vec3 OdeWorld::LinkOriginVelocity(int link) const {
  const dBodyID b = bodies_[link_body_[link]].id;
  const Vec3 p = LinkPose(link).translation();
  dVector3 v;
  dBodyGetPointVel(b, p.x(), p.y(), p.z(), v);
  return V(v);
}

Vec3 OdeWorld::LinkAngularVelocity(int link) const { return V(dBodyGetAngularVel(bodies_[link_body_[link]].id)); }

Vec3 OdeWorld::CenterOfMass() const {
  Vec3 c = Vec3::Zero();
  double m = 0.0;
  for (const Body& b : bodies_) {
    dMass mass;
    dBodyGetMass(b.id, &mass);
    c += mass.mass * V(dBodyGetPosition(b.id));
    m += mass.mass;
  }
  return c / m;
}

Vec3 OdeWorld::LinearMomentum() const {
  Vec3 p = Vec3::Zero();
  for (const Body& b : bodies_) {
    dMass mass;
    dBodyGetMass(b.id, &mass);
    p += mass.mass * V(dBodyGetLinearVel(b.id));
  }
  return p;
}

double OdeWorld::TerrainHeight(double x, double y) const {
  const double top = 10.0;
  dGeomID ray = dCreateRay(nullptr, top + 1000.0);
  dGeomRaySet(ray, x, y, top, 0.0, 0.0, -1.0);
  double best = -std::numeric_limits<double>::infinity();
  const int n = dSpaceGetNumGeoms(env_space_);
  for (int i = 0; i < n; ++i) {
    dContactGeom c;
    if (dCollide(ray, dSpaceGetGeom(env_space_, i), 1, &c, sizeof(dContactGeom)) > 0) best = std::max(best, c.pos[2]);
  }
  dGeomDestroy(ray);
  return best;
}

ContactWrench OdeWorld::LinkContactWrench(int link) const {
  ContactWrench w;
  const int body = link_body_[link];
  for (int i = 0; i < num_contacts_; ++i) {
    const ContactRecord& r = records_[i];
    if (r.robot_body != body) continue;
    const Vec3 f = r.robot_is_body1 ? V(feedback_[i].f1) : V(feedback_[i].f2);
    w.force_world += f;
    w.torque_world_origin += r.pos.cross(f);
    ++w.contacts;
  }
  return w;
}

bool OdeWorld::CenterOfPressure(Vec2* cop, double* fz_total) const {
  Vec2 moment = Vec2::Zero();
  double fz = 0.0;
  for (int i = 0; i < num_contacts_; ++i) {
    const ContactRecord& r = records_[i];
    if (r.robot_body < 0) continue;
    const double f = r.robot_is_body1 ? feedback_[i].f1[2] : feedback_[i].f2[2];
    moment += f * r.pos.head<2>();
    fz += f;
  }
  *fz_total = fz;
  if (fz <= 1e-6) return false;
  *cop = moment / fz;
  return true;
}

}  // namespace fw::sim
