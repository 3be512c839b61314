// Bullet's multibody constraint solver, with the robot's contacts warm-started and solved in
// the contact links' spatial bases. Bullet 3.24's own rows and sweeps give the same solution,
// to rounding, slower.
//
// Warm start (contact_solver.cpp). Bullet 3.24 starts every multibody contact row from zero
// impulse (its articulated warm start covers the normal rows only, and scales them by a ratio of
// right-hand sides), so a robot standing still rebuilds its whole weight and all friction from
// nothing every step. This solver starts each persistent contact point from
// btContactSolverInfo::m_warmstartingFactor times the impulses it carried in the previous step:
// the normal impulse, and the previous tangential impulse vector projected on this step's
// friction directions and clamped to the friction cone. The iterations then only correct the
// change, to the same residual. (A factor of 1 makes standing soles creep: 14 mm in 10 s; 0.85,
// Bullet's default, holds them.)
//
// Rows (contact_rows.cpp). Bullet runs one articulated-body solve (M^-1 J^T) and one Jacobian
// pass per row: three per contact point, twelve for a sole on four points. Every row on a link
// is a wrench w on that link, so its Jacobian and M^-1 J^T are w-combinations of the link's six
// spatial ones: six solves per link. The rows are Bullet's otherwise (the same right-hand sides,
// limits, CFM and order, to rounding).
//
// Iterations (contact_iterations.cpp). Bullet's Gauss-Seidel sweep reads and updates the whole
// generalized velocity change (6 + dofs numbers) three times per row. A contact row only sees
// its link's spatial velocity, J_l dv = (J_l M^-1 J_m^T) w for the impulses w on the links m,
// so the sweep runs on the 6-D velocities of the contact links, with the 6 x 6 blocks of the
// links' inverse inertia computed once, and maps the impulses back to dv once per sweep. The
// same sweep as Bullet's, the same order and clamping (the friction cone), to rounding.
//
// What we do not use is left to Bullet. A contact with rolling, spinning or anisotropic
// friction, or against a moving body or another multibody (self-collision), gets Bullet's rows;
// friction-direction caching or articulated warm starting (which then replaces ours) gets
// Bullet's rows for all. Bullet's sweeps run, on our rows where there are, when any row is
// Bullet's, the contacts are on more than one multibody, or friction is not Bullet's implicit
// cone on two directions. Known limit of the warm start: a point Bullet replaces in its manifold
// (a sliding point re-detected) keeps its old impulses with the new point's friction directions.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <Eigen/Core>

#include <utility>
#include <vector>

#include "contact_solver_check.hpp"

namespace mc {

class MultiBodyContactSolver : public btMultiBodyConstraintSolver {
 public:
  // false: Bullet builds and sweeps every contact row itself (the reference of the tests; the
  // warm start stays: btContactSolverInfo::m_warmstartingFactor 0 turns it off).
  void set_link_space(bool on) { link_space_ = on; }
  // A check for tests: Bullet builds every row we build, and runs every solve we sweep in the
  // link space, from the same state; the results are compared (then ours are kept). The robot
  // on static terrain only (checked: no rigid solver bodies or rows): only the robot's state is
  // saved and restored, and the restore is exact to rounding, so a checked run is not
  // bit-identical to an unchecked one.
  void set_check(bool on) { checking_ = on; }
  const ContactSolverCheck& check() const { return check_; }

  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;

 protected:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info,
                                btIDebugDraw* debug_drawer) override;
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) override;
  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;

 private:
  // The six spatial Jacobians of one link at its origin (angular x, y, z, then linear) and
  // their M^-1 J^T, each a vector of the multibody's 6 + dofs velocities.
  struct LinkBasis {
    btMultiBody* body;
    int link;
    int offset;                    // of its 12 vectors in basis_data_
    btScalar inverse_inertia[36];  // J_l M^-1 J_l^T, column-major
    btScalar velocity[6];          // J_l v
  };
  // A contact row in the link space: the wrench of its unit impulse on its link's origin.
  struct LinkRow {
    int basis = -1;  // in bases_; -1: a row of Bullet's
    btScalar wrench[6];
  };

  // Warm start (contact_solver.cpp): starts a row at `impulse`, as the iterations would.
  void warm_start(const btContactSolverInfo& info);
  void apply(btMultiBodySolverConstraint& row, const LinkRow& link_row, btScalar impulse);

  // Rows (contact_rows.cpp).
  bool builds_rows_of(const btPersistentManifold& manifold) const;
  void convert_manifold(btPersistentManifold& manifold, const btContactSolverInfo& info);
  void setup_row(btMultiBodySolverConstraint& row, LinkRow& link_row, const btVector3& direction,
                 btManifoldPoint& point, const btContactSolverInfo& info, bool friction);
  // The link row of a unit force along `direction` at `point` of a link.
  void describe_row(btMultiBody& body, int link, const btVector3& point, const btVector3& direction, LinkRow& link_row,
                    int& velocity_index);
  // The row's Jacobian and M^-1 J^T, for Bullet's sweeps and the check (the link-space sweeps
  // need neither).
  void materialize_row(btMultiBodySolverConstraint& row, const LinkRow& link_row);
  void materialize_rows();
  int basis_of(btMultiBody& body, int link);  // computed on first use in a step
  // Bullet's rows for the manifold, compared with ours (then built); the solver's arrays are
  // left as if Bullet had not been asked.
  void convert_and_check(btPersistentManifold& manifold, const btContactSolverInfo& info);

  // Iterations (contact_iterations.cpp).
  bool prepare_link_space(const btContactSolverInfo& info);  // false: Bullet's sweeps
  btScalar sweep_non_contact_rows(int iteration, const btContactSolverInfo& info);
  btScalar sweep_contacts_in_link_space(int iteration, const btContactSolverInfo& info);
  // One row's impulse change: the links' velocities and impulses follow.
  void apply_in_link_space(const LinkRow& row, const btScalar* response, btScalar impulse);
  // dv += sum_l M^-1 J_l^T W_l for the links' impulses W, in the solver's copy and the body's.
  void flush_link_impulses();

  // Tangential impulse (world frame) of each contact point in the previous step, gathered
  // before Bullet recomputes the friction directions.
  std::vector<std::pair<const btManifoldPoint*, btVector3>> previous_tangential_;

  bool link_space_ = true;
  bool checking_ = false;
  ContactSolverCheck check_;
  std::vector<LinkBasis> bases_;
  btAlignedObjectArray<btScalar> basis_data_;
  std::vector<LinkRow> normal_rows_, friction_rows_;  // beside Bullet's arrays, index for index

  // Link space of this step's solve (one multibody, its contact links l = 0..L-1):
  bool in_link_space_ = false;
  btMultiBody* body_ = nullptr;
  int velocity_index_ = 0;                 // of the body's dv in m_data.m_deltaVelocities
  Eigen::MatrixXd inverse_inertia_;        // (6L x 6L) J_l M^-1 J_m^T
  std::vector<btScalar> row_response_;     // (6L per row, normals then frictions) J_l dv per unit impulse
  std::vector<btScalar> link_velocity_;    // (6L) J_l dv
  std::vector<btScalar> link_impulse_;     // (6L) wrench impulses of this sweep
  std::vector<btScalar> velocity_change_;  // (6 + dofs) of this sweep
};

}  // namespace mc
