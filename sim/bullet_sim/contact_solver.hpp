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
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <utility>
#include <vector>

namespace mc {

class WarmStartedContactSolver : public btMultiBodyConstraintSolver {
 public:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;

 private:
  // Starts a row at `impulse`, as the solver's own iterations would apply it.
  void apply(btMultiBodySolverConstraint& row, btScalar impulse);

  // Tangential impulse (world frame) of each contact point in the previous step, gathered
  // before Bullet recomputes the friction directions.
  std::vector<std::pair<const btManifoldPoint*, btVector3>> previous_tangential_;
};

}  // namespace mc
