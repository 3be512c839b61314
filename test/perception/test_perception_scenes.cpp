// Segmentation of camera frames of every scene of config/scenes, noise and distortion on, against
// the ground truth (Hoover's metric at T = 0.8, edge errors), and the CLAMS calibration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "mc/perception/surface_segmenter.hpp"
#include "perception_eval.hpp"
#include "perception_scene.hpp"

namespace mc {
namespace {

const std::string kConfig = MC_CONFIG_DIR;

const DepthMultipliers& multipliers() {
  static const DepthMultipliers m = test::learn_flat_floor_multipliers(kConfig, DepthSensorModel{});
  return m;
}

TEST(DepthCalibration, LearnsTheSimulatedDistortionWithinOnePercent) {
  const DepthSensorModel sensor;
  const DepthMultipliers& m = multipliers();
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  // Held-out frames of a scene the learner never saw: M(u, v, measured) * distortion(u, v, z) = 1
  // at every pixel that sees the scene (the true multiplier undoes the distortion).
  auto ps = test::PerceptionScene::load(kConfig, "stairs_building");
  double worst = 0, sum = 0;
  long n = 0;
  for (double pitch : {0.0, 0.4, -0.3}) {
    ps.pose_robot(Vec3::Zero(), pitch);
    DepthView view;
    DepthRenderer().render(cam, ps.camera_pose, ps.primitives, view);
    DepthSensorModel clean = sensor;
    clean.noise = false;
    clean.disparity_subpixel = 0;
    std::vector<uint16_t> mm;
    clean.apply(cam, view, 0, 0.0001, mm);
    for (int v = 0; v < cam.height; v += 3) {
      for (int u = 0; u < cam.width; u += 3) {
        const size_t i = static_cast<size_t>(v) * cam.width + u;
        if (!mm[i]) continue;
        const double z = view.depth[i], measured = mm[i] * 1e-4;
        const double e = std::fabs(m.multiplier(u, v, measured) * sensor.distortion_factor(cam, u, v, z) - 1);
        worst = std::max(worst, e);
        sum += e;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 50000);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(sum / n, 0.002);
}

// RMS distance of the ground's points from their best plane, seen from the start of `scene`.
double ground_flatness(const std::string& scene, const DepthMultipliers* mult, bool distortion = true) {
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  auto ps = test::PerceptionScene::load(kConfig, scene);
  DepthView view;
  DepthRenderer().render(cam, ps.camera_pose, ps.primitives, view);
  std::vector<uint16_t> mm;
  DepthSensorModel sensor;
  sensor.distortion = distortion;
  sensor.apply(cam, view, 77, 0.001, mm);
  Image<float> depth;
  depth.resize(cam.width, cam.height);
  for (size_t i = 0; i < mm.size(); ++i)
    depth.data[i] = view.label[i] == SurfaceLabel::make(0, 4) ? mm[i] * 0.001f : 0.0f;  // the ground's top face
  if (mult) undistort_depth(*mult, depth);
  OrganizedCloud cloud;
  back_project(cam, depth, cloud);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  long n = 0;
  for (size_t i = 0; i < depth.size(); ++i) {
    if (depth.data[i] <= 0) continue;
    const Eigen::Vector3d p(cloud.x.data[i], cloud.y.data[i], cloud.z.data[i]);
    mean += p;
    scatter += p * p.transpose();
    ++n;
  }
  mean /= n;
  const Eigen::Matrix3d cov = scatter / n - mean * mean.transpose();
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0));
}

TEST(DepthCalibration, UndistortedPlanesAreFlatter) {
  for (const char* scene : {"flat", "stairs_paper"}) {
    const double before = ground_flatness(scene, nullptr), after = ground_flatness(scene, &multipliers());
    const double floor = ground_flatness(scene, nullptr, false);  // noise and quantisation alone
    std::printf("%s: ground plane residual RMS %.2f mm distorted, %.2f mm undistorted, %.2f mm without distortion\n",
                scene, before * 1e3, after * 1e3, floor * 1e3);
    // Undistortion removes the bending: what remains is the sensor's noise (within 5 %).
    EXPECT_LT(after, before) << scene;
    EXPECT_LT(after - floor, 0.2 * (before - floor)) << scene;
    EXPECT_LT(after, 1.05 * floor) << scene;
  }
}

TEST(DepthCalibration, TheDenseMultipliersAreTheModelsAtEveryPixelAndDepth) {
  // apply() (precomputed planes, blocks of one bin, two bins or more) against multiplier() at
  // every pixel of a frame whose depths cross the bin edges; and the counts overload against
  // converting first.
  const DepthMultipliers& m = multipliers();
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, test::kXtionHfov);
  auto ps = test::PerceptionScene::load(kConfig, "stairs_building");
  ps.pose_robot(Vec3::Zero(), 0.2);
  DepthView view;
  DepthRenderer().render(cam, ps.camera_pose, ps.primitives, view);
  std::vector<uint16_t> mm;
  DepthSensorModel().apply(cam, view, 3, 0.001, mm);
  Image<float> converted, fused;
  converted.resize(cam.width, cam.height);
  for (size_t i = 0; i < mm.size(); ++i) converted.data[i] = static_cast<float>(mm[i]) * 0.001f;
  const Image<float> measured = converted;
  m.apply(converted);
  m.apply(mm.data(), 0.001, fused);
  ASSERT_EQ(fused.width, cam.width);
  EXPECT_EQ(fused.data, converted.data);  // the same operations: bit for bit
  int crossing = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const float z = measured(u, v);
      if (z <= 0) {
        EXPECT_EQ(converted(u, v), 0.0f);
        continue;
      }
      crossing += std::fabs(z - 1.5f) < 0.05f || std::fabs(z - 2.5f) < 0.05f;
      // float planes against the double model: a few parts in 10^7
      ASSERT_NEAR(converted(u, v), z * m.multiplier(u, v, z), 1e-6 * z) << u << ", " << v;
    }
  EXPECT_GT(crossing, 1000) << "the frame crosses the bin edges at 1.5 and 2.5 m";
  Image<float> small;
  small.resize(320, 240);
  EXPECT_THROW(m.apply(small), std::invalid_argument);
}

TEST(DepthCalibration, SurvivesASaveAndLoad) {
  const std::string path = testing::TempDir() + "/multipliers.txt";
  multipliers().save(path, "test");
  const DepthMultipliers back = DepthMultipliers::load(path);
  for (double u : {0.0, 100.5, 639.0})
    for (double z : {0.6, 2.0, 4.4}) EXPECT_NEAR(back.multiplier(u, 200, z), multipliers().multiplier(u, 200, z), 1e-8);
  EXPECT_THROW(DepthMultipliers::load(testing::TempDir() + "/none.txt"), std::runtime_error);
}

TEST(Segmentation, FindsTheSupportSurfacesOfEveryScene) {
  const auto scores = test::score_scenes(kConfig, DepthSensorModel{}, &multipliers());
  int gt = 0, correct = 0;
  std::vector<double> edges;
  for (const auto& s : scores) {
    gt += s.hoover.ground_truth;
    correct += s.hoover.correct;
    edges.insert(edges.end(), s.edge_errors.begin(), s.edge_errors.end());
    std::printf("%-16s %-30s truth %d machine %d correct %d over %d under %d missed %d noise %d\n", s.scene.c_str(),
                s.view.c_str(), s.hoover.ground_truth, s.hoover.machine, s.hoover.correct, s.hoover.over,
                s.hoover.under, s.hoover.missed, s.hoover.noise);
    for (const auto& f : s.failures) std::printf("  FAILED %s\n", f.c_str());
  }
  ASSERT_GT(gt, 60);
  ASSERT_GT(edges.size(), 10000u);
  std::sort(edges.begin(), edges.end());
  const double p95 = edges[edges.size() * 95 / 100];
  std::printf("correct %d of %d support planes (%.1f %%), edge error median %.1f mm, p95 %.1f mm\n", correct, gt,
              100.0 * correct / gt, 1e3 * edges[edges.size() / 2], 1e3 * p95);
  EXPECT_GE(correct, 0.95 * gt);
  EXPECT_LE(p95, 0.010);
}

}  // namespace
}  // namespace mc
