// Distances between the robot's collision shapes, and between them and the environment
// (Sec. V-A: self-collision avoidance with swept-sphere volumes, environment-collision
// avoidance). FCL does the geometry; its headers stay in collision_checker.cpp.
//
// Robot shapes come from the model's URDF collisions: boxes, spheres, and cylinders taken as
// capsules (swept spheres) of the same radius and length. Self pairs exclude bodies adjacent
// in the tree and pairs that already overlap at a reference posture (designed contacts).
// Distances are signed: negative when shapes overlap (penetration depth).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mc/model/data.hpp"

namespace mc {

struct Obstacle {
  enum class Type { kBox, kCylinder, kSphere };
  std::string name;
  Type type = Type::kBox;
  Pose pose;                 // centre, world frame (cylinder axis = local z)
  Vec3 size = Vec3::Zero();  // box: full extents; cylinder: (radius, radius, length); sphere: (r, r, r)
};

struct CollisionDistance {
  double distance = 0;  // signed [m]
  int shape = -1;       // robot shape (index into Model::collisions)
  int other = -1;       // robot shape (self) or obstacle index (environment)
  bool environment = false;
};

class CollisionChecker {
 public:
  // reference: a posture whose overlapping pairs are allowed (e.g. the model's zero posture).
  CollisionChecker(const Model& model, std::vector<Obstacle> obstacles, const Configuration& reference);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  int num_self_pairs() const { return static_cast<int>(self_pairs_.size()); }

  // (body, obstacle) pairs allowed to touch: feet on their support, a hand on its rail.
  void set_allowed(std::vector<std::pair<int, int>> body_obstacle) { allowed_ = std::move(body_obstacle); }
  // The obstacles a point lies on or within `tolerance` of: the supports of a contact.
  std::vector<int> obstacles_near(const Vec3& point, double tolerance) const;
  // The obstacles a contact at `point` holds on: within surface_tolerance of a sole
  // (unilateral), within grasp_tolerance of a grasp point (the rail's axis is inside the closed
  // gripper, its surface a rail radius away). The planner's config sets both.
  // A sole stands on a box's upper face only: a toe within the tolerance of the next step's riser
  // does not stand on that step (the IK then let the foot into the riser, and the path planner
  // refused the stance).
  std::vector<int> contact_surfaces(const Vec3& point, bool unilateral) const;
  // The same for a contact frame: a sole holds on what is near its centre or any corner of the
  // sole's rectangle (set_sole_rectangle: the foot's own, not a stance's CoP bounds), so a sole
  // whose centre is just off a surface's edge still stands on it; a grasp on what is near its point.
  std::vector<int> contact_surfaces(const Pose& contact, bool unilateral) const;
  void set_sole_rectangle(const Eigen::Vector2d& rect_min, const Eigen::Vector2d& rect_max) {
    sole_min_ = rect_min, sole_max_ = rect_max;
  }
  void set_contact_tolerances(double surface, double grasp) {
    surface_tolerance_ = surface;
    grasp_tolerance_ = grasp;
  }
  double surface_tolerance() const { return surface_tolerance_; }
  double grasp_tolerance() const { return grasp_tolerance_; }

  // Places the robot shapes from the kinematics in `data` (after forward_kinematics).
  void update(const Data& data);
  // Every self or environment distance below `threshold` (bounding spheres prune the rest).
  std::vector<CollisionDistance> close_pairs(double threshold) const;
  // The smallest distance of the current placement (self and environment).
  CollisionDistance closest() const;
  // The distance of one pair at the current placement.
  double distance(const CollisionDistance& pair) const;
  std::string describe(const CollisionDistance& pair) const;

 private:
  struct Fcl;
  double pair_distance(int shape, int other, bool environment) const;
  bool allowed(int shape, int obstacle) const;

  const Model& model_;
  double surface_tolerance_ = 0.005, grasp_tolerance_ = 0.05;                                // [m]
  Eigen::Vector2d sole_min_ = Eigen::Vector2d::Zero(), sole_max_ = Eigen::Vector2d::Zero();  // [m] none: the centre
  std::vector<Obstacle> obstacles_;
  std::unique_ptr<Fcl> fcl_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<std::pair<int, int>> allowed_;
  std::vector<Vec3> centre_;    // bounding sphere centres of the placed robot shapes
  std::vector<double> radius_;  // and radii
};

}  // namespace mc
