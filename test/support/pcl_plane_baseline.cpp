#include "pcl_plane_baseline.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/planar_region.h>
#include <pcl/segmentation/plane_refinement_comparator.h>

namespace mc::test {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Regions =
    std::vector<pcl::PlanarRegion<pcl::PointXYZ>, Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>>;

struct PclPlaneBaseline::Impl {
  Cloud::Ptr cloud{new Cloud};
  Normals::Ptr normals{new Normals};
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  Regions regions;
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inliers, label_indices, boundaries;
  pcl::PointCloud<pcl::Label>::Ptr labels{new pcl::PointCloud<pcl::Label>};
  pcl::PointIndices contour;
  pcl::PointCloud<pcl::Label>::Ptr framed{new pcl::PointCloud<pcl::Label>};
};

namespace {

// `labels` with a one-pixel ring of no label around them.
void frame_labels(const pcl::PointCloud<pcl::Label>& labels, pcl::PointCloud<pcl::Label>& framed) {
  const uint32_t w = labels.width + 2, h = labels.height + 2;
  pcl::Label none;
  none.label = std::numeric_limits<uint32_t>::max();
  framed.resize(static_cast<size_t>(w) * h, none);
  framed.width = w;
  framed.height = h;
  for (uint32_t v = 0; v < labels.height; ++v)
    std::copy_n(&labels[static_cast<size_t>(v) * labels.width], labels.width, &framed[(v + 1) * w + 1]);
}

}  // namespace

PclPlaneBaseline::PclPlaneBaseline(const PclPlaneParams& params) : impl_(new Impl) {
  auto& ne = impl_->ne;
  ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
  ne.setMaxDepthChangeFactor(params.max_depth_change_factor);
  ne.setNormalSmoothingSize(params.normal_smoothing_size);
  ne.setDepthDependentSmoothing(params.depth_dependent_smoothing);
  auto& mps = impl_->mps;
  mps.setMinInliers(params.min_inliers);
  mps.setAngularThreshold(params.angular_threshold);
  mps.setDistanceThreshold(params.distance_threshold);  // the comparator makes it depth-dependent
  mps.setMaximumCurvature(params.maximum_curvature);
  // Left alone, the refinement compares at a fixed 2 cm: give it the same z^2 threshold.
  pcl::PlaneRefinementComparator<pcl::PointXYZ, pcl::Normal, pcl::Label>::Ptr refine(
      new pcl::PlaneRefinementComparator<pcl::PointXYZ, pcl::Normal, pcl::Label>);
  refine->setDistanceThreshold(static_cast<float>(params.distance_threshold), true);
  mps.setRefinementComparator(refine);
}

PclPlaneBaseline::~PclPlaneBaseline() = default;

void PclPlaneBaseline::extract(const PinholeCamera& camera, const uint16_t* depth, double depth_unit,
                               std::vector<PclPlane>& out) {
  const std::string bad = camera.check();
  if (!bad.empty()) throw std::invalid_argument("PclPlaneBaseline: " + bad);
  Cloud& cloud = *impl_->cloud;
  const auto w = static_cast<uint32_t>(camera.width), h = static_cast<uint32_t>(camera.height);
  if (cloud.width != w || cloud.height != h) {
    cloud.resize(static_cast<size_t>(w) * h);
    cloud.width = w;
    cloud.height = h;
    cloud.is_dense = false;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inv_fx = static_cast<float>(1 / camera.fx), inv_fy = static_cast<float>(1 / camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float unit = static_cast<float>(depth_unit);
  for (uint32_t v = 0; v < h; ++v) {
    for (uint32_t u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      pcl::PointXYZ& p = cloud[i];
      if (!depth[i]) {
        p.x = p.y = p.z = nan;
        continue;
      }
      const float z = depth[i] * unit;
      p.x = (static_cast<float>(u) - cx) * z * inv_fx;
      p.y = (static_cast<float>(v) - cy) * z * inv_fy;
      p.z = z;
    }
  }
  impl_->ne.setInputCloud(impl_->cloud);
  impl_->ne.compute(*impl_->normals);
  impl_->mps.setInputNormals(impl_->normals);
  impl_->mps.setInputCloud(impl_->cloud);
  // segment() appends to the coefficients, inliers and label indices it is given, and its
  // connected components read the labels as they were (a second frame crashes): the short
  // overload of segmentAndRefine, which PCL's apps use, makes them anew per call.
  impl_->regions.clear();
  impl_->coefficients.clear();
  impl_->inliers.clear();
  impl_->label_indices.clear();
  impl_->boundaries.clear();
  impl_->labels->clear();
  impl_->mps.segmentAndRefine(impl_->regions, impl_->coefficients, impl_->inliers, impl_->labels, impl_->label_indices,
                              impl_->boundaries);

  out.resize(impl_->regions.size());
  for (size_t k = 0; k < out.size(); ++k) {
    const auto& r = impl_->regions[k];
    PclPlane& p = out[k];
    p.coefficients = r.getCoefficients().cast<double>();
    // PCL's own flip towards the viewpoint is a coin toss (its viewpoint vector accumulates the
    // centroids, and the homogeneous 1 of the centroid cancels the dot product): face the camera.
    if (p.coefficients(3) < 0) p.coefficients = -p.coefficients;
    p.centroid = r.getCentroid().cast<double>();
    p.inliers = static_cast<int>(r.getCount());
    p.boundary.clear();
    const auto& contour = r.getContour();
    for (const auto& q : contour) p.boundary.push_back(q.getVector3fMap().cast<double>());
    if (!contour.empty()) continue;
    // segmentAndRefine traces the contour from the last inlier the refinement added, which may
    // lie inside the region, and PCL's trace cannot start where the only outside is the image
    // border (a floor over an image corner): no contour. Trace again from the region's first
    // pixel on its labels framed by a ring of no label.
    frame_labels(*impl_->labels, *impl_->framed);
    const auto& idx = impl_->inliers[k].indices;
    const int first = *std::min_element(idx.begin(), idx.end());
    const int fw = static_cast<int>(w) + 2;
    pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label>::findLabeledRegionBoundary(
        (first / static_cast<int>(w) + 1) * fw + first % static_cast<int>(w) + 1, impl_->framed, impl_->contour);
    for (const int i : impl_->contour.indices) {
      const size_t j = static_cast<size_t>(i / fw - 1) * w + (i % fw - 1);
      p.boundary.push_back(cloud[j].getVector3fMap().cast<double>());
    }
  }
}

}  // namespace mc::test
