// Closed kinematic chains through a fixed contact set (Sec. V-C, eqs. 19-22).
//
// The path planner's unknowns are the joint positions q. The base follows from the anchor,
// the first contact (a foot in full contact): its end-effector frame stays at its contact
// frame. Every other contact i must keep its frame too; their errors e_i(q) and the
// relative Jacobians rel J_{a,i} (joint space, eq. 20) make up the constraint
//   (19)  0 = J_multi qdot,   J_multi = [rel J_{a,2}; ...; rel J_{a,psi}]
// (pairs with the anchor span the same null space as all pairs). A step dq is projected into
// its null space (eq. 22) and the drift of the linearization is corrected by Gauss-Newton
// iterations back onto the manifold e(q) = 0.
#pragma once

#include <vector>

#include "mc/collision/collision_checker.hpp"
#include "mc/contact/contact_model.hpp"
#include "mc/force/force_distribution.hpp"
#include "mc/model/data.hpp"

namespace mc {

class ClosedChain {
 public:
  // contacts[0] is the anchor (unilateral). Bilateral contacts constrain position only.
  ClosedChain(const Model& model, std::vector<Contact> contacts);

  const std::vector<Contact>& contacts() const { return contacts_; }
  int dimension() const { return model_.nq(); }
  int codimension() const { return rows_; }  // rows of J_multi

  // The configuration whose anchor frame is at its contact frame (runs forward kinematics).
  Configuration anchored(const Eigen::VectorXd& q);
  // e(q) (codimension()) and J_multi(q) (codimension() x nq).
  void error(const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> e);
  void jacobian(const Eigen::VectorXd& q, Eigen::Ref<Eigen::MatrixXd> J);
  // (I - J^+ J) dq at q (eq. 22).
  Eigen::VectorXd project_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  // Gauss-Newton onto e = 0; false when it does not converge to `tolerance` in `iterations`.
  bool correct(Eigen::VectorXd& q, double tolerance = 1e-5, int iterations = 20);

  const Data& data() const { return data_; }

 private:
  void compute(const Eigen::VectorXd& q, bool with_jacobian);
  const Model& model_;
  std::vector<Contact> contacts_;
  std::vector<int> frames_;
  int rows_ = 0;
  Data data_;
  Eigen::VectorXd e_;
  Eigen::MatrixXd J_;
  Mat6X Ja_, Ji_;
};

// Validity of a configuration on the chain (Sec. V-A): joint limits, no collision (feet may
// touch their supports, hands their rails), quasi-static stability (e_qp, with the torque
// limits of eq. 17). Reasons name the violated constraint. e_qp up to `stability_tolerance`
// [N] counts as zero.
class ChainValidity {
 public:
  ChainValidity(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                double stability_tolerance = 1e-6);
  // "" when valid; requires `config` anchored (e.g. from ClosedChain::anchored).
  std::string check(const Configuration& config) { return check(config, tolerance_); }
  // ... with e_qp up to `stability_tolerance` [N] counting as zero.
  std::string check(const Configuration& config, double stability_tolerance);
  // Contacts of end effectors that are free on this path but start or end it in contact (a
  // foot lifting off or touching down, a hand leaving or taking the rail): a hand may close
  // around its rail; a foot within `near` of one of these contacts may touch the surface it
  // stands on to within `depth` and keeps `near_clearance` from everything else (the next
  // riser: a toe that grazes it while lifting off hits it under any tracking error; 4 mm is
  // below the 5 mm the stance IK accepts, so its stances are valid ends), and elsewhere keeps
  // `clearance` from everything. A foot on one of these placements (within 1 mm and 1 mrad,
  // the path's ends) may touch its surface to any depth, as the stance IK allows a sole on its
  // support: the perceived ground can lie millimetres above the sole that stands on it.
  void allow_free(const std::vector<Contact>& contacts, double depth = 0.002, double clearance = 0.01,
                  double near = 0.05, double near_clearance = 0.004);
  // The stability check's force distribution (its torque limits' scale, weights).
  void set_force_options(const ForceDistributionOptions& options) { force_.options = options; }

 private:
  const Model& model_;
  std::vector<Contact> contacts_;
  CollisionChecker* checker_;
  std::vector<std::pair<int, int>> allowed_;
  struct FreeFoot {
    int body = 0, frame = 0;
    std::vector<Vec3> contacts;  // where it lifts off or touches down
    std::vector<Pose> poses;     // ... the sole's poses there
    std::vector<int> surfaces;   // the obstacles these contacts are on
  };
  std::vector<FreeFoot> free_feet_;
  double grazing_depth_ = 0, free_clearance_ = 0, near_ = 0, near_clearance_ = 0;
  double tolerance_;
  Data data_;
  ForceDistribution force_;
};

}  // namespace mc
