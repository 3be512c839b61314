// The obstacle grid: points off the support surfaces mark voxels occupied, the robot's own links
// do not (self filter), and an obstacle that goes away is cleared by the rays that now pass.
#include <gtest/gtest.h>

#include <cmath>

#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/obstacle_grid.hpp"
#include "mc/perception/robot_primitives.hpp"
#include "mc/perception/surface_map.hpp"
#include "mc/perception/surface_segmenter.hpp"
#include "perception_eval.hpp"
#include "perception_scene.hpp"

namespace mc {
namespace {

const std::string kConfig = MC_CONFIG_DIR;

// Distance of a world point from the surface of a box or cylinder (0 inside).
double distance_to(const RenderPrimitive& p, const Vec3& w) {
  const Vec3 q = p.pose.R.transpose() * (w - p.pose.p);
  if (p.type == RenderPrimitive::Type::kCylinder) {
    const double radial = std::max(0.0, std::hypot(q.x(), q.y()) - p.size.x());
    const double axial = std::max(0.0, std::fabs(q.z()) - 0.5 * p.size.z());
    return std::hypot(radial, axial);
  }
  const Vec3 out = (q.cwiseAbs() - 0.5 * p.size).cwiseMax(0.0);
  return out.norm();
}

// Frames of a scene from the robot's start, segmented, mapped and inserted as surface_mapper does.
struct Frames {
  explicit Frames(const std::string& scene = "stairs_paper") : ps(test::PerceptionScene::load(kConfig, scene)) {}
  test::PerceptionScene ps;
  SurfaceMap map;
  PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  DepthSensorModel sensor;
  SurfaceSegmenter seg;
  DepthRenderer renderer;
  std::vector<RenderPrimitive> robot() const {
    return std::vector<RenderPrimitive>(ps.primitives.begin() + static_cast<long>(ps.scene.shapes.size()),
                                        ps.primitives.end());
  }
  // Renders `primitives` (default: the scene and the robot) at a neck pitch and inserts the frame.
  void insert(ObstacleGrid& grid, double pitch, int frame, bool self_filter = true,
              const std::vector<RenderPrimitive>* primitives = nullptr) {
    ps.pose_robot(Vec3::Zero(), pitch, 0.2 * std::sin(frame));
    DepthView view;
    renderer.render(cam, ps.camera_pose, primitives ? *primitives : ps.primitives, view);
    std::vector<uint16_t> mm;
    sensor.apply(cam, view, frame, 0.001, mm);
    std::vector<Surface> surfaces;
    seg.segment(cam, mm.data(), 0.001, ps.camera_pose.R.transpose() * Vec3::UnitZ(), nullptr, surfaces);
    map.update(surfaces, ps.camera_pose, frame);
    std::vector<SupportPlane> support;
    std::vector<int32_t> labels;
    add_support_planes(surfaces, ps.camera_pose, support);
    for (const Surface& s : surfaces) labels.push_back(s.label);
    add_support_planes(map.world_surfaces(), support);
    grid.insert(seg.cloud(), seg.normals(), seg.labels(), labels, support, ps.camera_pose,
                self_filter ? robot() : std::vector<RenderPrimitive>{});
  }
};

Vec3 centre(const ObstacleGrid& g, int i, int j, int k) {
  return g.origin() + g.params().resolution * Vec3(i + 0.5, j + 0.5, k + 0.5);
}

TEST(ObstacleGrid, MarksRisersAndRailPostsNotTreadsAndNotTheRobot) {
  Frames f;
  ObstacleGrid grid, unfiltered;
  for (int n = 0; n < 6; ++n) {
    f.insert(grid, 0.3 * std::sin(n), n);
    f.insert(unfiltered, 0.3 * std::sin(n), n, false);
  }
  const double res = grid.params().resolution;
  const std::vector<RenderPrimitive> robot = f.robot();
  const Vec3 eye = f.ps.camera_pose.p;
  int occupied = 0, phantom = 0, on_robot = 0, on_robot_unfiltered = 0;
  for (int k = 0; k < grid.nz(); ++k)
    for (int j = 0; j < grid.ny(); ++j)
      for (int i = 0; i < grid.nx(); ++i) {
        const Vec3 c = centre(grid, i, j, k);
        bool in_robot = false;
        for (const RenderPrimitive& link : robot) in_robot = in_robot || contains(link, c, 0.5 * res);
        if (unfiltered.occupied(i, j, k) && in_robot) ++on_robot_unfiltered;
        if (!grid.occupied(i, j, k)) continue;
        ++occupied;
        on_robot += in_robot;
        // Genuine: within half a voxel diagonal plus the sensor's 3 sigma and one disparity step
        // at that range of a scene shape.
        const double z = (c - eye).norm();
        const double margin = 0.5 * std::sqrt(3.0) * res + 3 * f.sensor.axial_sigma(z, 0.0) +
                              z * z / (f.sensor.baseline * f.sensor.disparity_focal * f.sensor.disparity_subpixel);
        double nearest = 1e9;
        for (size_t s = 0; s < f.ps.scene.shapes.size(); ++s)
          nearest = std::min(nearest, distance_to(f.ps.primitives[s], c));
        if (nearest > margin) ++phantom;
      }
  std::printf("occupied %d, phantom %d, on the robot %d (unfiltered %d)\n", occupied, phantom, on_robot,
              on_robot_unfiltered);
  EXPECT_GT(occupied, 20);
  EXPECT_LE(phantom, occupied / 50) << "at most 2 % of the occupied voxels away from every shape";
  EXPECT_GT(on_robot_unfiltered, 10) << "the robot's legs must be in view for the self filter to matter";
  EXPECT_EQ(on_robot, 0);
  // The far rail post (4 cm square, 1.18 m tall at x = 1.2, y = 0.75) is an obstacle over most
  // of its height.
  int post = 0, post_occupied = 0;
  for (double z = 0.1; z <= 0.7; z += res) {
    const Vec3 g = (Vec3(1.2, 0.75, z) - grid.origin()) / res;
    ++post;
    post_occupied += grid.occupied(static_cast<int>(g.x()), static_cast<int>(g.y()), static_cast<int>(g.z()));
  }
  EXPECT_GE(post_occupied, post / 2) << post_occupied << " of " << post;
  // The treads' tops are support, not obstacles: nothing occupied 1-3 cm above their middles.
  for (const Vec3& top : {Vec3(0.36, 0, 0.05), Vec3(0.58, 0, 0.10), Vec3(0.80, 0, 0.15)}) {
    const Vec3 g = (top + Vec3(0, 0, 0.02) - grid.origin()) / res;
    EXPECT_FALSE(grid.occupied(static_cast<int>(g.x()), static_cast<int>(g.y()), static_cast<int>(g.z())))
        << top.transpose();
  }
}

TEST(ObstacleGrid, BuildingStairsRisersAreObstacles) {
  // 0.15 m risers: step_3's front face (x = 0.81, z in 0.30-0.45) is occupied in most columns.
  Frames f("stairs_building");
  ObstacleGrid grid;
  for (int n = 0; n < 4; ++n) f.insert(grid, 0.2 * std::sin(n), n);
  const double res = grid.params().resolution;
  int riser = 0, riser_occupied = 0;
  for (double y = -0.4; y <= 0.4; y += res) {
    const Vec3 g = (Vec3(0.81, y, 0.375) - grid.origin()) / res;
    const int i = static_cast<int>(g.x()), j = static_cast<int>(g.y()), k = static_cast<int>(g.z());
    ++riser;
    riser_occupied += grid.occupied(i - 1, j, k) || grid.occupied(i, j, k);  // the face's voxel or the one before
  }
  EXPECT_GE(riser_occupied, riser / 2) << riser_occupied << " of " << riser;
}

TEST(ObstacleGrid, AnObstacleThatGoesAwayIsCleared) {
  Frames f;
  ObstacleGrid grid;
  std::vector<RenderPrimitive> with_box = f.ps.primitives;
  RenderPrimitive box;
  box.pose.p = Vec3(1.1, -0.6, 0.15);
  box.size = Vec3(0.2, 0.2, 0.3);
  box.id = 500;
  with_box.push_back(box);
  auto box_voxels = [&] {
    int n = 0;
    const double res = grid.params().resolution;
    for (int k = 0; k < grid.nz(); ++k)
      for (int j = 0; j < grid.ny(); ++j)
        for (int i = 0; i < grid.nx(); ++i)
          n += grid.occupied(i, j, k) && distance_to(box, centre(grid, i, j, k)) < res;
    return n;
  };
  for (int n = 0; n < 4; ++n) f.insert(grid, 0.1, n, true, &with_box);
  const int before = box_voxels();
  EXPECT_GT(before, 5);
  for (int n = 4; n < 14; ++n) f.insert(grid, 0.1, n);
  const int after = box_voxels();
  std::printf("box voxels: %d while there, %d after it went\n", before, after);
  EXPECT_LE(after, before / 10);
}

TEST(ObstacleGrid, RefusesBadParameters) {
  ObstacleGridParams p;
  p.resolution = 0.001;
  EXPECT_THROW(ObstacleGrid{p}, std::invalid_argument);
  p = {};
  p.size = Vec3(100, 1, 1);
  try {
    ObstacleGrid g(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1024"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mc
