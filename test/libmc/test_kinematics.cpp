// Kinematics against central finite differences at 100 random configurations.
#include <gtest/gtest.h>

#include "mc/model/centroidal.hpp"
#include "mc/model/com_coordinates.hpp"
#include "mc/model/kinematics.hpp"
#include "model_fixtures.hpp"

namespace mc {
namespace {

using testing::perturbed;
using testing::random_configuration;
using testing::toro;

constexpr double kStep = 1e-6;
// Central differences with h = 1e-6 on O(1) quantities: truncation ~h^2, round-off ~1e-16/h.
constexpr double kTol = 1e-6;

Pose pose_at(const Model& m, const Configuration& c, int frame) {
  Data d(m);
  forward_kinematics(m, d, c);
  return frame_pose(m, d, frame);
}

Vec3 com_at(const Model& m, const Configuration& c) {
  Data d(m);
  forward_kinematics(m, d, c);
  center_of_mass(m, d);
  return d.com;
}

TEST(Kinematics, ToroModelHasTheSpecifiedStructure) {
  const Model& m = toro();
  EXPECT_EQ(m.nq(), 27);
  EXPECT_NEAR(m.total_mass, 76.0, 2.0);
  for (const char* f : {"l_sole", "r_sole", "l_grasp", "r_grasp", "head_camera_optical", "l_ankle_ft", "pelvis"})
    EXPECT_GE(m.frame_index(f), 0) << f;
  for (const auto& j : m.joints) {
    EXPECT_GT(j.effort_limit, 0) << j.name;
    EXPECT_GT(j.velocity_limit, 0) << j.name;
    EXPECT_TRUE(j.has_position_limits && j.lower < j.upper) << j.name;
  }
  // Standing at the zero pose: soles flat on the ground, 1.74 m tall, soles 0.20 x 0.10 m.
  Data d(m);
  Configuration c = Configuration::neutral(m);
  forward_kinematics(m, d, c);
  const Pose l_sole = frame_pose(m, d, m.frame("l_sole")), r_sole = frame_pose(m, d, m.frame("r_sole"));
  EXPECT_NEAR(l_sole.p.z(), r_sole.p.z(), 1e-12);
  EXPECT_LT((l_sole.R - Mat3::Identity()).norm(), 1e-12);
  double top = -1e9;
  for (const auto& s : m.collisions) {
    const Pose X = d.body[s.body] * s.placement;
    const double half = s.type == CollisionShape::Type::kBox      ? (X.R.cwiseAbs() * s.size / 2).z()
                        : s.type == CollisionShape::Type::kSphere ? s.size.x()
                                                                  : s.size.z() / 2 + s.size.x();
    top = std::max(top, X.p.z() + half);
    if (s.link == "l_foot") {
      EXPECT_NEAR(s.size.x(), 0.20, 1e-9);
      EXPECT_NEAR(s.size.y(), 0.10, 1e-9);
    }
  }
  EXPECT_NEAR(top - l_sole.p.z(), 1.74, 0.03);
}

TEST(Kinematics, FrameJacobiansMatchFiniteDifferences) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(1);
  Mat6X J(6, m.nv()), JL(6, m.nv());
  for (int trial = 0; trial < 100; ++trial) {
    const Configuration c = random_configuration(m, rng);
    forward_kinematics(m, d, c);
    const int frame = static_cast<int>(rng() % m.frames.size());
    frame_jacobian(m, d, frame, Reference::kWorldAligned, J);
    frame_jacobian(m, d, frame, Reference::kLocal, JL);
    const Pose X = frame_pose(m, d, frame);
    for (int k = 0; k < m.nv(); ++k) {
      const Pose a = pose_at(m, perturbed(c, k, kStep), frame);
      const Pose b = pose_at(m, perturbed(c, k, -kStep), frame);
      const Vec3 v = (a.p - b.p) / (2 * kStep);
      const Vec3 w = log_so3(a.R * b.R.transpose()) / (2 * kStep);
      ASSERT_LT((J.col(k).head<3>() - v).norm(), kTol) << m.frames[frame].name << " column " << k;
      ASSERT_LT((J.col(k).tail<3>() - w).norm(), kTol) << m.frames[frame].name << " column " << k;
      ASSERT_LT((JL.col(k).head<3>() - X.R.transpose() * v).norm(), kTol);
      ASSERT_LT((JL.col(k).tail<3>() - X.R.transpose() * w).norm(), kTol);
    }
  }
}

TEST(Kinematics, ComJacobianMatchesFiniteDifferences) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Configuration c = random_configuration(m, rng);
    forward_kinematics(m, d, c);
    com_jacobian(m, d);
    for (int k = 0; k < m.nv(); ++k) {
      const Vec3 fd = (com_at(m, perturbed(c, k, kStep)) - com_at(m, perturbed(c, k, -kStep))) / (2 * kStep);
      ASSERT_LT((d.com_jacobian.col(k) - fd).norm(), kTol) << "column " << k;
    }
  }
}

TEST(Kinematics, GravityIsTheGradientOfPotentialEnergy) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(3);
  auto potential = [&](const Configuration& c) { return -m.total_mass * m.gravity.dot(com_at(m, c)); };
  for (int trial = 0; trial < 100; ++trial) {
    const Configuration c = random_configuration(m, rng);
    forward_kinematics(m, d, c);
    com_jacobian(m, d);
    gravity_vector(m, d);
    for (int k = 0; k < m.nv(); ++k) {
      const double fd = (potential(perturbed(c, k, kStep)) - potential(perturbed(c, k, -kStep))) / (2 * kStep);
      // V ~ 750 J: relative tolerance
      ASSERT_NEAR(d.gravity[k], fd, kTol * 1e3) << "coordinate " << k;
    }
  }
}

// Each column of A against the angular momentum about the CoM of the motion along that
// coordinate: sum over bodies of I_b w_b + m_b (c_b - c) x v_cb, with the bodies' velocities by
// central differences. Translating the whole robot moves no angular momentum.
TEST(Kinematics, CentroidalAngularMomentumMatrixMatchesFiniteDifferences) {
  const Model& m = toro();
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Configuration c = random_configuration(m, rng);
    Data d(m);
    forward_kinematics(m, d, c);
    center_of_mass(m, d);
    Eigen::MatrixXd A(3, m.nv());
    centroidal_angular_momentum_matrix(m, d, A);
    for (int k = 0; k < m.nv(); ++k) {
      Data plus(m), minus(m);
      forward_kinematics(m, plus, perturbed(c, k, kStep));
      forward_kinematics(m, minus, perturbed(c, k, -kStep));
      center_of_mass(m, plus), center_of_mass(m, minus);
      Vec3 L = Vec3::Zero();
      for (size_t b = 0; b < m.bodies.size(); ++b) {
        const Mat3 R = d.body[b].R;
        const Vec3 w = log_so3(plus.body[b].R * minus.body[b].R.transpose()) / (2 * kStep);
        const Vec3 v = (plus.body_com[b] - minus.body_com[b]) / (2 * kStep);
        const BodyInertia& in = m.bodies[b].inertia;
        L += R * in.inertia * R.transpose() * w + in.mass * (d.body_com[b] - d.com).cross(v);
      }
      EXPECT_LT((A.col(k) - L).norm(), 1e-5 * (1 + L.norm())) << "column " << k << " trial " << trial;
    }
    EXPECT_LT(A.leftCols<3>().norm(), 1e-9);
  }
}

TEST(Kinematics, CenterOfMassIsTheMassWeightedMean) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(4);
  const Configuration c = random_configuration(m, rng);
  forward_kinematics(m, d, c);
  center_of_mass(m, d);
  Vec3 sum = Vec3::Zero();
  double mass = 0;
  for (int b = 0; b < m.num_bodies(); ++b) {
    sum += m.bodies[b].inertia.mass * (d.body[b] * m.bodies[b].inertia.com);
    mass += m.bodies[b].inertia.mass;
  }
  EXPECT_NEAR(mass, m.total_mass, 1e-12);
  EXPECT_LT((sum / mass - d.com).norm(), 1e-12);
}

// Sec. IV: in CoM coordinates y = (x_c, R_b, q), Jacobians are J T^-1 and gravity is (m g0, 0).
TEST(ComCoordinates, JacobiansMatchFiniteDifferencesInY) {
  const Model& m = toro();
  Data d(m), scratch(m);
  std::mt19937_64 rng(5);
  Eigen::MatrixXd J(6, m.nv());
  Mat6X Jh(6, m.nv());
  for (int trial = 0; trial < 100; ++trial) {
    const Configuration c = random_configuration(m, rng);
    const ComConfiguration y = to_com_configuration(m, d, c);
    com_jacobian(m, d);
    const int frame = static_cast<int>(rng() % m.frames.size());
    frame_jacobian(m, d, frame, Reference::kWorldAligned, Jh);
    J = Jh;
    to_com_jacobian(d, J);
    auto pose_y = [&](int k, double h) {
      ComConfiguration yy = y;
      if (k < 3)
        yy.com[k] += h;
      else if (k < 6)
        yy.base_rotation = exp_so3(h * Vec3::Unit(k - 3)) * y.base_rotation;
      else
        yy.q[k - 6] += h;
      from_com_configuration(m, scratch, yy);
      return frame_pose(m, scratch, frame);
    };
    for (int k = 0; k < m.nv(); ++k) {
      const Pose a = pose_y(k, kStep), b = pose_y(k, -kStep);
      ASSERT_LT((J.col(k).head<3>() - (a.p - b.p) / (2 * kStep)).norm(), kTol) << "column " << k;
      ASSERT_LT((J.col(k).tail<3>() - log_so3(a.R * b.R.transpose()) / (2 * kStep)).norm(), kTol);
    }
  }
}

TEST(ComCoordinates, GravityActsOnTheComOnly) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    forward_kinematics(m, d, random_configuration(m, rng));
    com_jacobian(m, d);
    gravity_vector(m, d);
    // g_c = T^-T g: the CoM Jacobian in CoM coordinates is [I 0 0], so g_c = (m g0, 0, 0).
    Eigen::MatrixXd Jc = d.com_jacobian;
    to_com_jacobian(d, Jc);
    EXPECT_LT((Jc.leftCols<3>() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT(Jc.rightCols(m.nv() - 3).norm(), 1e-12);
    const Eigen::VectorXd g_c = Jc.transpose() * (-m.total_mass * m.gravity);
    EXPECT_NEAR(g_c[2], m.total_mass * 9.81, 1e-9);
    EXPECT_LT(g_c.tail(m.nv() - 3).norm(), 1e-9);
  }
}

TEST(ComCoordinates, VelocityMapsAreInverse) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(7);
  forward_kinematics(m, d, random_configuration(m, rng));
  com_jacobian(m, d);
  const Eigen::VectorXd nu = Eigen::VectorXd::Random(m.nv());
  EXPECT_LT((hip_velocity(d, com_velocity(d, nu)) - nu).norm(), 1e-12);
  EXPECT_LT((com_velocity(d, nu).head<3>() - d.com_jacobian * nu).norm(), 1e-12);
}

TEST(ComCoordinates, FromComConfigurationPutsTheComThere) {
  const Model& m = toro();
  Data d(m);
  std::mt19937_64 rng(8);
  ComConfiguration y = to_com_configuration(m, d, random_configuration(m, rng));
  y.com = Vec3(0.3, -0.2, 0.9);
  const Configuration c = from_com_configuration(m, d, y);
  EXPECT_LT((d.com - y.com).norm(), 1e-12);
  EXPECT_LT((c.base_orientation.toRotationMatrix() - y.base_rotation).norm(), 1e-12);
}

}  // namespace
}  // namespace mc
