// The rows of multibody contacts, built from per-link spatial bases (contact_solver.hpp).
//
// A unit force along n at a point p of a link is the wrench (r x n, n) at the link's origin o,
// r = p - o, so the row's Jacobian is J(p, n) = sum_k w_k J_k with w = (r x n, n) and J_k the
// link's Jacobian for the k-th unit spatial direction, and M^-1 J(p, n)^T = sum_k w_k M^-1 J_k^T.
// The rest of a row (right-hand side, CFM, limits) is what Bullet 3.24's
// btMultiBodyConstraintSolver gives a contact between a multibody link and a fixed body, to
// rounding (a few products are grouped differently).
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact_solver.hpp"

namespace mc {

namespace {

const btMultiBodyLinkCollider* link_collider(const btCollisionObject* object) {
  return btMultiBodyLinkCollider::upcast(object);
}

// Where Bullet takes a link's moments about: its frame's origin (the base's for link -1).
const btVector3& link_origin(const btMultiBody& body, int link) {
  return link < 0 ? body.getBasePos() : body.getLink(link).m_cachedWorldTransform.getOrigin();
}

}  // namespace

bool MultiBodyContactSolver::builds_rows_of(const btPersistentManifold& manifold) const {
  const btMultiBodyLinkCollider* a = link_collider(manifold.getBody0());
  const btMultiBodyLinkCollider* b = link_collider(manifold.getBody1());
  if ((a != nullptr) == (b != nullptr)) return false;  // one multibody link against one body
  const btCollisionObject* other = a ? manifold.getBody1() : manifold.getBody0();
  // the other body must be Bullet's fixed body: static, not moving
  if (const btRigidBody* rigid = btRigidBody::upcast(other))
    if (!rigid->isStaticObject() || rigid->isKinematicObject() || rigid->getInvMass() != 0) return false;
  if (manifold.getBody0()->hasAnisotropicFriction() || manifold.getBody1()->hasAnisotropicFriction()) return false;
  for (int i = 0; i < manifold.getNumContacts(); ++i) {
    const btManifoldPoint& p = manifold.getContactPoint(i);
    if (p.m_combinedRollingFriction > 0 || p.m_combinedSpinningFriction > 0) return false;
  }
  return true;
}

void MultiBodyContactSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                                             const btContactSolverInfo& info) {
  bases_.clear();
  basis_data_.resize(0);
  normal_rows_.clear();
  friction_rows_.clear();
  if (!link_space_ ||
      (info.m_solverMode & (SOLVER_USE_ARTICULATED_WARMSTARTING | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING))) {
    btMultiBodyConstraintSolver::convertContacts(manifolds, num_manifolds, info);
    normal_rows_.resize(m_multiBodyNormalContactConstraints.size());  // Bullet's rows, every one
    friction_rows_.resize(m_multiBodyFrictionContactConstraints.size());
    return;
  }
  // In the manifolds' order, as Bullet does (the Gauss-Seidel sweeps follow the rows' order).
  for (int m = 0; m < num_manifolds; ++m) {
    btPersistentManifold* manifold = manifolds[m];
    const bool ours = builds_rows_of(*manifold);
    if (ours && checking_)
      convert_and_check(*manifold, info);
    else if (ours)
      convert_manifold(*manifold, info);
    else if (link_collider(manifold->getBody0()) || link_collider(manifold->getBody1()))
      convertMultiBodyContact(manifold, info);
    else
      convertContact(manifold, info);
    normal_rows_.resize(m_multiBodyNormalContactConstraints.size());  // Bullet's rows: no link row
    friction_rows_.resize(m_multiBodyFrictionContactConstraints.size());
  }
  // the multibody constraints (joint limits, grasps): Bullet's conversion with no manifolds
  btMultiBodyConstraintSolver::convertContacts(nullptr, 0, info);
}

void MultiBodyContactSolver::convert_manifold(btPersistentManifold& manifold, const btContactSolverInfo& info) {
  btCollisionObject* objects[2] = {const_cast<btCollisionObject*>(manifold.getBody0()),
                                   const_cast<btCollisionObject*>(manifold.getBody1())};
  const btMultiBodyLinkCollider* colliders[2] = {link_collider(objects[0]), link_collider(objects[1])};
  int solver_body[2];
  for (int k = 0; k < 2; ++k) solver_body[k] = colliders[k] ? -1 : getOrInitSolverBody(*objects[k], info.m_timeStep);
  const auto init = [&](btMultiBodySolverConstraint& row, btManifoldPoint& point) {
    row.m_orgConstraint = nullptr;
    row.m_orgDofIndex = -1;
    row.m_solverBodyIdA = solver_body[0];
    row.m_solverBodyIdB = solver_body[1];
    row.m_multiBodyA = colliders[0] ? colliders[0]->m_multiBody : nullptr;
    row.m_linkA = colliders[0] ? colliders[0]->m_link : -1;
    row.m_multiBodyB = colliders[1] ? colliders[1]->m_multiBody : nullptr;
    row.m_linkB = colliders[1] ? colliders[1]->m_link : -1;
    row.m_originalContactPoint = &point;
  };
  const bool two_directions = info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS;
  for (int i = 0; i < manifold.getNumContacts(); ++i) {
    btManifoldPoint& point = manifold.getContactPoint(i);
    if (point.getDistance() > manifold.getContactProcessingThreshold()) {
      point.m_appliedImpulse = 0;  // nothing to warm start from next time
      point.m_prevRHS = 0;
      continue;
    }
    const int normal_index = m_multiBodyNormalContactConstraints.size();
    btMultiBodySolverConstraint& normal = m_multiBodyNormalContactConstraints.expandNonInitializing();
    normal_rows_.resize(m_multiBodyNormalContactConstraints.size());
    init(normal, point);
    setup_row(normal, normal_rows_.back(), point.m_normalWorldOnB, point, info, false);
    normal.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();

    btPlaneSpace1(point.m_normalWorldOnB, point.m_lateralFrictionDir1, point.m_lateralFrictionDir2);
    point.m_lateralFrictionDir1.normalize();
    point.m_lateralFrictionDir2.normalize();
    for (int k = 0; k < (two_directions ? 2 : 1); ++k) {
      btMultiBodySolverConstraint& friction = m_multiBodyFrictionContactConstraints.expandNonInitializing();
      friction_rows_.resize(m_multiBodyFrictionContactConstraints.size());
      init(friction, point);
      friction.m_frictionIndex = normal_index;
      setup_row(friction, friction_rows_.back(), k == 0 ? point.m_lateralFrictionDir1 : point.m_lateralFrictionDir2,
                point, info, true);
    }
    if (two_directions && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION))
      point.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
  }
}

void MultiBodyContactSolver::setup_row(btMultiBodySolverConstraint& row, LinkRow& link_row, const btVector3& direction,
                                       btManifoldPoint& point, const btContactSolverInfo& info, bool friction) {
  const btScalar dt = info.m_timeStep;
  // CFM and ERP: a compliant contact's stiffness k and damping d give cfm = 1 / (dt k + d),
  // erp = dt k / (dt k + d)
  btScalar cfm = friction ? info.m_frictionCFM : info.m_globalCfm;
  btScalar erp = friction ? info.m_frictionERP : info.m_erp2;
  if (!friction) {
    const int flags = point.m_contactPointFlags;
    if (flags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
      if (flags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = point.m_contactCFM;
      if (flags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = point.m_contactERP;
    } else if (flags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
      const btScalar denominator =
          btMax(dt * point.m_combinedContactStiffness1 + point.m_combinedContactDamping1, btScalar(SIMD_EPSILON));
      cfm = 1 / denominator;
      erp = dt * point.m_combinedContactStiffness1 / denominator;
    }
  }
  cfm /= dt;

  // Body A is pushed along `direction` at its point, body B the opposite way at its point.
  btScalar diagonal = 0, relative_velocity = 0;
  const auto side = [&](btMultiBody* body, int link, int solver_body, const btVector3& at, const btVector3& n,
                        int& velocity_index, int& jacobian_index, btVector3& moment, btVector3& normal,
                        btVector3& angular) {
    normal = n;
    angular.setZero();
    if (!body) {  // the fixed body: no velocity, no inverse mass
      moment = (at - m_tmpSolverBodyPool[solver_body].getWorldTransform().getOrigin()).cross(n);
      return;
    }
    describe_row(*body, link, at, n, link_row, velocity_index);
    moment = btVector3(link_row.wrench[0], link_row.wrench[1], link_row.wrench[2]);  // about the link's origin
    jacobian_index = -1;  // materialize_row() fills it when Bullet's code needs it
    // Bullet's J M^-1 J^T and J v, from the link's: w^T (J_l M^-1 J_l^T) w and w . (J_l v)
    const LinkBasis& basis = bases_[link_row.basis];
    for (int i = 0; i < 6; ++i) {
      btScalar inertia_w = 0;
      for (int k = 0; k < 6; ++k) inertia_w += basis.inverse_inertia[i + 6 * k] * link_row.wrench[k];
      diagonal += link_row.wrench[i] * inertia_w;
      relative_velocity += link_row.wrench[i] * basis.velocity[i];
    }
  };
  side(row.m_multiBodyA, row.m_linkA, row.m_solverBodyIdA, point.getPositionWorldOnA(), direction, row.m_deltaVelAindex,
       row.m_jacAindex, row.m_relpos1CrossNormal, row.m_contactNormal1, row.m_angularComponentA);
  side(row.m_multiBodyB, row.m_linkB, row.m_solverBodyIdB, point.getPositionWorldOnB(), -direction,
       row.m_deltaVelBindex, row.m_jacBindex, row.m_relpos2CrossNormal, row.m_contactNormal2, row.m_angularComponentB);
  const btScalar d = diagonal + cfm;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? info.m_sor / d : btScalar(0);  // 0: a redundant row
  row.m_friction = point.m_combinedFriction;

  btScalar velocity_error = -relative_velocity, positional_error = 0;
  if (friction) {
    // a friction anchor pulls the point back to where the contact was made
    const btScalar drift = point.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR
                               ? (point.getPositionWorldOnA() - point.getPositionWorldOnB()).dot(direction)
                               : btScalar(0);
    positional_error = -drift * erp / dt;
    row.m_lowerLimit = -row.m_friction;
    row.m_upperLimit = row.m_friction;
  } else {
    const btScalar restitution =
        restitutionCurve(relative_velocity, point.m_combinedRestitution, info.m_restitutionVelocityThreshold);
    velocity_error += btMax(restitution, btScalar(0));
    const btScalar distance = point.getDistance() + info.m_linearSlop;
    if (distance > 0)
      velocity_error -= distance / dt;  // closes the gap in this step, no faster
    else
      positional_error = -distance * erp / dt;
    row.m_lowerLimit = 0;
    row.m_upperLimit = 1e10f;
  }
  row.m_rhs = (positional_error + velocity_error) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = cfm * row.m_jacDiagABInv;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
}

int MultiBodyContactSolver::basis_of(btMultiBody& body, int link) {
  for (size_t b = 0; b < bases_.size(); ++b)
    if (bases_[b].body == &body && bases_[b].link == link) return int(b);
  const int dofs = body.getNumDofs() + 6;
  LinkBasis basis{&body, link, basis_data_.size(), {}, {}};
  basis_data_.resize(basis.offset + 12 * dofs);
  const btVector3& origin = link_origin(body, link);
  for (int k = 0; k < 6; ++k) {
    btVector3 angular(0, 0, 0), linear(0, 0, 0);
    (k < 3 ? angular : linear)[k % 3] = 1;
    btScalar* jacobian = &basis_data_[basis.offset + k * dofs];
    body.fillConstraintJacobianMultiDof(link, origin, angular, linear, jacobian, m_data.scratch_r, m_data.scratch_v,
                                        m_data.scratch_m);
    body.calcAccelerationDeltasMultiDof(jacobian, &basis_data_[basis.offset + (6 + k) * dofs], m_data.scratch_r,
                                        m_data.scratch_v);
  }
  LinkBasis& added = bases_.emplace_back(basis);
  using Basis = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6>>;
  const Basis jacobians(&basis_data_[basis.offset], dofs, 6), responses(&basis_data_[basis.offset + 6 * dofs], dofs, 6);
  Eigen::Map<Eigen::Matrix<double, 6, 6>>(added.inverse_inertia) = jacobians.transpose().lazyProduct(responses);
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(added.velocity) =
      jacobians.transpose().lazyProduct(Eigen::Map<const Eigen::VectorXd>(body.getVelocityVector(), dofs));
  return int(bases_.size()) - 1;
}

void MultiBodyContactSolver::describe_row(btMultiBody& body, int link, const btVector3& point,
                                          const btVector3& direction, LinkRow& link_row, int& velocity_index) {
  const int dofs = body.getNumDofs() + 6;
  velocity_index = body.getCompanionId();
  if (velocity_index < 0) {  // the multibody's first row in this solve: its velocity change
    velocity_index = m_data.m_deltaVelocities.size();
    body.setCompanionId(velocity_index);
    m_data.m_deltaVelocities.resize(velocity_index + dofs);
  }
  link_row.basis = basis_of(body, link);
  const btVector3& origin = link_origin(body, link);
  const btVector3 moment = (point - origin).cross(direction);
  for (int k = 0; k < 3; ++k) link_row.wrench[k] = moment[k], link_row.wrench[3 + k] = direction[k];
}

void MultiBodyContactSolver::materialize_row(btMultiBodySolverConstraint& row, const LinkRow& link_row) {
  int& index = row.m_multiBodyA ? row.m_jacAindex : row.m_jacBindex;
  if (link_row.basis < 0 || index >= 0) return;
  const LinkBasis& basis = bases_[link_row.basis];
  const int dofs = basis.body->getNumDofs() + 6;
  index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(index + dofs);
  m_data.m_deltaVelocitiesUnitImpulse.resize(index + dofs);
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> wrench(link_row.wrench);
  using Basis = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6>>;  // a column per direction
  Eigen::Map<Eigen::VectorXd>(&m_data.m_jacobians[index], dofs).noalias() =
      Basis(&basis_data_[basis.offset], dofs, 6).lazyProduct(wrench);
  Eigen::Map<Eigen::VectorXd>(&m_data.m_deltaVelocitiesUnitImpulse[index], dofs).noalias() =
      Basis(&basis_data_[basis.offset + 6 * dofs], dofs, 6).lazyProduct(wrench);
}

void MultiBodyContactSolver::materialize_rows() {
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i)
    materialize_row(m_multiBodyNormalContactConstraints[i], normal_rows_[i]);
  for (int i = 0; i < m_multiBodyFrictionContactConstraints.size(); ++i)
    materialize_row(m_multiBodyFrictionContactConstraints[i], friction_rows_[i]);
}

void MultiBodyContactSolver::convert_and_check(btPersistentManifold& manifold, const btContactSolverInfo& info) {
  const btMultiBodyLinkCollider* collider = link_collider(manifold.getBody0());
  if (!collider) collider = link_collider(manifold.getBody1());
  btMultiBody& body = *collider->m_multiBody;
  const int normals = m_multiBodyNormalContactConstraints.size();
  const int frictions = m_multiBodyFrictionContactConstraints.size();
  const int entries = m_data.m_jacobians.size(), velocities = m_data.m_deltaVelocities.size();
  const int companion = body.getCompanionId();

  convertMultiBodyContact(&manifold, info);
  std::vector<btMultiBodySolverConstraint> reference;
  for (int i = normals; i < m_multiBodyNormalContactConstraints.size(); ++i)
    reference.push_back(m_multiBodyNormalContactConstraints[i]);
  for (int i = frictions; i < m_multiBodyFrictionContactConstraints.size(); ++i)
    reference.push_back(m_multiBodyFrictionContactConstraints[i]);
  std::vector<btScalar> jacobians, responses;
  for (int i = entries; i < m_data.m_jacobians.size(); ++i) {
    jacobians.push_back(m_data.m_jacobians[i]);
    responses.push_back(m_data.m_deltaVelocitiesUnitImpulse[i]);
  }
  m_multiBodyNormalContactConstraints.resize(normals);
  m_multiBodyFrictionContactConstraints.resize(frictions);
  m_data.m_jacobians.resize(entries);
  m_data.m_deltaVelocitiesUnitImpulse.resize(entries);
  m_data.m_deltaVelocities.resize(velocities);
  body.setCompanionId(companion);

  convert_manifold(manifold, info);
  materialize_rows();
  std::vector<const btMultiBodySolverConstraint*> ours;
  for (int i = normals; i < m_multiBodyNormalContactConstraints.size(); ++i)
    ours.push_back(&m_multiBodyNormalContactConstraints[i]);
  for (int i = frictions; i < m_multiBodyFrictionContactConstraints.size(); ++i)
    ours.push_back(&m_multiBodyFrictionContactConstraints[i]);
  const auto record = [this](double difference, const char* what) {
    if (difference > check_.worst_row || std::isnan(difference))
      check_.worst_row = difference, check_.row_quantity = what;
  };
  if (ours.size() != reference.size()) record(HUGE_VAL, "number of rows");
  const int dofs = body.getNumDofs() + 6;
  for (size_t r = 0; r < std::min(ours.size(), reference.size()); ++r) {
    const btMultiBodySolverConstraint &a = *ours[r], &b = reference[r];
    ++check_.rows;
    // scalars relative to their magnitude, or to a floor far below what matters; directions
    // and moment arms (m) absolute
    const auto relative = [](double x, double y, double floor) {
      return std::abs(x - y) / std::max(std::abs(y), floor);
    };
    record(relative(a.m_cfm, b.m_cfm, 1e-12), "cfm");
    record(relative(a.m_jacDiagABInv, b.m_jacDiagABInv, 1e-12), "inverse diagonal");
    record(relative(a.m_lowerLimit, b.m_lowerLimit, 1e-12), "lower limit");
    record(relative(a.m_upperLimit, b.m_upperLimit, 1e-12), "upper limit");
    record(relative(a.m_friction, b.m_friction, 1e-12), "friction");
    record((a.m_contactNormal1 - b.m_contactNormal1).length() + (a.m_contactNormal2 - b.m_contactNormal2).length(),
           "normals");
    record((a.m_relpos1CrossNormal - b.m_relpos1CrossNormal).length() +
               (a.m_relpos2CrossNormal - b.m_relpos2CrossNormal).length(),
           "moment arms");
    // both sets were built at the same places of the solver's arrays
    if (a.m_frictionIndex != b.m_frictionIndex) record(HUGE_VAL, "friction index");
    if ((a.m_multiBodyA != nullptr) != (b.m_multiBodyA != nullptr)) record(HUGE_VAL, "sides");
    // the Jacobian and M^-1 J^T, normwise
    const int ja = a.m_multiBodyA ? a.m_jacAindex : a.m_jacBindex,
              jb = (b.m_multiBodyA ? b.m_jacAindex : b.m_jacBindex) - entries;
    double jacobian_difference = 0, jacobian_norm = 0, response_difference = 0, response_norm = 0;
    for (int i = 0; i < dofs; ++i) {
      jacobian_difference =
          std::max(jacobian_difference, double(std::abs(m_data.m_jacobians[ja + i] - jacobians[jb + i])));
      jacobian_norm = std::max(jacobian_norm, double(std::abs(jacobians[jb + i])));
      response_difference = std::max(response_difference,
                                     double(std::abs(m_data.m_deltaVelocitiesUnitImpulse[ja + i] - responses[jb + i])));
      response_norm = std::max(response_norm, double(std::abs(responses[jb + i])));
    }
    record(jacobian_difference / jacobian_norm, "Jacobian");
    // the right-hand side holds the relative velocity J v, a sum with cancellation: relative to
    // the sum of its terms' magnitudes
    double velocity_terms = 0;
    for (int i = 0; i < dofs; ++i) velocity_terms += std::abs(body.getVelocityVector()[i] * jacobians[jb + i]);
    record(std::abs(a.m_rhs - b.m_rhs) / std::max(std::abs(b.m_rhs) + b.m_jacDiagABInv * velocity_terms, 1e-12), "rhs");
    record(response_difference / response_norm, "M^-1 J^T");
  }
}

}  // namespace mc
