// Exact depth images of boxes, cylinders and spheres seen by a pinhole camera (the scene's shapes
// and the robot's collision shapes), with a label image telling which face of which primitive
// each pixel sees. Faces are planar polygons rasterised with a z-buffer on 1/z, which is linear
// in (u, v) on a plane, so box faces are exact; cylinders and spheres are inscribed polyhedra
// (Options: facets; the error is r (1 - cos(pi / facets))).
#pragma once

#include <cstdint>
#include <vector>

#include "mc/model/spatial.hpp"
#include "mc/perception/camera.hpp"

namespace mc {

struct RenderPrimitive {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  Pose pose;                 // centre in the world (cylinder axis = local z)
  Vec3 size = Vec3::Zero();  // box: full extents; cylinder: (radius, radius, length); sphere: (r, r, r)
  int id = 0;                // caller's id, >= 0 (a scene shape's index, a robot link's, ...)
};

// Which face of which primitive a pixel sees: id * 8 + face, or kNoSurface.
// Box faces 0..5 are +x, -x, +y, -y, +z, -z of the box; a cylinder's side is 0, its caps
// +z 1 and -z 2; a sphere is 0.
struct SurfaceLabel {
  static constexpr int32_t kNoSurface = -1;
  static int32_t make(int id, int face) { return id * 8 + face; }
  static int id(int32_t label) { return label / 8; }
  static int face(int32_t label) { return label % 8; }
};

struct DepthView {
  int width = 0, height = 0;
  std::vector<float> depth;          // [m] optical z, 0 where no surface
  std::vector<int32_t> label;        // SurfaceLabel per pixel
  std::vector<float> cos_incidence;  // |cos| of the angle between the ray and the face normal
  void resize(int w, int h);
};

class DepthRenderer {
 public:
  struct Options {
    double near_clip = 0.05;  // [m]
    int cylinder_facets = 32;
    int sphere_segments = 16;  // around the axis; half as many rings
  };
  DepthRenderer() = default;
  explicit DepthRenderer(const Options& options) : options_(options) {}

  // Renders `primitives` seen from `world_T_optical` (the optical frame's pose in the world).
  void render(const PinholeCamera& camera, const Pose& world_T_optical, const std::vector<RenderPrimitive>& primitives,
              DepthView& view);

 private:
  struct Facet {
    Eigen::Vector3f normal;  // unit, optical frame
    int32_t label = 0;
  };
  void add_polygon(const PinholeCamera& camera, const std::vector<Vec3>& world_vertices, const Vec3& world_normal,
                   int32_t label);

  Options options_;
  Pose optical_T_world_;
  std::vector<float> inv_z_;
  std::vector<int32_t> facet_of_pixel_;
  std::vector<Facet> facets_;
  std::vector<Vec3> clipped_, scratch_, polygon_;
};

}  // namespace mc
