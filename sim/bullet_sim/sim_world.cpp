#include "sim_world.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyPoint2Point.h>
#include <LinearMath/btAabbUtil2.h>

#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "contact_solver.hpp"
#include "mc/model/kinematics.hpp"

namespace mc {
namespace {

btVector3 bt(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
Vec3 eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btTransform bt(const Pose& X) {
  const Eigen::Quaterniond q(X.R);
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(X.p));
}

// Collision groups: the scene collides with the robot, robot links with each other only
// when self-collision is on.
constexpr int kSceneGroup = 1, kRobotGroup = 2;

}  // namespace

struct SimWorld::Internals {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  MultiBodyContactSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;  // per joint, or null
  std::vector<char> limit_active;                                        // in the world this step
  std::unordered_map<const btCollisionObject*, int> body_of;             // robot colliders
  std::unordered_map<const btCollisionObject*, std::string> name_of;     // scene objects
  // Released hands still around their rails: they collide again once apart (an opening gripper
  // lets the rail out; a compliant contact between overlapping shapes would clamp them).
  std::vector<std::pair<btCollisionObject*, btCollisionObject*>> releasing;  // (hand, rail)
  mutable Data data;
  explicit Internals(const Model& m) : data(m) {}
};

struct SimWorld::Grasp {
  std::string frame;
  int body;
  std::unique_ptr<btMultiBodyPoint2Point> constraint;
  btCollisionObject* hand = nullptr;  // collider of the hand's body
  btCollisionObject* rail = nullptr;
};

btCollisionObject* SimWorld::collider_of(int body) const {
  for (const auto& [object, b] : in_->body_of)
    if (b == body) return const_cast<btCollisionObject*>(object);
  return nullptr;
}

btCollisionObject* SimWorld::static_object(const std::string& name) const {
  for (const auto& [object, n] : in_->name_of)
    if (n == name) return const_cast<btCollisionObject*>(object);
  return nullptr;
}

SimWorld::SimWorld(const Model& model, const Scene& scene, const SimConfig& config)
    : model_(model), scene_(scene), config_(config), in_(std::make_unique<Internals>(model)) {
  if (!(config.timestep > 0)) throw std::invalid_argument("timestep must be positive");
  bullet_ = std::make_unique<BulletModel>(model, config.fixed_base);
  btMultiBody& mb = bullet_->multibody();
  mb.setHasSelfCollision(config.self_collision);
  mb.useRK4Integration(config.rk4);
  btMultiBodyDynamicsWorld& w = in_->world;
  w.setGravity(bt(config.gravity));
  btContactSolverInfo& info = w.getSolverInfo();
  info.m_numIterations = config.solver_iterations;
  info.m_leastSquaresResidualThreshold = config.solver_residual;  // stop iterating once converged
  info.m_erp2 = config.contact_erp;                               // contacts
  info.m_erp = 0.2;  // joint limits and grasps: Bullet's default (higher costs solver time)
  info.m_globalCfm = 0;
  info.m_warmstartingFactor = config.contact_warm_start;
  info.m_sor = config.solver_sor;
  in_->solver.set_link_space(config.link_space_contacts);
  in_->solver.set_check(config.check_contact_solver);
  w.addMultiBody(&mb, kRobotGroup, kSceneGroup | (config.self_collision ? kRobotGroup : 0));
  add_colliders();
  add_scene();
  for (const auto& f : config.grasp_frames) {
    const int frame = model.frame_index(f);
    if (frame < 0) throw std::invalid_argument("grasp frame '" + f + "' is not in the model");
    for (const auto& [object, body] : in_->body_of) {
      if (body != model.frames[frame].body) continue;
      for (const auto& shape : scene_.shapes) {
        if (!shape.graspable) continue;
        btCollisionObject* rail = static_object(shape.name);
        const_cast<btCollisionObject*>(object)->setIgnoreCollisionCheck(rail, true);
        rail->setIgnoreCollisionCheck(object, true);
      }
    }
  }
  // Joint limits: a constraint per limited joint, in the solver only while the joint is near
  // a limit (see update_limits): far from its limits a joint costs the solver nothing.
  in_->limits.resize(model.nq());
  in_->limit_active.assign(model.nq(), 0);
  if (config.joint_limits) {
    for (int j = 0; j < model.nq(); ++j) {
      const Joint& joint = model.joints[j];
      if (joint.has_position_limits)
        in_->limits[j] = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, j, joint.lower, joint.upper);
    }
  }
  tau_ = Eigen::VectorXd::Zero(model.nq());
  reset();
}

SimWorld::~SimWorld() {
  grasps_.clear();
  btMultiBodyDynamicsWorld& w = in_->world;
  for (int j = 0; j < model_.nq(); ++j)
    if (in_->limit_active[j]) w.removeMultiBodyConstraint(in_->limits[j].get());
  for (auto& c : in_->colliders) w.removeCollisionObject(c.get());
  for (auto& s : in_->statics) w.removeCollisionObject(s.get());
  w.removeMultiBody(&bullet_->multibody());
}

namespace {

// A mesh link's hull. Its polyhedral features give a contact manifold clipped from faces (a
// sole standing flat gets its four corners, as a box does), not one GJK point per step.
std::unique_ptr<btCollisionShape> convex_hull_shape(const ConvexHull& hull) {
  auto shape = std::make_unique<btConvexHullShape>();
  for (const Vec3& v : hull.vertices) shape->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  shape->recalcLocalAabb();
  shape->initializePolyhedralFeatures();
  return shape;
}

}  // namespace

void SimWorld::add_colliders() {
  btMultiBody& mb = bullet_->multibody();
  for (int b = 0; b < model_.num_bodies(); ++b) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const auto& s : model_.collisions) {
      if (s.body != b) continue;
      std::unique_ptr<btCollisionShape> shape;
      switch (s.type) {
        case CollisionShape::Type::kBox: shape = std::make_unique<btBoxShape>(bt(s.size / 2)); break;
        // limb cylinders are swept spheres (capsules): caps of the same radius beyond the ends
        case CollisionShape::Type::kCylinder: shape = std::make_unique<btCapsuleShapeZ>(s.size.x(), s.size.z()); break;
        case CollisionShape::Type::kSphere: shape = std::make_unique<btSphereShape>(s.size.x()); break;
        case CollisionShape::Type::kConvex: shape = convex_hull_shape(*s.hull); break;
      }
      shape->setMargin(0.001);  // a hull's margin lies outside it: 1 mm larger than the planner's
      compound->addChildShape(bt(bullet_->bullet_frame(b).inverse() * s.placement), shape.get());
      in_->shapes.push_back(std::move(shape));
    }
    if (compound->getNumChildShapes() == 0) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, b - 1);
    col->setCollisionShape(compound.get());
    col->setFriction(config_.robot_friction);
    col->setRestitution(0);
    // friction anchors keep a contact point where it was made: no creep of standing feet
    if (config_.friction_anchors)
      col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    if (config_.contact_stiffness > 0)
      col->setContactStiffnessAndDamping(config_.contact_stiffness, config_.contact_damping);
    in_->shapes.push_back(std::move(compound));
    in_->world.addCollisionObject(col.get(), kRobotGroup, kSceneGroup | (config_.self_collision ? kRobotGroup : 0));
    if (b == 0)
      mb.setBaseCollider(col.get());
    else
      mb.getLink(b - 1).m_collider = col.get();
    in_->body_of[col.get()] = b;
    in_->colliders.push_back(std::move(col));
  }
}

void SimWorld::add_scene() {
  for (const auto& s : scene_.shapes) {
    std::unique_ptr<btCollisionShape> shape;
    if (s.type == SceneShape::Type::kBox)
      shape = std::make_unique<btBoxShape>(bt(s.size / 2));
    else
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.y(), s.size.z() / 2));
    shape->setMargin(0.001);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(bt(s.pose));
    object->setFriction(s.friction);
    object->setRestitution(s.restitution);
    in_->world.addCollisionObject(object.get(), kSceneGroup, kRobotGroup);
    in_->name_of[object.get()] = s.name;
    in_->shapes.push_back(std::move(shape));
    in_->statics.push_back(std::move(object));
  }
}

const ContactSolverCheck& SimWorld::contact_check() const {
  return in_->solver.check();
}

int SimWorld::solver_iterations_used() const {
  return in_->solver.m_analyticsData.m_numIterationsUsed;
}

void SimWorld::sync_colliders() {
  btAlignedObjectArray<btQuaternion> q;
  btAlignedObjectArray<btVector3> p;
  bullet_->multibody().updateCollisionObjectWorldTransforms(q, p);
  // forget the contacts of the previous state (warm starting would carry them over)
  for (int i = 0; i < in_->dispatcher.getNumManifolds(); ++i)
    in_->dispatcher.getManifoldByIndexInternal(i)->clearManifold();
}

void SimWorld::reset() {
  Configuration c = Configuration::neutral(model_);
  c.base_position = scene_.base_position;
  c.base_orientation = scene_.base_orientation;
  for (const auto& [name, q] : scene_.joint_positions) c.q[model_.joint(name)] = q;
  if (!scene_.stand_on.empty()) {
    forward_kinematics(model_, in_->data, c);
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& f : scene_.stand_on)
      lowest = std::min(lowest, frame_pose(model_, in_->data, model_.frame(f)).p.z());
    c.base_position.z() += scene_.ground_height - lowest;
  }
  reset(c);
}

void SimWorld::reset(const Configuration& c) {
  if (c.q.size() != model_.nq())
    throw std::invalid_argument("reset: " + std::to_string(c.q.size()) + " joint positions for " +
                                std::to_string(model_.nq()) + " joints");
  if (!c.q.allFinite() || !c.base_position.allFinite() || !c.base_orientation.coeffs().allFinite())
    throw std::invalid_argument("reset: the configuration is not finite");
  while (!grasps_.empty()) release(grasps_.back()->frame);
  pushes_.clear();
  btMultiBody& mb = bullet_->multibody();
  bullet_->set_configuration(c);
  mb.setBaseVel(btVector3(0, 0, 0));
  mb.setBaseOmega(btVector3(0, 0, 0));
  for (int j = 0; j < model_.nq(); ++j) mb.setJointVel(j, 0);
  mb.clearForcesAndTorques();
  sync_colliders();
  tau_.setZero();
  time_ = 0;
  last_base_velocity_.setZero();
  base_acceleration_.setZero();
}

int SimWorld::set_joint_torques(const Eigen::VectorXd& tau) {
  if (tau.size() != model_.nq()) throw std::invalid_argument("wrong number of joint torques");
  int clamped = 0;
  for (int j = 0; j < model_.nq(); ++j) {
    const double limit = model_.joints[j].effort_limit;
    double t = tau[j];
    if (limit > 0 && std::fabs(t) > limit) t = std::copysign(limit, t), ++clamped;
    tau_[j] = t;
  }
  return clamped;
}

void SimWorld::step() {
  btMultiBody& mb = bullet_->multibody();
  for (int j = 0; j < model_.nq(); ++j) mb.addJointTorque(j, tau_[j]);
  for (auto& p : pushes_) {
    if (p.body == 0) {
      mb.addBaseForce(bt(p.force));
      mb.addBaseTorque(bt(p.torque));
    } else {
      mb.addLinkForce(p.body - 1, bt(p.force));
      mb.addLinkTorque(p.body - 1, bt(p.torque));
    }
    --p.steps_left;
  }
  pushes_.erase(std::remove_if(pushes_.begin(), pushes_.end(), [](const Push& p) { return p.steps_left <= 0; }),
                pushes_.end());
  update_limits();
  release_separated();
  in_->world.stepSimulation(config_.timestep, 0, config_.timestep);
  time_ += config_.timestep;
  const Vec3 v = base_origin_velocity();
  base_acceleration_ = (v - last_base_velocity_) / config_.timestep;
  last_base_velocity_ = v;
}

void SimWorld::release_separated() {
  auto apart = [](const btCollisionObject* a, const btCollisionObject* b) {
    btVector3 a_min, a_max, b_min, b_max;
    a->getCollisionShape()->getAabb(a->getWorldTransform(), a_min, a_max);
    b->getCollisionShape()->getAabb(b->getWorldTransform(), b_min, b_max);
    return !TestAabbAgainstAabb2(a_min, a_max, b_min, b_max);
  };
  auto& r = in_->releasing;
  for (auto it = r.begin(); it != r.end();) {
    if (apart(it->first, it->second)) {
      it->second->setIgnoreCollisionCheck(it->first, false);
      it = r.erase(it);
    } else {
      ++it;
    }
  }
}

void SimWorld::update_limits() {
  const btMultiBody& mb = bullet_->multibody();
  for (int j = 0; j < model_.nq(); ++j) {
    if (!in_->limits[j]) continue;
    const Joint& joint = model_.joints[j];
    // near: within what one step at the current speed, plus a margin, could cover
    const double q = mb.getJointPos(j), reach = std::fabs(mb.getJointVel(j)) * config_.timestep * 2 + 0.02;
    const bool near = q - joint.lower < reach || joint.upper - q < reach;
    if (near != static_cast<bool>(in_->limit_active[j])) {
      if (near)
        in_->world.addMultiBodyConstraint(in_->limits[j].get());
      else
        in_->world.removeMultiBodyConstraint(in_->limits[j].get());
      in_->limit_active[j] = near;
    }
  }
}

Vec3 SimWorld::base_origin_velocity() const {
  // v_b = v_com + w x (p_b - p_com), with p_b - p_com = -R_B * (offset of the CoM frame)
  const btMultiBody& mb = bullet_->multibody();
  const btQuaternion q = mb.getWorldToBaseRot().inverse();
  const Mat3 R = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  const Pose& f = bullet_->bullet_frame(0);
  return eig(mb.getBaseVel()) + eig(mb.getBaseOmega()).cross(-(R * (f.R.transpose() * f.p)));
}

SimState SimWorld::state() const {
  const btMultiBody& mb = bullet_->multibody();
  SimState s;
  s.time = time_;
  s.config = Configuration::neutral(model_);
  const Pose com_frame{Eigen::Quaterniond(mb.getWorldToBaseRot().w(), mb.getWorldToBaseRot().x(),
                                          mb.getWorldToBaseRot().y(), mb.getWorldToBaseRot().z())
                           .conjugate()
                           .toRotationMatrix(),
                       eig(mb.getBasePos())};
  const Pose base = com_frame * bullet_->bullet_frame(0).inverse();
  s.config.base_position = base.p;
  s.config.base_orientation = Eigen::Quaterniond(base.R).normalized();
  s.nu = Eigen::VectorXd::Zero(model_.nv());
  const Vec3 w = eig(mb.getBaseOmega());  // world frame
  s.nu.head<3>() = eig(mb.getBaseVel()) + w.cross(base.p - com_frame.p);
  s.nu.segment<3>(3) = w;
  for (int j = 0; j < model_.nq(); ++j) {
    s.config.q[j] = mb.getJointPos(j);
    s.nu[6 + j] = mb.getJointVel(j);
  }
  s.base_acceleration = base_acceleration_;
  return s;
}

double SimWorld::kinetic_energy() const {
  const btMultiBody& mb = bullet_->multibody();
  const int n = mb.getNumLinks();
  std::vector<btVector3> omega(n + 1), vel(n + 1);
  mb.compTreeLinkVelocities(omega.data(), vel.data());  // link frames, index 0 = base
  double e = 0;
  for (int i = 0; i <= n; ++i) {
    const double m = i == 0 ? mb.getBaseMass() : mb.getLinkMass(i - 1);
    const btVector3 I = i == 0 ? mb.getBaseInertia() : mb.getLinkInertia(i - 1);
    e += 0.5 * m * vel[i].length2() + 0.5 * (I.x() * omega[i].x() * omega[i].x() + I.y() * omega[i].y() * omega[i].y() +
                                             I.z() * omega[i].z() * omega[i].z());
  }
  return e;
}

Vec3 SimWorld::linear_momentum() const {
  const btMultiBody& mb = bullet_->multibody();
  const int n = mb.getNumLinks();
  std::vector<btVector3> omega(n + 1), vel(n + 1);
  mb.compTreeLinkVelocities(omega.data(), vel.data());
  Vec3 p = mb.getBaseMass() * eig(mb.getBaseVel());
  for (int i = 0; i < n; ++i) p += mb.getLinkMass(i) * eig(mb.localDirToWorld(i, vel[i + 1]));
  return p;
}

void SimWorld::push(int body, const Vec3& force, const Vec3& torque, double duration) {
  if (body < 0 || body >= model_.num_bodies()) throw std::invalid_argument("push: no such body");
  if (!force.allFinite() || !torque.allFinite() || !(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("push: the wrench and duration must be finite, the duration positive");
  pushes_.push_back({body, force, torque, std::max(1, static_cast<int>(std::lround(duration / config_.timestep)))});
}

std::string SimWorld::grasp(const std::string& frame, const std::string& shape_name) {
  const int f = model_.frame_index(frame);
  if (f < 0) return "no frame '" + frame + "' on the robot";
  if (grasping(frame)) return frame + " is already grasping";
  const SceneShape* shape = scene_.find(shape_name);
  if (!shape) return "no shape '" + shape_name + "' in scene " + scene_.name;
  if (!shape->graspable) return "shape '" + shape_name + "' is not graspable";
  const SimState s = state();
  forward_kinematics(model_, in_->data, s.config);
  const Pose X = frame_pose(model_, in_->data, f);
  // distance of the grasp point to the rail: to its axis for cylinders, to the box for boxes
  const Vec3 local = shape->pose.inverse() * X.p;
  double distance = 0;
  if (shape->type == SceneShape::Type::kCylinder) {
    const double along = std::max(0.0, std::fabs(local.z()) - shape->size.z() / 2);
    distance = std::hypot(local.head<2>().norm(), along);
  } else {
    distance = (local.cwiseAbs() - shape->size / 2).cwiseMax(0.0).norm();
  }
  if (distance > config_.grasp_tolerance) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%s is %.3f m from %s (tolerance %.3f m)", frame.c_str(), distance,
                  shape_name.c_str(), config_.grasp_tolerance);
    return buf;
  }
  const int body = model_.frames[f].body;
  const Pose body_pose = in_->data.body[body];
  const Vec3 pivot_in_link = (body_pose * bullet_->bullet_frame(body)).inverse() * X.p;
  auto g = std::make_unique<Grasp>();
  g->frame = frame;
  g->body = body;
  g->constraint =
      std::make_unique<btMultiBodyPoint2Point>(&bullet_->multibody(), body - 1, nullptr, bt(pivot_in_link), bt(X.p));
  g->constraint->setMaxAppliedImpulse(1e6);
  g->constraint->finalizeMultiDof();
  in_->world.addMultiBodyConstraint(g->constraint.get());
  // The hand closes around the rail: their shapes overlap and must not push each other apart.
  g->hand = collider_of(body);
  g->rail = static_object(shape_name);
  // (on the rail's side: btMultiBodyLinkCollider ignores its own list for static objects)
  if (g->hand && g->rail) g->rail->setIgnoreCollisionCheck(g->hand, true);
  auto& r = in_->releasing;
  r.erase(std::remove(r.begin(), r.end(), std::make_pair(g->hand, g->rail)), r.end());
  grasps_.push_back(std::move(g));
  return "";
}

std::string SimWorld::release(const std::string& frame) {
  for (auto it = grasps_.begin(); it != grasps_.end(); ++it) {
    if ((*it)->frame != frame) continue;
    in_->world.removeMultiBodyConstraint((*it)->constraint.get());
    if ((*it)->hand && (*it)->rail) in_->releasing.emplace_back((*it)->hand, (*it)->rail);
    grasps_.erase(it);
    return "";
  }
  return frame + " is not grasping anything";
}

bool SimWorld::grasping(const std::string& frame) const {
  for (const auto& g : grasps_)
    if (g->frame == frame) return true;
  return false;
}

std::vector<SimContact> SimWorld::contacts() const {
  std::vector<SimContact> out;
  btCollisionDispatcher& d = in_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    for (int side = 0; side < 2; ++side) {
      const btCollisionObject* self = side == 0 ? m->getBody0() : m->getBody1();
      const btCollisionObject* other = side == 0 ? m->getBody1() : m->getBody0();
      const auto it = in_->body_of.find(self);
      if (it == in_->body_of.end()) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        const btManifoldPoint& p = m->getContactPoint(k);
        if (p.getDistance() > 0.002 || p.m_appliedImpulse <= 0) continue;
        SimContact c;
        c.body = it->second;
        c.link = model_.bodies[c.body].link;
        const auto sit = in_->name_of.find(other);
        const auto oit = in_->body_of.find(other);
        c.other = sit != in_->name_of.end()   ? sit->second
                  : oit != in_->body_of.end() ? model_.bodies[oit->second].link
                                              : "?";
        // m_normalWorldOnB points from B into A: the force on A is along it.
        const double sign = side == 0 ? 1.0 : -1.0;
        c.normal = sign * eig(p.m_normalWorldOnB);
        c.position = eig(side == 0 ? p.getPositionWorldOnA() : p.getPositionWorldOnB());
        c.normal_force = p.m_appliedImpulse / config_.timestep;
        c.penetration = -p.getDistance();
        const Vec3 impulse = eig(p.m_normalWorldOnB) * p.m_appliedImpulse +
                             eig(p.m_lateralFrictionDir1) * p.m_appliedImpulseLateral1 +
                             eig(p.m_lateralFrictionDir2) * p.m_appliedImpulseLateral2;
        c.force = sign * impulse / config_.timestep;
        out.push_back(c);
      }
    }
  }
  return out;
}

Eigen::Matrix<double, 6, 1> SimWorld::sensor_wrench(int frame) const {
  const int body = model_.frames[frame].body;
  forward_kinematics(model_, in_->data, state().config);
  const Pose X = frame_pose(model_, in_->data, frame);
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  for (const auto& c : contacts()) {
    if (c.body != body) continue;
    f += c.force;
    t += (c.position - X.p).cross(c.force);
  }
  for (const auto& g : grasps_) {
    if (g->body != body) continue;
    // The constraint's three rows act along the world axes at the pivot; Bullet reports the
    // impulse with the sign of the constraint error, opposite to the force on the hand.
    Vec3 impulse;
    for (int k = 0; k < 3; ++k) impulse[k] = g->constraint->getAppliedImpulse(k);
    const Vec3 force = -impulse / config_.timestep;
    const Vec3 pivot = frame_pose(model_, in_->data, model_.frame(g->frame)).p;
    f += force;
    t += (pivot - X.p).cross(force);
  }
  Eigen::Matrix<double, 6, 1> w;
  w << X.R.transpose() * f, X.R.transpose() * t;
  return w;
}

}  // namespace mc
