#include "mc/collision/collision_checker.hpp"

#include <algorithm>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>

#include "mc/model/kinematics.hpp"

namespace mc {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

fcl::Transform3d to_fcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

double bounding_radius(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kBox: return 0.5 * s.size.norm();
    case CollisionShape::Type::kCylinder: return 0.5 * s.size.z() + s.size.x();  // capsule
    case CollisionShape::Type::kSphere: return s.size.x();
    case CollisionShape::Type::kConvex: return s.hull->radius;
  }
  return std::numeric_limits<double>::infinity();
}

// FCL's convex polytope of a hull: vertices, then faces as (3, i, j, k) each.
Geometry fcl_convex(const ConvexHull& hull) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.size());
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
}

// A lower bound on the distance between obstacle `o` and any shape within `radius` of `centre`:
// the distance from the centre to the obstacle itself, less the radius. Much tighter than
// the two bounding spheres for long treads and rails.
double obstacle_lower_bound(const Obstacle& o, const Vec3& centre, double radius) {
  const Vec3 local = o.pose.R.transpose() * (centre - o.pose.p);
  switch (o.type) {
    case Obstacle::Type::kBox: return (local.cwiseAbs() - 0.5 * o.size).cwiseMax(0.0).norm() - radius;
    case Obstacle::Type::kCylinder: {
      const double radial = std::max(std::hypot(local.x(), local.y()) - o.size.x(), 0.0);
      const double axial = std::max(std::abs(local.z()) - 0.5 * o.size.z(), 0.0);
      return std::hypot(radial, axial) - radius;
    }
    case Obstacle::Type::kSphere: return local.norm() - o.size.x() - radius;
  }
  return -std::numeric_limits<double>::infinity();
}

}  // namespace

struct CollisionChecker::Fcl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robot, obstacles;
};

CollisionChecker::CollisionChecker(const Model& model, std::vector<Obstacle> obstacles, const Configuration& reference)
    : model_(model), obstacles_(std::move(obstacles)), fcl_(std::make_unique<Fcl>()) {
  for (const auto& s : model.collisions) {
    Geometry g;
    switch (s.type) {
      case CollisionShape::Type::kBox: g = std::make_shared<fcl::Boxd>(s.size); break;
      case CollisionShape::Type::kCylinder: g = std::make_shared<fcl::Capsuled>(s.size.x(), s.size.z()); break;
      case CollisionShape::Type::kSphere: g = std::make_shared<fcl::Sphered>(s.size.x()); break;
      case CollisionShape::Type::kConvex: g = fcl_convex(*s.hull); break;
    }
    fcl_->robot.push_back(std::make_unique<fcl::CollisionObjectd>(g));
    radius_.push_back(bounding_radius(s));
  }
  centre_.assign(model.collisions.size(), Vec3::Zero());
  for (const auto& o : obstacles_) {
    Geometry g;
    switch (o.type) {
      case Obstacle::Type::kBox: g = std::make_shared<fcl::Boxd>(o.size); break;
      case Obstacle::Type::kCylinder: g = std::make_shared<fcl::Cylinderd>(o.size.x(), o.size.z()); break;
      case Obstacle::Type::kSphere: g = std::make_shared<fcl::Sphered>(o.size.x()); break;
    }
    auto obj = std::make_unique<fcl::CollisionObjectd>(g, to_fcl(o.pose));
    obj->computeAABB();
    fcl_->obstacles.push_back(std::move(obj));
  }
  // Self pairs: different, non-adjacent bodies that do not already overlap at the reference.
  Data d(model);
  forward_kinematics(model, d, reference);
  update(d);
  const int n = static_cast<int>(model.collisions.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const int ba = model.collisions[a].body, bb = model.collisions[b].body;
      if (ba == bb || model.bodies[ba].parent == bb || model.bodies[bb].parent == ba) continue;
      if (pair_distance(a, b, false) <= 0) continue;
      self_pairs_.emplace_back(a, b);
    }
  }
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::update(const Data& data) {
  for (size_t i = 0; i < model_.collisions.size(); ++i) {
    const CollisionShape& s = model_.collisions[i];
    const Pose X = data.body[s.body] * s.placement;
    fcl_->robot[i]->setTransform(to_fcl(X));
    centre_[i] = X.p;
  }
}

double CollisionChecker::pair_distance(int shape, int other, bool environment) const {
  const fcl::CollisionObjectd* a = fcl_->robot[shape].get();
  const fcl::CollisionObjectd* b = environment ? fcl_->obstacles[other].get() : fcl_->robot[other].get();
  // Separated: GJK distance. Overlapping: the penetration depth of a contact query (MPR),
  // because FCL 0.7's signed-distance EPA asserts on some deep box-capsule penetrations.
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GJKSolverType::GST_LIBCCD;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a, b, request, result);
  if (d > 0) return d;
  // A hull's depth from libccd's MPR can be far off (2 m for a 0.13 m overlap with a thick
  // slab): FCL's own GJK-EPA measures it (to 1e-3 against the box it was made of), though with
  // the opposite sign of the primitives' solvers.
  const bool hull = model_.collisions[shape].type == CollisionShape::Type::kConvex ||
                    (!environment && model_.collisions[other].type == CollisionShape::Type::kConvex);
  fcl::CollisionRequestd creq(1, true);
  creq.gjk_solver_type = hull ? fcl::GJKSolverType::GST_INDEP : fcl::GJKSolverType::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(a, b, creq, cres);
  if (!cres.isCollision()) return 0.0;  // touching
  return -std::fabs(cres.getContact(0).penetration_depth);
}

bool CollisionChecker::allowed(int shape, int obstacle) const {
  const int body = model_.collisions[shape].body;
  for (const auto& [b, o] : allowed_)
    if (b == body && o == obstacle) return true;
  return false;
}

std::vector<int> CollisionChecker::obstacles_near(const Vec3& point, double tolerance) const {
  std::vector<int> out;
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const Obstacle& o = obstacles_[i];
    const Vec3 local = o.pose.inverse() * point;
    double d = 0;
    if (o.type == Obstacle::Type::kBox) {
      d = (local.cwiseAbs() - o.size / 2).cwiseMax(0.0).norm();
    } else if (o.type == Obstacle::Type::kCylinder) {
      d = std::hypot(std::max(0.0, local.head<2>().norm() - o.size.x()),
                     std::max(0.0, std::fabs(local.z()) - o.size.z() / 2));
    } else {
      d = std::max(0.0, local.norm() - o.size.x());
    }
    if (d <= tolerance) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<CollisionDistance> CollisionChecker::close_pairs(double threshold) const {
  std::vector<CollisionDistance> out;
  for (const auto& [a, b] : self_pairs_) {
    if ((centre_[a] - centre_[b]).norm() - radius_[a] - radius_[b] > threshold) continue;
    const double d = pair_distance(a, b, false);
    if (d < threshold) out.push_back({d, a, b, false});
  }
  for (size_t s = 0; s < model_.collisions.size(); ++s) {
    for (size_t o = 0; o < obstacles_.size(); ++o) {
      if (allowed(static_cast<int>(s), static_cast<int>(o))) continue;
      if (obstacle_lower_bound(obstacles_[o], centre_[s], radius_[s]) > threshold) continue;
      const double d = pair_distance(static_cast<int>(s), static_cast<int>(o), true);
      if (d < threshold) out.push_back({d, static_cast<int>(s), static_cast<int>(o), true});
    }
  }
  return out;
}

CollisionDistance CollisionChecker::closest() const {
  CollisionDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const auto& p : close_pairs(std::numeric_limits<double>::infinity()))
    if (p.distance < best.distance) best = p;
  return best;
}

double CollisionChecker::distance(const CollisionDistance& pair) const {
  return pair_distance(pair.shape, pair.other, pair.environment);
}

std::string CollisionChecker::describe(const CollisionDistance& p) const {
  const std::string a = model_.collisions[p.shape].link;
  const std::string b = p.environment ? obstacles_[p.other].name : model_.collisions[p.other].link;
  char buf[200];
  std::snprintf(buf, sizeof(buf), "%s - %s at %.4f m", a.c_str(), b.c_str(), p.distance);
  return buf;
}

std::vector<int> CollisionChecker::contact_surfaces(const Vec3& point, bool unilateral) const {
  std::vector<int> out = obstacles_near(point, unilateral ? surface_tolerance_ : grasp_tolerance_);
  if (!unilateral) return out;
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](int i) {
                             const Obstacle& o = obstacles_[static_cast<size_t>(i)];
                             if (o.type != Obstacle::Type::kBox) return false;
                             // the box's axis nearest to the world's up, and the point's height along it
                             int k = 0;
                             for (int a = 1; a < 3; ++a)
                               if (std::fabs(o.pose.R(2, a)) > std::fabs(o.pose.R(2, k))) k = a;
                             const double up = o.pose.R(2, k) >= 0 ? 1.0 : -1.0;
                             const double along = up * (o.pose.inverse() * point)[k];
                             return along < 0.5 * o.size[k] - surface_tolerance_;
                           }),
            out.end());
  return out;
}

std::vector<int> CollisionChecker::contact_surfaces(const Pose& contact, bool unilateral) const {
  std::vector<int> out = contact_surfaces(contact.p, unilateral);
  if (!unilateral || (sole_min_.array() >= sole_max_.array()).any()) return out;
  for (int c = 0; c < 4; ++c) {
    const Vec3 corner = contact.p + contact.R * Vec3((c & 1) ? sole_max_.x() : sole_min_.x(),
                                                     (c & 2) ? sole_max_.y() : sole_min_.y(), 0.0);
    for (int o : contact_surfaces(corner, true))
      if (std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace mc
