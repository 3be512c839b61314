// Sec. II-A end to end: a depth image to the support surfaces it shows (segmentation.hpp has the
// steps). One SurfaceSegmenter per thread: it keeps its images between frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/perception/segmentation.hpp"

namespace mc {

// Wall time of each step of the last frame [ms] (steady clock; for benchmarks and the mapper's
// status, never for decisions).
struct SegmentationTimes {
  double convert = 0, undistort = 0, smooth = 0, back_project = 0, normals = 0, flood = 0, grow = 0, boundary = 0;
  double total() const { return convert + undistort + smooth + back_project + normals + flood + grow + boundary; }
};

class SurfaceSegmenter {
 public:
  explicit SurfaceSegmenter(SegmentationParams params = {});
  const SegmentationParams& params() const { return params_; }

  // `depth`: width x height counts of `depth_unit` metres (0 = no return). `up`: the direction
  // against gravity in the optical frame. `multipliers` may be null (no undistortion).
  // Throws std::invalid_argument naming what is wrong with the input; surfaces are in the
  // optical frame.
  void segment(const PinholeCamera& camera, const uint16_t* depth, double depth_unit, const Vec3& up,
               const DepthMultipliers* multipliers, std::vector<Surface>& surfaces);

  // What the last frame left (for evaluation and tests).
  const Image<float>& depth() const { return depth_; }  // after undistortion and smoothing
  const OrganizedCloud& cloud() const { return cloud_; }
  const NormalImage& normals() const { return normals_; }  // of the analysis image (normals().scale())
  // After step 4, of the analysis image (analysis_scale times coarser than the frame).
  const Image<int32_t>& flood_labels() const { return flood_labels_; }
  const Image<int32_t>& labels() const { return labels_; }  // after step 5
  const std::vector<int>& clusters() const { return clusters_; }
  int returns() const { return returns_; }  // pixels with depth in the last frame
  const SegmentationTimes& times() const { return times_; }

 private:
  SegmentationParams params_;
  Image<float> raw_, depth_, coarse_depth_;
  OrganizedCloud cloud_;
  NormalImage normals_;
  Image<int32_t> flood_labels_, labels_;
  std::vector<int> counts_, clusters_;
  std::vector<Vec3> mean_normals_;
  int returns_ = 0;
  SegmentationTimes times_;
};

}  // namespace mc
