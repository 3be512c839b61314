// What the feet and legs must avoid besides the support surfaces: a voxel occupancy grid in the
// world frame, published on OBSTACLE_MAP. Each frame's points that are not on a support surface
// (risers, step edges, walls, the rail, boxes) and not on the robot itself (its links, inflated by a margin:
// the self filter) mark their voxel as hit; every ray marks the voxels it passes as free (3D DDA,
// Amanatides and Woo 1987), except those hit in the same frame; each voxel is updated once per
// frame (a hit or a miss), however many rays meet it. Voxels hold log-odds of occupancy, clamped, as
// OctoMap's (Hornung et al. 2013) do, so that an obstacle that moves away is cleared again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/model/spatial.hpp"
#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/segmentation.hpp"
#include "mc/perception/surface_map.hpp"

namespace mc {

struct ObstacleGridParams {
  double resolution = 0.05;                      // [m] voxel edge
  Vec3 size = Vec3(6.0, 6.0, 2.5);               // [m] of the grid, centred in x, y on the first camera
  double z_min = -0.25;                          // [m] world height of the grid's floor
  int pixel_stride = 4;                          // every n-th pixel in u and v
  double max_range = 4.0;                        // [m] points farther are not used
  double self_padding = 0.03;                    // [m] inflation of the robot's links for the self filter
  double support_clearance = 0.03;               // [m] a point this close to a support surface's plane ...
  double support_tilt = 0.35;                    // [rad] ... with its normal this close to vertical is on it
  double hit = 0.85, miss = -0.4;                // log-odds per hit, per pass (OctoMap's 0.7 / 0.4 probabilities)
  double occupied = 0.0, min = -2.0, max = 3.5;  // log-odds threshold and clamps
  std::string check() const;
};

// A support surface as the grid sees it (world frame): points on its plane within `radius` of
// its centroid are support, not obstacles. From a frame's surfaces and the map's.
struct SupportPlane {
  Vec3 centroid = Vec3::Zero(), normal = Vec3::UnitZ();
  double radius = 0;  // [m]
};
void add_support_planes(const std::vector<Surface>& frame_surfaces, const Pose& world_T_camera,
                        std::vector<SupportPlane>& out);
// ... and the map's (SurfaceMap::world_surfaces()).
void add_support_planes(const std::vector<MapSurface>& world_surfaces, std::vector<SupportPlane>& out);

class ObstacleGrid {
 public:
  explicit ObstacleGrid(ObstacleGridParams params = {});
  const ObstacleGridParams& params() const { return params_; }

  // Adds a frame: the organized cloud, normals and final labels of the segmenter (optical frame),
  // the labels of its support surfaces, the support planes known (world frame: the frame's and
  // the map's), the camera pose, and the robot's links (world frame). Returns the number of
  // points that hit an obstacle voxel.
  int insert(const OrganizedCloud& cloud, const NormalImage& normals, const Image<int32_t>& labels,
             const std::vector<int32_t>& support_labels, const std::vector<SupportPlane>& support,
             const Pose& world_T_camera, const std::vector<RenderPrimitive>& robot);
  void clear();

  bool initialised() const { return initialised_; }
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  const Vec3& origin() const { return origin_; }  // world corner of voxel (0, 0, 0)
  bool occupied(int i, int j, int k) const { return logodds_[index(i, j, k)] > params_.occupied; }
  // nx*ny*nz, x fastest: 1 occupied, 0 free or unknown.
  void occupancy(std::vector<uint8_t>& out) const;
  int occupied_count() const;

 private:
  size_t index(int i, int j, int k) const { return (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i; }
  void trace(const Vec3& from, const Vec3& to);

  ObstacleGridParams params_;
  bool initialised_ = false;
  int n_[3] = {0, 0, 0};
  Vec3 origin_ = Vec3::Zero();
  std::vector<float> logodds_;
  static constexpr uint8_t kHit = 1, kPassed = 2;
  std::vector<uint8_t> mask_;  // what the frame being inserted did to each voxel
  std::vector<size_t> hit_cells_, passed_cells_;
  std::vector<Vec3> ray_ends_;
};

}  // namespace mc
