// Gauss-Seidel sweeps of the robot's contacts in the 6-D velocities of its contact links
// (contact_solver.hpp).
//
// Row r on link l, with unit-impulse wrench w_r, sees the velocity J_r dv = w_r . v_l, where
// v_l = J_l dv is the link's spatial velocity change. An impulse change d on row r changes
// every contact link's v_m by (J_m M^-1 J_l^T) w_r d: six numbers per link, computed once per
// solve, instead of the 6 + dofs of dv. After the sweep, dv gets sum_l M^-1 J_l^T W_l for the
// wrench impulses W_l the sweep applied. The rows, their order and their clamping (the normal
// rows, then each friction pair against its cone) are those of Bullet 3.24's
// btMultiBodyConstraintSolver::solveSingleIteration.
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact_solver.hpp"

namespace mc {

namespace {

using Basis = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6>>;  // a column per direction
using Vector6 = Eigen::Matrix<double, 6, 1>;

}  // namespace

bool MultiBodyContactSolver::prepare_link_space(const btContactSolverInfo& info) {
  if (bases_.empty() || m_multiBodyNormalContactConstraints.size() == 0) return false;
  // Bullet's cone friction on two directions, no torsional or spinning rows
  if (!(info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ||
      (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION))
    return false;
  if (m_multiBodyTorsionalFrictionContactConstraints.size() || m_multiBodySpinningFrictionContactConstraints.size())
    return false;
  body_ = bases_.front().body;
  for (const LinkBasis& b : bases_)
    if (b.body != body_) return false;
  for (const LinkRow& r : normal_rows_)
    if (r.basis < 0) return false;
  for (const LinkRow& r : friction_rows_)
    if (r.basis < 0) return false;
  const btMultiBodySolverConstraint& first = m_multiBodyNormalContactConstraints[0];
  velocity_index_ = first.m_multiBodyA ? first.m_deltaVelAindex : first.m_deltaVelBindex;

  // the links' inverse inertia blocks J_l M^-1 J_m^T, then each row's response
  const int links = int(bases_.size()), dofs = body_->getNumDofs() + 6, size = 6 * links;
  inverse_inertia_.resize(size, size);
  for (int l = 0; l < links; ++l)
    for (int m = 0; m < links; ++m)
      if (l == m)
        inverse_inertia_.block<6, 6>(6 * l, 6 * l) =
            Eigen::Map<const Eigen::Matrix<double, 6, 6>>(bases_[l].inverse_inertia);
      else
        inverse_inertia_.block<6, 6>(6 * l, 6 * m).noalias() =
            Basis(&basis_data_[bases_[l].offset], dofs, 6)
                .transpose()
                .lazyProduct(Basis(&basis_data_[bases_[m].offset + 6 * dofs], dofs, 6));
  const int rows = int(normal_rows_.size() + friction_rows_.size());
  row_response_.resize(size_t(rows) * size);
  for (int r = 0; r < rows; ++r) {
    const LinkRow& row = r < int(normal_rows_.size()) ? normal_rows_[r] : friction_rows_[r - normal_rows_.size()];
    Eigen::Map<Eigen::VectorXd>(&row_response_[size_t(r) * size], size).noalias() =
        inverse_inertia_.middleCols<6>(6 * row.basis).lazyProduct(Eigen::Map<const Vector6>(row.wrench));
  }
  link_velocity_.resize(size);
  link_impulse_.assign(size, 0);
  velocity_change_.resize(dofs);
  return true;
}

btScalar MultiBodyContactSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                                      btPersistentManifold** manifolds, int num_manifolds,
                                                      btTypedConstraint** constraints, int num_constraints,
                                                      const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  if (!in_link_space_)
    return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds,
                                                             constraints, num_constraints, info, debug_drawer);
  // rigid bodies, then the multibody constraints (joint limits, grasps), then the contacts
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  residual = btMax(residual, sweep_non_contact_rows(iteration, info));
  return btMax(residual, sweep_contacts_in_link_space(iteration, info));
}

btScalar MultiBodyContactSolver::solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                                                   btPersistentManifold** manifolds, int num_manifolds,
                                                                   btTypedConstraint** constraints, int num_constraints,
                                                                   const btContactSolverInfo& info,
                                                                   btIDebugDraw* debug_drawer) {
  const auto solve = [&] {
    btMultiBodyConstraintSolver::solveGroupCacheFriendlyIterations(bodies, num_bodies, manifolds, num_manifolds,
                                                                   constraints, num_constraints, info, debug_drawer);
  };
  // the check saves and restores the robot's state only: no rigid bodies or rows
  const bool checkable = m_tmpSolverBodyPool.size() <= 1 && m_tmpSolverContactConstraintPool.size() == 0 &&
                         m_tmpSolverNonContactConstraintPool.size() == 0;
  if (!checking_ || !in_link_space_ || !checkable) {
    solve();
    return 0;
  }
  // Bullet's sweeps first, from the same impulses, limits and velocity change as ours
  btMultiBodyConstraintArray* arrays[3] = {&m_multiBodyNormalContactConstraints, &m_multiBodyFrictionContactConstraints,
                                           &m_multiBodyNonContactConstraints};
  std::vector<btScalar> start;
  for (btMultiBodyConstraintArray* rows : arrays)
    for (int i = 0; i < rows->size(); ++i)
      start.insert(start.end(),
                   {btScalar((*rows)[i].m_appliedImpulse), (*rows)[i].m_lowerLimit, (*rows)[i].m_upperLimit});
  const int dofs = body_->getNumDofs() + 6;
  const std::vector<btScalar> dv_start(&m_data.m_deltaVelocities[velocity_index_],
                                       &m_data.m_deltaVelocities[velocity_index_] + dofs);
  in_link_space_ = false;
  solve();
  in_link_space_ = true;
  std::vector<btScalar> bullets;
  std::vector<btScalar> undo(dofs);
  for (int i = 0; i < dofs; ++i) {  // the multibody's pending velocity change got what dv got
    undo[i] = m_data.m_deltaVelocities[velocity_index_ + i] - dv_start[i];
    m_data.m_deltaVelocities[velocity_index_ + i] = dv_start[i];
  }
  body_->applyDeltaVeeMultiDof2(undo.data(), -1);
  size_t k = 0;
  for (btMultiBodyConstraintArray* rows : arrays)
    for (int i = 0; i < rows->size(); ++i, k += 3) {
      btMultiBodySolverConstraint& row = (*rows)[i];
      bullets.push_back(row.m_appliedImpulse);
      row.m_appliedImpulse = start[k], row.m_lowerLimit = start[k + 1], row.m_upperLimit = start[k + 2];
    }

  solve();
  double difference = 0, largest = 1e-9;  // N s
  k = 0;
  for (btMultiBodyConstraintArray* rows : arrays)
    for (int i = 0; i < rows->size(); ++i, ++k) {
      difference = std::max(difference, double(std::abs((*rows)[i].m_appliedImpulse - bullets[k])));
      largest = std::max(largest, double(std::abs(bullets[k])));
    }
  ++check_.solves;
  check_.worst_impulse = std::max(check_.worst_impulse, difference / largest);
  return 0;
}

btScalar MultiBodyContactSolver::sweep_non_contact_rows(int iteration, const btContactSolverInfo& info) {
  btScalar residual = 0;
  const int rows = m_multiBodyNonContactConstraints.size();
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    residual = 0;  // of the last inner sweep, as Bullet's
    for (int j = 0; j < rows; ++j) {
      btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[iteration & 1 ? j : rows - 1 - j];
      const btScalar r = resolveSingleConstraintRowGeneric(row);
      residual = btMax(residual, r * r);
      if (row.m_multiBodyA) row.m_multiBodyA->setPosUpdated(false);
      if (row.m_multiBodyB) row.m_multiBodyB->setPosUpdated(false);
    }
  }
  return residual;
}

void MultiBodyContactSolver::apply_in_link_space(const LinkRow& row, const btScalar* response, btScalar impulse) {
  const int size = int(link_velocity_.size());
  for (int i = 0; i < size; ++i) link_velocity_[i] += response[i] * impulse;
  for (int k = 0; k < 6; ++k) link_impulse_[6 * row.basis + k] += row.wrench[k] * impulse;
}

btScalar MultiBodyContactSolver::sweep_contacts_in_link_space(int iteration, const btContactSolverInfo& info) {
  const int links = int(bases_.size()), dofs = body_->getNumDofs() + 6, size = 6 * links;
  const int normals = m_multiBodyNormalContactConstraints.size();
  const Eigen::Map<const Eigen::VectorXd> dv(&m_data.m_deltaVelocities[velocity_index_], dofs);
  for (int l = 0; l < links; ++l)  // v_l = J_l dv: dv holds what the other rows did
    Eigen::Map<Vector6>(&link_velocity_[6 * l]).noalias() =
        Basis(&basis_data_[bases_[l].offset], dofs, 6).transpose().lazyProduct(dv);
  const auto seen = [this](const LinkRow& row) {  // J_r dv
    const btScalar* v = &link_velocity_[6 * row.basis];
    btScalar sum = 0;
    for (int k = 0; k < 6; ++k) sum += row.wrench[k] * v[k];
    return sum;
  };

  btScalar residual = 0;
  if (iteration < info.m_numIterations) {
    for (int i = 0; i < normals; ++i) {
      btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[i];
      btScalar delta = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm - seen(normal_rows_[i]) * c.m_jacDiagABInv;
      const btScalar sum = btScalar(c.m_appliedImpulse) + delta;
      if (sum < c.m_lowerLimit) {
        delta = c.m_lowerLimit - c.m_appliedImpulse;
        c.m_appliedImpulse = c.m_lowerLimit;
      } else if (sum > c.m_upperLimit) {
        delta = c.m_upperLimit - c.m_appliedImpulse;
        c.m_appliedImpulse = c.m_upperLimit;
      } else {
        c.m_appliedImpulse = sum;
      }
      apply_in_link_space(normal_rows_[i], &row_response_[size_t(i) * size], delta);
      const btScalar velocity = delta / c.m_jacDiagABInv;
      residual = btMax(residual, velocity * velocity);
    }
    // friction pairs, each inside the cone of its normal's impulse (Bullet's implicit cone:
    // both rows from the same velocities, the sum clipped along its own direction)
    for (int j = 0; j + 1 < m_multiBodyFrictionContactConstraints.size(); j += 2) {
      btMultiBodySolverConstraint& a = m_multiBodyFrictionContactConstraints[j];
      btMultiBodySolverConstraint& b = m_multiBodyFrictionContactConstraints[j + 1];
      if (a.m_frictionIndex != b.m_frictionIndex) continue;
      const btScalar normal = m_multiBodyNormalContactConstraints[a.m_frictionIndex].m_appliedImpulse;
      for (btMultiBodySolverConstraint* c : {&a, &b}) {
        c->m_lowerLimit = -c->m_friction * normal;
        c->m_upperLimit = c->m_friction * normal;
      }
      btScalar delta_b =
          b.m_rhs - btScalar(b.m_appliedImpulse) * b.m_cfm - seen(friction_rows_[j + 1]) * b.m_jacDiagABInv;
      btScalar delta_a = a.m_rhs - btScalar(a.m_appliedImpulse) * a.m_cfm - seen(friction_rows_[j]) * a.m_jacDiagABInv;
      const btScalar sum_a = btScalar(a.m_appliedImpulse) + delta_a, sum_b = btScalar(b.m_appliedImpulse) + delta_b;
      if (sum_a * sum_a + sum_b * sum_b >= a.m_lowerLimit * b.m_lowerLimit) {
        const btScalar angle = btAtan2(sum_a, sum_b);
        const btScalar limit_a = btFabs(a.m_lowerLimit * btSin(angle)), limit_b = btFabs(b.m_lowerLimit * btCos(angle));
        const auto clip = [](btMultiBodySolverConstraint& c, btScalar sum, btScalar limit, btScalar& delta) {
          const btScalar clipped = btMax(-limit, btMin(sum, limit));
          if (clipped != sum) delta = clipped - c.m_appliedImpulse;
          c.m_appliedImpulse = clipped;
        };
        clip(a, sum_a, limit_a, delta_a);
        clip(b, sum_b, limit_b, delta_b);
      } else {
        a.m_appliedImpulse = sum_a;
        b.m_appliedImpulse = sum_b;
      }
      apply_in_link_space(friction_rows_[j], &row_response_[size_t(normals + j) * size], delta_a);
      apply_in_link_space(friction_rows_[j + 1], &row_response_[size_t(normals + j + 1) * size], delta_b);
      const btScalar velocity = delta_a / a.m_jacDiagABInv + delta_b / b.m_jacDiagABInv;
      residual = btMax(residual, velocity * velocity);
    }
  }
  flush_link_impulses();
  return residual;
}

void MultiBodyContactSolver::flush_link_impulses() {
  const int links = int(bases_.size()), dofs = body_->getNumDofs() + 6;
  Eigen::Map<Eigen::VectorXd> change(velocity_change_.data(), dofs);
  change.setZero();
  for (int l = 0; l < links; ++l)
    change.noalias() += Basis(&basis_data_[bases_[l].offset + 6 * dofs], dofs, 6)
                            .lazyProduct(Eigen::Map<const Vector6>(&link_impulse_[6 * l]));
  Eigen::Map<Eigen::VectorXd>(&m_data.m_deltaVelocities[velocity_index_], dofs) += change;
  body_->applyDeltaVeeMultiDof2(velocity_change_.data(), 1);
  body_->setPosUpdated(false);
  std::fill(link_impulse_.begin(), link_impulse_.end(), btScalar(0));
}

}  // namespace mc
