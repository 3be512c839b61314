// A mesh link in the simulation (Bullet's convex hull of it) stands where the solid stands: a
// block made of a box mesh, dropped tilted onto the ground, comes to rest on a face with its
// centre half its height above the ground, as the same block made of a <box> does.
#include <gtest/gtest.h>

#include <filesystem>

#include "mc/model/urdf_loader.hpp"
#include "mesh_files.hpp"
#include "sim_world.hpp"

namespace mc {
namespace {

Scene ground() {
  Scene s;
  SceneShape g;
  g.name = "ground", g.size = Vec3(10, 10, 0.1), g.friction = 0.8;
  g.pose.p = Vec3(0, 0, -0.05);
  s.shapes.push_back(g);
  return s;
}

// Height of the block's centre after 3 s, dropped from 0.3 m tilted by 0.3 rad about x.
double rest_height(const Model& m, Vec3& velocity) {
  SimWorld sim(m, ground(), SimConfig{});
  Configuration c = Configuration::neutral(m);
  c.base_position = Vec3(0, 0, 0.3);
  c.base_orientation = Eigen::AngleAxisd(0.3, Vec3::UnitX());
  sim.reset(c);
  for (int i = 0; i < 3000; ++i) sim.step();
  velocity = sim.state().nu.head<3>();
  return sim.state().config.base_position.z();
}

TEST(SimMeshes, ABoxMeshRestsOnAFaceAsTheBoxDoes) {
  const Vec3 half(0.15, 0.1, 0.05);
  const auto [mesh, box] = testing::mesh_and_box_blocks(half);
  ASSERT_EQ(mesh.collisions.at(0).type, CollisionShape::Type::kConvex);
  Vec3 v_mesh, v_box;
  const double z_mesh = rest_height(mesh, v_mesh), z_box = rest_height(box, v_box);
  // on its largest face: centre at half the height; the hull's 1 mm collision margin lies
  // outside it, and the contact's stiffness lets it sink under 5 kg by well under a millimetre
  EXPECT_NEAR(z_mesh, half.z() + 0.001, 1e-3);
  EXPECT_NEAR(z_box, half.z(), 1e-3);
  EXPECT_LT(v_mesh.norm(), 1e-3) << "still moving";
  EXPECT_LT(v_box.norm(), 1e-3) << "still moving";
}

}  // namespace
}  // namespace mc
