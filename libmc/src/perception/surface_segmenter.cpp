#include "mc/perception/surface_segmenter.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mc {

std::string SegmentationParams::check() const {
  std::ostringstream e;
  if (normal_window < 3 || normal_window % 2 == 0 || normal_window > 31)
    e << "normal_window " << normal_window << " must be odd in [3, 31]";
  else if (analysis_scale != 1 && analysis_scale != 2 && analysis_scale != 4)
    e << "analysis_scale " << analysis_scale << " must be 1, 2 or 4";
  else if (normal_offset < 1 || normal_offset > 15)
    e << "normal_offset " << normal_offset << " must be in [1, 15]";
  else if (!(normal_max_depth_change > 0))
    e << "normal_max_depth_change must be > 0";
  else if (!(flood_depth_a >= 0) || !(flood_depth_b >= 0) || !(flood_depth_a + flood_depth_b > 0))
    e << "flood_depth_a and flood_depth_b must be >= 0 and not both 0";
  else if (!(flood_angle > 0 && flood_angle < 1.6))
    e << "flood_angle " << flood_angle << " rad must be in (0, pi/2)";
  else if (!(flood_region_angle > 0 && flood_region_angle < 3.2))
    e << "flood_region_angle " << flood_region_angle << " rad must be in (0, pi]";
  else if (!(min_cluster_fraction > 0 && min_cluster_fraction < 1))
    e << "min_cluster_fraction must be in (0, 1)";
  else if (!(max_tilt > 0 && max_tilt < 1.6))
    e << "max_tilt " << max_tilt << " rad must be in (0, pi/2)";
  else if (!(grow_a >= 0) || !(grow_b >= 0) || !(grow_max > 0))
    e << "grow_a, grow_b must be >= 0 and grow_max > 0";
  else if (!(merge_angle >= 0 && merge_angle < 1.6))
    e << "merge_angle must be in [0, pi/2)";
  else if (!(boundary_a >= 0) || !(boundary_b >= 0))
    e << "boundary_a and boundary_b must be >= 0";
  else if (!(boundary_angle > 0 && boundary_angle < 1.6))
    e << "boundary_angle must be in (0, pi/2)";
  else if (!(polygon_tolerance > 0 && polygon_tolerance < 1))
    e << "polygon_tolerance must be in (0, 1) m";
  else if (!(occluded_share >= 0 && occluded_share <= 1) || occluded_search < 1 || !(occluded_depth > 0))
    e << "occluded_share must be in [0, 1], occluded_search >= 1 and occluded_depth > 0";
  return e.str();
}

SurfaceSegmenter::SurfaceSegmenter(SegmentationParams params) : params_(params) {
  if (const std::string err = params_.check(); !err.empty())
    throw std::invalid_argument("segmentation parameters: " + err);
}

void SurfaceSegmenter::segment(const PinholeCamera& cam, const uint16_t* depth, double depth_unit, const Vec3& up,
                               const DepthMultipliers* multipliers, std::vector<Surface>& surfaces) {
  surfaces.clear();
  if (const std::string err = cam.check(); !err.empty()) throw std::invalid_argument("camera: " + err);
  if (!(depth_unit > 0 && depth_unit < 1)) throw std::invalid_argument("depth_unit must be in (0, 1) m");
  if (!(std::isfinite(up.norm()) && std::fabs(up.norm() - 1) < 1e-3))
    throw std::invalid_argument("the up direction is not a unit vector");
  const int w = cam.width, h = cam.height;
  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  auto lap = [&t](double& ms) {
    const auto now = Clock::now();
    ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
  };
  times_ = {};
  returns_ = 0;
  for (int i = 0, n = w * h; i < n; ++i) returns_ += depth[i] > 0;
  if (params_.undistort && multipliers && !multipliers->empty()) {  // 1., converting counts to metres
    if (multipliers->width() != w || multipliers->height() != h)
      throw std::invalid_argument("the depth multipliers are for " + std::to_string(multipliers->width()) + "x" +
                                  std::to_string(multipliers->height()) + " images, the frame is " + std::to_string(w) +
                                  "x" + std::to_string(h));
    lap(times_.convert);
    multipliers->apply(depth, depth_unit, raw_);
    lap(times_.undistort);
  } else {
    raw_.reshape(w, h);  // written whole below
    const float unit = static_cast<float>(depth_unit);
    for (size_t i = 0; i < raw_.size(); ++i) raw_.data[i] = static_cast<float>(depth[i]) * unit;
    lap(times_.convert);
  }
  if (params_.smooth)
    smooth_depth(raw_, params_, depth_);  // 2.
  else
    depth_ = raw_;
  lap(times_.smooth);
  back_project(cam, depth_, cloud_);  // 3.
  lap(times_.back_project);
  const int scale = params_.analysis_scale;
  if (scale == 1) {
    estimate_normals(cam, depth_, params_, normals_);
    lap(times_.normals);
    flood_fill_labels(depth_, normals_, params_, flood_labels_, counts_, mean_normals_);  // 4.
    clusters_ = clusters_of_interest(counts_, mean_normals_, cam.pixels(), up, params_);
  } else {  // steps 3-4 on the analysis image, its labels back on the full one
    const PinholeCamera coarse = cam.downsampled(scale);
    downsample_depth(depth_, scale, params_, coarse_depth_);
    estimate_normals(coarse, coarse_depth_, params_, normals_);
    normals_.shift = scale == 4 ? 2 : 1;
    lap(times_.normals);
    flood_fill_labels(coarse_depth_, normals_, params_, flood_labels_, counts_, mean_normals_);  // 4.
    clusters_ = clusters_of_interest(counts_, mean_normals_, coarse.pixels(), up, params_);
    upsample_labels(flood_labels_, scale, depth_, labels_);
  }
  if (scale == 1) labels_ = flood_labels_;
  lap(times_.flood);
  std::vector<Cluster> grown =
      scale == 1 ? grow_regions(cloud_, normals_, clusters_, params_, up, labels_)
                 : grow_regions(cloud_, normals_, clusters_, params_, up, flood_labels_, scale, labels_);  // 5.
  merge_coplanar_clusters(grown, params_, labels_);                                                        // 5b.
  lap(times_.grow);
  extract_surfaces(cam, cloud_, normals_, labels_, grown, params_, surfaces);  // 6.
  lap(times_.boundary);
}

}  // namespace mc
