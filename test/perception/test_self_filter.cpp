// The robot's own body out of a depth image (self_filter.hpp): a foot seen on the floor loses
// every pixel, and the floor keeps its returns but for a rim of the padding and dilation.
#include <gtest/gtest.h>

#include "map_fixtures.hpp"
#include "mc/perception/self_filter.hpp"

namespace mc {
namespace {

TEST(SelfFilter, TheFootGoesTheFloorStays) {
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, 1.0123);
  const Pose camera = test::head_camera_at(0, 0, 0);  // 1.6 m up, 1 rad below the horizon
  RenderPrimitive floor, foot;
  floor.pose.p = Vec3(1.0, 0, -0.05), floor.size = Vec3(6, 6, 0.1), floor.id = 0;
  foot.pose.p = Vec3(0.75, 0.05, 0.03), foot.size = Vec3(0.2, 0.1, 0.06), foot.id = 1;
  DepthRenderer renderer;
  DepthView view;
  renderer.render(cam, camera, {floor, foot}, view);
  std::vector<uint16_t> mm(view.depth.size());
  int foot_pixels = 0;
  for (size_t i = 0; i < mm.size(); ++i) {
    mm[i] = static_cast<uint16_t>(view.depth[i] * 1000 + 0.5);
    foot_pixels += view.label[i] != SurfaceLabel::kNoSurface && SurfaceLabel::id(view.label[i]) == 1;
  }
  ASSERT_GT(foot_pixels, 1000) << "the foot is in view";
  RenderPrimitive padded = foot;
  padded.size += Vec3::Constant(2 * 0.03);
  SelfFilterParams params;
  params.dilate = 2;
  SelfFilter filter(params);
  std::vector<uint16_t> out = mm;
  const int removed = filter.apply(cam, camera, {padded}, 0.001, out.data());
  int foot_left = 0, floor_kept = 0, floor_total = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const bool on_foot = view.label[i] != SurfaceLabel::kNoSurface && SurfaceLabel::id(view.label[i]) == 1;
    foot_left += on_foot && out[i] != 0;
    if (!on_foot && mm[i] != 0) ++floor_total, floor_kept += out[i] != 0;
  }
  EXPECT_EQ(foot_left, 0);
  EXPECT_GE(removed, foot_pixels);
  // The rim: the padded box's silhouette beyond the foot's plus 2 px; well under 3x the foot.
  EXPECT_LT(removed, 3 * foot_pixels);
  EXPECT_GT(floor_kept, floor_total - 2 * foot_pixels);
  // Nothing of the robot in view: nothing removed.
  RenderPrimitive away = padded;
  away.pose.p = Vec3(-2, 0, 3);
  std::vector<uint16_t> again = mm;
  EXPECT_EQ(filter.apply(cam, camera, {away}, 0.001, again.data()), 0);
  EXPECT_EQ(again, mm);
}

}  // namespace
}  // namespace mc
