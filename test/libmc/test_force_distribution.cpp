// Force distribution (eqs. 17, 18, 25-27) on the TORO model, checked with physics computed
// independently of the distribution: force sums, centres of pressure, and the joint torques
// of static equilibrium in hip coordinates.
#include <gtest/gtest.h>

#include <cmath>

#include "mc/force/force_distribution.hpp"
#include "mc/model/kinematics.hpp"
#include "model_fixtures.hpp"

namespace mc {
namespace {

using testing::toro;

// TORO standing at the zero pose with both soles on z = 0.
struct Standing {
  const Model& m = toro();
  Data d{m};
  Configuration c = Configuration::neutral(m);
  Standing() {
    forward_kinematics(m, d, c);
    c.base_position.z() = -frame_pose(m, d, m.frame("l_sole")).p.z();
    update();
  }
  void update() {
    forward_kinematics(m, d, c);
    com_jacobian(m, d);
    gravity_vector(m, d);
  }
  Contact foot(const std::string& sole) const {
    Contact k;
    k.end_effector = sole;
    k.pose = frame_pose(m, d, m.frame(sole));
    k.friction = 0.7, k.torsional_friction = 0.02, k.min_normal_force = 10.0;
    return k;
  }
  Contact hand(const std::string& grasp) const {
    Contact k;
    k.end_effector = grasp;
    k.pose = frame_pose(m, d, m.frame(grasp));
    k.type = Contact::Type::kBilateral;
    return k;
  }
  double weight() const { return m.total_mass * 9.81; }
};

// World force of a contact's wrench.
Vec3 world_force(const Model& m, const Data& d, const Contact& k, const Eigen::VectorXd& F) {
  return frame_pose(m, d, m.frame(k.end_effector)).R * F.head<3>();
}

// Joint torques of static equilibrium in hip coordinates, computed without CoM coordinates:
// the joint rows of  g = tau_full + sum J_i' F_i  (hip Jacobians, hip gravity vector).
Eigen::VectorXd hip_torques(const Model& m, const Data& d, const std::vector<Contact>& contacts,
                            const std::vector<Eigen::VectorXd>& F) {
  Eigen::VectorXd tau = d.gravity.tail(m.nq());
  Mat6X J(6, m.nv());
  for (size_t i = 0; i < contacts.size(); ++i) {
    frame_jacobian(m, d, m.frame(contacts[i].end_effector), Reference::kLocal, J);
    tau -= J.topRows(contacts[i].dim()).rightCols(m.nq()).transpose() * F[i];
  }
  return tau;
}

TEST(ForceDistribution, StandingOnBothFeetCarriesTheWeightWithCopsInsideTheFeet) {
  Standing s;
  const std::vector<Contact> feet = {s.foot("l_sole"), s.foot("r_sole")};
  ForceDistribution fd;
  fd.set_contacts(s.m, s.d, feet);
  const auto& r = fd.quasi_static();
  ASSERT_EQ(r.status, ForceDistributionResult::Status::kExact) << r.message;
  EXPECT_LT(r.e_qp, 1e-9 * s.weight());
  Vec3 total = Vec3::Zero();
  for (size_t i = 0; i < feet.size(); ++i) {
    total += world_force(s.m, s.d, feet[i], r.wrenches[i]);
    const Eigen::Vector2d cop = center_of_pressure(r.wrenches[i]);
    EXPECT_GE(cop.x(), -0.1 - 1e-9);
    EXPECT_LE(cop.x(), 0.1 + 1e-9);
    EXPECT_GE(cop.y(), -0.05 - 1e-9);
    EXPECT_LE(cop.y(), 0.05 + 1e-9);
    EXPECT_LE(contact_violation(feet[i], r.wrenches[i]), 1e-9);
  }
  EXPECT_NEAR(total.z(), s.weight(), 1e-9 * s.weight());
  EXPECT_NEAR(total.x(), 0.0, 1e-9 * s.weight());
  EXPECT_NEAR(total.y(), 0.0, 1e-9 * s.weight());
  // The two feet share the load nearly equally: the model is almost left-right symmetric.
  EXPECT_NEAR(r.wrenches[0][2], r.wrenches[1][2], 0.05 * s.weight());
}

TEST(ForceDistribution, TorquesAreTheStaticEquilibriumTorques) {
  Standing s;
  std::mt19937_64 rng(3);
  // Crouch a little so that every leg joint carries load.
  for (const char* side : {"l_", "r_"}) {
    s.c.q[s.m.joint(std::string(side) + "hip_pitch")] = -0.3;
    s.c.q[s.m.joint(std::string(side) + "knee")] = 0.6;
    s.c.q[s.m.joint(std::string(side) + "ankle_pitch")] = -0.3;
  }
  s.update();
  std::vector<Contact> contacts = {s.foot("l_sole"), s.foot("r_sole"), s.hand("l_grasp")};
  for (auto& k : contacts) k.pose = frame_pose(s.m, s.d, s.m.frame(k.end_effector));
  ForceDistribution fd;
  fd.set_contacts(s.m, s.d, contacts);
  const auto& r = fd.quasi_static();
  ASSERT_EQ(r.status, ForceDistributionResult::Status::kExact) << r.message;
  const Eigen::VectorXd expected = hip_torques(s.m, s.d, contacts, r.wrenches);
  EXPECT_LT((r.tau - expected).cwiseAbs().maxCoeff(), 1e-9 * s.weight()) << r.tau.transpose() << "\n"
                                                                         << expected.transpose();
  // and they respect the torque limits of eq. (17)
  for (int j = 0; j < s.m.nq(); ++j) EXPECT_LE(std::fabs(r.tau[j]), s.m.joints[j].effort_limit + 1e-9);
}

TEST(ForceDistribution, ComOutsideTheFootNeedsTheHandRail) {
  Standing s;
  // Only the right foot in contact: the CoM, between the feet, lies outside its rectangle.
  ForceDistribution fd;
  fd.set_contacts(s.m, s.d, {s.foot("r_sole")});
  const auto& alone = fd.quasi_static();
  ASSERT_EQ(alone.status, ForceDistributionResult::Status::kResidual) << alone.message;
  EXPECT_GT(alone.e_qp, 1.0);  // newton-metres of unbalanced moment, at least
  // The left hand grasping a rail (bilateral, forces only) restores balance: e_qp = 0.
  fd.set_contacts(s.m, s.d, {s.foot("r_sole"), s.hand("l_grasp")});
  const auto& with_rail = fd.quasi_static();
  ASSERT_EQ(with_rail.status, ForceDistributionResult::Status::kExact) << with_rail.message;
  EXPECT_LT(with_rail.e_qp, 1e-6);
  EXPECT_GT(with_rail.wrenches[1].norm(), 10.0);  // the hand really carries load
}

TEST(ForceDistribution, DesiredWrenchesAreTrackedWhenFeasible) {
  Standing s;
  const std::vector<Contact> feet = {s.foot("l_sole"), s.foot("r_sole")};
  ForceDistribution fd;
  fd.set_contacts(s.m, s.d, feet);
  const Eigen::VectorXd base = [&] {
    const auto& r = fd.quasi_static();
    Eigen::VectorXd F(12);
    F << r.wrenches[0], r.wrenches[1];
    return F;
  }();
  // F_d = a feasible distribution: (25) returns it exactly.
  const auto& r = fd.solve(fd.last_qp().b_eq, base);
  ASSERT_TRUE(r.feasible());
  EXPECT_LT((r.wrenches[0] - base.head(6)).norm(), 1e-6);
  // An infeasible F_d (all weight on one foot, pulling sideways) gives the closest feasible one.
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(12);
  bad[2] = s.weight(), bad[0] = 500;
  const auto& r2 = fd.solve(fd.last_qp().b_eq, bad);
  ASSERT_TRUE(r2.feasible());
  EXPECT_LE(contact_violation(feet[0], r2.wrenches[0]), 1e-9);
}

TEST(ForceDistribution, ConstraintsCanBeSwitchedOff) {
  Standing s;
  // One foot: with the CoP constraint (9) off, the foot can carry the off-centre weight.
  Contact foot = s.foot("r_sole");
  foot.enabled.center_of_pressure = false;
  foot.enabled.torsional_friction = false;
  ForceDistribution fd;
  fd.options.torque_limits = false;  // the ankle roll would need more than its limit
  fd.set_contacts(s.m, s.d, {foot});
  const auto& r = fd.quasi_static();
  EXPECT_TRUE(r.feasible()) << r.message;
  EXPECT_GT(std::fabs(center_of_pressure(r.wrenches[0]).y()), 0.05);  // outside the rectangle
}

TEST(ForceDistribution, TorqueLimitsBind) {
  Standing s;
  for (const char* side : {"l_", "r_"}) {
    s.c.q[s.m.joint(std::string(side) + "hip_pitch")] = -1.2;
    s.c.q[s.m.joint(std::string(side) + "knee")] = 2.2;
    s.c.q[s.m.joint(std::string(side) + "ankle_pitch")] = -1.0;
  }
  s.update();
  Model weak = s.m;  // same robot with knees of 5 N m
  weak.joints[weak.joint("l_knee")].effort_limit = 5;
  weak.joints[weak.joint("r_knee")].effort_limit = 5;
  ForceDistribution fd;
  fd.set_contacts(s.m, s.d, {s.foot("l_sole"), s.foot("r_sole")});
  const auto& strong = fd.quasi_static();
  ASSERT_TRUE(strong.feasible()) << strong.message;
  const double knee = std::fabs(strong.tau[s.m.joint("l_knee")]);
  ASSERT_GT(knee, 5.0);  // a deep crouch loads the knees
  ForceDistribution fd_weak;
  fd_weak.set_contacts(weak, s.d, {s.foot("l_sole"), s.foot("r_sole")});
  const auto& r = fd_weak.quasi_static();
  EXPECT_EQ(r.status, ForceDistributionResult::Status::kResidual) << "deep crouch on 5 N m knees must fail";
  EXPECT_LE(std::fabs(r.tau[weak.joint("l_knee")]), 5.0 + 1e-9);
}

// A planner's torque margin on one contact (single_contact_torque_scale): on a single sole (26)
// fixes the wrench, so a scaled limit below the knee's load leaves a residual; with both soles
// the scale does not apply.
TEST(ForceDistribution, TheSingleContactTorqueScaleBindsOnOneSoleOnly) {
  Standing s;
  for (const char* side : {"l_", "r_"}) {
    s.c.q[s.m.joint(std::string(side) + "hip_pitch")] = -0.3;
    s.c.q[s.m.joint(std::string(side) + "knee")] = 0.6;
    s.c.q[s.m.joint(std::string(side) + "ankle_pitch")] = -0.3;
  }
  s.update();
  // One sole wide enough to hold the CoM between the feet, on ankles strong enough for it
  Contact wide = s.foot("r_sole");
  wide.rect_min = Eigen::Vector2d(-0.1, -0.1), wide.rect_max = Eigen::Vector2d(0.1, 0.3);
  Model strong = s.m;
  for (const char* j : {"r_ankle_roll", "r_ankle_pitch", "r_hip_roll"})
    strong.joints[strong.joint(j)].effort_limit = 1e4;
  ForceDistribution full;
  full.set_contacts(strong, s.d, {wide});
  const auto& one = full.quasi_static();
  ASSERT_EQ(one.status, ForceDistributionResult::Status::kExact) << one.message;
  const int knee = strong.joint("r_knee");
  const double load = std::fabs(one.tau[knee]) / strong.joints[knee].effort_limit;
  ASSERT_GT(load, 0.1);
  ForceDistribution scaled;
  scaled.options.single_contact_torque_scale = 0.5 * load;
  scaled.set_contacts(strong, s.d, {wide});
  const auto& r = scaled.quasi_static();
  EXPECT_EQ(r.status, ForceDistributionResult::Status::kResidual);
  EXPECT_LE(std::fabs(r.tau[knee]), 0.5 * load * strong.joints[knee].effort_limit + 1e-9);
  scaled.set_contacts(strong, s.d, {s.foot("l_sole"), s.foot("r_sole")});
  EXPECT_EQ(scaled.quasi_static().status, ForceDistributionResult::Status::kExact);
}

TEST(ContactModel, TheOctagonOfEq7StaysInsideTheFrictionConeAndWithin8PercentOfIt) {
  Contact c;
  c.friction = 0.5;
  ASSERT_EQ(c.friction_model, Contact::FrictionModel::kInscribedOctagon);  // the default
  EXPECT_EQ(num_inequalities(c), 1 + 8 + 2 + 4);
  const double fz = 100;
  for (int k = 0; k < 720; ++k) {  // along every direction: the largest admitted tangential force
    const double a = 2 * M_PI * k / 720.0;
    double lo = 0, hi = 2 * c.friction * fz;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      Eigen::VectorXd F(6);
      F << mid * std::cos(a), mid * std::sin(a), fz, 0, 0, 0;
      (contact_violation(c, F) <= 0 ? lo : hi) = mid;
    }
    EXPECT_LE(lo, c.friction * fz * (1 + 1e-9)) << "direction " << a;  // inside the cone
    EXPECT_GE(lo, c.friction * fz * std::cos(M_PI / 8) * (1 - 1e-9)) << "direction " << a;
  }
}

TEST(ContactModel, InequalitiesMatchEquations6To9) {
  Contact c;
  c.friction = 0.5, c.torsional_friction = 0.02, c.min_normal_force = 5;
  c.friction_model = Contact::FrictionModel::kPyramid;  // (7) as the paper writes it
  Eigen::VectorXd F(6);
  F << 0, 0, 100, 0, 0, 0;
  EXPECT_LE(contact_violation(c, F), 0);
  F << 51, 0, 100, 0, 0, 0;  // (7)
  EXPECT_NEAR(contact_violation(c, F), 1.0, 1e-12);
  F << 0, 0, 4, 0, 0, 0;  // (6)
  EXPECT_NEAR(contact_violation(c, F), 1.0, 1e-12);
  F << 0, 0, 100, 0, 0, 2.5;  // (8): |tau_z| <= 2
  EXPECT_NEAR(contact_violation(c, F), 0.5, 1e-12);
  F << 0, 0, 100, 0, -11, 0;  // (9): CoP x = 0.11 > 0.1
  EXPECT_NEAR(contact_violation(c, F), 1.0, 1e-12);
  EXPECT_NEAR(center_of_pressure(F).x(), 0.11, 1e-12);
  F << 50, 50, 100, 0, 0, 0;  // the pyramid admits sqrt(2) mu f_z along a diagonal
  EXPECT_LE(contact_violation(c, F), 0);
  Contact hand;
  hand.type = Contact::Type::kBilateral;
  EXPECT_EQ(num_inequalities(hand), 0);
  hand.max_force = 100;
  EXPECT_EQ(num_inequalities(hand), 6);
}

}  // namespace
}  // namespace mc
