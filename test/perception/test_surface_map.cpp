// Sec. II-B: the continuous map. Alignment by centroids and planes, fusion of partial views, stable ids, and
// a camera path over the stairs whose camera poses drift.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "map_fixtures.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/surface_map.hpp"
#include "mc/perception/surface_segmenter.hpp"
#include "perception_eval.hpp"
#include "perception_scene.hpp"

namespace mc {
namespace {

using test::horizontal_rectangle;

Surface rectangle(double x0, double x1, double y0, double y1, double z, const Pose& world_T_camera, bool whole = true) {
  return horizontal_rectangle(x0, x1, y0, y1, z, world_T_camera, whole);
}

Pose camera_at(double x, double yaw) {
  return test::head_camera_at(x, 0, yaw);
}

// A pose source known to be centimetres off within a frame (the tests of the alignment itself).
SurfaceMapParams poor_odometry() {
  SurfaceMapParams p;
  p.drift_floor = 0.2;
  p.odometry_noise_position = 0.05;  // per frame: each frame's matches decide
  p.odometry_noise_rotation = 0.05;
  return p;
}

std::vector<Surface> stairs_seen_from(const Pose& true_pose) {
  return {rectangle(0.25, 0.47, -0.35, 0.35, 0.05, true_pose), rectangle(0.47, 0.69, -0.35, 0.35, 0.10, true_pose),
          rectangle(0.69, 0.91, -0.35, 0.35, 0.15, true_pose), rectangle(1.2, 1.6, 0.5, 0.9, 0.3, true_pose)};
}

TEST(SurfaceMap, AlignsAFrameWhosePoseJumpedAndKeepsTheIds) {
  SurfaceMap map(poor_odometry());
  const Pose p0 = camera_at(0, 0);
  map.update(stairs_seen_from(p0), p0, 0);
  ASSERT_EQ(map.surfaces().size(), 4u);
  // The robot moved 0.1 m forward, but the pose says 0.14 m and 0.05 rad of yaw.
  const Pose truth = camera_at(0.1, 0), reported = camera_at(0.14, 0.05);
  const MapUpdate u = map.update(stairs_seen_from(truth), reported, 1);
  EXPECT_TRUE(u.aligned) << u.note;
  EXPECT_EQ(u.matched, 4);
  EXPECT_EQ(u.added, 0);
  // The filter's prior (5 cm and 0.05 rad a frame) against four whole matches (1 cm centroids):
  // it keeps about 1 % of the jump (4 cm, 0.05 rad); 5 % is the bound.
  EXPECT_NEAR((map.world_T_camera().p - truth.p).norm(), 0, 0.05 * 0.04);
  EXPECT_NEAR(Eigen::AngleAxisd(map.world_T_camera().R.transpose() * truth.R).angle(), 0, 0.05 * 0.05);
  const auto world = map.world_surfaces();
  ASSERT_EQ(world.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(world[k].id, static_cast<int64_t>(k + 1));
  EXPECT_NEAR((world[1].centroid - Vec3(0.58, 0, 0.10)).norm(), 0, 0.5e-3);
}

TEST(SurfaceMap, FusesTwoHalvesOfASurfaceIntoOne) {
  SurfaceMap map;
  const Pose p = camera_at(0, 0);
  // One landing seen in two parts (cut by the image border), then whole.
  map.update({rectangle(0.5, 0.9, -0.4, 0.0, 0.2, p, false)}, p, 0);
  const MapUpdate u = map.update({rectangle(0.5, 0.9, -0.1, 0.4, 0.2, p, false)}, p, 1);
  EXPECT_EQ(u.added, 0);
  ASSERT_EQ(map.surfaces().size(), 1u);
  const MapSurface s = map.world_surfaces()[0];
  EXPECT_NEAR(s.area, 0.4 * 0.8, 0.01);
  double ymin = 1e9, ymax = -1e9;
  for (const Vec3& q : s.boundary) ymin = std::min(ymin, q.y()), ymax = std::max(ymax, q.y());
  EXPECT_NEAR(ymin, -0.4, 1e-6);
  EXPECT_NEAR(ymax, 0.4, 1e-6);
  EXPECT_FALSE(s.complete);
  map.update({rectangle(0.5, 0.9, -0.4, 0.4, 0.2, p)}, p, 2);
  EXPECT_TRUE(map.surfaces()[0].complete);
  EXPECT_NEAR((map.world_surfaces()[0].centroid - Vec3(0.7, 0, 0.2)).norm(), 0, 1e-6);
}

// The robot's own leg splits the floor in the image: both pieces are the one floor. Pieces seen
// apart and then together become one surface with the older id; two stones at one height that
// do not overlap stay two.
TEST(SurfaceMap, PiecesOfOneSurfaceAreOneAndSeparateStonesStayApart) {
  const Pose p = camera_at(0, 0);
  {
    SurfaceMap map;
    map.update({rectangle(0.5, 2.0, -1.0, 1.0, 0.0, p, false)}, p, 0);
    const MapUpdate u = map.update(
        {rectangle(0.5, 2.0, -1.0, -0.1, 0.0, p, false), rectangle(0.5, 2.0, 0.1, 1.0, 0.0, p, false)}, p, 1);
    EXPECT_EQ(u.added, 0);
    EXPECT_EQ(u.fused, 2);
    EXPECT_EQ(map.surfaces().size(), 1u);
  }
  {
    SurfaceMap map;
    map.update({rectangle(0.5, 1.2, -1.0, -0.1, 0.0, p, false)}, p, 0);
    map.update({rectangle(1.5, 2.0, 0.1, 1.0, 0.0, p, false)}, p, 1);
    ASSERT_EQ(map.surfaces().size(), 2u) << "apart so far";
    const MapUpdate u = map.update({rectangle(0.5, 2.0, -1.0, 1.0, 0.0, p, false)}, p, 2);
    EXPECT_EQ(u.merged, 1);
    ASSERT_EQ(map.surfaces().size(), 1u);
    EXPECT_EQ(map.surfaces()[0].id, 1);
    EXPECT_NEAR(map.world_surfaces()[0].area, 1.5 * 2.0, 0.05);
  }
  {
    SurfaceMap map;
    map.update({rectangle(0.5, 0.8, -0.15, 0.15, 0.1, p), rectangle(1.0, 1.3, -0.15, 0.15, 0.1, p)}, p, 0);
    map.update({rectangle(0.5, 0.8, -0.15, 0.15, 0.1, p), rectangle(1.0, 1.3, -0.15, 0.15, 0.1, p)}, p, 1);
    EXPECT_EQ(map.surfaces().size(), 2u);
  }
}

// The floor seen in part, from a pose 3 cm, 2 cm high and 0.02 rad of yaw off: returns the update
// and the camera pose the map settled on.
// The share of the height error the alignment of floor_seen_in_part corrects: the posterior of
// the prediction's variance (noise^2 + drift_per_metre^2 x moved) and the plane's (Kalman gain).
double height_gain(const SurfaceMapParams& p, double moved) {
  const double prior =
      p.odometry_noise_position * p.odometry_noise_position + p.drift_per_metre * p.drift_per_metre * moved;
  const double plane = p.alignment.plane_sigma * p.alignment.plane_sigma;
  return prior / (prior + plane);
}

MapUpdate floor_seen_in_part(SurfaceMapParams params, Pose& truth, Pose& reported, Pose& estimate) {
  SurfaceMap map(params);
  const Pose p0 = camera_at(0, 0);
  map.update({rectangle(-1, 2, -1, 1, 0.0, p0, false)}, p0, 0);  // the floor, cut by the image border
  truth = camera_at(0.05, 0);
  reported = camera_at(0.08, 0.02);
  reported.p.z() += 0.02;
  const MapUpdate u = map.update({rectangle(-1, 2, -1, 1, 0.0, truth, false)}, reported, 1);
  estimate = map.world_T_camera();
  return u;
}

TEST(SurfaceMap, OnePlaneSeenInPartCorrectsOnlyHeightAndTilt) {
  SurfaceMapParams params = poor_odometry();
  params.tilt_from_odometry = false;
  Pose truth, reported, est;
  const MapUpdate u = floor_seen_in_part(params, truth, reported, est);
  EXPECT_TRUE(u.aligned) << u.note;
  // A plane observes its offset and its normal's two tilts, nothing along it or about it.
  EXPECT_EQ(u.directions, 6);
  EXPECT_EQ(u.observed_directions, 3);
  // The height as the filter weighs it, up to what the tilt prior's lever arm couples in (as much
  // again at most); along and about the plane the prediction stays.
  const double gain = height_gain(params, (reported.p - camera_at(0, 0).p).norm());
  EXPECT_NEAR(est.p.z(), truth.p.z(), 2 * 0.02 * (1 - gain));
  EXPECT_NEAR(est.p.x(), reported.p.x(), 1e-6);
  EXPECT_NEAR(est.p.y(), reported.p.y(), 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(est.R.transpose() * reported.R).angle(), 0, 0.5e-3);
}

TEST(SurfaceMap, WithTiltFromTheOdometryOnePlaneCorrectsOnlyHeight) {
  Pose truth, reported, est;
  const MapUpdate u = floor_seen_in_part(poor_odometry(), truth, reported, est);
  EXPECT_TRUE(u.aligned) << u.note;
  EXPECT_EQ(u.directions, 4);  // x, y, z and yaw
  EXPECT_EQ(u.observed_directions, 1);
  // The height error was 2 cm; the filter corrects the gain's share of it, exactly.
  const double gain = height_gain(poor_odometry(), (reported.p - camera_at(0, 0).p).norm());
  EXPECT_NEAR(est.p.z(), reported.p.z() - 0.02 * gain, 1e-6);
  EXPECT_NEAR(est.p.x(), reported.p.x(), 1e-6);
  EXPECT_NEAR(est.p.y(), reported.p.y(), 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(est.R.transpose() * reported.R).angle(), 0, 1e-6);
}

// Normals a frame gets wrong (noise, the robot's own leg cutting a tread) would turn the camera
// with every alignment of all six directions; with the tilt from the odometry the alignment can
// only turn it about the vertical. Each frame's treads here are tilted 1 degree about a random
// horizontal axis (more than the segmenter's normals are off); the exact odometry's tilt stays and
// the treads stay level and at their height.
TEST(SurfaceMap, NormalsOffInEveryFrameDoNotTiltTheMap) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> heading(-3.14159, 3.14159);
  SurfaceMapParams params;  // the default drift budget: exact odometry
  params.tilt_from_odometry = !getenv("MC_ALL_SIX");
  SurfaceMap map(params);
  double worst_tilt = 0, worst_height = 0;
  for (int f = 0; f < 120; ++f) {
    const Pose truth = camera_at(0.004 * f, 0.1 * std::sin(0.2 * f));
    std::vector<Surface> seen = stairs_seen_from(truth);
    const double a = heading(rng);
    const Mat3 off = Eigen::AngleAxisd(0.0175, truth.R.transpose() * Vec3(std::cos(a), std::sin(a), 0)).matrix();
    for (Surface& s : seen) s.normal = off * s.normal;  // the plane's points stay
    map.update(seen, truth, f);
    // the world's up seen from the true camera and from the map's estimate of it
    const Vec3 up_true = truth.R.transpose() * Vec3::UnitZ(),
               up_est = map.world_T_camera().R.transpose() * Vec3::UnitZ();
    worst_tilt = std::max(worst_tilt, std::asin(std::min(1.0, up_true.cross(up_est).norm())));
  }
  EXPECT_LT(worst_tilt, 1e-9) << "the camera's tilt is the odometry's";
  const double treads[] = {0.05, 0.10, 0.15, 0.3};
  for (const MapSurface& m : map.world_surfaces()) {
    double nearest = 1e9;
    for (double z : treads) nearest = std::min(nearest, std::fabs(m.centroid.z() - z));
    worst_height = std::max(worst_height, nearest);
    // The low-pass averages the frames' random tilts: well under the 1 degree of each.
    EXPECT_LT(std::acos(m.normal.z()), 0.5 * 0.0175) << "surface " << m.id;
  }
  EXPECT_LT(worst_height, 0.005);
}

// Bad matches (a tread occluded by the one before it passes for whole, its centroid 0.1 m short
// of the true one) would pull an exact odometry along the stairs; the alignment may move the
// camera at most drift_floor + drift_per_metre * (distance travelled) from it, so the map stays.
TEST(SurfaceMap, AnAlignmentFarFromTheOdometryIsRefused) {
  SurfaceMap map;
  const Pose p0 = camera_at(0, 0);
  map.update(stairs_seen_from(p0), p0, 0);
  const Pose p1 = camera_at(0.1, 0);  // exact
  std::vector<Surface> seen = stairs_seen_from(p1);
  for (Surface& s : seen) s.centroid += p1.R.transpose() * Vec3(-0.1, 0, 0);  // every match 0.1 m short
  const MapUpdate u = map.update(seen, p1, 1);
  EXPECT_FALSE(u.aligned);
  EXPECT_NE(u.note.find("from its odometry"), std::string::npos) << u.note;
  EXPECT_NEAR((map.world_T_camera().p - p1.p).norm(), 0, 1e-9);
  // The same frame with an odometry allowed 0.2 m of error: aligned onto the bad matches.
  SurfaceMap loose(poor_odometry());
  loose.update(stairs_seen_from(p0), p0, 0);
  const MapUpdate v = loose.update(seen, p1, 1);
  EXPECT_TRUE(v.aligned) << v.note;
  EXPECT_GT((loose.world_T_camera().p - p1.p).norm(), 0.05);
}

// Distance of q from the boundary of the rectangle [x0, x1] x [y0, y1] (in x, y).
double rectangle_edge_distance(const Vec3& q, double x0, double x1, double y0, double y1) {
  const double dx = std::max({x0 - q.x(), 0.0, q.x() - x1}), dy = std::max({y0 - q.y(), 0.0, q.y() - y1});
  if (dx > 0 || dy > 0) return std::hypot(dx, dy);
  return std::min({q.x() - x0, x1 - q.x(), q.y() - y0, y1 - q.y()});
}

class SurfaceMapDrift : public ::testing::TestWithParam<unsigned> {};

TEST_P(SurfaceMapDrift, CameraPathOverTheStairsKeepsEdgesWithinOneCentimetre) {
  const std::string cfg = MC_CONFIG_DIR;
  const DepthSensorModel sensor;
  const DepthMultipliers mult = test::learn_flat_floor_multipliers(cfg, sensor);
  test::PerceptionScene ps = test::PerceptionScene::load(cfg, "stairs_paper");
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  SurfaceSegmenter seg;
  SurfaceMap map(poor_odometry());  // its pose random-walks 5 mm a frame, far beyond the default budget
  DepthRenderer renderer;
  std::mt19937 rng(GetParam());
  std::normal_distribution<double> step(0.0, 1.0);
  Pose drift;  // random walk: 5 mm and 3 mrad of yaw per frame
  const struct {
    const char* name;
    double x0, x1, y0, y1, z;
  } treads[] = {{"step_1", 0.25, 0.47, -0.35, 0.35, 0.05},
                {"step_2", 0.47, 0.69, -0.35, 0.35, 0.10},
                {"step_3", 0.69, 0.91, -0.35, 0.35, 0.15}};
  std::map<std::string, int64_t> id_of;
  const int frames = 40;
  double drift_max = 0;
  for (int f = 0; f < frames; ++f) {
    // Walking up to the stairs and looking around: 0.3 m forward, the neck nodding.
    ps.pose_robot(Vec3(0.3 * f / frames, 0.05 * std::sin(0.3 * f), 0), 0.25 * std::sin(0.2 * f),
                  0.15 * std::sin(0.13 * f));
    DepthView view;
    renderer.render(cam, ps.camera_pose, ps.primitives, view);
    std::vector<uint16_t> mm;
    sensor.apply(cam, view, 500 + f, 0.001, mm);
    // The robot's pose estimate drifts; the map only knows the drifting pose.
    if (f > 0 && !getenv("NO_DRIFT")) {
      drift.p += 0.005 * Vec3(step(rng), step(rng), 0.25 * step(rng));
      drift.R = Eigen::AngleAxisd(0.003 * step(rng), Vec3::UnitZ()).toRotationMatrix() * drift.R;
    }
    drift_max = std::max(drift_max, drift.p.norm());
    const Pose reported = drift * ps.camera_pose;
    std::vector<Surface> surfaces;
    seg.segment(cam, mm.data(), 0.001, reported.R.transpose() * Vec3::UnitZ(), &mult, surfaces);
    map.update(surfaces, reported, f);
    // Each tread keeps its id once it is in the map.
    for (const auto& t : treads) {
      const Vec3 c(0.5 * (t.x0 + t.x1), 0.5 * (t.y0 + t.y1), t.z);
      for (const MapSurface& m : map.world_surfaces()) {
        if ((m.centroid - c).norm() > 0.08) continue;
        if (!id_of.count(t.name)) id_of[t.name] = m.id;
        EXPECT_EQ(m.id, id_of[t.name]) << t.name << " at frame " << f;
      }
    }
  }
  EXPECT_GT(drift_max, 0.03) << "the drift must be large enough to matter";
  for (const auto& t : treads) {
    ASSERT_TRUE(id_of.count(t.name)) << t.name << " never mapped";
    const MapSurface* found = nullptr;
    const auto world = map.world_surfaces();
    for (const MapSurface& m : world)
      if (m.id == id_of[t.name]) found = &m;
    ASSERT_NE(found, nullptr);
    EXPECT_TRUE(found->complete) << t.name;
    double worst = 0;
    for (const Vec3& q : found->boundary) worst = std::max(worst, rectangle_edge_distance(q, t.x0, t.x1, t.y0, t.y1));
    std::printf("%s: id %lld, %d views, %zu boundary points, worst edge error %.1f mm, height %.1f mm off\n", t.name,
                static_cast<long long>(found->id), found->observations, found->boundary.size(), worst * 1e3,
                (found->centroid.z() - t.z) * 1e3);
    EXPECT_LT(worst, 0.01) << t.name;
    EXPECT_NEAR(found->centroid.z(), t.z, 0.01) << t.name;
  }
}

// Three drift walks (seeds of the random walk).
INSTANTIATE_TEST_SUITE_P(Seeds, SurfaceMapDrift, ::testing::Values(5u, 11u, 23u));

}  // namespace
}  // namespace mc
