// PCL's organized plane extraction, set up as PCL's users set it up, as the baseline of the
// perception benchmark (bench_perception) and checked by test_pcl_baseline. PCL stays in the .cpp.
//
// What runs on each frame, all inside extract():
//  1. the depth image to an organized pcl::PointCloud<pcl::PointXYZ> (NaN where no return), the
//     pinhole model of PinholeCamera (as our segmenter's back-projection);
//  2. pcl::IntegralImageNormalEstimation<PointXYZ, Normal>: AVERAGE_3D_GRADIENT, max depth change
//     factor 0.02 and depth-dependent smoothing as in PCL's "Normal Estimation Using Integral
//     Images" tutorial, normal smoothing size 20 as in PCL's organized segmentation apps (with the
//     tutorial's 10 this sensor's normals are too noisy at 1.5-3 m: planes break into pieces
//     below min_inliers; of the support surfaces in 36 views of config/scenes, half covered by one
//     plane: 62 % at 10, 86 % at 20). PCL's
//     definitions: a depth edge is a jump of more than factor * 2 (z + 1) between neighbours
//     (0.1 m at 1.5 m), and depth-dependent smoothing widens the window by z / 10 pixels only;
//  3. pcl::OrganizedMultiPlaneSegmentation<PointXYZ, Normal, Label>::segmentAndRefine with its
//     default PlaneCoefficientComparator: neighbours join when their normals differ by less than
//     3 deg and their plane offsets n . p by less than 2 cm * z^2 (depth-dependent), PCL's
//     defaults and its apps'. Regions of more than min_inliers pixels become planes: PCL's apps
//     take 5000-10000 on 640 x 480, we take our segmenter's 1 % of the image so that both look
//     for the same surfaces. PCL drops regions whose curvature (smallest eigenvalue of the
//     covariance over its trace, about sigma^2 / extent^2 for a plane) exceeds 0.001, a figure
//     for sigma of 1-2 mm: a 0.22 m x 0.5 m tread at 2.5 m (sigma about 10 mm here) has 0.004,
//     so we allow 0.01. The refinement grows the planes over neighbours within the same
//     2 cm * z^2 of the plane (a PlaneRefinementComparator made depth-dependent, as PCL's
//     pcd_organized_multi_plane_segmentation app does; left alone it uses a fixed 2 cm).
//  4. per plane its coefficients (normal turned to face the camera: PCL's own orientation is
//     unreliable), centroid, inlier count and PCL's contour (traced again where
//     segmentAndRefine returns none).
// PCL has no undistortion step: the baseline sees the depth as measured.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mc/perception/camera.hpp"

namespace mc::test {

struct PclPlaneParams {
  float max_depth_change_factor = 0.02f;
  float normal_smoothing_size = 20.0f;  // [px]
  bool depth_dependent_smoothing = true;
  unsigned min_inliers = 3072;                              // 1 % of 640 x 480
  double angular_threshold = 3.0 * 3.14159265358979 / 180;  // [rad]
  double distance_threshold = 0.02;                         // [m] at 1 m, times z^2
  double maximum_curvature = 0.01;                          // PCL's default: 0.001
};

// One plane in the camera's optical frame. PCL's convention: n . x + d = 0, n unit and facing
// the camera (n . centroid < 0).
struct PclPlane {
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();  // (n, d)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();      // of the inliers before refinement
  int inliers = 0;                                         // after refinement
  std::vector<Eigen::Vector3d> boundary;                   // contour points (measured, not projected)
};

// Holds PCL's objects and clouds between frames (one per thread).
class PclPlaneBaseline {
 public:
  explicit PclPlaneBaseline(const PclPlaneParams& params = {});
  ~PclPlaneBaseline();
  PclPlaneBaseline(const PclPlaneBaseline&) = delete;
  PclPlaneBaseline& operator=(const PclPlaneBaseline&) = delete;

  // `depth`: camera.width x camera.height counts of `depth_unit` metres (0 = no return).
  void extract(const PinholeCamera& camera, const uint16_t* depth, double depth_unit, std::vector<PclPlane>& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mc::test
