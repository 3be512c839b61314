#include "mc/perception/surface_segmenter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mc {

std::string SegmentationParams::check() const {
  std::ostringstream e;
  if (normal_window < 3 || normal_window % 2 == 0 || normal_window > 31)
    e << "normal_window " << normal_window << " must be odd in [3, 31]";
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
  else if (!(boundary_a >= 0) || !(boundary_b >= 0))
    e << "boundary_a and boundary_b must be >= 0";
  else if (!(boundary_angle > 0 && boundary_angle < 1.6))
    e << "boundary_angle must be in (0, pi/2)";
  else if (!(polygon_tolerance > 0 && polygon_tolerance < 1))
    e << "polygon_tolerance must be in (0, 1) m";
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
  raw_.reshape(w, h);  // written whole below
  returns_ = 0;
  for (size_t i = 0; i < raw_.size(); ++i) {
    raw_.data[i] = static_cast<float>(depth[i] * depth_unit);
    returns_ += depth[i] > 0;
  }
  if (params_.undistort && multipliers && !multipliers->empty()) undistort_depth(*multipliers, raw_);  // 1.
  if (params_.smooth)
    smooth_depth(raw_, params_, depth_);  // 2.
  else
    depth_ = raw_;
  back_project(cam, depth_, cloud_);  // 3.
  estimate_normals(cam, depth_, params_, normals_);
  flood_fill_labels(cloud_, normals_, params_, flood_labels_, counts_, mean_normals_);  // 4.
  clusters_ = clusters_of_interest(counts_, mean_normals_, cam.pixels(), up, params_);
  labels_ = flood_labels_;
  const std::vector<Cluster> grown = grow_regions(cloud_, normals_, clusters_, params_, up, labels_);  // 5.
  extract_surfaces(cam, cloud_, normals_, labels_, grown, params_, surfaces);                          // 6.
}

}  // namespace mc
