// Learning the CLAMS depth multipliers (Teichman, Miller and Thrun 2013) from a recorded
// sequence: each frame's measured depth against the depth of surfaces known in the world,
// rendered from the frame's camera pose. CLAMS gets that reference from SLAM over nearby,
// less distorted ranges; in simulation (or in a calibration room) the scene's surfaces and the
// camera poses are known, which is enough. Pixels that see the robot are left out, and so are
// pixels that disagree with the reference by more than `outlier` (an unknown object).
#pragma once

#include <cstdint>
#include <vector>

#include "mc/perception/depth_multipliers.hpp"
#include "mc/perception/depth_renderer.hpp"

namespace mc {

class DepthCalibration {
 public:
  // Multipliers per `cell` x `cell` pixels and per depth bin (CLAMS: a few bins over the range).
  DepthCalibration(const PinholeCamera& camera, int cell = 8,
                   std::vector<double> bin_depths = {0.5, 1.5, 2.5, 3.5, 4.5}, double outlier = 0.1);

  // One frame: `depth` in counts of `depth_unit` and the camera's pose. `primitives`: the known
  // surfaces and, with ids >= first_occluder_id, what may hide them but is not a reference (the
  // robot's own links: a foot on the floor is too close to it for the outlier test). Returns
  // the pixels used.
  int64_t add(const uint16_t* depth, double depth_unit, const Pose& world_T_optical,
              const std::vector<RenderPrimitive>& primitives, int first_occluder_id);

  DepthMultipliers result(double min_weight = 20) const { return learner_.result(min_weight); }
  int frames() const { return frames_; }
  int64_t samples() const { return learner_.samples(); }
  const PinholeCamera& camera() const { return camera_; }

 private:
  PinholeCamera camera_;
  double outlier_;
  MultiplierLearner learner_;
  DepthRenderer renderer_;
  DepthView view_;
  Image<float> measured_, truth_;
  int frames_ = 0;
};

}  // namespace mc
