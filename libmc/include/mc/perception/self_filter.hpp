// The robot's own body out of its depth images before Sec. II-A: looking down, the head camera
// sees its legs, feet and hands, whose flat faces (a foot's top, a lifted sole) would otherwise
// be segmented as support surfaces and fused into the map. The robot's collision shapes at the
// image's state, inflated by a margin, are rendered from the camera; every pixel whose return lies
// at or behind that silhouette (the robot, or what the robot hides) loses its return, and so do
// pixels within `dilate` pixels of it (mixed returns at the silhouette's edge).
#pragma once

#include <cstdint>
#include <vector>

#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/segmentation.hpp"

namespace mc {

struct SelfFilterParams {
  int dilate = 2;  // [px]
};

class SelfFilter {
 public:
  explicit SelfFilter(SelfFilterParams params = {}) : params_(params) {}
  // `robot`: the shapes at the image's state, inflated (robot_primitives with a padding).
  // `depth`: width x height counts of `depth_unit` (0 = no return), filtered in place. Returns the
  // number of returns removed.
  int apply(const PinholeCamera& camera, const Pose& world_T_optical, const std::vector<RenderPrimitive>& robot,
            double depth_unit, uint16_t* depth);
  // The pixels the last apply() took out (1), width x height; empty when the robot was not in view.
  const std::vector<uint8_t>& silhouette() const { return removed_; }

 private:
  SelfFilterParams params_;
  DepthRenderer renderer_;
  DepthView view_;
  std::vector<uint8_t> mask_, grown_, removed_;
};

// Surfaces whose boundary runs along the robot's silhouette for more than `share` of its pixels
// (within `radius` pixels) are partly hidden by the robot: marked occluded (segmentation.hpp).
void mark_occluded_by(const std::vector<uint8_t>& silhouette, int width, int height, int radius, double share,
                      std::vector<Surface>& surfaces);

}  // namespace mc
