// The simulated camera: exact depth of known geometry, labels, and each term of the sensor model.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/depth_sensor_model.hpp"

namespace mc {
namespace {

// A camera at height h looking straight down (optical z = world -z, optical x = world x).
Pose looking_down(double h) {
  Pose p;
  p.R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  p.p = Vec3(0, 0, h);
  return p;
}

RenderPrimitive box(const Vec3& centre, const Vec3& size, int id) {
  RenderPrimitive b;
  b.pose.p = centre;
  b.size = size;
  b.id = id;
  return b;
}

TEST(DepthRenderer, GroundSeenFromAboveHasTheAnalyticDepthEverywhere) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  DepthRenderer r;
  DepthView view;
  // A ground box much larger than the view: its top face at z = 0, camera 1.5 m above.
  r.render(cam, looking_down(1.5), {box(Vec3(0, 0, -0.05), Vec3(20, 20, 0.1), 3)}, view);
  for (size_t i = 0; i < view.depth.size(); ++i) {
    ASSERT_NEAR(view.depth[i], 1.5, 1e-5);
    ASSERT_EQ(view.label[i], SurfaceLabel::make(3, 4));  // +z face
    const int u = static_cast<int>(i) % cam.width, v = static_cast<int>(i) / cam.width;
    const double rx = (u - cam.cx) / cam.fx, ry = (v - cam.cy) / cam.fy;
    ASSERT_NEAR(view.cos_incidence[i], 1.0 / std::sqrt(1 + rx * rx + ry * ry), 1e-5);
  }
}

TEST(DepthRenderer, TiltedPlaneAndOcclusionAreExact) {
  const PinholeCamera cam = PinholeCamera::from_fov(80, 60, 1.0);
  DepthRenderer r;
  DepthView view;
  // A box on the ground in the centre of the view: its top at 0.3 m, the ground around it at 0.
  const auto ground = box(Vec3(0, 0, -0.05), Vec3(20, 20, 0.1), 0);
  const auto block = box(Vec3(0, 0, 0.15), Vec3(0.4, 0.4, 0.3), 1);
  r.render(cam, looking_down(2.0), {ground, block}, view);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const size_t i = static_cast<size_t>(v) * cam.width + u;
      // The ray through (u, v) meets the top of the block at z = 1.7 (optical) when its footprint
      // lies within +-0.2 m.
      const double x = (u - cam.cx) / cam.fx * 1.7, y = (v - cam.cy) / cam.fy * 1.7;
      if (std::fabs(x) < 0.199 && std::fabs(y) < 0.199) {
        EXPECT_NEAR(view.depth[i], 1.7, 1e-5);
        EXPECT_EQ(view.label[i], SurfaceLabel::make(1, 4));
      } else if (std::fabs(x) > 0.201 || std::fabs(y) > 0.201) {
        EXPECT_GT(view.depth[i], 1.7 - 1e-5);  // a side face or the ground, never nearer
      }
    }
  }
  // Turned by 30 deg about x, a plane 2 m in front: depth z(v) = d / (cos a + sin a * ry) for the
  // plane n = (0, sin a, cos a)... checked through a box face far larger than the view.
  const double a = 0.5236;
  Pose cam_pose;  // optical frame = world frame
  RenderPrimitive wall = box(Vec3(0, 0, 2.0 + 0.05), Vec3(10, 10, 0.1), 2);
  wall.pose.R = Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
  wall.pose.p = Vec3(0, 0, 2.0) + wall.pose.R * Vec3(0, 0, 0.05);
  r.render(cam, cam_pose, {wall}, view);
  const Vec3 n = wall.pose.R.col(2);
  for (int v = 0; v < cam.height; v += 7) {
    for (int u = 0; u < cam.width; u += 5) {
      const Vec3 ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double expected = n.dot(Vec3(0, 0, 2.0)) / n.dot(ray);
      EXPECT_NEAR(view.depth[static_cast<size_t>(v) * cam.width + u], expected, 2e-5 * expected);
    }
  }
}

TEST(DepthRenderer, CylinderAndSphereAreWithinTheirFacetError) {
  const PinholeCamera cam = PinholeCamera::from_fov(120, 90, 0.6);
  DepthRenderer r;
  DepthView view;
  RenderPrimitive cyl;
  cyl.type = RenderPrimitive::Type::kCylinder;
  cyl.pose.R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();  // axis along world x
  cyl.pose.p = Vec3(0, 0, 0);
  cyl.size = Vec3(0.1, 0.1, 2.0);
  cyl.id = 5;
  RenderPrimitive sph;
  sph.type = RenderPrimitive::Type::kSphere;
  sph.pose.p = Vec3(0.0, 0.25, 0);
  sph.size = Vec3::Constant(0.08);
  sph.id = 6;
  r.render(cam, looking_down(1.0), {cyl, sph}, view);
  const double cyl_err = 0.1 * (1 - std::cos(M_PI / 32)), sph_err = 0.08 * (1 - std::cos(M_PI / 8));
  int cyl_px = 0, sph_px = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const size_t i = static_cast<size_t>(v) * cam.width + u;
      if (view.label[i] < 0) continue;
      const Vec3 ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Vec3 p = looking_down(1.0) * (ray * view.depth[i]);  // world point
      if (SurfaceLabel::id(view.label[i]) == 5) {
        ++cyl_px;
        EXPECT_LE(std::hypot(p.y(), p.z()), 0.1 + 1e-6);
        EXPECT_GE(std::hypot(p.y(), p.z()), 0.1 - cyl_err - 1e-4);
      } else {
        ++sph_px;
        const double rr = (p - sph.pose.p).norm();
        EXPECT_LE(rr, 0.08 + 1e-6);
        EXPECT_GE(rr, 0.08 - sph_err - 1e-4);
      }
    }
  }
  EXPECT_GT(cyl_px, 100);
  EXPECT_GT(sph_px, 50);
}

TEST(DepthRenderer, ShapesBehindTheCameraAreClippedNotWrapped) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  DepthRenderer r;
  DepthView view;
  Pose forward;  // optical axis = world +z, a box entirely behind it
  r.render(cam, forward, {box(Vec3(0, 0, -2.0), Vec3(1, 1, 1), 0)}, view);
  EXPECT_EQ(std::count(view.label.begin(), view.label.end(), SurfaceLabel::kNoSurface),
            static_cast<long>(view.label.size()));
}

DepthView flat_wall(const PinholeCamera& cam, double z) {
  DepthView v;
  v.resize(cam.width, cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const size_t i = static_cast<size_t>(y) * cam.width + x;
      v.depth[i] = static_cast<float>(z);
      v.label[i] = 0;
      v.cos_incidence[i] = 1.0f;
    }
  return v;
}

TEST(DepthSensorModel, AxialNoiseFollowsTheModelAndIsDeterministic) {
  const PinholeCamera cam = PinholeCamera::from_fov(160, 120, 1.0);
  DepthSensorModel m;
  m.distortion = false;
  m.disparity_subpixel = 0;  // noise alone
  for (double z : {0.8, 1.5, 2.5, 3.5}) {
    const DepthView wall = flat_wall(cam, z);
    std::vector<uint16_t> a, b, c;
    m.apply(cam, wall, 7, 0.0001, a);
    m.apply(cam, wall, 7, 0.0001, b);
    m.apply(cam, wall, 8, 0.0001, c);
    EXPECT_EQ(a, b) << "same seed and frame, same image";
    EXPECT_NE(a, c) << "another frame, other noise";
    double s = 0, s2 = 0;
    for (uint16_t d : a) s += d * 1e-4, s2 += d * 1e-4 * d * 1e-4;
    const double n = static_cast<double>(a.size()), mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
    const double expected = m.axial_sigma(z, 0.0);
    // 19200 samples: the standard deviation's standard error is sd / sqrt(2 n), 0.5 %; the 4096
    // quantiles of the table truncate the tails at 3.5 sigma (0.1 % less spread).
    EXPECT_NEAR(sd, expected, 0.03 * expected) << "z " << z;
    EXPECT_NEAR(mean, z, 4 * expected / std::sqrt(n) + 1e-4);
  }
}

TEST(DepthSensorModel, DisparityQuantisationRangeAndGrazingAngles) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  DepthSensorModel m;
  m.noise = false;
  m.distortion = false;
  const double bfq = m.baseline * m.disparity_focal * m.disparity_subpixel;
  for (double z : {0.7, 1.3, 2.2, 3.1, 4.2}) {
    std::vector<uint16_t> out;
    m.apply(cam, flat_wall(cam, z), 0, 0.0001, out);
    const double expected = bfq / std::round(bfq / z);  // the nearest disparity level
    EXPECT_NEAR(out[100] * 1e-4, expected, 1e-4) << z;
    // The level spacing is z^2 / (b f q): about 2.9 mm at 1 m, 4.6 cm at 4 m (Khoshelham 2012).
    EXPECT_LE(std::fabs(expected - z), 0.5 * z * z / bfq * 1.01);
  }
  std::vector<uint16_t> out;
  m.apply(cam, flat_wall(cam, 0.3), 0, 0.001, out);
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), static_cast<long>(out.size())) << "nearer than min_range";
  m.apply(cam, flat_wall(cam, 5.0), 0, 0.001, out);
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), static_cast<long>(out.size())) << "beyond max_range";
  DepthView grazing = flat_wall(cam, 2.0);
  std::fill(grazing.cos_incidence.begin(), grazing.cos_incidence.end(), static_cast<float>(std::cos(1.45)));
  m.apply(cam, grazing, 0, 0.001, out);
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), static_cast<long>(out.size())) << "beyond max_incidence";
}

TEST(DepthSensorModel, DistortionBendsAPlaneAwayTowardsTheCorners) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  DepthSensorModel m;
  m.noise = false;
  m.disparity_subpixel = 0;
  std::vector<uint16_t> out;
  m.apply(cam, flat_wall(cam, 3.0), 0, 0.0001, out);
  const double centre = out[24 * 64 + 32] * 1e-4, corner = out[0] * 1e-4;
  EXPECT_NEAR(centre, 3.0 * m.distortion_factor(cam, 32, 24, 3.0), 1e-4);
  EXPECT_NEAR(corner, 3.0 * m.distortion_factor(cam, 0, 0, 3.0), 1e-4);
  // rho^2 = ((u - cx) / (w/2))^2 / 2 + ((v - cy) / (h/2))^2 / 2, k0 + k1 z = 0.024 at 3 m.
  EXPECT_NEAR(m.distortion_factor(cam, 0, 0, 3.0), 1 + 0.024 * 0.5 * (std::pow(31.5 / 32, 2) + std::pow(23.5 / 24, 2)),
              1e-9);
  EXPECT_GT(corner - centre, 0.05);
}

TEST(DepthSensorModel, EdgesLoseReturnsOnTheFarSide) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  DepthView v = flat_wall(cam, 3.0);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 32; ++x) v.depth[static_cast<size_t>(y) * 64 + x] = 1.5f;  // a nearer left half
  DepthSensorModel m;
  m.edge_dropout = 1.0;
  std::vector<uint16_t> out;
  m.apply(cam, v, 0, 0.001, out);
  for (int y = 0; y < 48; ++y) {
    EXPECT_EQ(out[static_cast<size_t>(y) * 64 + 32], 0) << "far side of the edge";
    EXPECT_GT(out[static_cast<size_t>(y) * 64 + 31], 0) << "near side keeps its return";
  }
  m.edge_jump = -1;
  EXPECT_NE(m.check(), "");
}

}  // namespace
}  // namespace mc
