#include "mc/model/com_coordinates.hpp"

namespace mc {

ComConfiguration to_com_configuration(const Model& model, Data& data, const Configuration& config) {
  forward_kinematics(model, data, config);
  center_of_mass(model, data);
  return {data.com, data.body[0].R, config.q};
}

Configuration from_com_configuration(const Model& model, Data& data, const ComConfiguration& y) {
  Configuration c;
  c.base_orientation = Eigen::Quaterniond(y.base_rotation).normalized();
  c.q = y.q;
  forward_kinematics(model, data, c);  // base at the origin with the right orientation
  center_of_mass(model, data);
  c.base_position = y.com - data.com;
  forward_kinematics(model, data, c);
  center_of_mass(model, data);
  return c;
}

void to_com_jacobian(const Data& data, Eigen::Ref<Eigen::MatrixXd> J) {
  const Mat3 S = skew(data.com - data.body[0].p);
  const int nq = static_cast<int>(J.cols()) - 6;
  for (Eigen::Index i = 0; i < J.rows(); ++i) {  // row by row: no temporaries
    const Eigen::RowVector3d lin = J.row(i).head<3>();
    J.row(i).segment<3>(3) += lin * S;
    J.row(i).tail(nq).noalias() -= lin * data.com_jacobian.rightCols(nq);
  }
}

Eigen::VectorXd com_velocity(const Data& data, const Eigen::VectorXd& nu) {
  Eigen::VectorXd out(nu.size());
  com_velocity(data, nu, out);
  return out;
}

void com_velocity(const Data& data, const Eigen::VectorXd& nu, Eigen::VectorXd& out) {
  out = nu;
  out.head<3>().noalias() = data.com_jacobian * nu;
}

Eigen::VectorXd hip_velocity(const Data& data, const Eigen::VectorXd& nu_c) {
  const Vec3 r = data.com - data.body[0].p;
  const int nq = static_cast<int>(nu_c.size()) - 6;
  Eigen::VectorXd out = nu_c;
  out.head<3>() = nu_c.head<3>() + skew(r) * nu_c.segment<3>(3) - data.com_jacobian.rightCols(nq) * nu_c.tail(nq);
  return out;
}

}  // namespace mc
