#include "mc/force/centred_wrenches.hpp"

#include <algorithm>

namespace mc {

Eigen::Vector3d centred_moment_factors(const Contact& contact, double fz, double edge_force, double torque_weight) {
  Eigen::Vector3d factors = Eigen::Vector3d::Ones();
  if (contact.type != Contact::Type::kUnilateral || torque_weight <= 0) return factors;
  const Eigen::Vector2d half = 0.5 * (contact.rect_max - contact.rect_min);
  const double edges[3] = {half.y() * fz, half.x() * fz, contact.torsional_friction * fz};  // tau_x, tau_y, tau_z
  for (int a = 0; a < 3; ++a)
    if (edges[a] > 0) factors[a] = edge_force * edge_force / (torque_weight * edges[a] * edges[a]);
  return factors;
}

std::vector<Eigen::VectorXd> centred_quasi_static(ForceDistribution& force, const Model& model, const Data& data,
                                                  const std::vector<Contact>& contacts,
                                                  const CentredWrenchOptions& options) {
  force.set_contacts(model, data, contacts);
  const ForceDistributionResult& plain = force.quasi_static();
  std::vector<Eigen::VectorXd> wrenches = plain.wrenches;
  if (!plain.feasible()) return wrenches;
  const double weight = model.total_mass * model.gravity.norm();
  const double edge_force = options.edge_force_share * weight;
  const double torque_weight = force.options.torque_weight;
  Eigen::VectorXd factors = Eigen::VectorXd::Ones(force.num_variables());
  bool any = false;
  int row = 0;
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Contact& k = contacts[c];
    if (k.type == Contact::Type::kUnilateral && torque_weight > 0) {
      const double fz = std::max(wrenches[c][2], options.min_normal_share * weight);
      factors.segment<3>(row + 3) = centred_moment_factors(k, fz, edge_force, torque_weight);
      any = true;
    }
    row += k.dim();
  }
  if (!any) return wrenches;
  force.scale_weights(factors);
  const ForceDistributionResult& centred = force.quasi_static();
  if (centred.feasible()) wrenches = centred.wrenches;
  return wrenches;
}

}  // namespace mc
