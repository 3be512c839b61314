// Sec. II-A: a depth image to flat support surfaces, one function per step of the paper:
//   1. undistort_depth       depth_multipliers.cpp   CLAMS multipliers
//   2. smooth_depth          point_cloud.cpp         3x3 Gaussian, holes left out
//   3. back_project          point_cloud.cpp         pinhole model
//      downsample_depth      point_cloud.cpp         the analysis image of steps 3-4 (analysis_scale)
//      estimate_normals      normals.cpp             box means from integral sums, cross products
//   4. flood_fill_labels     flood_fill.cpp          Alg. 1, open list; label statistics
//      clusters_of_interest  flood_fill.cpp          >= 1 % of the image, normal near gravity
//      upsample_labels       flood_fill.cpp          the analysis labels to the depth image's pixels
//   5. grow_regions          region_growing.cpp      by distance to each cluster's plane
//  5b. merge_coplanar_clusters region_merging.cpp    touching pieces of one plane are one
//   6. extract_surfaces      surface_boundary.cpp    boundary pixels, polygon, centroid, area
// SurfaceSegmenter (surface_segmenter.hpp) runs them with its own workspace. By default the
// normals and the flood fill, which only decide which pixels belong together, see the image
// downsampled 2 x 2 (a quarter of the pixels, and normals as good: each is a mean of 4 returns);
// region growing takes the clusters back to the full image's edges, and the boundaries are its
// pixels.
// Images are float, row-major; a depth of 0 means no return.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mc/model/spatial.hpp"
#include "mc/perception/camera.hpp"
#include "mc/perception/depth_multipliers.hpp"
#include "mc/perception/image.hpp"

namespace mc {

struct OrganizedCloud {  // camera-frame points of a depth image; z = 0: none
  Image<float> x, y, z;
  void resize(int w, int h);
};

struct NormalImage {  // unit normals facing the camera; valid = 0 where none could be estimated
  Image<float> nx, ny, nz;
  Image<uint8_t> valid;
  int shift = 0;  // the normal of depth pixel (u, v) is that of (u >> shift, v >> shift)
  void resize(int w, int h);
  int scale() const { return 1 << shift; }
  // Index into nx, ny, nz, valid of depth pixel (u, v) (shifts: no division per pixel).
  size_t at(int u, int v) const {
    const int a = std::min(u >> shift, valid.width - 1), b = std::min(v >> shift, valid.height - 1);
    return static_cast<size_t>(b) * valid.width + a;
  }
};

struct SegmentationParams {
  bool undistort = true;  // apply the multipliers when given
  bool smooth = true;     // step 2
  // Normals and the flood fill (steps 3-4) run on the depth image downsampled by this factor, 1,
  // 2 or 4 (blocks of analysis_scale^2 pixels, downsample_depth); region growing and the boundaries
  // (steps 5-6) on the full image, so that the edges keep the full resolution. 1: all steps on the
  // full image as in the paper. The pixel sizes below (normal_window, normal_offset) count
  // pixels of the analysis image.
  int analysis_scale = 2;
  // Normals (step 3): box means over normal_window x normal_window pixels, tangents between the
  // means normal_offset pixels left/right and up/down. A pixel whose box mean depth differs from
  // its own by more than normal_max_depth_change * z is on a depth edge: no normal.
  int normal_window = 3;
  int normal_offset = 2;
  double normal_max_depth_change = 0.02;
  // Alg. 1: neighbours join when |D - D'| <= flood_depth_a + flood_depth_b z^2 and the angle of
  // their normals is <= flood_angle (the depth term follows the sensor's z^2 noise).
  double flood_depth_a = 0.004, flood_depth_b = 0.006;  // [m], [1/m]
  double flood_angle = 0.12;                            // [rad]
  double flood_region_angle = 0.20;    // [rad] and within this of the region's mean normal (see flood_fill.cpp)
  double min_cluster_fraction = 0.01;  // of the image's pixels
  double max_tilt = 0.35;              // [rad] from the gravity direction
  // Region growing (step 5): within min(grow_a + grow_b z^2, grow_max) of the cluster's
  // least-squares plane.
  double grow_a = 0.006, grow_b = 0.006, grow_max = 0.03;
  // Step 5b: clusters that touch and whose normals are within merge_angle, each centroid within
  // the growing tolerance of the other's plane, are one surface (a tread Alg. 1 cut in two).
  double merge_angle = 0.05;  // [rad]
  // Boundary (step 6): a boundary pixel sees the plane when its depth is within boundary_a +
  // boundary_b z^2 of where its ray meets the plane, it lies at most boundary_a above the plane and
  // it has no normal at more than boundary_angle from the plane's; its point is then that
  // intersection (exact up to the pixel).
  // Any other (a riser pixel grown into a tread) is projected onto the plane along the normal.
  // Douglas-Peucker tolerance of the polygon in the plane.
  double boundary_a = 0.006, boundary_b = 0.006;  // [m], [1/m]
  double boundary_angle = 0.5;                    // [rad]
  double polygon_tolerance = 0.008;               // [m]
  // A surface is occluded when more than occluded_share of its contour pixels have, within
  // occluded_search pixels beyond them, a return on another region nearer by occluded_depth.
  double occluded_share = 0.05;
  int occluded_search = 6;       // [px]
  double occluded_depth = 0.05;  // [m]: far beyond the depth noise; a riser above a tread's back edge is not
  std::string check() const;
};

// A flat support surface seen in one frame, in the camera's optical frame.
struct Surface {
  Vec3 centroid = Vec3::Zero();           // area-weighted mean of the member points, on the plane
  Vec3 normal = Vec3::UnitZ();            // unit, pointing against gravity
  std::vector<Vec3> polygon;              // boundary, counter-clockwise seen along -normal (from above)
  std::vector<Vec3> boundary_points;      // every boundary pixel, on the plane
  std::vector<uint32_t> boundary_pixels;  // the pixel of each boundary point, u | v << 16
  double area = 0;                        // [m^2] of the polygon
  int members = 0;                        // pixels
  int label = 0;                          // in the final label image
  bool touches_image_border = false;      // partly outside the field of view
  // Partly hidden: a share of its boundary runs along a nearer surface (the nose of the step above
  // it) or the robot's silhouette (mark_occluded_by, self_filter.hpp). Its centroid is not the
  // surface's, as at the image border.
  bool occluded = false;
  bool whole() const { return !touches_image_border && !occluded; }
};

// 1.
void undistort_depth(const DepthMultipliers& multipliers, Image<float>& depth);
// 2. Normalised convolution: pixels without return neither contribute nor receive depth. A
// pixel whose smoothed depth moved by more than flood_depth_a + flood_depth_b z^2 sat on a depth
// edge and keeps its own depth (smoothing across the edge would move it off both surfaces).
void smooth_depth(const Image<float>& depth, const SegmentationParams& params, Image<float>& smoothed);
// 3.
void back_project(const PinholeCamera& camera, const Image<float>& depth, OrganizedCloud& cloud);
// The analysis image: the mean of each block of scale x scale pixels when all of them have a
// return and their depths lie within flood_depth_a + flood_depth_b z^2 of each other, else 0 (a
// block across a depth edge belongs to neither side). Its camera is camera.downsampled(scale).
void downsample_depth(const Image<float>& depth, int scale, const SegmentationParams& params, Image<float>& out);
void estimate_normals(const PinholeCamera& camera, const Image<float>& depth, const SegmentationParams& params,
                      NormalImage& normals);
// 4. Labels 1..n (0: invalid or not visited); `counts` and `mean_normals` are indexed by label.
// `depth` and `normals` are of the same (analysis) image.
int flood_fill_labels(const Image<float>& depth, const NormalImage& normals, const SegmentationParams& params,
                      Image<int32_t>& labels, std::vector<int>& counts, std::vector<Vec3>& mean_normals);
// The labels of clusters of interest (large enough, normal within max_tilt of `up`).
std::vector<int> clusters_of_interest(const std::vector<int>& counts, const std::vector<Vec3>& mean_normals, int pixels,
                                      const Vec3& up, const SegmentationParams& params);
// Labels of the analysis image (`scale` times coarser) to the pixels of `depth`: a pixel with a
// return takes its block's label, one without none.
void upsample_labels(const Image<int32_t>& coarse, int scale, const Image<float>& depth, Image<int32_t>& labels);
// 5. Grows each cluster of interest over connected pixels near its plane (any label that is
// not another cluster of interest), cluster by cluster in label order.
struct Plane {
  Vec3 n = Vec3::UnitZ();  // n . x = d
  double d = 0;
};
struct Cluster {
  int label = 0;
  Plane plane;  // least squares, fitted before growing
  // Sum of z^3 * point over the members that face along the plane (a grown riser pixel is a
  // member, not in the sum), and of z^3: a pixel covers z^3 / (d fx fy) of a plane at distance d,
  // so sum / weight is the centroid of the surface's area, not of its pixels (which crowd the
  // near side).
  Vec3 sum = Vec3::Zero();
  double weight = 0;
  int count = 0;                         // members after growing
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // bounding box in the image
};
std::vector<Cluster> grow_regions(const OrganizedCloud& cloud, const NormalImage& normals,
                                  const std::vector<int>& clusters, const SegmentationParams& params, const Vec3& up,
                                  Image<int32_t>& labels);
// The same when `labels` is upsample_labels(coarse, scale, ...) of the analysis image's labels
// `coarse`: the clusters are measured on its runs (scale^2 times fewer label reads); the labels
// come out identical, the statistics up to the order of their sums.
std::vector<Cluster> grow_regions(const OrganizedCloud& cloud, const NormalImage& normals,
                                  const std::vector<int>& clusters, const SegmentationParams& params, const Vec3& up,
                                  const Image<int32_t>& coarse, int scale, Image<int32_t>& labels);
// 5b. Clusters that touch in the image and lie on one plane (normals within merge_angle, each
// centroid within the growing tolerance of the other's plane) become one, under the lower
// label; returns how many merged away (region_merging.cpp).
int merge_coplanar_clusters(std::vector<Cluster>& clusters, const SegmentationParams& params, Image<int32_t>& labels);
// 6.
void extract_surfaces(const PinholeCamera& camera, const OrganizedCloud& cloud, const NormalImage& normals,
                      const Image<int32_t>& labels, const std::vector<Cluster>& clusters,
                      const SegmentationParams& params, std::vector<Surface>& surfaces);

}  // namespace mc
