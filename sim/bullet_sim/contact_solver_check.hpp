// How far the robot's contacts solved in the links' spatial bases (contact_solver.hpp) are from
// Bullet's own solver, when SimConfig::check_contact_solver has every step solved both ways.
#pragma once

#include <string>

namespace mc {

struct ContactSolverCheck {
  // rows: every contact row built by both, compared quantity by quantity
  long rows = 0;
  double worst_row = 0;      // largest difference, relative to each quantity's magnitude
  std::string row_quantity;  // the quantity it was in
  // sweeps: each solve run by both from the same rows, the impulses compared
  long solves = 0;
  double worst_impulse = 0;  // largest impulse difference, relative to the largest impulse
};

}  // namespace mc
