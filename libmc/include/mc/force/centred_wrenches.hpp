// The quasi-static wrenches a plan hands its controller as F^d (eqs. (25), (26)), with the soles'
// centres of pressure kept central where the stance allows.
//
// The minimum of (25) with F^d = 0 weighs every sole's moment alike, so a lightly loaded sole
// gets its centre of pressure on its rectangle's corner for a few N m (a sole just set down
// beside a loaded one: 138 N at (-50, -25) mm, the corner of its 50 x 25 mm planning
// rectangle). The controller tracking that F^d has no room left: its compliance wrench takes
// the centre of pressure to the corner of its own rectangle, the sole bears on one corner and
// spins about it (a generated staircase: 40 mm of slide).
//
// Here (25) is solved twice. The second solve weighs each unilateral contact's moments by the
// first solve's normal force, so that it penalizes the centre of pressure's offset relative to
// the rectangle, (tau_x / (h_y f_z))^2 + (tau_y / (h_x f_z))^2, and the torsion relative to
// mu~ f_z: a centre of pressure on the edge costs as much as `edge_force` of force. The weights
// vary continuously with the stance, so do the wrenches along a path (a jump would cost force
// rate). The constraints are unchanged: the result is exact wherever the plain one is.
#pragma once

#include <vector>

#include "mc/force/force_distribution.hpp"

namespace mc {

struct CentredWrenchOptions {
  double edge_force_share = 0.25;  // edge_force as a share of the robot's weight m g
  double min_normal_share = 0.02;  // f_z in the weights at least this share of m g (a contact barely loaded)
};

// Factors for a unilateral contact's three moment weights (torque_weight each in Q of (25)) that
// make a moment whose centre of pressure, or torsion, sits on its bound at normal force fz cost
// edge_force^2; ones for a contact without a bound.
Eigen::Vector3d centred_moment_factors(const Contact& contact, double fz, double edge_force, double torque_weight);

// `data` holds forward_kinematics and com_jacobian of the stance; `force` keeps its options.
// Returns the wrenches per contact (contact frame) and leaves `force` holding their solve.
std::vector<Eigen::VectorXd> centred_quasi_static(ForceDistribution& force, const Model& model, const Data& data,
                                                  const std::vector<Contact>& contacts,
                                                  const CentredWrenchOptions& options = {});

}  // namespace mc
