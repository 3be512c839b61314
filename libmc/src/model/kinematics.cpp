#include "mc/model/kinematics.hpp"

#include <cmath>

namespace mc {
namespace {

// R_place * Rot(axis_kind, angle), without forming the elementary rotation.
inline Mat3 rotate_about(const Mat3& M, int kind, const Vec3& axis, double angle) {
  double s, c;
  sincos(angle, &s, &c);
  Mat3 out;
  switch (kind) {
    case 0:  // x
      out.col(0) = M.col(0);
      out.col(1) = c * M.col(1) + s * M.col(2);
      out.col(2) = -s * M.col(1) + c * M.col(2);
      return out;
    case 1:  // y
      out.col(0) = c * M.col(0) - s * M.col(2);
      out.col(1) = M.col(1);
      out.col(2) = s * M.col(0) + c * M.col(2);
      return out;
    case 2:  // z
      out.col(0) = c * M.col(0) + s * M.col(1);
      out.col(1) = -s * M.col(0) + c * M.col(1);
      out.col(2) = M.col(2);
      return out;
    default: return M * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  }
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const Configuration& config) {
  data.body[0].R = config.base_orientation.normalized().toRotationMatrix();
  data.body[0].p = config.base_position;
  const int n = model.num_bodies();
  for (int b = 1; b < n; ++b) {
    const Body& body = model.bodies[b];
    const Pose& parent = data.body[body.parent];
    const double q = config.q[b - 1];
    Pose& out = data.body[b];
    const Vec3 origin = parent.R * body.placement.p + parent.p;
    if (model.joints[b - 1].type == JointType::kPrismatic) {
      out.R.noalias() = parent.R * body.placement.R;
      out.p = origin + out.R * (body.axis * q);
    } else {
      out.R.noalias() = parent.R * rotate_about(body.placement.R, body.axis_kind, body.axis, q);
      out.p = origin;
    }
    data.axis[b].noalias() = out.R * body.axis;
  }
}

Pose frame_pose(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  return data.body[f.body] * f.placement;
}

void frame_jacobian(const Model& model, const Data& data, int frame, Reference ref, Eigen::Ref<Mat6X> J) {
  const Frame& f = model.frames[frame];
  const Pose& bp = data.body[f.body];
  const Vec3 p = bp.R * f.placement.p + bp.p;
  J.setZero();
  // Base: v = v_b + w_b x (p - p_b)
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -skew(p - data.body[0].p);
  J.block<3, 3>(3, 3).setIdentity();
  for (int b = f.body; b > 0; b = model.bodies[b].parent) {
    const Vec3& a = data.axis[b];
    if (model.joints[b - 1].type == JointType::kPrismatic) {
      J.block<3, 1>(0, 5 + b) = a;
    } else {
      J.block<3, 1>(0, 5 + b) = a.cross(p - data.body[b].p);
      J.block<3, 1>(3, 5 + b) = a;
    }
  }
  if (ref == Reference::kLocal) {
    const Mat3 Rt = (bp.R * f.placement.R).transpose();
    for (Eigen::Index c = 0; c < J.cols(); ++c) {  // column by column: no temporaries
      const Vec3 v = J.col(c).head<3>(), w = J.col(c).tail<3>();
      J.col(c).head<3>().noalias() = Rt * v;
      J.col(c).tail<3>().noalias() = Rt * w;
    }
  }
}

void center_of_mass(const Model& model, Data& data) {
  const int n = model.num_bodies();
  for (int b = 0; b < n; ++b) {
    const BodyInertia& in = model.bodies[b].inertia;
    data.body_com[b] = data.body[b].R * in.com + data.body[b].p;
    data.subtree_mc[b] = in.mass * data.body_com[b];
  }
  for (int b = n - 1; b > 0; --b) data.subtree_mc[model.bodies[b].parent] += data.subtree_mc[b];
  data.com = data.subtree_mc[0] / model.total_mass;
}

void com_jacobian(const Model& model, Data& data) {
  center_of_mass(model, data);
  Mat3X& J = data.com_jacobian;
  J.leftCols<3>().setIdentity();
  J.block<3, 3>(0, 3) = -skew(data.com - data.body[0].p);
  const double inv_m = 1.0 / model.total_mass;
  const int n = model.num_bodies();
  // Column of joint b: (1/M) * a x (sum over the subtree of m (c - o_b)) = (1/M) a x (mc - m_sub o_b).
  const std::vector<double>& subtree_mass = model.subtree_mass;
  for (int b = 1; b < n; ++b) {
    const Vec3& a = data.axis[b];
    if (model.joints[b - 1].type == JointType::kPrismatic) {
      J.col(5 + b) = (subtree_mass[b] * inv_m) * a;
    } else {
      J.col(5 + b) = inv_m * a.cross(data.subtree_mc[b] - subtree_mass[b] * data.body[b].p);
    }
  }
}

void gravity_vector(const Model& model, Data& data) {
  // g = J_com^T (-m gravity)
  data.gravity.noalias() = data.com_jacobian.transpose() * (-model.total_mass * model.gravity);
}

}  // namespace mc
