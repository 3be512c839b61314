#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <filesystem>

#include "mc/model/urdf_loader.hpp"
#include "mesh_files.hpp"
#include "model_file.hpp"

namespace {

std::string write_temp(const std::string& text) {
  char name[] = "/tmp/mc_model_XXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

std::string error_of(const std::string& path) {
  try {
    mc::read_robot_model(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, ReadsTheToroModel) {
  const auto m = mc::read_robot_model(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  EXPECT_EQ(m.robot_name, "toro");
  EXPECT_EQ(m.content_hash.size(), 16u);
  EXPECT_EQ(m.content_hash, mc::hex64(mc::fnv1a64(m.urdf)));
}

TEST(ModelFile, HashIsFnv1a64) {
  // Reference values of the FNV-1a 64-bit test suite.
  EXPECT_EQ(mc::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(mc::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(mc::fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(ModelFile, ClearErrors) {
  EXPECT_EQ(error_of("/nonexistent/robot.urdf"), "/nonexistent/robot.urdf: cannot open the URDF file");
  const auto empty = write_temp("");
  EXPECT_EQ(error_of(empty), empty + ": the URDF file is empty");
  const auto not_urdf = write_temp("<html><body>hello</body></html>");
  EXPECT_EQ(error_of(not_urdf), not_urdf + ": no <robot name=\"...\"> element: not a URDF");
  std::remove(empty.c_str());
  std::remove(not_urdf.c_str());
}

// A URDF whose joint names a link that does not exist was published; consumers then failed one
// by one. The publisher refuses it, naming the problem.
TEST(ModelFile, RefusesAModelItsConsumersCannotLoad) {
  const auto broken = write_temp(R"(<robot name="broken">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="base"/><child link="shin"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>)");
  const std::string err = error_of(broken);
  EXPECT_NE(err.find(broken + ": not a usable robot model: "), std::string::npos) << err;
  EXPECT_NE(err.find("shin"), std::string::npos) << err;
  std::remove(broken.c_str());
}

// A robot whose collision meshes sit beside its URDF: what is published names them by absolute
// file:// URIs, so that a consumer, which gets text and no directory, loads the same hulls; a
// missing mesh is refused at the publisher, naming the link.
TEST(ModelFile, PublishesMeshUrisEveryConsumerCanResolve) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mc_model_mesh_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  mc::testing::write_binary_stl((dir / "meshes/torso.stl").string(),
                                mc::testing::box_mesh(Eigen::Vector3d(0.1, 0.1, 0.2)));
  const std::string robot = R"(<robot name="meshy">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="MESH"/></geometry></collision></link>
</robot>)";
  std::string text = robot;
  text.replace(text.find("MESH"), 4, "meshes/torso.stl");
  std::ofstream(dir / "meshy.urdf") << text;
  const mc::RobotModelFile m = mc::read_robot_model((dir / "meshy.urdf").string());
  EXPECT_NE(m.urdf.find("file://" + (dir / "meshes/torso.stl").string()), std::string::npos) << m.urdf;
  EXPECT_EQ(m.content_hash, mc::hex64(mc::fnv1a64(m.urdf))) << "the hash is of what is published";
  const mc::Model received = mc::load_urdf_string(m.urdf, "ROBOT_MODEL meshy");
  ASSERT_EQ(received.collisions.size(), 1u);
  EXPECT_TRUE(received.collisions[0].size.isApprox(Eigen::Vector3d(0.2, 0.2, 0.4), 1e-6));

  text = robot;
  text.replace(text.find("MESH"), 4, "meshes/nope.stl");
  std::ofstream(dir / "missing.urdf") << text;
  const std::string err = error_of((dir / "missing.urdf").string());
  EXPECT_NE(err.find("link 'base': collision mesh 'meshes/nope.stl': no file"), std::string::npos) << err;
  fs::remove_all(dir);
}

}  // namespace
