// The simulated world: the robot as a Bullet btMultiBody (double precision, built from the
// libmc Model) standing in a static scene. No LCM here: the bullet_sim service wraps it.
//
// Physics: one Featherstone step per tick (1 ms by default), joint limits as Bullet
// multibody constraints, no joint damping or motors, no default link damping, contacts with
// Coulomb friction (robot and scene coefficients multiply; the robot's default is 1, so the
// scene's value is the contact's). Joint torques are clamped to the URDF effort limits.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bullet_model.hpp"
#include "contact_solver_check.hpp"
#include "scene.hpp"

class btMultiBodyDynamicsWorld;
class btMultiBodyPoint2Point;
class btCollisionObject;
class btCollisionShape;

namespace mc {

struct SimConfig {
  double timestep = 0.001;        // [s]
  int solver_iterations = 100;    // at most
  double solver_residual = 1e-6;  // squared velocity residual at which the solver stops early
  // Successive over-relaxation of the Gauss-Seidel contact solver. 1.3 (ODE's default) cuts
  // the iterations of TORO standing on the stairs from 19 to 14 but leaves a robot dropped on
  // the ground jittering (kinetic energy 0.02 J after 5 s instead of 1e-4 J): Bullet's 1 kept.
  double solver_sor = 1.0;
  // Contacts start from this fraction of the previous step's impulses (contact_solver.hpp); 0: off.
  double contact_warm_start = 0.85;
  // The robot's contacts built and solved in its contact links' spatial bases (contact_solver.hpp:
  // the same rows and sweeps to rounding, faster); false: Bullet's own rows and sweeps, the
  // reference (warm-started all the same; contact_warm_start 0 for none).
  bool link_space_contacts = true;
  // Tests: Bullet builds every contact row and runs every solve too, from the same state, and
  // the results are compared (contact_check()); the robot on static terrain only.
  bool check_contact_solver = false;
  double robot_friction = 1.0;  // multiplies the scene's friction
  // Compliant robot contacts, per contact point (a sole has four): 3e6 N/m sinks 0.03 mm under
  // TORO standing, and the damping makes a point on a 9 kg share of the robot about critically
  // damped. Rigid contacts (stiffness 0) recover penetration through the velocity (no split
  // impulse for multibodies): a loaded sole bounced between its heel and toe edges and left the
  // ground for single steps under 540 N, at 1 kHz, and crept 1-3 cm in the one-foot-and-hand
  // phases of the stairs climbs; compliant, it stays within 2 mm. 1e6 N/m let the impacts of a
  // passive robot collapsing after a drop sink up to 6.4 mm; 3e6, at most 4.8 mm (2-10 cm drops).
  double contact_stiffness = 3e6;  // [N/m]; 0: rigid contacts with contact_erp
  double contact_damping = 1e4;    // [N s/m]; with contact_stiffness
  // Error reduction of rigid contacts (penetration recovery per step; Bullet's m_erp2). Its
  // default 0.2 let a loaded sole on three manifold points creep and turn (1 cm over 10 s at
  // |f_t| / f_n = 0.05, far inside the friction cone); 0.6 holds it. Joint limits and grasps
  // keep 0.2.
  double contact_erp = 0.6;
  bool self_collision = false;
  bool joint_limits = true;
  bool fixed_base = false;  // the base held in place (tests, calibration)
  Vec3 gravity = Vec3(0, 0, -9.81);
  double grasp_tolerance = 0.03;  // [m] grasp point to the rail's axis
  // Frames of the hands: their bodies do not collide with graspable shapes (a gripper closes
  // around the rail, its grasp frame on the rail's axis; its collision shapes would hold it off)
  std::vector<std::string> grasp_frames;
  bool rk4 = false;              // Bullet's RK4: contact-free runs only (it breaks contacts and constraints)
  bool friction_anchors = true;  // contacts stick where they were made until friction breaks
};

struct SimState {
  double time = 0;                        // [s] simulated
  Configuration config;                   // base pose (root link frame) and joint positions
  Eigen::VectorXd nu;                     // (v_b, w_b, qdot): base origin velocity and angular velocity, world
  Vec3 base_acceleration = Vec3::Zero();  // [m/s^2] of the base origin over the last step
};

struct SimContact {
  int body = 0;       // robot body
  std::string link;   // its URDF link
  std::string other;  // scene shape or robot link
  Vec3 position = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // from `other` into the robot link
  double normal_force = 0;     // [N]
  double penetration = 0;      // [m] > 0 when the shapes overlap
  Vec3 force = Vec3::Zero();   // [N] total contact force on the link (normal and friction)
};

class SimWorld {
 public:
  SimWorld(const Model& model, const Scene& scene, const SimConfig& config);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  const Model& model() const { return model_; }
  const Scene& scene() const { return scene_; }
  const SimConfig& config() const { return config_; }

  // The scene's initial state (base pose, joints), at rest; time restarts at 0.
  void reset();
  // A given configuration at rest. Throws std::invalid_argument on a wrong size or NaN.
  void reset(const Configuration& config);

  // Joint torques for the next step, clamped to the effort limits; returns how many were clamped.
  int set_joint_torques(const Eigen::VectorXd& tau);
  const Eigen::VectorXd& joint_torques() const { return tau_; }
  // Advances one tick.
  void step();

  double time() const { return time_; }
  // Constraint solver iterations of the last step (at most SimConfig::solver_iterations).
  int solver_iterations_used() const;
  SimState state() const;
  double kinetic_energy() const;
  Vec3 linear_momentum() const;

  // A wrench (world frame, about the body's centre of mass) on a body for `duration` seconds.
  void push(int body, const Vec3& force, const Vec3& torque, double duration);
  // A bilateral point constraint between a hand frame and a graspable scene shape; returns an
  // empty string on success, else the reason it was refused.
  std::string grasp(const std::string& frame, const std::string& shape);
  std::string release(const std::string& frame);
  bool grasping(const std::string& frame) const;

  // Contacts of the last step.
  std::vector<SimContact> contacts() const;
  // Wrench the environment exerts on the body of `frame` (contacts and grasps), expressed in
  // that frame and taken about its origin: what a 6-axis F/T sensor there reads, less the
  // inertia of the part beyond it.
  Eigen::Matrix<double, 6, 1> sensor_wrench(int frame) const;

  // With SimConfig::check_contact_solver: how far our contact rows and impulses were from Bullet's.
  const ContactSolverCheck& contact_check() const;

  // The raw multibody, for tests.
  const BulletModel& bullet() const { return *bullet_; }

 private:
  struct Grasp;
  struct Push {
    int body;
    Vec3 force, torque;
    int steps_left;
  };
  void add_colliders();
  void add_scene();
  void sync_colliders();
  void update_limits();
  void release_separated();           // released hands collide with their rails again once apart
  Vec3 base_origin_velocity() const;  // world frame, without building a whole state
  btCollisionObject* collider_of(int body) const;
  btCollisionObject* static_object(const std::string& name) const;

  const Model& model_;
  Scene scene_;
  SimConfig config_;
  std::unique_ptr<BulletModel> bullet_;
  struct Internals;
  std::unique_ptr<Internals> in_;
  std::vector<Push> pushes_;
  std::vector<std::unique_ptr<Grasp>> grasps_;
  Eigen::VectorXd tau_;
  double time_ = 0;
  Vec3 last_base_velocity_ = Vec3::Zero();
  Vec3 base_acceleration_ = Vec3::Zero();
};

}  // namespace mc
