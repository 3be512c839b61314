// depth_image_t, surface_map_t and obstacle_map_t <-> mc_perception: round trips, both pixel
// encodings, and the reasons a broken image is refused.
#include <gtest/gtest.h>

#include <random>

#include "mc/convert/perception.hpp"

namespace mc {
namespace {

std::vector<uint16_t> random_depth(const PinholeCamera& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint16_t> d(static_cast<size_t>(c.pixels()));
  for (size_t i = 0; i < d.size(); ++i) d[i] = (i % 7 == 0) ? 0 : static_cast<uint16_t>(500 + rng() % 4000);
  return d;
}

TEST(PerceptionMessages, DepthImagesRoundTripRawAndZlib) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  const std::vector<uint16_t> depth = random_depth(cam, 3);
  for (bool zlib : {false, true}) {
    depth_image_t m;
    convert::to_msg(cam, depth, 0.001, zlib, m);
    EXPECT_EQ(m.encoding, zlib ? depth_image_t::ENCODING_ZLIB_U16 : depth_image_t::ENCODING_RAW_U16);
    EXPECT_EQ(m.size, static_cast<int32_t>(m.data.size()));
    PinholeCamera back;
    std::vector<uint16_t> out;
    ASSERT_EQ(convert::from_msg(m, back, out), "");
    EXPECT_EQ(out, depth);
    EXPECT_EQ(back.width, cam.width);
    EXPECT_DOUBLE_EQ(back.fx, cam.fx);
  }
}

TEST(PerceptionMessages, BrokenImagesAreRefusedWithTheReason) {
  const PinholeCamera cam = PinholeCamera::from_fov(64, 48, 1.0);
  const std::vector<uint16_t> depth = random_depth(cam, 4);
  depth_image_t raw, z;
  convert::to_msg(cam, depth, 0.001, false, raw);
  convert::to_msg(cam, depth, 0.001, true, z);
  PinholeCamera c;
  std::vector<uint16_t> out;
  auto reason = [&](depth_image_t m) { return convert::from_msg(m, c, out); };
  depth_image_t m = raw;
  m.data.resize(100);
  EXPECT_NE(reason(m).find("100 bytes of pixels for 64x48 (expected 6144)"), std::string::npos) << reason(m);
  m = z;
  m.data.resize(m.data.size() / 2);
  EXPECT_NE(reason(m).find("zlib"), std::string::npos) << reason(m);
  m = z;
  m.height = 96;  // the stream holds half the pixels the header says
  EXPECT_NE(reason(m).find("zlib stream holds 6144 bytes for 64x96"), std::string::npos) << reason(m);
  m = raw;
  m.fx = -1;
  EXPECT_NE(reason(m).find("camera"), std::string::npos) << reason(m);
  m = raw;
  m.depth_unit = 0;
  EXPECT_NE(reason(m).find("depth_unit"), std::string::npos) << reason(m);
  m = raw;
  m.encoding = 5;
  EXPECT_NE(reason(m).find("unknown encoding 5"), std::string::npos) << reason(m);
}

TEST(PerceptionMessages, SurfaceMapsRoundTrip) {
  MapSurface s;
  s.id = 42;
  s.centroid = Vec3(0.5, -0.1, 0.15);
  s.normal = Vec3(0, 0.1, 1).normalized();
  s.boundary = {Vec3(0.4, -0.2, 0.15), Vec3(0.6, -0.2, 0.15), Vec3(0.6, 0.0, 0.15)};
  s.area = 0.02;
  s.observations = 7;
  s.last_seen_utime = 123;
  const surface_map_t m = convert::to_msg({s}, 99);
  ASSERT_EQ(m.num_surfaces, 1);
  EXPECT_EQ(m.surfaces[0].num_points, 3);
  const std::vector<MapSurface> back = convert::from_msg(m);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].id, 42);
  EXPECT_EQ(back[0].observations, 7);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(back[0].boundary[k], s.boundary[k]);
  EXPECT_EQ(back[0].normal, s.normal);
}

}  // namespace
}  // namespace mc
