// Sec. II-A: a depth image to flat support surfaces, one function per step of the paper:
//   1. undistort_depth       depth_multipliers.cpp   CLAMS multipliers
//   2. smooth_depth          point_cloud.cpp         3x3 Gaussian (OpenCV), holes left out
//   3. back_project          point_cloud.cpp         pinhole model
//      estimate_normals      normals.cpp             box means from integral sums, cross products
//   4. flood_fill_labels     flood_fill.cpp          Alg. 1, open list; label statistics
//      clusters_of_interest  flood_fill.cpp          >= 1 % of the image, normal near gravity
//   5. grow_regions          region_growing.cpp      by distance to each cluster's plane
//   6. extract_surfaces      surface_boundary.cpp    boundary pixels, polygon, centroid, area
// SurfaceSegmenter (surface_segmenter.hpp) runs them with its own workspace.
// Images are float, row-major; a depth of 0 means no return.
#pragma once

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
  void resize(int w, int h);
};

struct SegmentationParams {
  bool undistort = true;  // apply the multipliers when given
  bool smooth = true;     // step 2
  // Normals (step 3): box means over normal_window x normal_window pixels, tangents between the
  // means normal_offset pixels left/right and up/down. A pixel whose box mean depth differs from
  // its own by more than normal_max_depth_change * z is on a depth edge: no normal.
  int normal_window = 7;
  int normal_offset = 3;
  double normal_max_depth_change = 0.02;
  // Alg. 1: neighbours join when |D - D'| <= flood_depth_a + flood_depth_b z^2 and the angle of
  // their normals is <= flood_angle (the depth term follows the sensor's z^2 noise).
  double flood_depth_a = 0.004, flood_depth_b = 0.006;  // [m], [1/m]
  double flood_angle = 0.10;                            // [rad]
  double flood_region_angle = 0.20;    // [rad] and within this of the region's mean normal (see flood_fill.cpp)
  double min_cluster_fraction = 0.01;  // of the image's pixels
  double max_tilt = 0.35;              // [rad] from the gravity direction
  // Region growing (step 5): within min(grow_a + grow_b z^2, grow_max) of the cluster's
  // least-squares plane.
  double grow_a = 0.006, grow_b = 0.006, grow_max = 0.03;
  // Boundary (step 6): a boundary pixel sees the plane when its depth is within boundary_a +
  // boundary_b z^2 of where its ray meets the plane and it has no normal at more than
  // boundary_angle from the plane's; its point is then that intersection (exact up to the pixel).
  // Any other (a riser pixel grown into a tread) is projected onto the plane along the normal.
  // Douglas-Peucker tolerance of the polygon in the plane.
  double boundary_a = 0.006, boundary_b = 0.006;  // [m], [1/m]
  double boundary_angle = 0.5;                    // [rad]
  double polygon_tolerance = 0.008;               // [m]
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
};

// 1.
void undistort_depth(const DepthMultipliers& multipliers, Image<float>& depth);
// 2. Normalised convolution: pixels without return neither contribute nor receive depth. A
// pixel whose smoothed depth moved by more than flood_depth_a + flood_depth_b z^2 sat on a depth
// edge and keeps its own depth (smoothing across the edge would move it off both surfaces).
void smooth_depth(const Image<float>& depth, const SegmentationParams& params, Image<float>& smoothed);
// 3.
void back_project(const PinholeCamera& camera, const Image<float>& depth, OrganizedCloud& cloud);
void estimate_normals(const PinholeCamera& camera, const Image<float>& depth, const SegmentationParams& params,
                      NormalImage& normals);
// 4. Labels 1..n (0: invalid or not visited); `counts` and `mean_normals` are indexed by label.
int flood_fill_labels(const OrganizedCloud& cloud, const NormalImage& normals, const SegmentationParams& params,
                      Image<int32_t>& labels, std::vector<int>& counts, std::vector<Vec3>& mean_normals);
// The labels of clusters of interest (large enough, normal within max_tilt of `up`).
std::vector<int> clusters_of_interest(const std::vector<int>& counts, const std::vector<Vec3>& mean_normals, int pixels,
                                      const Vec3& up, const SegmentationParams& params);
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
// 6.
void extract_surfaces(const PinholeCamera& camera, const OrganizedCloud& cloud, const NormalImage& normals,
                      const Image<int32_t>& labels, const std::vector<Cluster>& clusters,
                      const SegmentationParams& params, std::vector<Surface>& surfaces);

}  // namespace mc
