// Collision meshes: convex hulls (qhull), mesh files (assimp) in the formats vendors ship, URI
// resolution, and the URDF loader's use of them. Expected values are the meshes' own geometry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "mc/model/convex_hull.hpp"
#include "mc/model/mesh_file.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mesh_files.hpp"

namespace mc {
namespace {

namespace fs = std::filesystem;
using testing::box_mesh;

// A fresh directory under /tmp, removed at the end of the test.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("mc_mesh_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// Every point lies inside or on every face plane of the hull, and the faces point outward.
void expect_contains(const ConvexHull& h, const std::vector<Vec3>& points) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : h.vertices) centre += v / static_cast<double>(h.vertices.size());
  for (const auto& t : h.triangles) {
    const Vec3 &a = h.vertices[t[0]], &b = h.vertices[t[1]], &c = h.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    EXPECT_GT(n.dot(a - centre), 0) << "a face points inward";
    for (const Vec3& p : points) ASSERT_LE(n.dot(p - a), 1e-12) << "a point outside the hull";
  }
}

TEST(ConvexHull, OfABoxAndPointsInsideIsTheBox) {
  const Vec3 half(0.1, 0.05, 0.2);
  std::vector<Vec3> points = box_mesh(half).vertices;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) points.push_back(half.cwiseProduct(Vec3(u(rng), u(rng), u(rng))));
  const ConvexHull h = convex_hull(points);
  EXPECT_EQ(h.vertices.size(), 8u) << "interior points are not hull vertices";
  EXPECT_EQ(h.triangles.size(), 12u) << "a box's six faces, two triangles each";
  EXPECT_TRUE(h.box_min.isApprox(-half, 1e-15));
  EXPECT_TRUE(h.box_max.isApprox(half, 1e-15));
  EXPECT_NEAR(h.radius, half.norm(), 1e-15);
  expect_contains(h, points);
}

// Points on a sphere are all hull vertices; a closed triangulated surface of V vertices has
// 2 V - 4 faces (Euler: V - E + F = 2 with 3 F = 2 E).
TEST(ConvexHull, OfPointsOnASphereHasEveryPointAndEulersFaceCount) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  std::vector<Vec3> points;
  for (int i = 0; i < 300; ++i) points.push_back(0.3 * Vec3(n(rng), n(rng), n(rng)).normalized());
  const ConvexHull h = convex_hull(points);
  EXPECT_EQ(h.vertices.size(), points.size());
  EXPECT_EQ(h.triangles.size(), 2 * points.size() - 4);
  EXPECT_NEAR(h.radius, 0.3, 1e-12);
  expect_contains(h, points);
}

TEST(ConvexHull, WithoutVolumeSaysWhy) {
  EXPECT_THROW(convex_hull({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}), DegenerateHull);
  std::vector<Vec3> flat;
  for (int i = 0; i < 10; ++i) flat.emplace_back(0.1 * i, 0.01 * i * i, 0.0);
  try {
    convex_hull(flat);
    FAIL() << "a flat point set has no hull";
  } catch (const DegenerateHull& e) {
    EXPECT_NE(std::string(e.what()).find("span no volume"), std::string::npos) << e.what();
  }
  flat[3].x() = std::nan("");
  EXPECT_THROW(convex_hull(flat), DegenerateHull);
}

// The formats vendors ship, each read back to the box it was written from (COLLADA with a
// node transform and a unit of centimetres, its Z_UP axis kept as written, as rviz reads it).
TEST(MeshFile, ReadsBinaryAndAsciiStlObjAndColladaToTheirGeometry) {
  TempDir dir;
  const Vec3 half(0.03, 0.02, 0.1), offset(0.01, -0.02, 0.05);
  const testing::TriangleMesh box = box_mesh(half);
  testing::write_binary_stl(dir / "box.stl", box);
  testing::write_ascii_stl(dir / "box_ascii.stl", box);
  testing::write_obj(dir / "box.obj", box);
  testing::write_dae(dir / "box.dae", box, offset, 0.01);
  for (const std::string file : {"box.stl", "box_ascii.stl", "box.obj", "box.dae"}) {
    const bool dae = file == "box.dae";
    const std::vector<Vec3> v = read_mesh_vertices(dir / file, Vec3(2, 1, 1));
    ASSERT_GE(v.size(), 8u) << file;
    Vec3 lo = v[0], hi = v[0];
    for (const Vec3& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vec3 centre = dae ? Vec3(2 * offset.x(), offset.y(), offset.z()) : Vec3::Zero();
    const Vec3 scaled_half(2 * half.x(), half.y(), half.z());
    EXPECT_LT((lo - (centre - scaled_half)).norm(), 1e-6) << file;  // STL stores floats
    EXPECT_LT((hi - (centre + scaled_half)).norm(), 1e-6) << file;
  }
  std::ofstream(dir / "broken.stl") << "solid nothing\n facet normal 0 0 1\n outer loop\n vertex 1 2\n";
  try {
    read_mesh_vertices(dir / "broken.stl");
    FAIL() << "a broken STL was read";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.stl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh_vertices(dir / "missing.stl"), ModelError);
}

TEST(MeshFile, ResolvesRelativeFileAndPackageUris) {
  TempDir dir;
  fs::create_directories(dir.path / "my_robot/meshes");
  fs::create_directories(dir.path / "my_robot/urdf");
  fs::create_directories(dir.path / "elsewhere/other_robot/meshes");
  const std::string foot = dir / "my_robot/meshes/foot.stl", other = dir / "elsewhere/other_robot/meshes/hand.stl";
  testing::write_binary_stl(foot, box_mesh(Vec3::Constant(0.1)));
  testing::write_binary_stl(other, box_mesh(Vec3::Constant(0.1)));
  const std::string urdf_dir = dir / "my_robot/urdf";
  EXPECT_EQ(fs::path(resolve_mesh_uri("../meshes/foot.stl", urdf_dir)), fs::path(urdf_dir) / "../meshes/foot.stl");
  EXPECT_EQ(resolve_mesh_uri("file://" + foot, ""), foot);
  EXPECT_EQ(resolve_mesh_uri(foot, "/nowhere"), foot);
  // package://NAME: the directory called NAME above the URDF
  EXPECT_TRUE(fs::equivalent(resolve_mesh_uri("package://my_robot/meshes/foot.stl", urdf_dir), foot));
  // ... or one in MC_PACKAGE_PATH
  EXPECT_THROW(resolve_mesh_uri("package://other_robot/meshes/hand.stl", urdf_dir), ModelError);
  ::setenv("MC_PACKAGE_PATH", (dir / "elsewhere").c_str(), 1);
  EXPECT_TRUE(fs::equivalent(resolve_mesh_uri("package://other_robot/meshes/hand.stl", urdf_dir), other));
  ::unsetenv("MC_PACKAGE_PATH");
  try {
    resolve_mesh_uri("package://nosuch/meshes/x.stl", urdf_dir);
    FAIL() << "an unknown package was resolved";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("package 'nosuch' not found"), std::string::npos) << what;
    EXPECT_NE(what.find("MC_PACKAGE_PATH"), std::string::npos) << what;
  }
  try {
    resolve_mesh_uri("meshes/foot.stl", "");
    FAIL() << "a relative path without a directory was resolved";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("without its directory"), std::string::npos) << e.what();
  }
}

std::string mesh_robot(const std::string& uri, const std::string& scale = "1 1 1") {
  return R"(<robot name="r">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.5"/><geometry><mesh filename=")" +
         uri + R"(" scale=")" + scale + R"("/></geometry></collision></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="camera"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="mount" type="fixed"><parent link="base"/><child link="camera"/></joint>
</robot>)";
}

// A mesh link becomes its hull, scaled and placed by the URDF; the text model_publisher sends
// (absolute URIs) loads to the same hull without the file's directory; a link with mass and no
// collision geometry is reported (a light sensor frame is not).
TEST(UrdfMeshes, AMeshLinkIsItsHullAndTheTextSentLoadsAnywhere) {
  TempDir dir;
  fs::create_directories(dir.path / "meshes");
  testing::write_binary_stl(dir / "meshes/torso.stl", box_mesh(Vec3(0.1, 0.15, 0.2)));
  std::ofstream(dir / "r.urdf") << mesh_robot("meshes/torso.stl", "1 1 0.5");
  const Model m = load_urdf_file(dir / "r.urdf");
  ASSERT_EQ(m.collisions.size(), 1u);
  const CollisionShape& s = m.collisions[0];
  ASSERT_EQ(s.type, CollisionShape::Type::kConvex);
  EXPECT_TRUE(s.size.isApprox(Vec3(0.2, 0.3, 0.2), 1e-6)) << s.size.transpose();
  EXPECT_EQ(s.hull->vertices.size(), 8u);
  EXPECT_NEAR(s.placement.p.z(), 0.5, 1e-12);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_NE(m.notes[0].find("links with mass and no collision geometry: arm (1 kg): "), std::string::npos)
      << m.notes[0];

  std::ifstream in(dir / "r.urdf");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string sent = with_absolute_mesh_uris(text, dir.path.string());
  EXPECT_NE(sent.find("file://" + fs::path(dir / "meshes/torso.stl").lexically_normal().string()), std::string::npos);
  EXPECT_THROW(load_urdf_string(text, "text"), ModelError) << "a relative mesh path needs the directory";
  const Model received = load_urdf_string(sent, "ROBOT_MODEL");
  ASSERT_EQ(received.collisions.size(), 1u);
  EXPECT_TRUE(received.collisions[0].size.isApprox(s.size, 1e-12));
  const std::string primitives = R"(<robot name="p"><link name="b"><inertial><mass value="1"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";
  EXPECT_EQ(with_absolute_mesh_uris(primitives, dir.path.string()), primitives) << "no mesh: the text as it was";
}

TEST(UrdfMeshes, AMissingMeshIsAnErrorNamingLinkAndFileAndAFlatOneIsReported) {
  TempDir dir;
  try {
    load_urdf_string(mesh_robot("meshes/nope.stl"), "r.urdf", dir.path.string());
    FAIL() << "a missing mesh was accepted";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("r.urdf: link 'base': collision mesh 'meshes/nope.stl': no file"), std::string::npos) << what;
  }
  testing::TriangleMesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  flat.triangles = {{0, 1, 2}, {1, 3, 2}};
  testing::write_binary_stl(dir / "flat.stl", flat);
  const Model m = load_urdf_string(mesh_robot(dir / "flat.stl"), "r.urdf", dir.path.string());
  EXPECT_TRUE(m.collisions.empty());
  ASSERT_EQ(m.warnings.size(), 1u);
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_NE(m.warnings[0].find("link 'base': collision mesh " + (dir / "flat.stl") +
                               " is left out: the points span no volume"),
            std::string::npos)
      << m.warnings[0];
  EXPECT_NE(m.notes[0].find("no collision geometry: base (2 kg), arm (1 kg): "), std::string::npos) << m.notes[0];
}

}  // namespace
}  // namespace mc
