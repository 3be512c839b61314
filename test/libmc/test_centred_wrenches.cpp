// The plan's F^d with centred centres of pressure (centred_wrenches.hpp) and the controller's
// moment weights of the same rule (balance_controller.hpp), on TORO leaning over its left foot.
#include <gtest/gtest.h>

#include <cmath>

#include "mc/control/balance_controller.hpp"
#include "mc/force/centred_wrenches.hpp"
#include "mc/model/com_coordinates.hpp"
#include "mc/model/kinematics.hpp"
#include "model_fixtures.hpp"

namespace mc {
namespace {

using testing::toro;

// TORO on both soles, its pelvis moved sideways over the left sole (hip and ankle rolls of
// `roll`) and leaning forward (ankle pitches of `pitch`): the right sole carries little, and
// the forward lean needs moments about the soles' y axes.
struct Leaning {
  const Model& m = toro();
  Data d{m};
  Configuration c = Configuration::neutral(m);
  explicit Leaning(double roll, double pitch = -0.04) {
    for (const char* side : {"l_", "r_"}) {
      c.q[m.joint(std::string(side) + "hip_roll")] = roll;
      c.q[m.joint(std::string(side) + "ankle_roll")] = -roll;
      c.q[m.joint(std::string(side) + "ankle_pitch")] = pitch;
    }
    forward_kinematics(m, d, c);
    com_jacobian(m, d);
  }
  Contact sole(const std::string& frame) const {
    Contact k;
    k.end_effector = frame, k.label = frame;
    k.pose = frame_pose(m, d, m.frame(frame));
    k.friction = 0.6, k.torsional_friction = 0.005, k.min_normal_force = 10;
    k.rect_min = {-0.05, -0.025}, k.rect_max = {0.05, 0.025};  // the planner's, inside its margins
    return k;
  }
  std::vector<Contact> soles() const { return {sole("l_sole"), sole("r_sole")}; }
  double weight() const { return m.total_mass * m.gravity.norm(); }
};

// The centre of pressure's offset as a share of the rectangle's half size, the larger axis.
double cop_share(const Contact& k, const Eigen::VectorXd& F) {
  const Eigen::Vector2d cop = center_of_pressure(F);
  const Eigen::Vector2d mid = 0.5 * (k.rect_min + k.rect_max), half = 0.5 * (k.rect_max - k.rect_min);
  return ((cop - mid).cwiseAbs().cwiseQuotient(half)).maxCoeff();
}

// Net wrench the contacts exert, about the CoM, world axes: (force, moment).
Vec6 net_wrench(const Leaning& s, const std::vector<Contact>& contacts, const std::vector<Eigen::VectorXd>& F) {
  Vec6 net = Vec6::Zero();
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Pose X = frame_pose(s.m, s.d, s.m.frame(contacts[i].end_effector));
    const Vec3 f = X.R * F[i].head<3>(), tau = X.R * F[i].tail<3>();
    net.head<3>() += f;
    net.tail<3>() += tau + (X.p - s.d.com).cross(f);
  }
  return net;
}

TEST(CentredWrenches, KeepALightSolesCentreOfPressureOffTheEdgeThePlainMinimumPutsItOn) {
  for (const double roll : {0.06, 0.08, 0.1}) {
    Leaning s(roll);
    const auto soles = s.soles();
    ForceDistribution fd;
    fd.set_contacts(s.m, s.d, soles);
    const ForceDistributionResult plain = fd.quasi_static();
    ASSERT_TRUE(plain.feasible()) << plain.message;
    EXPECT_GE(std::max(cop_share(soles[0], plain.wrenches[0]), cop_share(soles[1], plain.wrenches[1])), 0.99)
        << "roll " << roll << ": the plain minimum of (25) no longer puts a centre of pressure on its edge";
    const std::vector<Eigen::VectorXd> centred = centred_quasi_static(fd, s.m, s.d, soles);
    ASSERT_EQ(centred.size(), soles.size());
    // the same constraints (6)-(9) and the same balance (26): the weight, no moment about the CoM
    for (size_t i = 0; i < soles.size(); ++i) {
      EXPECT_LE(contact_violation(soles[i], centred[i]), 1e-9);
      EXPECT_LE(cop_share(soles[i], centred[i]), 0.85) << "roll " << roll << ", sole " << i;
    }
    const Vec6 net = net_wrench(s, soles, centred);
    EXPECT_NEAR(net[2], s.weight(), 1e-6 * s.weight());
    EXPECT_LT(net.head<2>().norm(), 1e-6 * s.weight());
    EXPECT_LT(net.tail<3>().norm(), 1e-6 * s.weight());
  }
}

TEST(CentredWrenches, VaryContinuouslyWithTheStance) {
  // along a lean of 0.1 rad in steps of 2 mrad no step changes any wrench by more than the
  // slope of the whole change would allow twice over: no jump between shares
  std::vector<std::vector<Eigen::VectorXd>> along;
  for (int k = 0; k <= 50; ++k) {
    Leaning s(0.02 + 0.002 * k);
    ForceDistribution fd;
    along.push_back(centred_quasi_static(fd, s.m, s.d, s.soles()));
  }
  double largest = 0, total = 0;
  for (size_t k = 1; k < along.size(); ++k) {
    double step = 0;
    for (size_t i = 0; i < 2; ++i) step = std::max(step, (along[k][i] - along[k - 1][i]).cwiseAbs().maxCoeff());
    largest = std::max(largest, step);
    total += step;
  }
  EXPECT_GT(total, 50.0);  // the lean moves real load (N) from sole to sole
  EXPECT_LT(largest, 2.0 * total / static_cast<double>(along.size() - 1));
}

// The controller's moments weighed by the planned load: its compliance wrench (a 5 mm CoM error)
// leaves a sole planned at 71 or 24 N near its centre of pressure, where equal weights take it
// toward the corner.
TEST(CentredWrenches, TheControllerWeighsASolesMomentsByItsPlannedLoad) {
  for (const double roll : {0.15, 0.17}) {
    double share[2] = {0, 0};
    for (const bool weighed : {true, false}) {
      Leaning s(roll);
      const auto soles = s.soles();
      ForceDistribution fd;
      const std::vector<Eigen::VectorXd> planned = centred_quasi_static(fd, s.m, s.d, soles);
      ASSERT_LT(planned[0][2], 0.1 * s.weight());  // the left sole is the light one
      BalanceGains g;
      if (!weighed) g.cop_weights.edge_force_share = 0;
      BalanceController controller(s.m, g);
      const ComConfiguration y = to_com_configuration(s.m, s.d, s.c);
      BalanceReference ref;
      ref.com = y.com + Vec3(0.005, 0.003, 0), ref.hip_rotation = y.base_rotation, ref.q = y.q;
      for (size_t i = 0; i < soles.size(); ++i) {
        BalanceReference::Balancing b;
        b.contact = soles[i];
        b.contact.rect_min = {-0.1, -0.05}, b.contact.rect_max = {0.1, 0.05};  // the sole's
        b.desired = planned[i];
        ref.balancing.push_back(b);
      }
      const BalanceOutput& out = controller.compute(s.c, Eigen::VectorXd::Zero(s.m.nv()), ref);
      ASSERT_TRUE(out.ok()) << out.message;
      Contact held = ref.balancing[0].contact;  // the controller's rectangle, inside cop_margin
      held.rect_min += g.cop_margin, held.rect_max -= g.cop_margin;
      share[weighed] = cop_share(held, out.wrenches[0]);
    }
    EXPECT_LT(share[true], 0.3) << "roll " << roll;
    EXPECT_GT(share[false], 0.8) << "roll " << roll << ": equal weights no longer move the light sole's CoP";
  }
}

}  // namespace
}  // namespace mc
