#include "perception_eval.hpp"

#include <cstdio>

#include "mc/perception/depth_calibration.hpp"
#include "mc/perception/surface_segmenter.hpp"
#include "perception_scene.hpp"
#include "perception_truth.hpp"

namespace mc::test {

DepthMultipliers learn_flat_floor_multipliers(const std::string& config_dir, const DepthSensorModel& sensor,
                                              int frames_per_pose) {
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, kXtionHfov);
  DepthCalibration calibration(cam);
  PerceptionScene flat = PerceptionScene::load(config_dir, "flat");
  DepthRenderer renderer;
  DepthView view;
  std::vector<uint16_t> mm;
  uint64_t frame = 1000;
  for (double pitch = -0.5; pitch <= 0.9 + 1e-9; pitch += 0.1) {
    for (double crouch : {0.0, -0.3}) {
      flat.pose_robot(Vec3(0, 0, crouch), pitch);
      renderer.render(cam, flat.camera_pose, flat.primitives, view);
      for (int k = 0; k < frames_per_pose; ++k) {
        sensor.apply(cam, view, frame++, 0.001, mm);
        calibration.add(mm.data(), 0.001, flat.camera_pose, flat.primitives, kRobotId);
      }
    }
  }
  return calibration.result();
}

std::vector<ViewScore> score_scenes(const std::string& config_dir, const DepthSensorModel& sensor,
                                    const DepthMultipliers* multipliers, const SegmentationParams& params) {
  const PinholeCamera cam = PinholeCamera::from_fov(640, 480, kXtionHfov);
  SurfaceSegmenter seg(params);
  DepthRenderer renderer;
  std::vector<ViewScore> out;
  uint64_t frame = 0;
  struct Stance {
    const char* name;
    Vec3 offset;
    double neck_pitch;
  };
  const Stance stances[] = {{"start", Vec3::Zero(), 0.0},
                            {"0.15 m forward", Vec3(0.15, 0, 0), 0.0},
                            {"looking 0.3 rad further down", Vec3::Zero(), 0.3},
                            {"0.1 m left, 0.15 rad down", Vec3(0.05, 0.1, 0), 0.15}};
  for (const std::string& name : scene_names(config_dir)) {
    PerceptionScene ps = PerceptionScene::load(config_dir, name);
    for (const Stance& st : stances) {
      ps.pose_robot(st.offset, st.neck_pitch);
      DepthView view;
      renderer.render(cam, ps.camera_pose, ps.primitives, view);
      std::vector<uint16_t> mm;
      sensor.apply(cam, view, frame++, 0.001, mm);
      std::vector<Surface> surfaces;
      seg.segment(cam, mm.data(), 0.001, ps.camera_pose.R.transpose() * Vec3::UnitZ(), multipliers, surfaces);
      Image<uint8_t> returns;
      returns.resize(cam.width, cam.height);
      for (size_t i = 0; i < mm.size(); ++i) returns.data[i] = mm[i] > 0;
      const int min_pixels = static_cast<int>(params.min_cluster_fraction * cam.pixels());
      const TruthRegions truth = support_regions(ps.primitives, view, returns, params.max_tilt, min_pixels, kRobotId);
      std::vector<int32_t> machine;
      for (const Surface& s : surfaces) machine.push_back(s.label);
      ViewScore score;
      score.scene = name;
      score.view = st.name;
      score.hoover = hoover_score(truth.labels, truth.ids, seg.labels(), machine, returns, 0.8);
      for (size_t a = 0; a < truth.ids.size(); ++a) {
        const std::string shape = ps.scene.shapes[SurfaceLabel::id(truth.faces[a])].name;
        const int m = score.hoover.correct_pairs[a];
        if (m < 0) {
          score.failures.push_back(name + " (" + st.name + "): " + shape + " not correctly detected");
          continue;
        }
        for (const Surface& s : surfaces) {
          if (s.label != m) continue;
          const auto e = edge_errors(cam, ps.camera_pose, s, truth.faces[a], ps.primitives, view, returns);
          score.edge_errors.insert(score.edge_errors.end(), e.begin(), e.end());
        }
      }
      out.push_back(std::move(score));
    }
  }
  return out;
}

}  // namespace mc::test
