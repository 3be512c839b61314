// The paper's base coordinates (Sec. IV; Henze, Roa, Ott 2016): the CoM position x_c and the
// hip orientation R_b replace the hip pose, with velocities v_c = (xdot_c, w_b). In these
// coordinates the gravity term of eq. (4) is (m g0, 0): joints feel no gravity torque.
//
// With r = x_c - p_b and J_cq the joint columns of the CoM Jacobian,
//   (v_c, qdot) = T nu,  T = [[I, -[r]x, J_cq], [0, I, 0], [0, 0, I]],
// so any Jacobian maps as J_c = J T^-1, T^-1 = [[I, [r]x, -J_cq], [0, I, 0], [0, 0, I]].
// The first six columns of J_c are the "base part" J_u of eqs. (18), (24)-(26), the rest the
// "joint part" J_l of eqs. (17), (27).
#pragma once

#include "mc/model/kinematics.hpp"

namespace mc {

// y = (x_c, R_b, q) of the paper.
struct ComConfiguration {
  Vec3 com = Vec3::Zero();
  Mat3 base_rotation = Mat3::Identity();
  Eigen::VectorXd q;
};

// x_c, R_b of a configuration (runs forward_kinematics and center_of_mass).
ComConfiguration to_com_configuration(const Model& model, Data& data, const Configuration& config);
// The base pose that puts the CoM at y.com: p_b = x_c - R_b c_b(q), c_b the CoM in the base frame.
Configuration from_com_configuration(const Model& model, Data& data, const ComConfiguration& y);

// J <- J T^-1, in place, for a Jacobian with nv columns in hip coordinates (needs com_jacobian).
void to_com_jacobian(const Data& data, Eigen::Ref<Eigen::MatrixXd> J);
// T nu and T^-1 nu_c (needs com_jacobian).
Eigen::VectorXd com_velocity(const Data& data, const Eigen::VectorXd& nu);
// The same into `out` (nv), without allocating.
void com_velocity(const Data& data, const Eigen::VectorXd& nu, Eigen::VectorXd& out);
Eigen::VectorXd hip_velocity(const Data& data, const Eigen::VectorXd& nu_c);

}  // namespace mc
