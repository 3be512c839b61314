// Every bad URDF gives an error naming the file and the link or joint.
#include <gtest/gtest.h>

#include "mc/model/urdf_loader.hpp"

namespace mc {
namespace {

std::string link(const std::string& name, const std::string& inertial = R"(<inertial><mass value="1"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>)") {
  return "<link name=\"" + name + "\">" + inertial + "</link>\n";
}
std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& type = "revolute") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n";
}
std::string robot(const std::string& body) {
  return "<robot name=\"r\">\n" + body + "</robot>";
}

std::string error_of(const std::string& xml) {
  try {
    load_urdf_string(xml, "bad.urdf");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(UrdfErrors, MissingFile) {
  try {
    load_urdf_file("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/robot.urdf: cannot open the URDF file");
  }
}

TEST(UrdfErrors, InvalidXml) {
  EXPECT_EQ(error_of("<robot name=\"r\">\n<link name=\"a\">\n</robot>").rfind("bad.urdf: invalid XML at line ", 0), 0u);
}

TEST(UrdfErrors, UnknownJointType) {
  const std::string e = error_of(robot(link("a") + link("b") + joint("spin", "a", "b", "spherical")));
  EXPECT_NE(e.find("bad.urdf: invalid URDF"), std::string::npos) << e;
  EXPECT_NE(e.find("spin"), std::string::npos) << e;
}

TEST(UrdfErrors, UnsupportedJointType) {
  EXPECT_EQ(error_of(robot(link("a") + link("b") + joint("free", "a", "b", "floating"))),
            "bad.urdf: joint 'free': type 'floating' is not supported (fixed, revolute, continuous, prismatic)");
}

TEST(UrdfErrors, ZeroAndNegativeMass) {
  const std::string zero =
      R"(<inertial><mass value="0"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)";
  EXPECT_EQ(error_of(robot(link("a") + link("b", zero) + joint("j", "a", "b"))),
            "bad.urdf: link 'b': mass must be positive, got 0.000000");
  const std::string negative =
      R"(<inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)";
  EXPECT_EQ(error_of(robot(link("a", negative))), "bad.urdf: link 'a': mass must be positive, got -2.000000");
}

TEST(UrdfErrors, InvalidInertia) {
  const std::string indefinite =
      R"(<inertial><mass value="1"/><inertia ixx="1" iyy="-1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)";
  EXPECT_EQ(error_of(robot(link("a", indefinite))).rfind("bad.urdf: link 'a': inertia is not positive definite", 0),
            0u);
  const std::string triangle =
      R"(<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)";
  EXPECT_EQ(
      error_of(robot(link("a", triangle))).rfind("bad.urdf: link 'a': inertia violates the triangle inequality", 0),
      0u);
}

TEST(UrdfErrors, Loop) {
  EXPECT_EQ(error_of(robot(link("a") + link("b") + link("c") + joint("ab", "a", "b") + joint("bc", "b", "c") +
                           joint("ac", "a", "c"))),
            "bad.urdf: link 'c' is the child of two joints ('bc' and 'ac'): the kinematic graph has a loop");
  EXPECT_EQ(error_of(robot(link("a") + link("b") + joint("ab", "a", "b") + joint("ba", "b", "a"))),
            "bad.urdf: every link is the child of a joint: the kinematic graph has a loop");
}

TEST(UrdfErrors, SeveralRoots) {
  EXPECT_EQ(error_of(robot(link("a") + link("b") + link("c") + joint("ab", "a", "b"))),
            "bad.urdf: the URDF has several root links ('a', 'c'): links must form one tree");
}

TEST(UrdfErrors, RevoluteWithoutLimitsAndZeroAxis) {
  const std::string no_limit =
      R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>)";
  const std::string e = error_of(robot(link("a") + link("b") + no_limit));
  EXPECT_NE(e.find("j"), std::string::npos) << e;
  const std::string zero_axis =
      R"(<joint name="z" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>)";
  const std::string e2 = error_of(robot(link("a") + link("b") + zero_axis));
  EXPECT_NE(e2.find("z"), std::string::npos) << e2;
}

TEST(UrdfModel, FixedJointsAreMergedAndKeptAsFrames) {
  const std::string xml = robot(link("base") + link("arm") + link("tool") + joint("shoulder", "base", "arm") +
                                R"(<joint name="weld" type="fixed"><parent link="arm"/><child link="tool"/>
                                     <origin xyz="1 0 0"/></joint>)");
  const Model m = load_urdf_string(xml);
  EXPECT_EQ(m.num_bodies(), 2);
  EXPECT_EQ(m.nq(), 1);
  EXPECT_DOUBLE_EQ(m.bodies[1].inertia.mass, 2.0);
  EXPECT_DOUBLE_EQ(m.bodies[1].inertia.com.x(), 0.5);
  // parallel axis: 2 * 0.1 + 2 * 1 * 0.5^2 about y and z
  EXPECT_NEAR(m.bodies[1].inertia.inertia(1, 1), 0.2 + 0.5, 1e-12);
  EXPECT_NEAR(m.bodies[1].inertia.inertia(0, 0), 0.2, 1e-12);
  const int tool = m.frame("tool");
  EXPECT_EQ(m.frames[tool].body, 1);
  EXPECT_DOUBLE_EQ(m.frames[tool].placement.p.x(), 1.0);
  EXPECT_THROW(m.frame("nope"), ModelError);
  EXPECT_THROW(m.joint("weld"), ModelError);
}

// TORO is all primitives; its joint housings (the hip, shoulder, ankle, wrist and neck links
// between two joints) carry mass and no shape, and are named in one note (a warning would make every service DEGRADED).
TEST(UrdfWarnings, ToroNamesItsLinksWithoutShapesInOneLine) {
  const Model m = load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  ASSERT_EQ(m.notes.size(), 1u);
  for (const char* link : {"l_hip_yaw_link (1 kg)", "r_ankle_link (0.5 kg)", "neck_link", "r_wrist_link"})
    EXPECT_NE(m.notes[0].find(link), std::string::npos) << link << " in " << m.notes[0];
  EXPECT_EQ(m.notes[0].find("pelvis"), std::string::npos) << m.notes[0];
}

}  // namespace
}  // namespace mc
