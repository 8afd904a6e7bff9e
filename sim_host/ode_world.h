// ode_world.h: the ODE plant: one body per rigid body of the robot (fixed links merged), hinge
// and slider joints with limits, collision primitives, terrain geometry, contacts with
// feedback. The only place (with its .cc) that talks to ODE about the robot.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "firmware/core/types.h"
#include "sim_host/robot_description.h"

namespace fw::sim {

struct WorldOptions {
  double dt_s = 0.0005;              // physics step
  double gravity_mps2 = 9.81;        // along -z
  // QuickStep settings that keep Atlas standing under joint PD (DESIGN.md s6: DRCSim used
  // 50 iterations, SOR 1.4 at 1 ms; ODE's default 20 / 1.3 fell).
  int iterations = 50;
  double sor = 1.4;
  double erp = 0.2;
  double cfm = 0.0;
  // Contact stiffness per contact point, mapped as Gazebo does: soft_erp = dt kp / (dt kp + kd),
  // soft_cfm = 1 / (dt kp + kd) (DRCSim feet: kp 1e6 N/m, kd 100 N s/m, mu 1.5).
  double contact_kp_Npm = 1e6;
  double contact_kd_Nspm = 100.0;
  double mu = 1.0;
  std::uint64_t seed = 1;            // ODE's own generator (QuickStep row order)
  // Smallest rotational inertia any ODE body gets (kg m^2, added isotropically to bodies whose
  // smallest principal moment is below it); 0 keeps the URDF values. See README (sim).
  double min_inertia_kgm2 = 0.0;
  bool exact_solver = false;         // dWorldStep (Dantzig LCP, ~10x slower) instead of QuickStep
};

// One terrain geometry as it is now (the replay file draws it): the plane z = 0 or a box.
struct TerrainPiece {
  bool plane = false;
  Vec3 box_size_m = Vec3::Zero();  // full edge lengths (boxes)
  Iso3 pose = Iso3::Identity();    // box frame (its centre) in the world
  bool moving = false;             // a dynamic box (loose blocks)
};

// Sum of the contact wrenches the environment exerts on one robot body in the last step.
struct ContactWrench {
  Vec3 force_world = Vec3::Zero();
  Vec3 torque_world_origin = Vec3::Zero();  // about the world origin
  int contacts = 0;
};

class OdeWorld {
 public:
  OdeWorld();
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  // Creates bodies, joints and geoms for `robot` in its q = 0 configuration (which defines the
  // zero of every joint). false with *error on failure.
  bool Build(const RobotDescription& robot, const WorldOptions& options, std::string* error);

  // Terrain (static unless a mass is given).
  void AddGroundPlane();
  void AddStaticBox(const Vec3& center, const Mat3& rotation, const Vec3& size);
  void AddDynamicBox(const Vec3& center, const Mat3& rotation, const Vec3& size, double mass_kg);

  // Places the robot at base pose `base` (root link frame) with joint positions q (indexed like
  // robot.joints()), all velocities zero.
  void SetRobotState(const Iso3& base, const std::vector<double>& q_by_joint);

  // Efforts and forces for the next Step (cleared after it).
  void AddJointEffort(int joint, double effort);
  void AddLinkForce(int link, const Vec3& force_world);  // at the CoM of the link's body
  // Implicit joint damper for the next Step: the joint's motor row applies
  //   effort = kd (target_velocity - qd_end)  clamped to [-max_effort, max_effort],
  // with qd_end the velocity at the end of the step (ODE: dParamVel, dParamFMax and the row's
  // CFM = 1 / kd). kd <= 0 or max_effort <= 0 switches the motor row off.
  void SetJointMotor(int joint, double target_velocity, double kd, double max_effort);
  // Coulomb friction of a joint as an implicit zero-velocity row (an extra ODE angular motor)
  // limited to friction_Nm; 0 removes it. Hinges only.
  void SetJointFriction(int joint, double friction_Nm);

  // One physics step of options.dt_s: collision, QuickStep, contact feedback.
  void Step();

  // Position after the last Step or SetRobotState, rad or m, URDF convention, unwrapped.
  double JointPosition(int joint) const;
  double JointVelocity(int joint) const;
  Iso3 LinkPose(int link) const;
  // Linear velocity of the link frame origin and angular velocity, world axes.
  Vec3 LinkOriginVelocity(int link) const;
  Vec3 LinkAngularVelocity(int link) const;
  Vec3 CenterOfMass() const;
  Vec3 LinearMomentum() const;
  double robot_mass_kg() const { return robot_mass_kg_; }
  // Contact wrench on the body that carries `link`, summed over the last Step.
  ContactWrench LinkContactWrench(int link) const;
  // Centre of pressure of all robot-environment contacts of the last step (world xy), and the
  // total vertical force; false when no contact carries force.
  bool CenterOfPressure(Vec2* cop, double* fz_total) const;
  // Height of the highest terrain surface (ground, boxes, blocks) below (x, y), found with a
  // vertical ray from z = 10 m; -infinity when there is none (scenario space).
  double TerrainHeight(double x, double y) const;
  // The terrain in the order it was added (stable over the run; moving boxes at their pose now).
  std::vector<TerrainPiece> TerrainPieces() const;
  int body_of_link(int link) const { return link_body_[link]; }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int last_contact_count() const { return num_contacts_; }

 private:
  struct Body {
    dBodyID id = nullptr;
    int main_link = -1;
    Vec3 com_in_main_link = Vec3::Zero();
    double mass_kg = 0.0;
  };
  struct Joint {
    dJointID id = nullptr;
    dJointID friction = nullptr;  // dAMotor for Coulomb friction (hinges only)
    bool hinge = true;
    double turns = 0.0;       // unwrapping of the hinge angle (continuous joints)
    double last_angle = 0.0;
    double q = 0.0;           // position after the last Step / SetRobotState (cached)
  };
  struct ContactRecord {
    int robot_body = -1;
    bool robot_is_body1 = true;
    Vec3 pos = Vec3::Zero();
  };
  static constexpr int kMaxContacts = 512;
  static constexpr int kMaxContactsPerPair = 8;

  static void NearCallback(void* data, dGeomID a, dGeomID b);
  void Collide(dGeomID a, dGeomID b);
  void UpdateUnwrap();
  // Pose of the ODE body frame (at the body CoM) in the main link frame is Translation(com).
  Iso3 BodyPose(int body) const;

  const RobotDescription* robot_ = nullptr;
  WorldOptions options_;
  dWorldID world_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dSpaceID env_space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  std::vector<Body> bodies_;
  std::vector<int> link_body_;            // link -> body
  std::vector<Iso3> link_in_body_frame_;  // link frame in its ODE body frame
  std::vector<Joint> joints_;             // indexed like robot.joints() (fixed: id null)
  std::vector<dBodyID> env_bodies_;
  std::vector<dGeomID> env_geoms_;  // terrain in the order added (TerrainPieces)
  double robot_mass_kg_ = 0.0;
  double soft_erp_ = 0.0, soft_cfm_ = 0.0;
  std::array<dJointFeedback, kMaxContacts> feedback_{};
  std::array<ContactRecord, kMaxContacts> records_{};
  int num_contacts_ = 0;
};

}  // namespace fw::sim
