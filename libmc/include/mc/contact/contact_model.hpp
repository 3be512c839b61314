// The contact model of Sec. IV, eqs. (6)-(9), as linear inequalities C F <= d on a contact's
// wrench F, expressed in the contact frame (z normal to the surface, pointing into the robot).
//
// Unilateral contacts (feet) have a rectangular area and the wrench F = (f_x, f_y, f_z,
// tau_x, tau_y, tau_z) about the contact frame origin:
//   (6) f_z >= f_min                          minimum normal force
//   (7) |f_x|, |f_y| <= mu f_z                friction pyramid (the paper's; by default here the
//                                             octagon inscribed in the cone, see FrictionModel)
//   (8) |tau_z| <= mu~ f_z                    torsional friction
//   (9) p_x = -tau_y / f_z in [x_min, x_max]  centre of pressure inside the rectangle
//       p_y =  tau_x / f_z in [y_min, y_max]
// Bilateral contacts (hands grasping a rail) transmit forces only, F = (f_x, f_y, f_z), with
// an optional bound on each force component (grip strength). Every constraint can be
// switched off individually.
#pragma once

#include <Eigen/Core>
#include <string>

#include "mc/model/spatial.hpp"

namespace mc {

struct Contact {
  enum class Type { kUnilateral, kBilateral };

  std::string end_effector;  // model frame of the end effector in contact
  std::string label;         // e.g. L1, R2, H1
  Pose pose;                 // desired contact frame T_i in the world
  Type type = Type::kUnilateral;
  std::string target;  // bilateral: the obstacle the hand holds ("" unknown), for its gripper

  double friction = 0.5;                     // mu, eq. (7)
  double torsional_friction = 0.01;          // mu~ [m], eq. (8)
  double min_normal_force = 0.0;             // f_z^min [N], eq. (6)
  Eigen::Vector2d rect_min = {-0.1, -0.05};  // CoP bounds (x, y) [m] in the contact frame, eq. (9)
  Eigen::Vector2d rect_max = {0.1, 0.05};
  double max_force = 0.0;  // bilateral: bound on |f_x|, |f_y|, |f_z| [N]; 0 = none
  // (7) as the paper writes it, the pyramid |f_x|, |f_y| <= mu f_z (4 rows), admits sqrt(2) mu f_z
  // of tangential force along the sole's diagonals: a sole on a generated ramp was asked for 0.69
  // f_z at mu = 0.61 and slid on a 0.7 surface. The octagon inscribed in the cone |f_t| <= mu f_z
  // (8 rows: facets at mu cos(pi/8) f_z along the axes and the diagonals) never exceeds it and
  // gives up at most 7.6 % of it.
  enum class FrictionModel { kPyramid, kInscribedOctagon };
  FrictionModel friction_model = FrictionModel::kInscribedOctagon;

  struct Enabled {
    bool min_normal_force = true;    // (6)
    bool friction = true;            // (7)
    bool torsional_friction = true;  // (8)
    bool center_of_pressure = true;  // (9)
    bool max_force = true;           // bilateral grip bound
  } enabled;

  // Size of the wrench: 6 for unilateral, 3 (forces) for bilateral contacts.
  int dim() const { return type == Type::kUnilateral ? 6 : 3; }
};

// Number of rows of the contact's inequalities.
int num_inequalities(const Contact& c);
// Writes C (num_inequalities x dim) and d so that the admissible wrenches are C F <= d.
void contact_inequalities(const Contact& c, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::VectorXd> d);
// Largest violation of the contact model by F (<= 0 when F is admissible).
double contact_violation(const Contact& c, const Eigen::Ref<const Eigen::VectorXd>& F);

// Centre of pressure (x, y) in the contact frame of a unilateral wrench, eq. (9).
Eigen::Vector2d center_of_pressure(const Eigen::Ref<const Eigen::VectorXd>& F);

}  // namespace mc
