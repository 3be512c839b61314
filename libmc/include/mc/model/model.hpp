// The robot model: an immutable kinematic tree with a floating base, built once from a URDF
// (see urdf_loader.hpp) and shared read-only by every thread. Per-call workspace lives in
// Data (data.hpp), as in Pinocchio's Model/Data split.
//
// Bodies: the floating base (index 0, the URDF root link) and one body per movable joint.
// Links attached by fixed joints are merged into their parent body (mass, CoM and inertia
// combined) and stay available as frames. Every body's frame is its joint frame, so body b
// (b >= 1) is moved by joint b - 1, whose position is q[b - 1].
//
// Velocities are nu = (v_b, w_b, qdot): the base origin's linear velocity and the base's angular
// velocity, both in world axes, then the joint rates. nv = 6 + nq.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mc/model/convex_hull.hpp"
#include "mc/model/spatial.hpp"

namespace mc {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { kRevolute, kContinuous, kPrismatic };

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  int body = 0;                     // the body it moves
  bool has_position_limits = true;  // false for continuous joints
  double lower = 0, upper = 0;      // [rad] or [m]
  double velocity_limit = 0;        // [rad/s] or [m/s]; 0 = none given
  double effort_limit = 0;          // [N m] or [N]; 0 = none given
  double damping = 0, friction = 0;
};

// Mass properties of a body, merged from all links rigidly attached to it.
struct BodyInertia {
  double mass = 0;
  Vec3 com = Vec3::Zero();      // in the body frame
  Mat3 inertia = Mat3::Zero();  // about the CoM, body axes
};

struct Body {
  std::string link;           // URDF link that defines the body frame
  int parent = -1;            // -1 for the floating base
  Pose placement;             // parent body frame -> this joint frame at q = 0
  Vec3 axis = Vec3::UnitZ();  // unit joint axis in the body frame
  int axis_kind = 3;          // 0, 1, 2: the axis is +x, +y, +z (fast path); 3: general
  BodyInertia inertia;
};

// A named frame rigidly attached to a body: every URDF link is one.
struct Frame {
  std::string name;
  int body = 0;
  Pose placement;  // body frame -> this frame
};

// Collision geometry from the URDF, attached to a body. A mesh becomes its convex hull.
struct CollisionShape {
  enum class Type { kBox, kCylinder, kSphere, kConvex };
  std::string link;  // URDF link that carries it
  int body = 0;
  Pose placement;  // body frame -> shape frame (cylinder axis = local z)
  Type type = Type::kBox;
  // box: full extents; cylinder: (radius, radius, length); sphere: (r, r, r);
  // convex: the extents of the hull's bounds
  Vec3 size = Vec3::Zero();
  std::shared_ptr<const ConvexHull> hull;  // convex: vertices and faces in the shape frame
  std::string mesh;                        // convex: the mesh file it was made of
};

class Model {
 public:
  std::string name;
  std::vector<Body> bodies;   // topological order: parent index < child index
  std::vector<Joint> joints;  // joints[b - 1] moves bodies[b]
  std::vector<Frame> frames;
  std::vector<CollisionShape> collisions;
  // What the URDF has that the model leaves out (a flat collision mesh, a geometry of unknown
  // type), one sentence each: a service that loads a model reports them (DEGRADED), so that
  // nothing is dropped silently.
  std::vector<std::string> warnings;
  // What a user should know but need not fix (links with mass and no collision geometry, which
  // pass through everything): the services that load a URDF file log them.
  std::vector<std::string> notes;
  double total_mass = 0;
  std::vector<double> subtree_mass;  // mass of each body and all its descendants
  Vec3 gravity = Vec3(0, 0, -9.81);  // [m/s^2] world frame

  int nq() const { return static_cast<int>(joints.size()); }
  int nv() const { return 6 + nq(); }
  int num_bodies() const { return static_cast<int>(bodies.size()); }

  // Indices by name; -1 when absent.
  int frame_index(const std::string& frame) const;
  int joint_index(const std::string& joint) const;
  // The same, throwing a ModelError naming what is missing.
  int frame(const std::string& frame) const;
  int joint(const std::string& joint) const;
  std::vector<std::string> joint_names() const;
};

}  // namespace mc
