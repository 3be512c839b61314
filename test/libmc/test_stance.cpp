// Stances by hierarchical IK (Sec. V-B), checked by an independent validator: forward
// kinematics of the answer, a fresh force distribution, the contact model and the limits.
#include <gtest/gtest.h>

#include <chrono>

#include "mc/model/kinematics.hpp"
#include "mc/plan/contact_sequence.hpp"
#include "mc/stance/hierarchical_ik.hpp"
#include "model_fixtures.hpp"
#include "stairs_fixture.hpp"

namespace mc {
namespace {

using testing::toro;

using testing::stairs_obstacles;

Contact foot(const std::string& ee, const std::string& label, const Vec3& p, double yaw = 0) {
  return testing::foot_contact(ee, label, p, yaw);
}
Contact rail(const std::string& label, double x) {
  return testing::rail_contact(label, x);
}
ComConfiguration standing_start(const Model& m) {
  return testing::crouched_start(m);
}
StanceOptions toro_options() {
  return testing::toro_stance_options();
}

// The independent check every stance must pass.
void validate(const Model& m, const std::vector<Contact>& contacts, const StanceResult& r,
              CollisionChecker* checker = nullptr) {
  Data d(m);
  const Configuration c = from_com_configuration(m, d, r.y);
  for (const auto& k : contacts) {
    const Pose X = frame_pose(m, d, m.frame(k.end_effector));
    EXPECT_LT((X.p - k.pose.p).norm(), 1e-3) << k.label;
    if (k.type == Contact::Type::kUnilateral) {
      EXPECT_LT(log_so3(X.R.transpose() * k.pose.R).norm(), 0.01) << k.label;
    }
  }
  for (int j = 0; j < m.nq(); ++j) {
    EXPECT_GE(c.q[j], m.joints[j].lower - 1e-9) << m.joints[j].name;
    EXPECT_LE(c.q[j], m.joints[j].upper + 1e-9) << m.joints[j].name;
  }
  com_jacobian(m, d);
  ForceDistribution fd;
  fd.set_contacts(m, d, contacts);
  const auto& f = fd.quasi_static();
  EXPECT_LE(f.e_qp, 1e-6);
  for (size_t i = 0; i < contacts.size(); ++i) EXPECT_LE(contact_violation(contacts[i], f.wrenches[i]), 1e-6);
  for (int j = 0; j < m.nq(); ++j) EXPECT_LE(std::fabs(f.tau[j]), m.joints[j].effort_limit + 1e-6) << m.joints[j].name;
  if (checker) {
    // nothing touches but the feet on their supports and the hand on its rail
    std::vector<std::pair<int, int>> allowed;
    for (const auto& k : contacts)
      for (int o : checker->obstacles_near(k.pose.p, k.type == Contact::Type::kUnilateral ? 0.005 : 0.05))
        allowed.emplace_back(m.frames[m.frame(k.end_effector)].body, o);
    checker->set_allowed(allowed);
    checker->update(d);
    const CollisionDistance worst = checker->closest();
    EXPECT_GT(worst.distance, 0.0) << checker->describe(worst);
  }
}

TEST(Stance, OnTheStairsWithoutCollisions) {
  const Model& m = toro();
  CollisionChecker checker(m, stairs_obstacles(), Configuration::neutral(m));
  StanceSolver solver(m, toro_options());
  solver.set_collision_checker(&checker);
  const std::vector<std::vector<Contact>> stances = {
      {foot("l_sole", "L2", Vec3(0.36, 0.095, 0.05)), foot("r_sole", "R1", Vec3(0.03, -0.095, 0)), rail("H1", 0.2)},
      {foot("l_sole", "L2", Vec3(0.36, 0.095, 0.05)), rail("H1", 0.2)},
      {foot("l_sole", "L3", Vec3(0.58, 0.095, 0.10)), foot("r_sole", "R2", Vec3(0.36, -0.095, 0.05))},
      {foot("l_sole", "L4", Vec3(0.80, 0.095, 0.15)), foot("r_sole", "R4", Vec3(0.80, -0.095, 0.15)),
       rail("H2", 0.64)}};
  for (const auto& contacts : stances) {
    const StanceResult r = solver.solve(contacts, standing_start(m));
    ASSERT_TRUE(r.ok()) << describe(contacts) << ": " << r.message;
    validate(m, contacts, r, &checker);
  }
}

// The tighter model of the robustness pass, built independently of the solver.
double tighter_e_qp(const Model& m, const std::vector<Contact>& contacts, const ComConfiguration& y,
                    const StanceOptions::Robustness& r, std::vector<Eigen::Vector2d>* cops = nullptr) {
  std::vector<Contact> tight = contacts;
  for (auto& c : tight) {
    if (c.type != Contact::Type::kUnilateral) continue;
    const Eigen::Vector2d mid = (c.rect_min + c.rect_max) / 2, half = r.cop_scale * (c.rect_max - c.rect_min) / 2;
    c.rect_min = mid - half, c.rect_max = mid + half, c.friction *= r.friction_scale;
  }
  Data d(m);
  from_com_configuration(m, d, y);
  com_jacobian(m, d);
  ForceDistribution fd;
  fd.options.torque_scale = r.torque_scale;
  fd.set_contacts(m, d, tight);
  const auto& f = fd.quasi_static();
  if (cops)
    for (size_t i = 0; i < contacts.size(); ++i)
      if (contacts[i].type == Contact::Type::kUnilateral) cops->push_back(center_of_pressure(f.wrenches[i]));
  return f.status == ForceDistributionResult::Status::kExact ? 0.0 : f.e_qp;
}

// A stance from the inequality of eq. (18) alone lies on the stable region's boundary; the
// robustness pass moves it inside, where a tighter contact model holds it as well.
TEST(Stance, RobustnessPassMovesStancesInsideTheStableRegion) {
  const Model& m = toro();
  CollisionChecker checker(m, stairs_obstacles(), Configuration::neutral(m));
  StanceOptions plain_options = toro_options();
  plain_options.robustness.iterations = 0;
  StanceSolver robust(m, toro_options()), plain(m, plain_options);
  robust.set_collision_checker(&checker);
  plain.set_collision_checker(&checker);
  const auto& tight = toro_options().robustness;
  const std::vector<std::vector<Contact>> stances = {
      {foot("l_sole", "L2", Vec3(0.36, 0.095, 0.05)), foot("r_sole", "R1", Vec3(0.03, -0.095, 0)), rail("H1", 0.2)},
      {foot("l_sole", "L2", Vec3(0.36, 0.095, 0.05)), rail("H1", 0.2)},
      {foot("r_sole", "R1", Vec3(0.03, -0.095, 0))},
      {foot("l_sole", "L3", Vec3(0.58, 0.095, 0.10)), foot("r_sole", "R2", Vec3(0.36, -0.095, 0.05))}};
  int improved = 0;
  for (const auto& contacts : stances) {
    const StanceResult a = plain.solve(contacts, standing_start(m)), b = robust.solve(contacts, standing_start(m));
    ASSERT_TRUE(a.ok() && b.ok()) << describe(contacts) << ": " << a.message << b.message;
    validate(m, contacts, b, &checker);
    std::vector<Eigen::Vector2d> cops;
    const double before = tighter_e_qp(m, contacts, a.y, tight), after = tighter_e_qp(m, contacts, b.y, tight, &cops);
    std::printf("%s: tighter model's e_qp %.3f N -> %.3f N\n", describe(contacts).c_str(), before, after);
    EXPECT_NEAR(after, b.robust_e_qp, 1e-6);
    EXPECT_LE(after, before + 1e-9) << describe(contacts);
    if (after < before - 1.0) ++improved;
    // the pass stops within 1e-4 of the weight; a CoP is then inside its scaled rectangle to
    // within that share of the weight's lever (|tau| / f_z, f_z >= f_min)
    EXPECT_LE(after, 1e-4 * m.total_mass * 9.81 + 1e-9) << describe(contacts);
    for (const Eigen::Vector2d& p : cops) {
      EXPECT_LE(std::fabs(p.x()), tight.cop_scale * 0.1 + 1e-3) << describe(contacts);
      EXPECT_LE(std::fabs(p.y()), tight.cop_scale * 0.05 + 1e-3) << describe(contacts);
    }
  }
  EXPECT_GE(improved, 2);  // stances on the boundary moved inside (not a pass that moves nothing)
}

TEST(Stance, ShiftedAndTurnedFeet) {
  const Model& m = toro();
  StanceSolver solver(m, toro_options());
  const std::vector<Contact> contacts = {foot("l_sole", "L1", Vec3(0.05, 0.13, 0), 0.15),
                                         foot("r_sole", "R1", Vec3(-0.05, -0.11, 0), -0.1)};
  const StanceResult r = solver.solve(contacts, standing_start(m));
  ASSERT_TRUE(r.ok()) << r.message;
  validate(m, contacts, r);
}

TEST(Stance, LeftFootOnTheFirstStep) {
  const Model& m = toro();
  StanceSolver solver(m, toro_options());
  const std::vector<Contact> contacts = {foot("l_sole", "L2", Vec3(0.36, 0.095, 0.05)),
                                         foot("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  const StanceResult r = solver.solve(contacts, standing_start(m));
  ASSERT_TRUE(r.ok()) << r.message;
  validate(m, contacts, r);
}

TEST(Stance, BothFeetAndTheHandOnTheRail) {
  const Model& m = toro();
  StanceSolver solver(m, toro_options());
  const std::vector<Contact> contacts = {foot("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                                         foot("r_sole", "R1", Vec3(0.03, -0.095, 0)), rail("H1", 0.2)};
  const StanceResult r = solver.solve(contacts, standing_start(m));
  ASSERT_TRUE(r.ok()) << r.message;
  validate(m, contacts, r);
}

TEST(Stance, OneFootAndTheRail) {
  const Model& m = toro();
  StanceSolver solver(m, toro_options());
  const std::vector<Contact> contacts = {foot("r_sole", "R1", Vec3(0.03, -0.095, 0)), rail("H1", 0.2)};
  const StanceResult r = solver.solve(contacts, standing_start(m));
  ASSERT_TRUE(r.ok()) << r.message;
  validate(m, contacts, r);
}

// A stance shared by two sets (Sec. V-D), [R1] -> [L2,R1] with L2 on a 14 degree ramp: held by
// its support R1 alone, and by L2 and R1 together with each carrying at least f_z^min (6), since
// the path after it holds it with both.
TEST(Stance, ASharedStanceIsHeldByItsSupportAndByItsWholeSetLoaded) {
  const Model& m = toro();
  for (const double slope : {0.0, 0.12, 0.24}) {
    StanceSolver solver(m, toro_options());
    Contact up = foot("l_sole", "L2", Vec3(0.25, 0.095, 0.04));
    up.pose.R = Eigen::AngleAxisd(-slope, Vec3::UnitY()).toRotationMatrix();  // toes up the ramp
    const std::vector<Contact> both = {up, foot("r_sole", "R1", Vec3(0.03, -0.095, 0))};
    const std::vector<Contact> support = {both[1]};
    const StanceResult r = solver.solve(both, standing_start(m), nullptr, &support);
    ASSERT_TRUE(r.ok()) << "slope " << slope << ": " << r.message;
    validate(m, both, r);  // frames, limits, and held by both with f_z >= f_z^min
    Data d(m);
    from_com_configuration(m, d, r.y);
    com_jacobian(m, d);
    ForceDistribution alone;
    alone.set_contacts(m, d, support);
    EXPECT_TRUE(alone.quasi_static().feasible()) << "slope " << slope << ": not held by R1 alone";
  }
}

TEST(Stance, UnreachableAndUnstableRequestsFailWithTheReason) {
  const Model& m = toro();
  StanceOptions o = toro_options();
  o.max_restarts = 2;
  StanceSolver solver(m, o);
  const auto t0 = std::chrono::steady_clock::now();
  const StanceResult far = solver.solve(
      {foot("l_sole", "L1", Vec3(2.0, 0.095, 0)), foot("r_sole", "R1", Vec3(0.03, -0.095, 0))}, standing_start(m));
  EXPECT_EQ(far.status, StanceResult::Status::kContactsNotReached);
  EXPECT_NE(far.message.find("contact frames not reached"), std::string::npos) << far.message;
  // feet on a 20 degree slope without friction cannot hold the robot
  std::vector<Contact> slope = {foot("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                                foot("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  for (auto& k : slope) k.pose.R = Eigen::AngleAxisd(0.35, Vec3::UnitY()).toRotationMatrix(), k.friction = 0;
  const StanceResult slip = solver.solve(slope, standing_start(m));
  EXPECT_EQ(slip.status, StanceResult::Status::kUnstable) << slip.message;
  EXPECT_NE(slip.message.find("e_qp"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

TEST(Stance, SameSeedSameStance) {
  const Model& m = toro();
  const std::vector<Contact> contacts = {foot("r_sole", "R1", Vec3(0.03, -0.095, 0)), rail("H1", 0.2)};
  StanceSolver a(m, toro_options()), b(m, toro_options());
  const StanceResult ra = a.solve(contacts, standing_start(m)), rb = b.solve(contacts, standing_start(m));
  EXPECT_EQ(ra.y.q, rb.y.q);
  EXPECT_EQ(ra.y.com, rb.y.com);
}

}  // namespace
}  // namespace mc
