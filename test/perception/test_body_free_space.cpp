// The robot's body as free space (body_free_space.hpp): a perceived tread whose fused nosing
// reaches 25 mm over the toe standing in front of its riser (the building stairs' tread 2 as the
// e2e run mapped it: x from 0.505, the riser at 0.53) is cut back to the toe along its whole
// front edge, and neither the tread the foot stands on nor a surface above the body changes.
#include <gtest/gtest.h>

#include "mc/perception/body_free_space.hpp"

namespace mc {
namespace {

MapSurface rectangle(double x0, double x1, double y0, double y1, double z) {
  MapSurface s;
  s.centroid = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
  s.normal = Vec3::UnitZ();
  const int n = 40;  // points along each side, counter-clockwise from above
  for (int k = 0; k < n; ++k) s.boundary.emplace_back(x0 + (x1 - x0) * k / n, y0, z);
  for (int k = 0; k < n; ++k) s.boundary.emplace_back(x1, y0 + (y1 - y0) * k / n, z);
  for (int k = 0; k < n; ++k) s.boundary.emplace_back(x1 - (x1 - x0) * k / n, y1, z);
  for (int k = 0; k < n; ++k) s.boundary.emplace_back(x0, y1 - (y1 - y0) * k / n, z);
  s.area = (x1 - x0) * (y1 - y0);
  return s;
}

RenderPrimitive box(const Vec3& centre, const Vec3& size) {
  RenderPrimitive p;
  p.type = RenderPrimitive::Type::kBox;
  p.pose.p = centre;
  p.size = size;
  return p;
}

double min_x_over(const MapSurface& s, double y0, double y1) {
  double x = 1e9;
  for (const Vec3& p : s.boundary)
    if (p.y() > y0 && p.y() < y1) x = std::min(x, p.x());
  return x;
}

TEST(BodyFreeSpace, ATreadReachingOverTheToeIsCutBackToIt) {
  // tread 1 at 0.15 m (x 0.25-0.53), the perceived tread 2 at 0.30 m reaching back to 0.505
  std::vector<MapSurface> map = {rectangle(0.25, 0.53, -0.5, 0.5, 0.15), rectangle(0.505, 0.825, -0.5, 0.5, 0.30)};
  const std::vector<MapSurface> before = map;
  // the left foot on tread 1, its toe at x = 0.52 (a 0.22 x 0.1 x 0.07 m foot box), the shank
  // above it; the torso far above tread 2
  const std::vector<RenderPrimitive> body = {box(Vec3(0.41, 0.095, 0.185), Vec3(0.22, 0.10, 0.07)),
                                             box(Vec3(0.40, 0.095, 0.45), Vec3(0.08, 0.08, 0.5)),
                                             box(Vec3(0.45, 0.0, 1.2), Vec3(0.3, 0.4, 0.4))};
  BodyClipParams params;
  const int moved = clip_surfaces_to_body(map, body, params);
  EXPECT_GT(moved, 0);
  // tread 1 carries the foot: unchanged
  for (size_t i = 0; i < before[0].boundary.size(); ++i) EXPECT_EQ(map[0].boundary[i], before[0].boundary[i]);
  EXPECT_DOUBLE_EQ(map[0].area, before[0].area);
  // tread 2 ends at the toe and the margin along its whole front edge (the planners' box under
  // it is a rectangle), its other edges as they were
  const double toe = 0.41 + 0.11;
  EXPECT_NEAR(min_x_over(map[1], -0.5, 0.5), toe + params.margin, 1e-12);
  EXPECT_NEAR(min_x_over(map[1], -0.5, -0.3), toe + params.margin, 1e-12);
  for (size_t i = 0; i < map[1].boundary.size(); ++i) {
    EXPECT_DOUBLE_EQ(map[1].boundary[i].z(), 0.30);
    EXPECT_DOUBLE_EQ(map[1].boundary[i].y(), before[1].boundary[i].y());
    if (before[1].boundary[i].x() >= toe + params.margin) {
      EXPECT_EQ(map[1].boundary[i], before[1].boundary[i]);
    }
  }
  EXPECT_NEAR(map[1].area, (0.825 - toe - params.margin) * 1.0, 1e-9);
}

// A perceived map 1.6 degrees off put tread 1 23 mm above the sole standing on it: the tread
// the robot stands on is not cut away (a body part counts from `below` under the plane).
TEST(BodyFreeSpace, TheTreadUnderASoleIsKeptWhenTheMapStandsTooHigh) {
  std::vector<MapSurface> map = {rectangle(0.25, 0.53, -0.5, 0.5, 0.173)};
  const std::vector<MapSurface> before = map;
  EXPECT_EQ(clip_surfaces_to_body(map, {box(Vec3(0.41, 0.095, 0.185), Vec3(0.22, 0.10, 0.07))}), 0);
  EXPECT_DOUBLE_EQ(map[0].area, before[0].area);
}

TEST(BodyFreeSpace, ASurfaceAboveTheBodyOrTiltedPlanesKeepTheirHeights) {
  // a sloped surface (10 degrees about y) over a foot: points moved stay on its plane
  MapSurface ramp = rectangle(0.0, 1.0, -0.5, 0.5, 0.3);
  const double a = 10 * 3.14159265358979323846 / 180;
  ramp.normal = Vec3(-std::sin(a), 0, std::cos(a));
  for (Vec3& p : ramp.boundary) p.z() = 0.3 + std::tan(a) * (p.x() - 0.5);
  std::vector<MapSurface> map = {ramp};
  const int moved = clip_surfaces_to_body(map, {box(Vec3(0.1, 0.0, 0.05), Vec3(0.22, 1.2, 0.07))});
  EXPECT_GT(moved, 0);
  for (const Vec3& p : map[0].boundary) EXPECT_NEAR(p.z(), 0.3 + std::tan(a) * (p.x() - 0.5), 1e-12);
  // a body part that reaches up through the plane counts by its lowest point; one above does not
  std::vector<MapSurface> high = {rectangle(0.0, 1.0, -0.5, 0.5, 0.3)};
  EXPECT_EQ(clip_surfaces_to_body(high, {box(Vec3(0.5, 0.0, 0.5), Vec3(0.2, 0.2, 0.3))}), 0);
}

}  // namespace
}  // namespace mc
