#include "mc/contact/contact_model.hpp"

#include <cmath>
#include <limits>

namespace mc {

int num_inequalities(const Contact& c) {
  const auto& e = c.enabled;
  if (c.type == Contact::Type::kBilateral) return (e.max_force && c.max_force > 0) ? 6 : 0;
  const int friction_rows = c.friction_model == Contact::FrictionModel::kPyramid ? 4 : 8;
  return (e.min_normal_force ? 1 : 0) + (e.friction ? friction_rows : 0) + (e.torsional_friction ? 2 : 0) +
         (e.center_of_pressure ? 4 : 0);
}

void contact_inequalities(const Contact& c, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::VectorXd> d) {
  C.setZero();
  d.setZero();
  const auto& e = c.enabled;
  int r = 0;
  if (c.type == Contact::Type::kBilateral) {
    if (e.max_force && c.max_force > 0) {
      for (int k = 0; k < 3; ++k) {
        C(r, k) = 1, d[r++] = c.max_force;
        C(r, k) = -1, d[r++] = c.max_force;
      }
    }
    return;
  }
  enum { fx, fy, fz, tx, ty, tz };
  if (e.min_normal_force) C(r, fz) = -1, d[r++] = -c.min_normal_force;       // (6)
  if (e.friction && c.friction_model == Contact::FrictionModel::kPyramid) {  // (7)
    for (int k : {fx, fy}) {
      C(r, k) = 1, C(r++, fz) = -c.friction;
      C(r, k) = -1, C(r++, fz) = -c.friction;
    }
  } else if (e.friction) {  // (7) as the octagon inscribed in the cone: n . f_t <= mu cos(pi/8) f_z
    const double facet = c.friction * std::cos(M_PI / 8);
    const double s = std::sqrt(0.5);
    for (const auto& n : {std::pair<double, double>{1, 0}, {0, 1}, {s, s}, {s, -s}}) {
      C(r, fx) = n.first, C(r, fy) = n.second, C(r++, fz) = -facet;
      C(r, fx) = -n.first, C(r, fy) = -n.second, C(r++, fz) = -facet;
    }
  }
  if (e.torsional_friction) {  // (8)
    C(r, tz) = 1, C(r++, fz) = -c.torsional_friction;
    C(r, tz) = -1, C(r++, fz) = -c.torsional_friction;
  }
  if (e.center_of_pressure) {  // (9): x_min f_z <= -tau_y <= x_max f_z, y_min f_z <= tau_x <= y_max f_z
    C(r, ty) = -1, C(r++, fz) = -c.rect_max.x();
    C(r, ty) = 1, C(r++, fz) = c.rect_min.x();
    C(r, tx) = 1, C(r++, fz) = -c.rect_max.y();
    C(r, tx) = -1, C(r++, fz) = c.rect_min.y();
  }
}

double contact_violation(const Contact& c, const Eigen::Ref<const Eigen::VectorXd>& F) {
  const int m = num_inequalities(c);
  if (m == 0) return -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd C(m, c.dim());
  Eigen::VectorXd d(m);
  contact_inequalities(c, C, d);
  return (C * F - d).maxCoeff();
}

Eigen::Vector2d center_of_pressure(const Eigen::Ref<const Eigen::VectorXd>& F) {
  return {-F[4] / F[2], F[3] / F[2]};
}

}  // namespace mc
