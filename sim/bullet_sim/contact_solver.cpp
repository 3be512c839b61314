// The solver's set-up and the warm start of the contacts (contact_solver.hpp).
#include "contact_solver.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <algorithm>
#include <cmath>

namespace mc {

btScalar MultiBodyContactSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                                              btPersistentManifold** manifolds, int num_manifolds,
                                                              btTypedConstraint** constraints, int num_constraints,
                                                              const btContactSolverInfo& info,
                                                              btIDebugDraw* debug_drawer) {
  // (with Bullet's articulated warm start, Bullet's alone)
  const bool warm = (info.m_solverMode & SOLVER_USE_WARMSTARTING) && info.m_warmstartingFactor > 0 &&
                    !(info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING);
  previous_tangential_.clear();
  if (warm) {
    for (int m = 0; m < num_manifolds; ++m) {
      for (int i = 0; i < manifolds[m]->getNumContacts(); ++i) {
        const btManifoldPoint& p = manifolds[m]->getContactPoint(i);
        previous_tangential_.emplace_back(&p, p.m_lateralFrictionDir1 * p.m_appliedImpulseLateral1 +
                                                  p.m_lateralFrictionDir2 * p.m_appliedImpulseLateral2);
      }
    }
  }
  const btScalar result = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  in_link_space_ = link_space_ && prepare_link_space(info);
  if (!in_link_space_) materialize_rows();  // Bullet's sweeps use every row's Jacobian and M^-1 J^T
  if (warm) warm_start(info);
  if (in_link_space_) flush_link_impulses();
  return result;
}

void MultiBodyContactSolver::warm_start(const btContactSolverInfo& info) {
  const btScalar factor = info.m_warmstartingFactor;
  const bool two_directions = info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS;
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& normal = m_multiBodyNormalContactConstraints[i];
    const auto* point = static_cast<const btManifoldPoint*>(normal.m_originalContactPoint);
    if (!point || point->m_appliedImpulse <= 0) continue;
    const btScalar normal_impulse = factor * point->m_appliedImpulse;
    apply(normal, normal_rows_[i], normal_impulse);

    const auto previous = std::find_if(previous_tangential_.begin(), previous_tangential_.end(),
                                       [point](const auto& entry) { return entry.first == point; });
    if (previous == previous_tangential_.end()) continue;
    const int f = normal.m_frictionIndex;
    btMultiBodySolverConstraint* rows[2] = {&m_multiBodyFrictionContactConstraints[f],
                                            two_directions ? &m_multiBodyFrictionContactConstraints[f + 1] : nullptr};
    const btVector3 directions[2] = {point->m_lateralFrictionDir1, point->m_lateralFrictionDir2};
    btScalar impulse[2] = {0, 0};
    for (int k = 0; k < 2; ++k)
      if (rows[k]) impulse[k] = factor * previous->second.dot(directions[k]);
    // inside the cone of this step's warm normal impulse
    const btScalar limit = rows[0]->m_friction * normal_impulse, magnitude = std::hypot(impulse[0], impulse[1]);
    const btScalar scale = magnitude > limit && magnitude > 0 ? limit / magnitude : btScalar(1);
    for (int k = 0; k < 2; ++k)
      if (rows[k] && impulse[k] != 0) apply(*rows[k], friction_rows_[f + k], scale * impulse[k]);
  }
}

void MultiBodyContactSolver::apply(btMultiBodySolverConstraint& row, const LinkRow& link_row, btScalar impulse) {
  row.m_appliedImpulse = impulse;
  if (in_link_space_) {  // to the link's impulse, mapped to the velocities at once
    for (int k = 0; k < 6; ++k) link_impulse_[6 * link_row.basis + k] += link_row.wrench[k] * impulse;
    return;
  }
  // Bullet 3.24 updates the bodies' velocities during the iterations
  // (DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS): a multibody's pending delta and the
  // solver's copy get the impulse, a rigid body's solver body its share, as a sweep would.
  if (btMultiBody* body = row.m_multiBodyA) {
    btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
    body->applyDeltaVeeMultiDof2(unit, impulse);
    applyDeltaVee(unit, impulse, row.m_deltaVelAindex, body->getNumDofs() + 6);
  } else if (row.m_solverBodyIdA >= 0) {
    btSolverBody& rigid = m_tmpSolverBodyPool[row.m_solverBodyIdA];
    rigid.internalApplyImpulse(row.m_contactNormal1 * rigid.internalGetInvMass(), row.m_angularComponentA, impulse);
  }
  if (btMultiBody* body = row.m_multiBodyB) {
    btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex];
    body->applyDeltaVeeMultiDof2(unit, impulse);
    applyDeltaVee(unit, impulse, row.m_deltaVelBindex, body->getNumDofs() + 6);
  } else if (row.m_solverBodyIdB >= 0) {
    btSolverBody& rigid = m_tmpSolverBodyPool[row.m_solverBodyIdB];
    rigid.internalApplyImpulse(row.m_contactNormal2 * rigid.internalGetInvMass(), row.m_angularComponentB, impulse);
  }
}

}  // namespace mc
