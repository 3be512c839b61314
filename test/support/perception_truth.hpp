// Ground truth for perception tests: which faces of a scene a camera sees are support surfaces,
// and how far a detected boundary lies from the true edge of the surface it found.
#pragma once

#include <vector>

#include "mc/perception/camera.hpp"
#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/image.hpp"
#include "mc/perception/segmentation.hpp"

namespace mc::test {

// World normal of a primitive's face (SurfaceLabel::face numbering); zero for curved faces.
Vec3 face_normal(const RenderPrimitive& p, int face);

// The ground-truth support regions of a view: connected pieces (4-neighbours, pixels with a
// measured return) of the faces whose normal is within `max_tilt` of +z, of primitives with
// id < `max_id` (the scene, not the robot), of at least `min_pixels` pixels. The ground seen left
// and right of a staircase is two regions, as it is two surfaces in the image.
struct TruthRegions {
  Image<int32_t> labels;       // region index + 1 per pixel, 0 elsewhere
  std::vector<int32_t> ids;    // 1..n
  std::vector<int32_t> faces;  // the SurfaceLabel of each region
};
TruthRegions support_regions(const std::vector<RenderPrimitive>& primitives, const DepthView& view,
                             const Image<uint8_t>& returns, double max_tilt, int min_pixels, int max_id);

// Distances [m] from the boundary points of `surface` (optical frame) to the true boundary of
// the face `label` (world): the face's polygon minus where other primitives stand on it. Points
// where the surface's boundary is not an edge of the face are left out: near the image border,
// next to pixels without a return, or next to a nearer occluder.
std::vector<double> edge_errors(const PinholeCamera& camera, const Pose& world_T_optical, const Surface& surface,
                                int32_t label, const std::vector<RenderPrimitive>& primitives, const DepthView& view,
                                const Image<uint8_t>& returns);

}  // namespace mc::test
