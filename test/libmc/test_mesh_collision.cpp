// A mesh link in the collision checker (FCL's convex polytope of its hull) measures what the
// same solid written as a primitive measures: a box mesh against a <box>.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "mc/collision/collision_checker.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mesh_files.hpp"

namespace mc {
namespace {

TEST(MeshCollision, ABoxMeshIsAsFarFromObstaclesAsTheBox) {
  const auto [mesh, box] = testing::mesh_and_box_blocks(Vec3(0.1, 0.05, 0.15), R"(xyz="0.02 0 0" rpy="0 0 0.3")");
  ASSERT_EQ(mesh.collisions.at(0).type, CollisionShape::Type::kConvex);

  std::vector<Obstacle> obstacles(3);
  obstacles[0].name = "ground", obstacles[0].size = Vec3(4, 4, 0.1), obstacles[0].pose.p = Vec3(0, 0, -0.05);
  obstacles[1].name = "post", obstacles[1].type = Obstacle::Type::kCylinder, obstacles[1].size = Vec3(0.05, 0.05, 2);
  obstacles[1].pose.p = Vec3(0.4, 0.1, 1);
  obstacles[2].name = "ball", obstacles[2].type = Obstacle::Type::kSphere, obstacles[2].size = Vec3::Constant(0.08);
  obstacles[2].pose.p = Vec3(-0.3, -0.2, 0.3);
  const Configuration reference = Configuration::neutral(mesh);
  CollisionChecker with_mesh(mesh, obstacles, reference), with_box(box, obstacles, reference);
  Data dm(mesh), db(box);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int separated = 0, in_ground = 0, overlapping = 0;
  for (int i = 0; i < 300; ++i) {
    Configuration c = reference;
    c.base_position = Vec3(0.25 * u(rng), 0.2 * u(rng), 0.14 + 0.16 * u(rng));
    c.base_orientation = Eigen::AngleAxisd(M_PI * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized());
    forward_kinematics(mesh, dm, c);
    forward_kinematics(box, db, c);
    with_mesh.update(dm);
    with_box.update(db);
    const Pose X = dm.body[0] * mesh.collisions[0].placement;
    double lowest = HUGE_VAL;  // the block's lowest corner: its depth in the ground when below 0
    for (const Vec3& v : mesh.collisions[0].hull->vertices) lowest = std::min(lowest, (X * v).z());
    for (int o = 0; o < 3; ++o) {
      const CollisionDistance pair{0, 0, o, true};
      const double a = with_mesh.distance(pair), b = with_box.distance(pair);
      if (b > 1e-4) {  // GJK on both: libccd stops within 1e-4 m on the curved post and ball
        ++separated;
        EXPECT_NEAR(a, b, o == 0 ? 1e-6 : 1e-4) << "pose " << i << ", " << obstacles[o].name;
      } else if (o == 0 && lowest < -1e-3 && lowest > -0.045) {  // in the ground, less than half its depth
        ++in_ground;
        EXPECT_NEAR(a, lowest, 1e-3) << "pose " << i;
      } else if (b < -1e-3) {
        ++overlapping;
        EXPECT_LT(a, 0) << "pose " << i << ", " << obstacles[o].name;
      }
    }
  }
  EXPECT_GT(separated, 300);
  EXPECT_GT(in_ground, 30);
  EXPECT_GT(overlapping, 5);
}

}  // namespace
}  // namespace mc
