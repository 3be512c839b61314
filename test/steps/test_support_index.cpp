// has_support() (Sec. III-B): the footprint's four corners inside one surface, against an
// independent winding-number test on random soles; convex surfaces (tested by half planes),
// an L-shaped landing and a clockwise polygon (by the crossing number), a tilted surface and
// a sole under another surface.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mc/steps/support_index.hpp"
#include "winding_number.hpp"

namespace mc {
namespace {

constexpr double kPi = 3.14159265358979323846;

StepSurface polygon(int64_t id, std::vector<Vec3> points) {
  StepSurface s;
  s.id = id;
  s.polygon = std::move(points);
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : s.polygon) c += p;
  s.centroid = c / static_cast<double>(s.polygon.size());
  return s;
}

using test::winding_inside;

// Random soles over the surface's box: has_support() says yes exactly when all four corners are
// inside by the winding number (soles within 1e-9 m of an edge left out: either answer is right).
void agrees_with_winding(const StepSurface& s, int trials) {
  const SupportIndex index({s}, 0.3);
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  const double a = 0.5 * foot.length + foot.margin, b = 0.5 * foot.width + foot.margin;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-0.3, 1.6), uy(-0.3, 1.6), uyaw(-kPi, kPi);
  int yes = 0, no = 0;
  for (int t = 0; t < trials; ++t) {
    const double x = ux(rng), y = uy(rng), yaw = uyaw(rng), c = std::cos(yaw), sn = std::sin(yaw);
    bool all = true, near_edge = false;
    for (int q = 0; q < 4; ++q) {
      const double dx = (q & 1) ? a : -a, dy = (q & 2) ? b : -b;
      const double cx = x + c * dx - sn * dy, cy = y + sn * dx + c * dy;
      all &= winding_inside(s.polygon, cx, cy);
      for (double ex : {-1e-9, 1e-9})
        for (double ey : {-1e-9, 1e-9})
          near_edge |= winding_inside(s.polygon, cx + ex, cy + ey) != winding_inside(s.polygon, cx, cy);
    }
    if (near_edge) continue;
    Placement p;
    const bool got = index.has_support(x, y, yaw, -1, 1, foot, p);
    EXPECT_EQ(got, all) << "sole at (" << x << ", " << y << ") yaw " << yaw << " on surface " << s.id;
    if (got) {
      EXPECT_EQ(p.surface_id, s.id);
    }
    (got ? yes : no)++;
  }
  EXPECT_GT(yes, trials / 20) << "the test places soles on the surface";
  EXPECT_GT(no, trials / 20);
}

TEST(SupportIndex, AConvexTreadAgreesWithTheWindingNumber) {
  agrees_with_winding(polygon(1, {{0, 0, 0}, {1.2, 0.1, 0}, {1.1, 0.9, 0}, {0.1, 0.7, 0}}), 4000);
}

TEST(SupportIndex, AnLShapedLandingAgreesWithTheWindingNumber) {
  // Not convex: a sole in the L's notch is not on it although its box holds it.
  const StepSurface l = polygon(2, {{0, 0, 0}, {1.4, 0, 0}, {1.4, 0.4, 0}, {0.4, 0.4, 0}, {0.4, 1.4, 0}, {0, 1.4, 0}});
  agrees_with_winding(l, 4000);
  const SupportIndex index({l}, 0.3);
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  Placement p;
  EXPECT_FALSE(index.has_support(0.9, 0.9, 0.0, -1, 1, foot, p)) << "in the notch";
  EXPECT_TRUE(index.has_support(0.9, 0.2, 0.0, -1, 1, foot, p)) << "on the long leg";
}

TEST(SupportIndex, AClockwisePolygonIsStillTestedRight) {
  agrees_with_winding(polygon(3, {{0.1, 0.7, 0}, {1.1, 0.9, 0}, {1.2, 0.1, 0}, {0, 0, 0}}), 2000);
}

TEST(SupportIndex, TheSoleFollowsATiltedSurfaceAndIsNotPlacedUnderAnother) {
  const double pitch = 0.2;
  StepSurface ramp = polygon(4, {{0, 0, 0}, {1, 0, std::tan(pitch)}, {1, 1, std::tan(pitch)}, {0, 1, 0}});
  ramp.normal = Vec3(-std::sin(pitch), 0, std::cos(pitch));
  const StepSurface lid = polygon(5, {{0.6, 0.6, 0.9}, {0.9, 0.6, 0.9}, {0.9, 0.9, 0.9}, {0.6, 0.9, 0.9}});
  const SupportIndex index({ramp, lid}, 0.3, 0.1, 1.0);
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  Placement p;
  ASSERT_TRUE(index.has_support(0.3, 0.3, 0.0, -1, 1, foot, p));
  EXPECT_NEAR((p.sole.R.col(2) - ramp.normal).norm(), 0, 1e-12) << "z along the normal";
  EXPECT_NEAR(p.sole.p.z(), 0.3 * std::tan(pitch), 1e-12);
  EXPECT_NEAR(p.sole.R.col(0).y(), 0, 1e-12) << "heading +x projected onto the plane";
  EXPECT_FALSE(index.has_support(0.75, 0.75, 0.0, -1, 0.5, foot, p)) << "under the lid, 0.75 m above";
}

// A sole on the ground before a step: its toe may not go under the tread's nose, nor come
// within the clearance of its riser (the foot's box would touch the step's solid).
TEST(SupportIndex, AToeStaysShortOfTheRiserByTheClearance) {
  const StepSurface ground = polygon(1, {{-1, -1, 0}, {2, -1, 0}, {2, 1, 0}, {-1, 1, 0}});
  const StepSurface tread = polygon(2, {{0.25, -0.5, 0.15}, {0.53, -0.5, 0.15}, {0.53, 0.5, 0.15}, {0.25, 0.5, 0.15}});
  const double clearance = 0.005;
  const SupportIndex index({ground, tread}, 0.3, 0.1, 1.0, clearance);
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  const double toe = 0.5 * foot.length + foot.margin;  // the footprint's half length, 0.1 m
  Placement p;
  // centres short of the riser (x = 0.25) by the toe, then by the clearance more
  EXPECT_FALSE(index.has_support(0.25 - toe + 0.01, 0.0, 0.0, -0.1, 0.1, foot, p)) << "toe under the nose";
  EXPECT_FALSE(index.has_support(0.25 - toe - clearance + 0.005, 0.0, 0.0, -0.1, 0.1, foot, p))
      << "toe within the clearance";
  ASSERT_TRUE(index.has_support(0.25 - toe - clearance - 0.005, 0.0, 0.0, -0.1, 0.1, foot, p));
  EXPECT_EQ(p.surface_id, 1);
  // turned 90 degrees, the sole's side is what approaches the riser
  const double side = 0.5 * foot.width + foot.margin;
  EXPECT_FALSE(index.has_support(0.25 - side - clearance + 0.005, 0.0, kPi / 2, -0.1, 0.1, foot, p));
  EXPECT_TRUE(index.has_support(0.25 - side - clearance - 0.005, 0.0, kPi / 2, -0.1, 0.1, foot, p));
}

// A block turned 45 degrees whose corner points into the sole's side, between its corners: no
// corner of the footprint is under it, and still the foot would stand in it.
TEST(SupportIndex, ATurnedBlockBetweenTheSolesCornersIsNoPlaceForIt) {
  const StepSurface ground = polygon(1, {{-1, -1, 0}, {2, -1, 0}, {2, 1, 0}, {-1, 1, 0}});
  const double h = 0.1;  // the block's half diagonal; its corner at y = y_corner
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  const double side = 0.5 * foot.width + foot.margin, clearance = 0.005;
  for (const double gap : {-0.01, 0.01}) {  // the corner 1 cm inside the grown footprint, or outside
    const double yc = side + clearance + gap;
    const StepSurface block = polygon(2, {{0, yc, 0.05}, {h, yc + h, 0.05}, {0, yc + 2 * h, 0.05}, {-h, yc + h, 0.05}});
    const SupportIndex index({ground, block}, 0.3, 0.1, 1.0, clearance);
    Placement p;
    EXPECT_EQ(index.has_support(0.0, 0.0, 0.0, -0.1, 0.1, foot, p), gap > 0) << "corner gap " << gap;
  }
}

// With a shin clearance, a riser taller than `above` keeps that much more room beyond the toe; a
// lower one (a step shorter than the shank's lowest point) keeps the toe clearance alone.
TEST(SupportIndex, ATallRiserKeepsTheShinClearanceBeyondTheToe) {
  const StepSurface ground = polygon(1, {{-1, -1, 0}, {2, -1, 0}, {2, 1, 0}, {-1, 1, 0}});
  const double clearance = 0.005, shin = 0.05;
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  const double toe = 0.5 * foot.length + foot.margin;
  for (const double rise : {0.15, 0.05}) {
    const StepSurface tread =
        polygon(2, {{0.25, -0.5, rise}, {0.53, -0.5, rise}, {0.53, 0.5, rise}, {0.25, 0.5, rise}});
    SupportIndex index({ground, tread}, 0.3, 0.1, 1.0, clearance);
    index.set_shin_clearance(shin, 0.09);
    Placement p;
    const bool tall = rise > 0.09;
    // within the shin clearance: refused before a tall riser only
    EXPECT_EQ(index.has_support(0.25 - toe - clearance - shin + 0.005, 0.0, 0.0, -0.1, 0.1, foot, p), !tall)
        << "rise " << rise;
    EXPECT_TRUE(index.has_support(0.25 - toe - clearance - shin - 0.005, 0.0, 0.0, -0.1, 0.1, foot, p))
        << "rise " << rise;
    // the toe clearance holds for both
    EXPECT_FALSE(index.has_support(0.25 - toe - clearance + 0.003, 0.0, 0.0, -0.1, 0.1, foot, p)) << "rise " << rise;
  }
}

// A perceived tread whose boundary has corner points 2 cm before its riser (depth noise at the
// stair's sides): contact_planner's solid of it (support_solid.hpp, the smallest rectangle
// around the boundary) has its riser face there across the whole width, so a toe must keep the
// clearance from that face, not from the polygon's edge in front of the sole.
TEST(SupportIndex, AToeStaysShortOfTheSolidThatCornerPointsWiden) {
  const StepSurface ground = polygon(1, {{-1, -1, 0}, {2, -1, 0}, {2, 1, 0}, {-1, 1, 0}});
  const StepSurface tread = polygon(2, {{0.23, -0.5, 0.15},
                                        {0.25, -0.45, 0.15},
                                        {0.25, 0.45, 0.15},
                                        {0.23, 0.5, 0.15},
                                        {0.53, 0.5, 0.15},
                                        {0.53, -0.5, 0.15}});
  const double clearance = 0.005;
  const SupportIndex index({ground, tread}, 0.3, 0.1, 1.0, clearance);
  Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  const double toe = 0.5 * foot.length + foot.margin;
  Placement p;
  ASSERT_TRUE(index.inside(1, 0.24, 0.0) == false);  // the polygon's edge in front of the sole is at 0.25
  EXPECT_FALSE(index.has_support(0.25 - toe - clearance - 0.005, 0.0, 0.0, -0.1, 0.1, foot, p))
      << "clear of the polygon, within the clearance of the solid's face at 0.23";
  EXPECT_TRUE(index.has_support(0.23 - toe - clearance - 0.005, 0.0, 0.0, -0.1, 0.1, foot, p));
}

}  // namespace
}  // namespace mc
