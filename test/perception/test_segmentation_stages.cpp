// Sec. II-A step by step on synthetic images with analytic answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/segmentation_metrics.hpp"
#include "mc/perception/self_filter.hpp"
#include "mc/perception/surface_segmenter.hpp"

namespace mc {
namespace {

RenderPrimitive box(const Vec3& centre, const Vec3& size, int id, const Mat3& R = Mat3::Identity()) {
  RenderPrimitive b;
  b.pose.R = R;
  b.pose.p = centre;
  b.size = size;
  b.id = id;
  return b;
}

// A camera 1.6 m above the ground at x = 0, looking along +x and pitched down by `pitch`.
Pose head_camera(double pitch) {
  // optical z = forward-down, x = right (-y world), y = down
  const Vec3 fwd(std::cos(pitch), 0, -std::sin(pitch));
  const Vec3 right(0, -1, 0);
  Pose p;
  p.R.col(0) = right;
  p.R.col(2) = fwd;
  p.R.col(1) = fwd.cross(right);
  p.p = Vec3(0, 0, 1.6);
  return p;
}

struct Frame {
  PinholeCamera cam = PinholeCamera::from_fov(640, 480, 58.0 * M_PI / 180);
  Pose pose;
  DepthView truth;
  std::vector<uint16_t> depth;  // counts of `unit`
  double unit = 0.001;
  Vec3 up() const { return pose.R.transpose() * Vec3::UnitZ(); }
};

Frame render(const std::vector<RenderPrimitive>& prims, const Pose& pose, bool noisy, double unit = 0.001) {
  Frame f;
  f.pose = pose;
  DepthRenderer().render(f.cam, pose, prims, f.truth);
  DepthSensorModel m;
  m.distortion = false;
  m.noise = noisy;
  if (!noisy) m.disparity_subpixel = 0;
  m.apply(f.cam, f.truth, 0, unit, f.depth);
  f.unit = unit;
  return f;
}

const RenderPrimitive kGround = box(Vec3(0, 0, -0.05), Vec3(20, 20, 0.1), 0);

// The surfaces the default segmenter finds in a frame.
std::vector<Surface> segmented(const Frame& f) {
  std::vector<Surface> s;
  SurfaceSegmenter().segment(f.cam, f.depth.data(), f.unit, f.up(), nullptr, s);
  return s;
}

// The defaults (normals of the analysis image, half the resolution) and the paper's full
// resolution (its 7 x 7 box, offset 3).
SegmentationParams full_resolution() {
  SegmentationParams p;
  p.analysis_scale = 1;
  p.normal_window = 7;
  p.normal_offset = 3;
  return p;
}

TEST(Normals, OfATiltedPlaneAreWithinAFractionOfADegree) {
  // A ramp tilted by 0.3 rad about y filling the view.
  const Mat3 R = Eigen::AngleAxisd(-0.3, Vec3::UnitY()).toRotationMatrix();
  // Depth in 0.1 mm counts: rounding to 1 mm leaves terraces that tilt normals by up to
  // 0.5 mm / (2 * normal_offset pixels) ~ 1 deg at 2 m.
  const Frame f = render({box(Vec3(1.5, 0, -0.05), Vec3(20, 20, 0.1), 0, R)}, head_camera(1.0), false, 0.0001);
  for (const SegmentationParams& p : {SegmentationParams{}, full_resolution()}) {
    SurfaceSegmenter seg(p);
    std::vector<Surface> s;
    seg.segment(f.cam, f.depth.data(), f.unit, f.up(), nullptr, s);
    const Vec3 n_true = f.pose.R.transpose() * R.col(2);
    std::vector<double> err;
    const NormalImage& N = seg.normals();
    ASSERT_EQ(N.scale(), p.analysis_scale);
    ASSERT_EQ(N.valid.width, f.cam.width / p.analysis_scale);
    for (size_t i = 0; i < N.valid.size(); ++i)
      if (N.valid.data[i])
        err.push_back(std::acos(std::min(1.0, Vec3(N.nx.data[i], N.ny.data[i], N.nz.data[i]).dot(n_true))));
    ASSERT_GT(err.size(), 0.9 * N.valid.size()) << "scale " << p.analysis_scale;
    std::sort(err.begin(), err.end());
    // 0.05 mm rounding over tangents of 6-8 pixels (1.5-3 cm): a few thousandths of a radian.
    EXPECT_LT(err[err.size() / 2], 0.002) << "scale " << p.analysis_scale;
    EXPECT_LT(err[err.size() * 99 / 100], 0.005) << "scale " << p.analysis_scale;
    ASSERT_EQ(s.size(), 1u);
    EXPECT_LT(std::acos(s[0].normal.dot(n_true)), 0.002);
  }
}

TEST(AnalysisImage, ItsCameraSeesTheBlockCentresAlongTheSameRays) {
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, 1.0);
  PinholeCamera off = cam;
  off.cx = 300.25, off.cy = 250.75, off.fy = 1.02 * cam.fx;
  for (const PinholeCamera& c : {cam, off})
    for (int s : {2, 4}) {
      const PinholeCamera d = c.downsampled(s);
      EXPECT_EQ(d.width, c.width / s);
      EXPECT_EQ(d.height, c.height / s);
      for (int i : {0, 7, d.width - 1}) {
        const double centre = s * i + 0.5 * (s - 1);  // of block i in full pixels
        EXPECT_NEAR((i - d.cx) / d.fx, (centre - c.cx) / c.fx, 1e-12);
        EXPECT_NEAR((i - d.cy) / d.fy, (centre - c.cy) / c.fy, 1e-12);
      }
    }
}

TEST(AnalysisImage, BlocksAcrossADepthEdgeOrAHoleHaveNoDepth) {
  // 8 x 4 pixels: columns 0-2 at 1 m, 3-7 at 1.5 m (an edge inside block 1), a hole at (6, 2).
  Image<float> depth;
  depth.resize(8, 4);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 8; ++u) depth(u, v) = u < 3 ? 1.0f : 1.5f;
  depth(6, 2) = 0;
  depth(0, 0) = 1.004f;  // noise within flood_depth_a + flood_depth_b z^2 = 1 cm
  const SegmentationParams p;
  Image<float> half;
  downsample_depth(depth, 2, p, half);
  ASSERT_EQ(half.width, 4);
  ASSERT_EQ(half.height, 2);
  EXPECT_FLOAT_EQ(half(0, 0), (1.004f + 3.0f) / 4);
  EXPECT_EQ(half(1, 0), 0.0f);  // 1 m and 1.5 m
  EXPECT_FLOAT_EQ(half(2, 0), 1.5f);
  EXPECT_EQ(half(3, 1), 0.0f);  // the hole
  EXPECT_FLOAT_EQ(half(2, 1), 1.5f);
  // Back to the full image: a block's label on its pixels that have a return.
  Image<int32_t> coarse, labels;
  coarse.resize(4, 2, 0);
  coarse(3, 1) = 5;
  coarse(0, 0) = 2;
  upsample_labels(coarse, 2, depth, labels);
  EXPECT_EQ(labels(0, 0), 2);
  EXPECT_EQ(labels(1, 1), 2);
  EXPECT_EQ(labels(7, 3), 5);
  EXPECT_EQ(labels(6, 2), 0) << "no return";
  EXPECT_EQ(labels(2, 0), 0);
}

TEST(FloodFill, SplitsAStepIntoTreadAndGroundAndDropsTheRiser) {
  // A 0.15 m step 1 m ahead: the tread, the riser facing the camera, the ground.
  const auto step = box(Vec3(1.3, 0, 0.075), Vec3(0.5, 1.2, 0.15), 1);
  const Frame f = render({kGround, step}, head_camera(0.9), true);
  SurfaceSegmenter seg;
  std::vector<Surface> s;
  seg.segment(f.cam, f.depth.data(), 0.001, f.up(), nullptr, s);
  // Clusters of interest: the tread (z = 0.15) and the ground (z = 0), one each; the riser is
  // vertical and not among them.
  std::vector<double> heights;
  for (const Surface& x : s) heights.push_back((f.pose * x.centroid).z());
  std::sort(heights.begin(), heights.end());
  ASSERT_EQ(heights.size(), 2u);
  EXPECT_NEAR(heights[0], 0.0, 0.005);
  EXPECT_NEAR(heights[1], 0.15, 0.005);
  // The riser's pixels (label +x face... facing the camera is -x) belong to neither.
  const int32_t riser = SurfaceLabel::make(1, 1);
  int riser_px = 0, riser_in = 0;
  std::set<int> surface_labels;
  for (const Surface& x : s) surface_labels.insert(x.label);
  for (size_t i = 0; i < f.truth.label.size(); ++i) {
    if (f.truth.label[i] != riser || !f.depth[i]) continue;
    ++riser_px;
    riser_in += surface_labels.count(seg.labels().data[i]) > 0;
  }
  ASSERT_GT(riser_px, 2000);
  // Region growing takes the riser's pixels within its tolerance of the tread's plane (below the
  // edge) and of the ground's (above the floor), no more: 2 tol / 0.15 m of it, plus a margin.
  const SegmentationParams p;
  const double z = (f.pose.inverse() * Vec3(1.05, 0, 0.075)).z();
  const double tol = std::min(p.grow_a + p.grow_b * z * z, p.grow_max);
  EXPECT_LT(riser_in, (2 * tol / 0.15 + 0.05) * riser_px);
}

// Steps 1-3 of a frame by hand (depth in metres, the cloud, normals at the params' resolution),
// for the tests that spoil normals before the flood fill.
struct Stages {
  Image<float> depth;
  OrganizedCloud cloud;
  NormalImage normals;
  Stages(const Frame& f, const SegmentationParams& p) {
    depth.resize(f.cam.width, f.cam.height);
    for (size_t i = 0; i < depth.size(); ++i) depth.data[i] = f.depth[i] * 0.001f;
    back_project(f.cam, depth, cloud);
    estimate_normals(f.cam, depth, p, normals);
  }
};

TEST(RegionGrowing, FillsAHoleTheFloodFillLeft) {
  const Frame f = render({kGround}, head_camera(1.0), false);
  SegmentationParams p;
  Stages st(f, p);
  const Image<float>& depth = st.depth;
  const OrganizedCloud& cloud = st.cloud;
  NormalImage& normals = st.normals;
  // Spoil the normals in a disc (what noise does): the flood fill cannot enter it.
  const int cu = 320, cv = 240, r = 30;
  int hole = 0;
  for (int v = cv - r; v <= cv + r; ++v)
    for (int u = cu - r; u <= cu + r; ++u)
      if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) normals.valid(u, v) = 0, ++hole;
  Image<int32_t> labels;
  std::vector<int> counts;
  std::vector<Vec3> means;
  flood_fill_labels(depth, normals, p, labels, counts, means);
  const std::vector<int> interest = clusters_of_interest(counts, means, f.cam.pixels(), f.up(), p);
  ASSERT_EQ(interest.size(), 1u);
  EXPECT_EQ(labels(cu, cv), 0);
  const std::vector<Cluster> grown = grow_regions(cloud, normals, interest, p, f.up(), labels);
  int filled = 0;
  for (int v = cv - r; v <= cv + r; ++v)
    for (int u = cu - r; u <= cu + r; ++u)
      if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) filled += labels(u, v) == interest[0];
  EXPECT_EQ(filled, hole);
  EXPECT_EQ(grown[0].count, f.cam.pixels());
  EXPECT_NEAR(grown[0].plane.n.dot(f.up()), 1.0, 1e-4);
}

TEST(RegionGrowing, MeasuringTheAnalysisImagesRunsGivesTheSameClusters) {
  // A noisy step: the clusters measured on the full label image and on the runs of the analysis
  // image it was upsampled from grow into the same labels, with the same statistics.
  const auto step = box(Vec3(1.3, 0, 0.075), Vec3(0.5, 1.2, 0.15), 1);
  const Frame f = render({kGround, step}, head_camera(0.9), true);
  SurfaceSegmenter seg;
  std::vector<Surface> s;
  seg.segment(f.cam, f.depth.data(), f.unit, f.up(), nullptr, s);
  ASSERT_GE(seg.clusters().size(), 2u);
  Image<int32_t> a, b;
  upsample_labels(seg.flood_labels(), 2, seg.depth(), a);
  b = a;
  const SegmentationParams p;
  const std::vector<Cluster> by_pixels = grow_regions(seg.cloud(), seg.normals(), seg.clusters(), p, f.up(), a);
  const std::vector<Cluster> by_blocks =
      grow_regions(seg.cloud(), seg.normals(), seg.clusters(), p, f.up(), seg.flood_labels(), 2, b);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.data, seg.labels().data) << "as the segmenter grew them";
  ASSERT_EQ(by_pixels.size(), by_blocks.size());
  for (size_t c = 0; c < by_pixels.size(); ++c) {
    const Cluster &x = by_pixels[c], &y = by_blocks[c];
    EXPECT_EQ(x.count, y.count);
    EXPECT_EQ(x.u0, y.u0);
    EXPECT_EQ(x.u1, y.u1);
    EXPECT_EQ(x.v0, y.v0);
    EXPECT_EQ(x.v1, y.v1);
    EXPECT_NEAR(x.plane.n.dot(y.plane.n), 1.0, 1e-12);
    EXPECT_NEAR(x.plane.d, y.plane.d, 1e-9);
    EXPECT_NEAR((x.sum / x.weight - y.sum / y.weight).norm(), 0.0, 1e-9);  // the same sums, another order
  }
}

// Step 5b on a label image with analytic planes: a 40 x 20 image, cluster 1 in the left half,
// cluster 2 in the right (columns from `split`), both facing the camera 1.5 m away.
struct TwoPieces {
  Image<int32_t> labels;
  std::vector<Cluster> clusters;
  TwoPieces(int split, const Plane& right_plane) {
    labels.resize(40, 20);
    for (int v = 0; v < 20; ++v)
      for (int u = 0; u < 40; ++u) labels(u, v) = u < 20 ? 1 : u >= split ? 2 : 0;
    clusters = {piece(1, 0, 19, Plane{Vec3(0, 0, -1), -1.5}), piece(2, split, 39, right_plane)};
  }
  static Cluster piece(int label, int u0, int u1, const Plane& plane) {
    Cluster c;
    c.label = label, c.plane = plane, c.u0 = u0, c.u1 = u1, c.v0 = 0, c.v1 = 19;
    c.count = (u1 - u0 + 1) * 20;
    // a centroid on its plane, beside the image's centre: 0.2 m to the side
    const Vec3 at(label == 1 ? -0.2 : 0.2, 0, 1.5);
    const Vec3 on = at - (plane.n.dot(at) - plane.d) * plane.n;
    c.weight = c.count, c.sum = c.weight * on;
    return c;
  }
};

TEST(RegionMerging, TouchingPiecesOfOnePlaneBecomeOneCluster) {
  TwoPieces t(20, Plane{Vec3(0, 0, -1), -1.5});
  const SegmentationParams p;
  EXPECT_EQ(merge_coplanar_clusters(t.clusters, p, t.labels), 1);
  ASSERT_EQ(t.clusters.size(), 1u);
  EXPECT_EQ(t.clusters[0].label, 1);
  EXPECT_EQ(t.clusters[0].count, 800);
  EXPECT_EQ(t.clusters[0].u1, 39);
  for (int32_t l : t.labels.data) EXPECT_EQ(l, 1);
  EXPECT_NEAR((t.clusters[0].sum / t.clusters[0].weight - Vec3(0, 0, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(t.clusters[0].plane.n.dot(Vec3(0, 0, -1)), 1.0, 1e-12);
}

TEST(RegionMerging, KeepsApartAnotherPlaneOrAPieceThatDoesNotTouch) {
  const SegmentationParams p;
  // 3 cm behind: a step's tread and the one beyond it (more than grow_max away)
  TwoPieces behind(20, Plane{Vec3(0, 0, -1), -1.53});
  // tilted by 1.5 merge_angle about the image's vertical axis through the image's centre: each
  // centroid within the tolerance of the other's plane (0.2 m x 0.075 = 15 mm of 19.5), the
  // normals not within merge_angle
  const double a = 1.5 * p.merge_angle;
  const Vec3 n(-std::sin(a), 0, -std::cos(a));
  TwoPieces tilted(20, Plane{n, n.dot(Vec3(0, 0, 1.5))});
  // the same plane, but a column of unlabelled pixels between them
  TwoPieces apart(21, Plane{Vec3(0, 0, -1), -1.5});
  for (TwoPieces* t : {&behind, &tilted, &apart}) {
    const Image<int32_t> before = t->labels;
    EXPECT_EQ(merge_coplanar_clusters(t->clusters, p, t->labels), 0);
    EXPECT_EQ(t->clusters.size(), 2u);
    EXPECT_EQ(t->labels.data, before.data);
  }
}

TEST(Boundary, OfABlockTopIsItsRectangle) {
  // A 0.4 x 0.3 m block top 0.1 m high, 1.1 m ahead, well inside the view.
  const auto block = box(Vec3(1.1, 0.05, 0.05), Vec3(0.4, 0.3, 0.1), 1);
  const Frame f = render({kGround, block}, head_camera(1.0), true);
  SurfaceSegmenter seg;
  std::vector<Surface> s;
  seg.segment(f.cam, f.depth.data(), 0.001, f.up(), nullptr, s);
  const Surface* top = nullptr;
  for (const Surface& x : s)
    if ((f.pose * x.centroid).z() > 0.05) top = &x;
  ASSERT_NE(top, nullptr);
  EXPECT_FALSE(top->touches_image_border);
  const std::vector<Vec3> corners = {{0.9, -0.1, 0.1}, {1.3, -0.1, 0.1}, {1.3, 0.2, 0.1}, {0.9, 0.2, 0.1}};
  // Four corners, counter-clockwise from above, each within 1 cm of a true corner.
  ASSERT_EQ(top->polygon.size(), 4u);
  double turn = 0;
  for (size_t k = 0; k < 4; ++k) {
    const Vec3 a = f.pose * top->polygon[k], b = f.pose * top->polygon[(k + 1) % 4];
    turn += a.x() * b.y() - b.x() * a.y();
    double best = 1e9;
    for (const Vec3& c : corners) best = std::min(best, (a - c).norm());
    EXPECT_LT(best, 0.01) << "corner " << k;
  }
  EXPECT_GT(turn, 0) << "counter-clockwise seen from above";
  EXPECT_NEAR(top->area, 0.12, 0.006);
  EXPECT_NEAR((f.pose * top->centroid - Vec3(1.1, 0.05, 0.1)).norm(), 0.0, 0.005);
}

// The floor in front of a step whose riser rises across the view: the floor's boundary runs along
// the riser's foot. The band around that corner has no normals here (as at the image border, or
// where noise spoils them): the flood fill leaves it and region growing takes back the riser's
// lowest pixels, which lie up to the growing tolerance (2.8 cm) above the floor. Their rays meet
// the floor's plane behind the riser; they must keep their own positions.
TEST(Boundary, AFloorEndsAtTheFootOfARiserRisingFromIt) {
  const auto step = box(Vec3(1.2, 0, 0.075), Vec3(0.4, 20, 0.15), 1);  // riser at x = 1.0
  const Frame f = render({kGround, step}, head_camera(1.0), false);
  const SegmentationParams p = full_resolution();
  Stages st(f, p);
  const Image<float>& depth = st.depth;
  const OrganizedCloud& cloud = st.cloud;
  NormalImage& normals = st.normals;
  int spoilt = 0;
  for (int v = 0; v < f.cam.height; ++v)
    for (int u = 0; u < f.cam.width; ++u) {
      const size_t i = static_cast<size_t>(v) * f.cam.width + u;
      const Vec3 w = f.pose * Vec3(cloud.x.data[i], cloud.y.data[i], cloud.z.data[i]);
      if (w.x() > 0.96 && w.x() < 1.01 && w.z() < 0.04) normals.valid(u, v) = 0, ++spoilt;
    }
  ASSERT_GT(spoilt, 1000);
  Image<int32_t> labels;
  std::vector<int> counts;
  std::vector<Vec3> means;
  flood_fill_labels(depth, normals, p, labels, counts, means);
  const std::vector<int> interest = clusters_of_interest(counts, means, f.cam.pixels(), f.up(), p);
  const std::vector<Cluster> grown = grow_regions(cloud, normals, interest, p, f.up(), labels);
  std::vector<Surface> s;
  extract_surfaces(f.cam, cloud, normals, labels, grown, p, s);
  const Surface* floor = nullptr;
  for (const Surface& x : s)
    if (std::fabs((f.pose * x.centroid).z()) < 0.02) floor = &x;
  ASSERT_NE(floor, nullptr);
  double beyond = -1;  // [m] the farthest a boundary point along the riser lies past it
  int along = 0;
  for (const Vec3& q : floor->boundary_points) {
    const Vec3 w = f.pose * q;
    if (std::fabs(w.y()) > 0.25 || std::fabs(w.x() - 1.0) > 0.1) continue;
    ++along;
    beyond = std::max(beyond, w.x() - 1.0);
  }
  ASSERT_GT(along, 50) << "the floor's boundary runs along the riser";
  // A ray at 58 degrees below the horizon meets the floor 0.62 h behind a riser point at height
  // h; boundary_a (6 mm) of height is what may still take the intersection.
  EXPECT_LT(beyond, 0.62 * p.boundary_a + 0.001);
}

// The block top of the test above with a post in front of it, between it and the camera: the top
// is still found, but its boundary runs along the nearer post, so it is not seen whole; without
// the post, and for the ground around it, nothing is hidden by a nearer surface.
TEST(Boundary, ASurfaceBehindANearerOneIsOccludedAndTheWholeOneIsNot) {
  const auto block = box(Vec3(1.1, 0.05, 0.05), Vec3(0.4, 0.3, 0.1), 1);
  const auto post = box(Vec3(0.75, 0.17, 0.4), Vec3(0.04, 0.04, 0.8), 2);  // before the block, over its left part
  for (const bool with_post : {false, true}) {
    std::vector<RenderPrimitive> prims{kGround, block};
    if (with_post) prims.push_back(post);
    const Frame f = render(prims, head_camera(1.0), true);
    const std::vector<Surface> s = segmented(f);
    const Surface* top = nullptr;
    for (const Surface& x : s)
      if ((f.pose * x.centroid).z() > 0.05 && (f.pose * x.centroid).z() < 0.2) top = &x;  // not the post's top
    ASSERT_NE(top, nullptr) << (with_post ? "with" : "without") << " the post";
    EXPECT_FALSE(top->touches_image_border);
    EXPECT_EQ(top->occluded, with_post);
    EXPECT_EQ(top->whole(), !with_post);
  }
}

// The robot's silhouette: a surface whose boundary runs along it is partly hidden by the robot.
TEST(Boundary, ASurfaceAlongTheRobotsSilhouetteIsOccluded) {
  const auto block = box(Vec3(1.1, 0.05, 0.05), Vec3(0.4, 0.3, 0.1), 1);
  const Frame f = render({kGround, block}, head_camera(1.0), true);
  std::vector<Surface> s = segmented(f);
  ASSERT_FALSE(s.empty());
  const int w = f.cam.width, h = f.cam.height;
  std::vector<uint8_t> silhouette(static_cast<size_t>(w) * h, 0);
  std::vector<Surface> untouched = s;
  mark_occluded_by(silhouette, w, h, 2, 0.05, untouched);
  for (const Surface& x : untouched) EXPECT_FALSE(x.occluded) << "an empty silhouette hides nothing";
  // the silhouette over a fifth of the first surface's boundary pixels
  Surface& first = s.front();
  for (size_t k = 0; k < first.boundary_pixels.size() / 5; ++k) {
    const uint32_t px = first.boundary_pixels[k];
    silhouette[static_cast<size_t>(px >> 16) * w + (px & 0xffff)] = 1;
  }
  mark_occluded_by(silhouette, w, h, 2, 0.05, s);
  EXPECT_TRUE(s.front().occluded);
}

TEST(SurfaceSegmenter, RefusesBadInputWithTheReason) {
  SurfaceSegmenter seg;
  std::vector<Surface> s;
  std::vector<uint16_t> d(640 * 480, 1000);
  PinholeCamera cam;
  cam.fx = std::nan("");
  try {
    seg.segment(cam, d.data(), 0.001, Vec3::UnitZ(), nullptr, s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("focal"), std::string::npos) << e.what();
  }
  EXPECT_THROW(seg.segment(PinholeCamera(), d.data(), 0.001, Vec3(0, 0, 2), nullptr, s), std::invalid_argument);
  SegmentationParams bad;
  bad.normal_window = 4;
  EXPECT_THROW(SurfaceSegmenter{bad}, std::invalid_argument);
  bad = {};
  bad.analysis_scale = 3;  // not a power of two: NormalImage::at shifts
  EXPECT_THROW(SurfaceSegmenter{bad}, std::invalid_argument);
}

TEST(HooverScore, CountsEachKindOfOutcome) {
  // Ground truth: four regions in columns 0-9, 10-19, 20-29, 30-39; machine: region 1 exact,
  // region 2 in two halves (over), regions 3 and 4 as one (under), plus noise in another area.
  Image<int32_t> truth, machine;
  truth.resize(50, 10, 0);
  machine.resize(50, 10, 0);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 50; ++u) {
      truth(u, v) = u < 40 ? u / 10 + 1 : 0;
      machine(u, v) = u < 10 ? 11 : u < 15 ? 12 : u < 20 ? 13 : u < 40 ? 14 : 15;
    }
  Image<uint8_t> all;
  const HooverScore s = hoover_score(truth, {1, 2, 3, 4}, machine, {11, 12, 13, 14, 15}, all, 0.8);
  EXPECT_EQ(s.correct, 1);
  EXPECT_EQ(s.over, 1);
  EXPECT_EQ(s.under, 1);
  EXPECT_EQ(s.missed, 0);
  EXPECT_EQ(s.noise, 1);
  EXPECT_EQ(s.correct_pairs[0], 11);
  // A region only 70 % covered is missed at T = 0.8.
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 10; ++u) machine(u, v) = 0;
  EXPECT_EQ(hoover_score(truth, {1}, machine, {11}, all, 0.8).missed, 1);
}

}  // namespace
}  // namespace mc
