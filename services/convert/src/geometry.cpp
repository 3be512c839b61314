#include "mc/convert/geometry.hpp"

#include <Eigen/Geometry>

namespace mc::convert {

Pose to_pose(const pose_t& m) {
  Pose p;
  p.p = Vec3(m.position[0], m.position[1], m.position[2]);
  p.R = Eigen::Quaterniond(m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3])
            .normalized()
            .toRotationMatrix();
  return p;
}

pose_t to_msg(const Pose& p) {
  pose_t m{};
  const Eigen::Quaterniond q(p.R);
  for (int k = 0; k < 3; ++k) m.position[k] = p.p[k];
  m.orientation[0] = q.w(), m.orientation[1] = q.x(), m.orientation[2] = q.y(), m.orientation[3] = q.z();
  return m;
}

Eigen::Matrix<double, 6, 1> to_vector(const wrench_t& m) {
  Eigen::Matrix<double, 6, 1> F;
  F << m.force[0], m.force[1], m.force[2], m.torque[0], m.torque[1], m.torque[2];
  return F;
}

wrench_t to_wrench(const Eigen::VectorXd& F) {
  wrench_t m{};
  for (int k = 0; k < 3 && k < F.size(); ++k) m.force[k] = F[k];
  for (int k = 0; k < 3 && k + 3 < F.size(); ++k) m.torque[k] = F[k + 3];
  return m;
}

}  // namespace mc::convert
