// has_support() of Alg. 2 (Sec. III-B): does a sole at (x, y, yaw) stand on one support surface
// of the map, all four corners of its footprint inside that surface's polygon? The sole follows
// the surface it stands on: its z axis is the surface's normal (ramps, tilted blocks), its x
// axis the heading projected onto the plane. Surfaces tilted beyond max_tilt are not stood on.
// A uniform grid over the surfaces' bounding boxes finds the candidates of a point.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc {

struct StepSurface {
  int64_t id = 0;
  Vec3 centroid = Vec3::Zero(), normal = Vec3::UnitZ();  // unit, up
  std::vector<Vec3> polygon;                             // on the plane, counter-clockwise from above
};

// The sole's rectangle, enlarged by `margin` on every side: perception errors are absorbed by a
// more conservative foot (Sec. VIII).
struct Footprint {
  double length = 0, width = 0;  // [m] of the sole: the robot's, from its config (no default)
  double margin = 0.01;          // [m]
  std::string check() const;
};

struct Placement {
  Pose sole;  // the sole frame in the world (z = the surface's normal)
  int64_t surface_id = -1;
  int surface = -1;  // index in the SupportIndex
};

class SupportIndex {
 public:
  SupportIndex() = default;
  // Surfaces with fewer than 3 points or tilted beyond `max_tilt` are left out (ignored()).
  // `headroom`: a sole under another surface less than this above it stands inside a solid.
  // `clearance`: the footprint grown by this on each side stays out from under other surfaces (a
  // toe short of a riser, not touching it), and from under the solids that contact_planner makes
  // of them (support_solid.hpp), which cover more than their polygons.
  SupportIndex(const std::vector<StepSurface>& surfaces, double max_tilt, double cell = 0.1, double headroom = 1.0,
               double clearance = 0.005);

  // The shin's clearance: a surface higher than `above` over the sole (a riser taller than the
  // ankle) keeps `clearance` beyond the toe as well, where the shank of a bent knee leans over
  // it (a standing leg's shank went 1-2.4 cm into the next riser of 0.17 m stairs); 0: none.
  void set_shin_clearance(double clearance, double above) { shin_clearance_ = clearance, shin_above_ = above; }

  bool empty() const { return surfaces_.empty(); }
  size_t size() const { return surfaces_.size(); }
  const std::vector<std::string>& ignored() const { return ignored_; }  // why each surface was left out
  // Height of surface `s`'s plane at (x, y).
  double height(int s, double x, double y) const;
  // A placement of the sole centred over (x, y) with heading `yaw` on a surface whose plane at
  // (x, y) lies within [z_min, z_max]; the highest such surface wins. Returns false when none
  // holds the whole footprint, or when another surface lies above the sole within the headroom.
  bool has_support(double x, double y, double yaw, double z_min, double z_max, const Footprint& foot,
                   Placement& out) const;
  // The same with the heading given as (cos yaw, sin yaw).
  bool has_support(double x, double y, double cos_yaw, double sin_yaw, double z_min, double z_max,
                   const Footprint& foot, Placement& out) const;
  // Why no sequence of steps can lead from the start soles to the goal stance, or "" when one may:
  // surfaces are linked when their polygons come within `reach` of each other horizontally and
  // their heights differ by a step's [dz_min, dz_max] somewhere (a superset of what the search
  // can step, so "" is never wrong); the start links to surfaces within reach of its soles, the
  // goal (a stance's midpoint) to those within reach / 2 + half a foot.
  std::string unreachable(const Vec3& start_left, const Vec3& start_right, const Vec3& goal, double reach,
                          double dz_min, double dz_max) const;
  // Is the horizontal point inside surface s's polygon?
  bool inside(int s, double x, double y) const;

 private:
  struct Surface {
    int64_t id;
    Vec3 normal;
    double d;                    // n . p = d
    std::vector<double> px, py;  // the polygon, horizontal
    double x0, x1, y0, y1;       // bounding box
    double z0, z1;               // height range of the polygon
    bool convex = false;         // counter-clockwise and convex: tested by `edges`
    struct Edge {
      double a, b, c;  // inside: a x + b y >= c
    };
    std::vector<Edge> edges;
    // The solid contact_planner stands on and collides with (support_solid.hpp): the smallest
    // rectangle around the polygon, centre, unit axis and half sides. A corner point of a
    // perceived tread 2 cm before its riser puts the riser's face there for the whole tread.
    Eigen::Vector2d solid_centre = Eigen::Vector2d::Zero(), solid_axis = Eigen::Vector2d::UnitX(),
                    solid_half = Eigen::Vector2d::Zero();
  };
  bool in_solid(const Surface& t, double x, double y) const;
  bool overlaps_solid(const Surface& t, const std::array<Eigen::Vector2d, 4>& sole) const;
  std::vector<Surface> surfaces_;
  std::vector<std::string> ignored_;
  double cell_ = 0.1, headroom_ = 1.0, clearance_ = 0.005, gx0_ = 0, gy0_ = 0;
  double shin_clearance_ = 0, shin_above_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> grid_;  // surfaces whose box meets the cell
};

}  // namespace mc
