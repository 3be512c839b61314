// The PCL baseline of bench_perception is set up right: on frames of the paper's stairs with the
// sensor's noise, it finds the floor and the three treads as planes, as close to them as one
// pixel's noise allows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "pcl_plane_baseline.hpp"
#include "perception_eval.hpp"
#include "perception_scene.hpp"

namespace mc {
namespace {

const std::string kConfig = MC_CONFIG_DIR;
constexpr double kDeg = 3.14159265358979323846 / 180;

// A support surface of config/scenes/stairs_paper.yaml: its top face and its height.
struct Tread {
  const char* shape;
  double x0, x1, y0, y1, z;
};
const Tread kTreads[] = {{"step_1", 0.25, 0.47, -0.35, 0.35, 0.05},
                         {"step_2", 0.47, 0.69, -0.35, 0.35, 0.10},
                         {"step_3", 0.69, 0.91, -0.35, 0.35, 0.15}};

// One pixel's depth noise at depth z and incidence theta: the axial noise and the disparity step
// (uniform, so step / sqrt 12) of the sensor model.
double pixel_sigma(const DepthSensorModel& s, double z, double incidence) {
  const double step = z * z / (s.baseline * s.disparity_focal * s.disparity_subpixel);
  return std::hypot(s.axial_sigma(z, incidence), step / std::sqrt(12.0));
}

struct Seen {  // what the camera sees of one surface
  int pixels = 0;
  double sigma = 0, depth = 0;  // the noise and depth of its farthest pixel
};

struct WorldPlane {
  Vec3 normal, centroid;  // world; the normal faces the camera (up, for a floor seen from above)
  double d = 0;           // normal . x + d = 0
  int inliers = 0;
  std::vector<Vec3> boundary;
  double height_at(double x, double y) const { return -(d + normal.x() * x + normal.y() * y) / normal.z(); }
};

void check_view(const Vec3& offset, double neck_pitch) {
  SCOPED_TRACE("view " + std::to_string(offset.x()) + " m forward, neck " + std::to_string(neck_pitch) + " rad");
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  auto ps = test::PerceptionScene::load(kConfig, "stairs_paper");
  ps.pose_robot(offset, neck_pitch);
  DepthView view;
  DepthRenderer().render(cam, ps.camera_pose, ps.primitives, view);
  // Noise, disparity steps and dropouts on. The smooth distortion is off: PCL has no calibration
  // step to remove it, and its bias (up to k1 z^2, 2.7 cm at 1.8 m in the image corners) would hide
  // setup errors of the same size.
  DepthSensorModel sensor;
  sensor.distortion = false;
  std::vector<uint16_t> mm;
  sensor.apply(cam, view, 7, 0.001, mm);

  // What the camera sees of the floor (index 0) and each tread.
  Seen seen[4];
  for (size_t i = 0; i < mm.size(); ++i) {
    if (!mm[i] || view.label[i] == SurfaceLabel::kNoSurface) continue;
    const int id = SurfaceLabel::id(view.label[i]);
    if (id >= test::kRobotId || SurfaceLabel::face(view.label[i]) != 4) continue;  // +z faces only
    const std::string& name = ps.scene.shapes[id].name;
    const int k = name == "ground" ? 0 : name == "step_1" ? 1 : name == "step_2" ? 2 : name == "step_3" ? 3 : -1;
    if (k < 0) continue;
    ++seen[k].pixels;
    seen[k].sigma = std::max(seen[k].sigma, pixel_sigma(sensor, view.depth[i], std::acos(view.cos_incidence[i])));
    seen[k].depth = std::max(seen[k].depth, static_cast<double>(view.depth[i]));
  }

  test::PclPlaneBaseline pcl;
  std::vector<test::PclPlane> planes;
  pcl.extract(cam, mm.data(), 0.001, planes);
  std::vector<WorldPlane> world;
  for (const auto& p : planes) {
    WorldPlane w;
    w.normal = ps.camera_pose.R * p.coefficients.head<3>();
    w.centroid = ps.camera_pose * p.centroid;
    w.d = p.coefficients(3) - w.normal.dot(ps.camera_pose.p);
    w.inliers = p.inliers;
    for (const Vec3& q : p.boundary) w.boundary.push_back(ps.camera_pose * q);
    std::printf(
        "  plane: normal %6.3f %6.3f %6.3f, centroid %6.3f %6.3f "
        "%6.3f, %d inliers, %zu contour points\n",
        w.normal.x(), w.normal.y(), w.normal.z(), w.centroid.x(), w.centroid.y(), w.centroid.z(), w.inliers,
        w.boundary.size());
    EXPECT_NEAR(w.normal.norm(), 1, 1e-6);
    EXPECT_LT(p.coefficients.head<3>().dot(p.centroid), 0) << "the normal faces the camera";
    world.push_back(w);
  }

  // Every horizontal plane is on the floor or a tread: its normal within PCL's angular threshold
  // (3 deg) of vertical, far above the tilt noise leaves a fit over thousands of pixels
  // (sigma / (extent sqrt N), below 0.1 deg); its height within 3 sigma of the truth, sigma the
  // noise of the surface's farthest pixel: a fit does much better than one pixel, a wrong setup
  // (units, intrinsics, a plane across a 5 cm step) far worse.
  const double max_tilt = 3 * kDeg;
  auto on = [](const Tread& t, const Vec3& c) { return c.x() > t.x0 && c.x() < t.x1 && c.y() > t.y0 && c.y() < t.y1; };
  int floor_inliers = 0;
  for (const WorldPlane& w : world) {
    if (w.normal.z() < std::cos(20 * kDeg)) continue;  // a riser, a post
    // The surface of nearest height its centroid is on (the floor's may lie under the stairs).
    int k = 0;
    const double h = w.height_at(w.centroid.x(), w.centroid.y());
    for (int t = 0; t < 3; ++t)
      if (on(kTreads[t], w.centroid) && std::fabs(h - kTreads[t].z) < std::fabs(h - (k ? kTreads[k - 1].z : 0.0)))
        k = t + 1;
    const double truth = k ? kTreads[k - 1].z : 0.0;
    const double tol = 3 * seen[k].sigma;
    EXPECT_LT(std::atan2(w.normal.head<2>().norm(), w.normal.z()), max_tilt) << (k ? kTreads[k - 1].shape : "ground");
    EXPECT_NEAR(h, truth, tol) << (k ? kTreads[k - 1].shape : "ground");
    EXPECT_FALSE(w.boundary.empty()) << "no contour";
    if (k == 0) floor_inliers += w.inliers;
  }
  // Each tread is one plane over most of what the camera sees of it (the refinement adds the riser
  // pixels within 2 cm z^2 of its plane, so it may count more); the floor may be several.
  EXPECT_GT(floor_inliers, seen[0].pixels / 2) << "ground";
  for (int t = 0; t < 3; ++t) {
    const Tread& tr = kTreads[t];
    int found = 0;
    for (const WorldPlane& w : world) {
      if (w.normal.z() < std::cos(20 * kDeg) || !on(tr, w.centroid) || std::fabs(w.centroid.z() - tr.z) > 0.025)
        continue;
      ++found;
      EXPECT_GT(w.inliers, seen[t + 1].pixels / 2) << tr.shape;
      EXPECT_NEAR(w.height_at(0.5 * (tr.x0 + tr.x1), 0), tr.z, 3 * seen[t + 1].sigma) << tr.shape << " at its centre";
      // Its contour is on the tread's edges (in x, y: riser pixels the refinement added lie on them
      // too), within 3 sigma along the ray and two pixels.
      const double margin = 3 * seen[t + 1].sigma + 2 * seen[t + 1].depth / cam.fx;
      double outside = 0;
      for (const Vec3& q : w.boundary)
        outside = std::max({outside, tr.x0 - q.x(), q.x() - tr.x1, tr.y0 - q.y(), q.y() - tr.y1});
      EXPECT_LT(outside, margin) << tr.shape;
      std::printf("  %s: contour at most %.1f mm outside the tread\n", tr.shape, 1e3 * outside);
    }
    EXPECT_EQ(found, 1) << tr.shape;
    std::printf("  %s: %d pixels seen, farthest pixel's sigma %.1f mm\n", tr.shape, seen[t + 1].pixels,
                1e3 * seen[t + 1].sigma);
  }
  std::printf("  ground: %d pixels seen, farthest pixel's sigma %.1f mm\n", seen[0].pixels, 1e3 * seen[0].sigma);
}

TEST(PclPlaneBaseline, FindsTheFloorAndTheTreadsOfThePaperStairs) {
  check_view(Vec3::Zero(), 0.3);
  check_view(Vec3(0.15, 0, 0), 0.15);
}

TEST(PclPlaneBaseline, RejectsABadCamera) {
  test::PclPlaneBaseline pcl;
  PinholeCamera cam;
  cam.fx = 0;
  std::vector<uint16_t> depth(static_cast<size_t>(cam.width) * cam.height, 1000);
  std::vector<test::PclPlane> planes;
  EXPECT_THROW(pcl.extract(cam, depth.data(), 0.001, planes), std::invalid_argument);
}

}  // namespace
}  // namespace mc
