// Physics of the simulated world, with tolerances from the physics: energy, momentum,
// static equilibrium against libmc's gravity vector, contact and grasp behaviour.
#include <gtest/gtest.h>

#include "mc/force/force_distribution.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "model_fixtures.hpp"
#include "sim_world.hpp"

namespace mc {
namespace {

using testing::toro;

Scene flat_ground() {
  Scene s;
  s.name = "flat";
  SceneShape ground;
  ground.name = "ground";
  ground.size = Vec3(10, 10, 0.1);
  ground.pose.p = Vec3(0, 0, -0.05);
  ground.friction = 0.8;
  s.shapes.push_back(ground);
  return s;
}

// TORO on its soles: base height so that the soles touch z = 0.
Configuration standing(const Model& m, double crouch = 0.0) {
  Configuration c = Configuration::neutral(m);
  for (const char* side : {"l_", "r_"}) {
    c.q[m.joint(std::string(side) + "hip_pitch")] = -crouch;
    c.q[m.joint(std::string(side) + "knee")] = 2 * crouch;
    c.q[m.joint(std::string(side) + "ankle_pitch")] = -crouch;
  }
  Data d(m);
  forward_kinematics(m, d, c);
  c.base_position.z() = -frame_pose(m, d, m.frame("l_sole")).p.z();
  return c;
}

double potential(const Model& m, const Configuration& c) {
  Data d(m);
  forward_kinematics(m, d, c);
  center_of_mass(m, d);
  return -m.total_mass * m.gravity.dot(d.com);
}

// A passive robot (no joint damping, no motors) dropped from three heights: the collapse after
// landing is chaotic (1e-7 m of height moves the worst impact from one foot to the other), so
// one drop says little. The simulator must not create energy (kinetic plus potential never
// above the start: contacts only dissipate), must stop the fall within 5 mm of penetration,
// and must bring the body to rest: after 5 s the base is still and the kinetic energy left is
// below 1e-3 of the 500-700 J the fall released. (An undamped limb may keep swinging: in one
// collapse a limb kept 0.08 J for seconds, which is physics, not a failure to come to rest.)
TEST(SimWorld, PassiveRobotDroppedOnGroundComesToRest) {
  const Model& m = toro();
  for (const double height : {0.02, 0.05, 0.10}) {
    SimWorld sim(m, flat_ground(), SimConfig{});
    Configuration c = standing(m);
    c.base_position.z() += height;
    sim.reset(c);
    const double start = potential(m, sim.state().config);
    double worst_penetration = 0, most_energy = -HUGE_VAL;
    for (int i = 0; i < 5000; ++i) {
      sim.step();
      for (const auto& k : sim.contacts()) worst_penetration = std::max(worst_penetration, k.penetration);
      ASSERT_TRUE(sim.state().nu.allFinite()) << "exploded at step " << i << " from " << height << " m";
      most_energy = std::max(most_energy, sim.kinetic_energy() + potential(m, sim.state().config));
    }
    const double released = start - sim.kinetic_energy() - potential(m, sim.state().config);
    EXPECT_LT(most_energy - start, 0.01) << "from " << height << " m";  // J
    EXPECT_LT(worst_penetration, 0.005) << "from " << height << " m";
    EXPECT_LT(sim.kinetic_energy(), 1e-3 * released) << "still moving after 5 s, from " << height << " m";
    EXPECT_LT(sim.state().nu.head<3>().norm(), 0.01) << "from " << height << " m";      // m/s
    EXPECT_LT(sim.state().nu.segment<3>(3).norm(), 0.01) << "from " << height << " m";  // rad/s
    EXPECT_GT(sim.state().config.base_position.z(), 0.05);                              // on the ground, not through it
    EXPECT_LT(sim.state().config.base_position.z(), 1.1);
  }
}

// Worst deviation of the total energy over 10 s, and the largest kinetic energy reached.
std::pair<double, double> pendulum_energy_drift(const SimConfig& cfg) {
  const Model m = load_urdf_file(std::string(MC_TEST_DATA) + "/pendulum.urdf");
  SimWorld sim(m, Scene{}, cfg);
  Configuration c = Configuration::neutral(m);
  c.q << 1.2, -0.7;
  sim.reset(c);
  const double e0 = sim.kinetic_energy() + potential(m, sim.state().config);
  double worst = 0, swing = 0;
  const int steps = static_cast<int>(std::lround(10.0 / cfg.timestep));
  for (int i = 0; i < steps; ++i) {
    sim.step();
    const double e = sim.kinetic_energy() + potential(m, sim.state().config);
    worst = std::max(worst, std::fabs(e - e0) / std::fabs(e0 - potential(m, Configuration::neutral(m))));
    swing = std::max(swing, sim.kinetic_energy());
  }
  return {worst, swing};
}

// Energy relative to the pendulum's rest state (about 2.6 J here).
TEST(SimWorld, FrictionlessPendulumConservesEnergy) {
  SimConfig rk4;
  rk4.fixed_base = true;
  rk4.rk4 = true;  // contact-free: Bullet's RK4 integrator
  const auto [drift_rk4, swing] = pendulum_energy_drift(rk4);
  EXPECT_GT(swing, 1.0);  // it really swings: joules of kinetic energy
  EXPECT_LT(drift_rk4, 0.01);
  // The default semi-implicit Euler gains energy at O(dt): within 1% at 0.1 ms.
  SimConfig euler;
  euler.fixed_base = true;
  euler.timestep = 1e-4;
  EXPECT_LT(pendulum_energy_drift(euler).first, 0.01);
}

TEST(SimWorld, LibmcGravityTorquesHoldTheFixedBaseRobot) {
  const Model& m = toro();
  SimConfig cfg;
  cfg.fixed_base = true;
  SimWorld sim(m, Scene{}, cfg);
  Data d(m);
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    Configuration c = testing::random_configuration(m, rng);
    c.base_position = Vec3(0, 0, 1);
    c.base_orientation = Eigen::Quaterniond::Identity();
    // keep away from the joint limits, where Bullet's limit constraints would act
    for (int j = 0; j < m.nq(); ++j) {
      const Joint& jt = m.joints[j];
      c.q[j] = std::clamp(c.q[j], jt.lower + 0.05, jt.upper - 0.05);
    }
    sim.reset(c);
    forward_kinematics(m, d, c);
    std::vector<Vec3> start;
    for (int b = 0; b < m.num_bodies(); ++b) start.push_back(d.body[b].p);
    for (int i = 0; i < 5000; ++i) {
      forward_kinematics(m, d, sim.state().config);
      com_jacobian(m, d);
      gravity_vector(m, d);
      sim.set_joint_torques(d.gravity.tail(m.nq()));  // tau = g(q): exact compensation
      sim.step();
    }
    forward_kinematics(m, d, sim.state().config);
    double drift = 0;
    for (int b = 0; b < m.num_bodies(); ++b) drift = std::max(drift, (d.body[b].p - start[b]).norm());
    EXPECT_LT(drift, 0.001) << "trial " << trial;
  }
}

TEST(SimWorld, PushChangesMomentumByTheImpulse) {
  const Model& m = toro();
  SimConfig cfg;
  cfg.gravity = Vec3::Zero();
  SimWorld sim(m, Scene{}, cfg);
  sim.reset(standing(m));
  const Vec3 force(50, 20, -30);
  sim.push(0, force, Vec3(0, 0, 5), 0.2);
  for (int b : {m.frames[m.frame("l_grasp")].body}) sim.push(b, Vec3(0, -10, 0), Vec3::Zero(), 0.1);
  const Vec3 p0 = sim.linear_momentum();
  for (int i = 0; i < 400; ++i) sim.step();
  const Vec3 expected = force * 0.2 + Vec3(0, -10, 0) * 0.1;
  EXPECT_LT((sim.linear_momentum() - p0 - expected).norm(), 0.02 * expected.norm());
  // the IMU's base acceleration is the change of the base origin's velocity over the step
  sim.push(0, force, Vec3(0, 0, 5), 0.01);
  const Vec3 v1 = sim.state().nu.head<3>();
  sim.step();
  const Vec3 v2 = sim.state().nu.head<3>();
  EXPECT_LT((sim.state().base_acceleration - (v2 - v1) / sim.config().timestep).norm(), 1e-6);
  EXPECT_GT(sim.state().base_acceleration.norm(), 0.1);
}

TEST(SimWorld, GraspHoldsUnderA200NewtonPullAndReleases) {
  const Model& m = toro();
  SimConfig cfg;
  cfg.fixed_base = true;
  Data d(m);
  const Configuration c = standing(m);
  forward_kinematics(m, d, c);
  const Pose hand = frame_pose(m, d, m.frame("l_grasp"));
  Scene scene;
  SceneShape rail;
  rail.name = "handrail";
  rail.type = SceneShape::Type::kCylinder;
  rail.size = Vec3(0.02, 0.02, 1.0);
  rail.pose.R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();  // along x
  rail.pose.p = hand.p + Vec3(0.1, 0, 0.01);
  rail.graspable = true;
  scene.shapes.push_back(rail);
  SceneShape far = rail;
  far.name = "far_rail";
  far.pose.p = hand.p + Vec3(0, 0.3, 0);
  scene.shapes.push_back(far);
  SimWorld sim(m, scene, cfg);
  sim.reset(c);

  const std::string refused = sim.grasp("l_grasp", "far_rail");
  EXPECT_NE(refused.find("l_grasp is 0.300 m from far_rail (tolerance 0.030 m)"), std::string::npos) << refused;
  EXPECT_NE(sim.grasp("l_grasp", "nothing").find("no shape"), std::string::npos);
  ASSERT_EQ(sim.grasp("l_grasp", "handrail"), "");
  EXPECT_TRUE(sim.grasping("l_grasp"));

  const int hand_body = m.frames[m.frame("l_grasp")].body;
  auto grasp_point = [&] {
    forward_kinematics(m, d, sim.state().config);
    return frame_pose(m, d, m.frame("l_grasp")).p;
  };
  const Vec3 held = grasp_point();
  sim.push(hand_body, Vec3(0, 200, 0), Vec3::Zero(), 1.0);  // pull outwards, away from the body
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    sim.step();
    worst = std::max(worst, (grasp_point() - held).norm());
  }
  EXPECT_LT(worst, 0.005) << "the grasp let the hand slip";
  // The wrist sensor sees the rail pulling back: about -200 N along world y.
  const auto w = sim.sensor_wrench(m.frame("l_wrist_ft"));
  forward_kinematics(m, d, sim.state().config);
  const Vec3 f_world = frame_pose(m, d, m.frame("l_wrist_ft")).R * w.head<3>();
  EXPECT_LT(f_world.y(), -150.0) << f_world.transpose();

  ASSERT_EQ(sim.release("l_grasp"), "");
  EXPECT_FALSE(sim.grasping("l_grasp"));
  sim.push(hand_body, Vec3(0, 200, 0), Vec3::Zero(), 0.3);
  for (int i = 0; i < 300; ++i) sim.step();
  EXPECT_GT((grasp_point() - held).norm(), 0.05) << "released hand did not move";
}

// A joint PD around the initial posture plus, as feed-forward, the quasi-static torques of
// libmc's force distribution for the two-foot stance (eq. 27), for `steps` ticks.
struct Standing {
  Vec3 l_slide, r_slide;      // sole displacements [m]
  double base_height_change;  // [m]
  double contact_fz;          // total vertical contact force at the end [N]
  double sensor_fz;           // the ankle F/T sensors' vertical forces, world frame [N]
  double mean_iterations;     // of the contact solver
};

Standing stand_under_pd(const SimConfig& config, int steps) {
  const Model& m = toro();
  SimWorld sim(m, flat_ground(), config);
  const Configuration c = standing(m, 0.15);
  sim.reset(c);
  Data d(m);
  forward_kinematics(m, d, c);
  com_jacobian(m, d);
  ForceDistribution fd;
  std::vector<Contact> feet(2);
  feet[0].end_effector = "l_sole", feet[1].end_effector = "r_sole";
  fd.set_contacts(m, d, feet);
  const Eigen::VectorXd tau_static = fd.quasi_static().tau;
  auto sole = [&](const char* f) {
    forward_kinematics(m, d, sim.state().config);
    return frame_pose(m, d, m.frame(f)).p;
  };
  // Gains in proportion to each joint's strength: stiff legs, soft wrists (a stiff PD on a
  // light wrist is unstable when integrated explicitly at 1 kHz).
  Eigen::VectorXd kp(m.nq()), kd(m.nq());
  for (int j = 0; j < m.nq(); ++j) kp[j] = 8.0 * m.joints[j].effort_limit, kd[j] = 0.1 * m.joints[j].effort_limit;
  const Vec3 l0 = sole("l_sole"), r0 = sole("r_sole");
  long iterations = 0;
  for (int i = 0; i < steps; ++i) {
    const SimState s = sim.state();
    sim.set_joint_torques(tau_static + kp.cwiseProduct(c.q - s.config.q) - kd.cwiseProduct(s.nu.tail(m.nq())));
    sim.step();
    iterations += sim.solver_iterations_used();
  }
  Standing r;
  r.l_slide = sole("l_sole") - l0;
  r.r_slide = sole("r_sole") - r0;
  r.base_height_change = sim.state().config.base_position.z() - c.base_position.z();
  r.contact_fz = 0;
  for (const auto& k : sim.contacts()) r.contact_fz += k.force.z();
  r.sensor_fz = 0;
  for (const char* ft : {"l_ankle_ft", "r_ankle_ft"}) {
    forward_kinematics(m, d, sim.state().config);
    r.sensor_fz += (frame_pose(m, d, m.frame(ft)).R * sim.sensor_wrench(m.frame(ft)).head<3>()).z();
  }
  r.mean_iterations = double(iterations) / steps;
  return r;
}

// The robot should not move at all, and Bullet's ground must carry exactly the weight libmc
// distributed.
TEST(SimWorld, StandsUnderJointPdWithFeetStill) {
  const Model& m = toro();
  const Standing r = stand_under_pd(SimConfig{}, 10000);
  EXPECT_LT(r.l_slide.norm(), 0.001);
  EXPECT_LT(r.r_slide.norm(), 0.001);
  EXPECT_NEAR(r.base_height_change, 0, 0.002);  // still up, barely sagging
  EXPECT_NEAR(r.contact_fz, m.total_mass * 9.81, 1e-3 * m.total_mass * 9.81);
  // the ankle F/T sensors read the ground's wrench: together the weight
  EXPECT_NEAR(r.sensor_fz, m.total_mass * 9.81, 1e-3 * m.total_mass * 9.81);
}

// Warm-started contacts (contact_solver.hpp) reach the same standing equilibrium as Bullet's
// cold start in fewer iterations: same soles and heights to 0.1 mm, same ground force to 0.1%.
TEST(SimWorld, WarmStartedContactsConvergeFasterToTheSameEquilibrium) {
  const Model& m = toro();
  SimConfig cold;
  cold.contact_warm_start = 0;
  const Standing a = stand_under_pd(cold, 2000), b = stand_under_pd(SimConfig{}, 2000);
  ASSERT_GT(SimConfig{}.contact_warm_start, 0);
  EXPECT_LT(b.mean_iterations, 0.95 * a.mean_iterations);
  EXPECT_LT((a.l_slide - b.l_slide).norm(), 1e-4);
  EXPECT_LT((a.r_slide - b.r_slide).norm(), 1e-4);
  EXPECT_NEAR(a.base_height_change, b.base_height_change, 1e-4);
  EXPECT_NEAR(a.contact_fz, b.contact_fz, 1e-3 * m.total_mass * 9.81);
}

// The robot's contacts solved in the links' spatial bases (contact_solver.hpp) are Bullet's own
// solver to rounding: at every step, Bullet builds the same contact rows and runs the same
// sweeps from the same state (SimConfig::check_contact_solver), for a robot dropped onto its
// soles, held by a joint PD, its hand on a rail, and pushed sideways, on a floor
// where it sticks and on one where its soles slide (friction on its cone). Fixed sweeps: an
// early stop lets rounding decide between k and k + 1 of them. (Whole trajectories cannot be
// compared: a change of 1e-15 m in the drop height alone changes the velocities by 2 cm/s at
// touch-down in Bullet's own solver, through which manifold points are made first.)
ContactSolverCheck checked_drop_and_push(double friction, const Vec3& push) {
  const Model& m = toro();
  SimConfig config;
  config.check_contact_solver = true;
  config.solver_residual = 0;
  config.solver_iterations = 30;
  config.grasp_frames = {"l_grasp"};
  Scene floor = flat_ground();
  floor.shapes[0].friction = friction;
  Configuration c = standing(m, 0.15);
  Data d(m);
  forward_kinematics(m, d, c);
  SceneShape rail;  // at the left hand: grasped while standing (a multibody constraint's rows)
  rail.name = "handrail";
  rail.type = SceneShape::Type::kCylinder;
  rail.size = Vec3(0.02, 0.02, 1.0);
  rail.pose.R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
  rail.pose.p = frame_pose(m, d, m.frame("l_grasp")).p;
  rail.graspable = true;
  floor.shapes.push_back(rail);
  SimWorld sim(m, floor, config);
  c.base_position.z() += 0.01;
  sim.reset(c);
  Eigen::VectorXd kp(m.nq()), kd(m.nq());
  for (int j = 0; j < m.nq(); ++j) kp[j] = 8.0 * m.joints[j].effort_limit, kd[j] = 0.1 * m.joints[j].effort_limit;
  size_t most_contacts = 0;
  for (int i = 0; i < 600; ++i) {
    if (i == 100) {
      EXPECT_EQ(sim.grasp("l_grasp", "handrail"), "");
    }
    if (i == 200) sim.push(0, push, Vec3::Zero(), 0.2);
    if (i == 500) {
      EXPECT_EQ(sim.release("l_grasp"), "");
    }
    const SimState s = sim.state();
    sim.set_joint_torques(kp.cwiseProduct(c.q - s.config.q) - kd.cwiseProduct(s.nu.tail(m.nq())));
    sim.step();
    most_contacts = std::max(most_contacts, sim.contacts().size());
  }
  EXPECT_GE(most_contacts, 8u);  // both soles on four points
  return sim.contact_check();
}

TEST(SimWorld, LinkSpaceContactsAreBulletsSolver) {
  for (const double friction : {0.8, 0.1}) {
    const ContactSolverCheck check = checked_drop_and_push(friction, Vec3(40, 150, 0));
    EXPECT_GT(check.rows, 500 * 6 * 3) << "friction " << friction;
    EXPECT_GT(check.solves, 500) << "friction " << friction;
    // rounding: a row is a sum of six products instead of one pass; 30 sweeps
    EXPECT_LT(check.worst_row, 1e-9) << check.row_quantity << ", friction " << friction;
    EXPECT_LT(check.worst_impulse, 1e-9) << "friction " << friction;
  }
}

TEST(SimWorld, RunsAreBitIdentical) {
  const Model& m = toro();
  auto run = [&] {
    SimWorld sim(m, flat_ground(), SimConfig{});
    sim.reset(standing(m, 0.1));
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0, 20);
    for (int i = 0; i < 500; ++i) {
      Eigen::VectorXd tau(m.nq());
      for (int j = 0; j < m.nq(); ++j) tau[j] = n(rng);
      sim.set_joint_torques(tau);
      sim.step();
    }
    return sim.state();
  };
  const SimState a = run(), b = run();
  EXPECT_EQ(a.config.q, b.config.q);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.config.base_position, b.config.base_position);
}

TEST(SimWorld, TorquesAreClampedToTheLimits) {
  const Model& m = toro();
  SimWorld sim(m, flat_ground(), SimConfig{});
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
  tau[0] = 1e6;
  tau[1] = -1e6;
  EXPECT_EQ(sim.set_joint_torques(tau), 2);
  EXPECT_THROW(sim.set_joint_torques(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Configuration bad = Configuration::neutral(m);
  bad.q[0] = std::nan("");
  EXPECT_THROW(sim.reset(bad), std::invalid_argument);
}

}  // namespace
}  // namespace mc
