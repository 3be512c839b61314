#include "mc/model/centroidal.hpp"

namespace mc {

// Each body b contributes I_b w_b + m_b (c_b - c) x v_cb, with w_b and v_cb (the velocity of its
// CoM) linear in nu through the joints between it and the base.
void centroidal_angular_momentum_matrix(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> A) {
  A.setZero();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const BodyInertia& in = model.bodies[b].inertia;
    if (!(in.mass > 0)) continue;
    const Mat3& R = data.body[b].R;
    const Mat3 I = R * in.inertia * R.transpose();  // world axes, about the body's CoM
    const Vec3 c = data.body_com[b];
    const Mat3 arm = in.mass * skew(c - data.com);  // m_b [c_b - c]x
    // the base: v_cb = v_b + w x (c_b - p_b), w_b = w (linear columns give m (c_b - c) x v, summing to 0)
    A.block<3, 3>(0, 0) += arm;
    A.block<3, 3>(0, 3) += I - arm * skew(c - data.body[0].p);
    // each joint on the way to the base
    for (int j = static_cast<int>(b); j > 0; j = model.bodies[static_cast<size_t>(j)].parent) {
      const Joint& joint = model.joints[static_cast<size_t>(j - 1)];
      const Vec3& axis = data.axis[static_cast<size_t>(j)];
      const Eigen::Index col = 6 + (j - 1);
      if (joint.type == JointType::kPrismatic)
        A.col(col) += arm * axis;
      else
        A.col(col) += I * axis + arm * axis.cross(c - data.body[static_cast<size_t>(j)].p);
    }
  }
}

}  // namespace mc
