// CBiRRT with J_multi (Sec. V-C) on the three Fig. 5 problems taken from a plan of the paper's
// stairs (fig5_transitions.hpp). Every path is checked point by point and chord by chord by an
// independent validator, with the planner's own guarantees as tolerances: every point on the
// manifold to manifold_tolerance, every chord between consecutive points to edge_tolerance.
#include <gtest/gtest.h>

#include <random>

#include "fig5_transitions.hpp"
#include "mc/cbirrt/cbirrt.hpp"
#include "mc/model/kinematics.hpp"
#include "model_fixtures.hpp"
#include "stairs_fixture.hpp"

namespace mc {
namespace {

using testing::toro;

struct Fig5 {
  const Model& m = toro();
  CollisionChecker checker{m, testing::stairs_obstacles(), Configuration::neutral(m)};
  std::vector<testing::Fig5Transition> transitions = testing::fig5_transitions(m, checker);
  static Fig5& get() {  // one plan of the stairs for every test
    static Fig5 fixture;
    return fixture;
  }
};

// The largest error of any contact frame at q (anchored on the chain's first contact): position
// [m] and rotation [rad], from the model alone, as the planner's max-abs component error.
double constraint_error(const Model& m, const std::vector<Contact>& contacts, const Eigen::VectorXd& q) {
  ClosedChain chain(m, contacts);
  const Configuration c = chain.anchored(q);
  Data d(m);
  forward_kinematics(m, d, c);
  double worst = 0;
  for (const auto& k : contacts) {
    const Pose X = frame_pose(m, d, m.frame(k.end_effector));
    worst = std::max(worst, (X.p - k.pose.p).cwiseAbs().maxCoeff());
    if (k.type == Contact::Type::kUnilateral)
      worst = std::max(worst, log_so3(k.pose.R * X.R.transpose()).cwiseAbs().maxCoeff());
  }
  return worst;
}

// Joint limits, quasi-static stability and collisions of one path point. Contacts may touch what
// they stand on or hold; a free foot may graze its own support by up to 2 mm near its contact,
// and touch it to any depth on its placement.
void expect_valid_point(Fig5& f, const testing::Fig5Transition& t, const Eigen::VectorXd& q, double stability,
                        const std::string& where) {
  const Model& m = f.m;
  ClosedChain chain(m, t.leg.chain);
  const Configuration c = chain.anchored(q);
  for (int j = 0; j < m.nq(); ++j) {
    ASSERT_GE(c.q[j], m.joints[j].lower - 1e-9) << where << " " << m.joints[j].name;
    ASSERT_LE(c.q[j], m.joints[j].upper + 1e-9) << where << " " << m.joints[j].name;
  }
  Data d(m);
  forward_kinematics(m, d, c);
  com_jacobian(m, d);
  ForceDistribution fd;
  fd.set_contacts(m, d, t.leg.chain);
  ASSERT_LE(fd.quasi_static().e_qp, stability) << where;
  std::vector<std::pair<int, int>> allowed;
  for (const auto& k : t.leg.chain)
    for (int o : f.checker.obstacles_near(k.pose.p, k.type == Contact::Type::kUnilateral ? 0.005 : 0.05))
      allowed.emplace_back(m.frames[m.frame(k.end_effector)].body, o);
  for (const auto& k : t.leg.free_contacts)
    if (k.type == Contact::Type::kBilateral)
      for (int o : f.checker.obstacles_near(k.pose.p, 0.05))
        allowed.emplace_back(m.frames[m.frame(k.end_effector)].body, o);
  f.checker.set_allowed(allowed);
  f.checker.update(d);
  for (const auto& hit : f.checker.close_pairs(0.0)) {
    if (hit.distance >= 0) continue;
    bool grazing = false;
    for (const auto& k : t.leg.free_contacts) {
      if (k.type != Contact::Type::kUnilateral || !hit.environment) continue;
      const int foot = m.frames[m.frame(k.end_effector)].body;
      const auto own = f.checker.obstacles_near(k.pose.p, 0.005);
      const Pose X = frame_pose(m, d, m.frame(k.end_effector));
      const bool on_placement =
          (X.p - k.pose.p).norm() < 1e-3 && log_so3(X.R.transpose() * k.pose.R).norm() < 1e-3;  // any depth
      grazing |= m.collisions[hit.shape].body == foot && std::count(own.begin(), own.end(), hit.other) &&
                 (on_placement || hit.distance > -0.002);
    }
    ASSERT_TRUE(grazing) << where << ": " << f.checker.describe(hit);
  }
}

void validate_path(Fig5& f, const testing::Fig5Transition& t, const CbirrtResult& r, const CbirrtOptions& o) {
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), t.leg.q_start);
  EXPECT_EQ(r.path.back(), t.leg.q_goal);
  // the ends are the IK's stances, re-anchored: accepted up to 1 mN (cbirrt.cpp); the rest 1e-6 N
  for (size_t i = 0; i < r.path.size(); ++i) {
    const std::string where = t.name + " point " + std::to_string(i) + " of " + std::to_string(r.path.size());
    const bool end = i == 0 || i + 1 == r.path.size();
    ASSERT_LE(constraint_error(f.m, t.leg.chain, r.path[i]), end ? 10 * o.manifold_tolerance : o.manifold_tolerance)
        << where;
    expect_valid_point(f, t, r.path[i], end ? 1e-3 : 1e-6, where);
    if (i == 0) continue;
    const Eigen::VectorXd mid = 0.5 * (r.path[i - 1] + r.path[i]);
    ASSERT_LE(constraint_error(f.m, t.leg.chain, mid), o.edge_tolerance + o.manifold_tolerance) << where << " chord";
    ASSERT_LE((r.path[i] - r.path[i - 1]).norm(), 2 * o.step) << where;
  }
}

// A sole standing 3 mm below the top of the ground's solid (perceived ground above the sole that
// stands on it): as a path's end, on its placement, the free foot is valid, as the stance IK
// holds it; 5 mm off that placement it is a collision (only 2 mm of grazing there).
TEST(ChainValidity, AFreeFootOnItsPlacementMayTouchItsSurfaceToAnyDepth) {
  const Model& m = toro();
  Obstacle ground;
  ground.name = "ground", ground.pose.p = Vec3(0, 0, -0.05), ground.size = Vec3(4, 4, 0.1);
  CollisionChecker checker(m, {ground}, Configuration::neutral(m));
  Contact left = testing::foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0));
  Contact right = testing::foot_contact("r_sole", "R1", Vec3(0.03, -0.095, -0.003));
  StanceSolver solver(m, testing::toro_stance_options());
  solver.set_collision_checker(&checker);
  const std::vector<Contact> holding = {left};  // the right foot about to lift off
  const StanceResult stance = solver.solve({left, right}, testing::crouched_start(m), nullptr, &holding);
  ASSERT_TRUE(stance.ok()) << stance.message;
  ClosedChain chain(m, {left});
  {
    ChainValidity validity(m, {left}, &checker);
    validity.allow_free({right});
    EXPECT_EQ(validity.check(chain.anchored(stance.config.q), 1e-3), "");
  }
  Contact beside = right;
  beside.pose.p.x() += 0.005;
  ChainValidity validity(m, {left}, &checker);
  validity.allow_free({beside});
  EXPECT_NE(validity.check(chain.anchored(stance.config.q), 1e-3).find("collision r_foot - ground"), std::string::npos);
}

TEST(Cbirrt, Fig5ProblemsComeFromThePlanAndAreNotTrivial) {
  Fig5& f = Fig5::get();
  ASSERT_EQ(f.transitions.size(), 3u);
  for (const auto& t : f.transitions) {
    EXPECT_GE(t.joint_distance, testing::kMinJointDistance) << t.name;
    EXPECT_GE(t.largest_motion, testing::kMinMotion) << t.name;
    // both ends hold the chain: they are the IK's stances of the plan
    EXPECT_LE(constraint_error(f.m, t.leg.chain, t.leg.q_start), 1e-4) << t.name;
    EXPECT_LE(constraint_error(f.m, t.leg.chain, t.leg.q_goal), 1e-4) << t.name;
  }
}

// The paper: J_multi solves every problem at every step size. Here at the smallest, the default
// and the largest, where chords between nodes strayed up to 8.5e-4 m before they were checked.
TEST(Cbirrt, JmultiSolvesEveryFig5ProblemAndEveryPointAndChordHolds) {
  Fig5& f = Fig5::get();
  for (double eps : {0.01, 0.05, 0.2}) {
    for (const auto& t : f.transitions) {
      CbirrtOptions o;
      o.step = eps;
      o.time_limit = 10;  // far above the milliseconds these take: a timeout is a failure
      o.free_contacts = t.leg.free_contacts;
      const CbirrtResult r = plan_cbirrt(f.m, t.leg.chain, &f.checker, t.leg.q_start, t.leg.q_goal, o);
      ASSERT_TRUE(r.solved) << t.name << " eps " << eps << ": " << r.message;
      EXPECT_GT(r.nodes, 0);
      SCOPED_TRACE(t.name + " eps " + std::to_string(eps));
      validate_path(f, t, r, o);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(Cbirrt, BerensonsCbirrtSolvesThemToo) {
  Fig5& f = Fig5::get();
  for (const auto& t : f.transitions) {
    CbirrtOptions o;
    o.use_null_space = false;
    o.time_limit = 10;
    o.free_contacts = t.leg.free_contacts;
    const CbirrtResult r = plan_cbirrt(f.m, t.leg.chain, &f.checker, t.leg.q_start, t.leg.q_goal, o);
    ASSERT_TRUE(r.solved) << t.name << ": " << r.message;
    validate_path(f, t, r, o);
  }
}

TEST(Cbirrt, SameSeedSamePath) {
  Fig5& f = Fig5::get();
  const auto& t = f.transitions.back();
  CbirrtOptions o;
  o.free_contacts = t.leg.free_contacts;
  const CbirrtResult a = plan_cbirrt(f.m, t.leg.chain, &f.checker, t.leg.q_start, t.leg.q_goal, o);
  const CbirrtResult b = plan_cbirrt(f.m, t.leg.chain, &f.checker, t.leg.q_start, t.leg.q_goal, o);
  ASSERT_TRUE(a.solved && b.solved) << a.message << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

// Eq. (22): a step in the null space of J_multi leaves the manifold only to second order in
// its length (the drift the correction removes); an unprojected step leaves it to first order.
TEST(Cbirrt, NullSpaceStepsDriftQuadratically) {
  Fig5& f = Fig5::get();
  const auto& t = f.transitions.back();
  ClosedChain chain(f.m, t.leg.chain);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 1);
  Eigen::VectorXd dir(f.m.nq());
  for (int j = 0; j < f.m.nq(); ++j) dir[j] = n(rng);
  dir.normalize();
  Eigen::VectorXd q = t.leg.q_start;
  ASSERT_TRUE(chain.correct(q, 1e-12, 50));  // exactly on the manifold
  Eigen::VectorXd e(chain.codimension());
  auto drift = [&](double eps, bool project) {
    Eigen::VectorXd dq = eps * dir;
    if (project) dq = chain.project_step(q, dq);
    chain.error(q + dq, e);
    return e.norm();
  };
  const double raw1 = drift(0.02, false), raw2 = drift(0.01, false);
  const double proj1 = drift(0.02, true), proj2 = drift(0.01, true);
  EXPECT_NEAR(raw1 / raw2, 2.0, 0.2);    // first order
  EXPECT_NEAR(proj1 / proj2, 4.0, 0.4);  // second order
  EXPECT_LT(proj2, 0.05 * raw2);
}

// The baseline must solve these problems too, with paths as valid as ours (its geodesic
// interpolation projects every state to our tolerance; its chords are not refined, so they are
// held to the drift of its delta: second order, below 1e-3 at 0.05 rad).
TEST(Cbirrt, OmplProjectedBaselineSolvesTheFig5Problems) {
  Fig5& f = Fig5::get();
  for (const auto& t : f.transitions) {
    CbirrtOptions o;
    o.time_limit = 20;
    o.free_contacts = t.leg.free_contacts;
    const CbirrtResult r = plan_ompl_projected(f.m, t.leg.chain, &f.checker, t.leg.q_start, t.leg.q_goal, o);
    ASSERT_TRUE(r.solved) << t.name << ": " << r.message;
    ASSERT_GE(r.path.size(), 2u);
    for (size_t i = 0; i < r.path.size(); ++i) {
      ASSERT_LE(constraint_error(f.m, t.leg.chain, r.path[i]), 10 * o.manifold_tolerance) << t.name << " " << i;
      expect_valid_point(f, t, r.path[i], i == 0 || i + 1 == r.path.size() ? 1e-3 : 1e-6,
                         t.name + " point " + std::to_string(i));
    }
  }
}

TEST(Cbirrt, InvalidEndpointsAreReported) {
  Fig5& f = Fig5::get();
  const auto& t = f.transitions.back();  // on [L2, H1]: the hand closes the chain
  Eigen::VectorXd off = t.leg.q_goal;
  off[0] += 0.3;  // breaks the chain
  const CbirrtResult r = plan_cbirrt(f.m, t.leg.chain, &f.checker, t.leg.q_start, off, CbirrtOptions{});
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.message, "goal is not on the closed chain");
}

}  // namespace
}  // namespace mc
