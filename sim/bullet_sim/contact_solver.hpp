// Bullet's multibody constraint solver with warm-started contacts.
//
// Bullet 3.24 starts every multibody contact row from zero impulse (its articulated warm start
// covers the normal rows only, and scales them by a ratio of right-hand sides), so a robot
// standing still rebuilds its whole weight and all friction from nothing every step. This
// solver starts each persistent contact point from btContactSolverInfo::m_warmstartingFactor
// times the impulses it carried in the previous step: the normal impulse, and the previous
// tangential impulse vector projected on this step's friction directions and clamped to the
// friction cone. The iterations then only correct the change, to the same residual. (A factor
// of 1 makes standing soles creep: 14 mm in 10 s; 0.85, Bullet's default, holds them.)
//
// It also builds the rows of the multibody contacts itself (contact_rows.cpp). Bullet runs one
// articulated-body solve (M^-1 J^T) and one Jacobian pass per row: three per contact point,
// twelve for a sole on four points, most of a standing robot's step. Every row of a link is a
// wrench on that link, so its Jacobian and M^-1 J^T are combinations of the link's six spatial
// ones: six solves per link instead of three per point. The rows are Bullet's otherwise (the
// same right-hand sides, limits, CFM and order), and Bullet's iterations solve them; contacts
// it has options we do not use for (rolling or spinning friction, anisotropic friction,
// friction-direction caching, articulated warm starting, a moving body on the other side) are
// left to Bullet's own code.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <utility>
#include <vector>

#include "contact_row_check.hpp"

namespace mc {

class WarmStartedContactSolver : public btMultiBodyConstraintSolver {
 public:
  // false: Bullet builds every contact row itself (the reference the tests compare against).
  void set_link_basis_rows(bool on) { link_basis_rows_ = on; }
  // A check for tests: Bullet builds every row we build too, and the two are compared.
  void set_check_rows(bool on) { check_rows_ = on; }
  const ContactRowCheck& row_check() const { return row_check_; }

  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;

 protected:
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) override;

 private:
  // The six spatial Jacobians of one link at its origin (angular x, y, z, then linear) and
  // their M^-1 J^T, each a vector of the multibody's 6 + dofs velocities.
  struct LinkBasis {
    const btMultiBody* body;
    int link;
    int rows;    // contact rows on the link this step
    int offset;  // of its 12 vectors in basis_data_; -1 until computed
  };
  bool builds_rows_of(const btPersistentManifold& manifold) const;
  void convert_manifold(btPersistentManifold& manifold, const btContactSolverInfo& info);
  void setup_row(btMultiBodySolverConstraint& row, const btVector3& direction, btManifoldPoint& point,
                 const btContactSolverInfo& info, bool friction);
  // Fills row's Jacobian and M^-1 J^T for a unit force along `direction` at `point` of a link.
  void fill_jacobian(btMultiBody& body, int link, const btVector3& point, const btVector3& direction,
                     int& velocity_index, int& jacobian_index);
  LinkBasis& basis_of(const btMultiBody& body, int link);
  // Bullet's rows for the manifold, compared with ours (then built); the solver's arrays are
  // left as if Bullet had not been asked.
  void convert_and_check(btPersistentManifold& manifold, const btContactSolverInfo& info);

  // Starts a row at `impulse`, as the solver's own iterations would apply it.
  void apply(btMultiBodySolverConstraint& row, btScalar impulse);

  // Tangential impulse (world frame) of each contact point in the previous step, gathered
  // before Bullet recomputes the friction directions.
  std::vector<std::pair<const btManifoldPoint*, btVector3>> previous_tangential_;

  bool link_basis_rows_ = true;
  bool check_rows_ = false;
  ContactRowCheck row_check_;
  std::vector<LinkBasis> bases_;
  btAlignedObjectArray<btScalar> basis_data_;
};

}  // namespace mc
