// An orocos-KDL tree built straight from urdfdom (as kdl_parser does, without its ROS
// dependencies): the independent kinematics reference of the tests and benchmarks.
#pragma once

#include <kdl/tree.hpp>
#include <map>
#include <string>

namespace mc::testing {

struct KdlRobot {
  KDL::Tree tree;
  std::string root;
  std::map<std::string, unsigned> q_index;  // movable joint name -> index into KDL's joint array
  KDL::RigidBodyInertia root_inertia;       // of the root link, which a KDL::Tree has no segment for
};

KdlRobot kdl_from_urdf_file(const std::string& path);

}  // namespace mc::testing
