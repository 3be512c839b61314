// TORO standing with its knees bent a little, soles on z = 0: the start of the tests' plans.
#pragma once

#include <string>

#include "mc/model/com_coordinates.hpp"
#include "mc/model/kinematics.hpp"

namespace mc::testing {

inline Configuration crouched_configuration(const Model& m) {
  Data d(m);
  Configuration c = Configuration::neutral(m);
  for (const char* side : {"l_", "r_"}) {
    c.q[m.joint(std::string(side) + "hip_pitch")] = -0.15;
    c.q[m.joint(std::string(side) + "knee")] = 0.3;
    c.q[m.joint(std::string(side) + "ankle_pitch")] = -0.15;
  }
  forward_kinematics(m, d, c);
  c.base_position.z() = -frame_pose(m, d, m.frame("l_sole")).p.z();
  return c;
}

inline ComConfiguration crouched_start(const Model& m) {
  Data d(m);
  return to_com_configuration(m, d, crouched_configuration(m));
}

}  // namespace mc::testing
