// The angular rows of the centroidal momentum matrix (Orin and Goswami 2008): the robot's
// angular momentum about its centre of mass, L = A nu, for hip velocities nu. With CoM
// coordinates (to_com_jacobian) it is L = A_c (xdot_c, w_b, qdot), whose first three columns are
// zero. Where a single contact holds the robot, its rate moves the centre of pressure by
// L_dot / (m g) (the zero-moment point with angular momentum), which the quasi-static model leaves
// out.
#pragma once

#include "mc/model/kinematics.hpp"

namespace mc {

// 3 x nv, world axes (after forward_kinematics and center_of_mass).
void centroidal_angular_momentum_matrix(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> A);

}  // namespace mc
