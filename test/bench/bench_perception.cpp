// Perception (Sec. II) on 640 x 480 frames of the simulated Xtion, noise and distortion on, one
// thread (OpenCV's included). BENCH:
//  - a frame through SurfaceSegmenter::segment (CLAMS multipliers learned beforehand), median and
//    p95 and each step's median, and PCL's organized plane extraction (pcl_plane_baseline.hpp) on
//    the same frames; the same with every step at full resolution (analysis_scale 1);
//  - Hoover's correct detections and the edge errors over every scene (perception_eval.hpp), with
//    the defaults and at full resolution;
//  - SurfaceMap::update of a frame seeing 10 surfaces of a 60-surface map from a pose 3 cm and
//    0.03 rad off (the alignment runs);
//  - the simulated camera: rendering (scene and robot) and the sensor model of one frame.
// Frames: several stances and neck angles on three scenes, rendered before the timed loops.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "map_fixtures.hpp"
#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/surface_map.hpp"
#include "mc/perception/surface_segmenter.hpp"
#include "pcl_plane_baseline.hpp"
#include "perception_eval.hpp"
#include "perception_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mc::Pose;
using mc::Vec3;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

void require(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "bench_perception: %s\n", what.c_str());
  std::exit(1);
}

struct Frame {
  std::string name;
  std::vector<uint16_t> mm;
  Vec3 up;  // against gravity, optical frame
};

// Frames of three scenes from stances around the start, the neck nodding and turning; the
// simulated camera's time per frame into `sim_ms`.
std::vector<Frame> render_frames(const std::string& cfg, const mc::PinholeCamera& cam,
                                 const mc::DepthSensorModel& sensor, std::vector<double>& sim_ms) {
  struct Stance {
    Vec3 offset;
    double pitch, yaw;
  };
  const Stance stances[] = {{Vec3::Zero(), 0.0, 0.0},         {Vec3::Zero(), 0.15, 0.0},
                            {Vec3::Zero(), 0.3, 0.0},         {Vec3::Zero(), 0.4, 0.0},
                            {Vec3(0.1, 0, 0), 0.15, 0.0},     {Vec3(0.1, 0, 0), 0.3, 0.1},
                            {Vec3(0.05, 0.1, 0), 0.2, -0.1},  {Vec3(0.05, -0.1, 0), 0.25, 0.15},
                            {Vec3(0.15, 0.05, 0), 0.35, 0.0}, {Vec3(-0.05, 0, 0), 0.1, -0.15}};
  mc::DepthRenderer renderer;
  mc::DepthView view;
  std::vector<uint16_t> mm;
  std::vector<Frame> frames;
  uint64_t n = 0;
  for (const char* scene : {"stairs_paper", "stairs_building", "stepping_stones"}) {
    auto ps = mc::test::PerceptionScene::load(cfg, scene);
    for (const Stance& s : stances) {
      ps.pose_robot(s.offset, s.pitch, s.yaw);
      for (int k = 0; k < 2; ++k) {  // two frames of their own noise per stance
        Frame f;
        f.name = std::string(scene) + " frame " + std::to_string(n);
        f.up = ps.camera_pose.R.transpose() * Vec3::UnitZ();
        // Into one buffer, as camera_sim renders (a fresh image would time its page faults too).
        const auto t0 = Clock::now();
        renderer.render(cam, ps.camera_pose, ps.primitives, view);
        const double render_ms = ms_since(t0);
        sensor.apply(cam, view, n++, 0.001, mm);
        sim_ms.push_back(ms_since(t0));
        if (std::getenv("MC_BENCH_VERBOSE"))
          std::fprintf(stderr, "camera_sim: render %.3f ms, sensor model %.3f ms\n", render_ms,
                       sim_ms.back() - render_ms);
        f.mm = mm;
        frames.push_back(std::move(f));
      }
    }
  }
  return frames;
}

using mc::test::horizontal_rectangle;
Pose camera_at(double x, double y, double yaw) {
  return mc::test::head_camera_at(x, y, yaw);
}

// Tiles of 0.3 m on a 0.5 m grid, 10 along x by 6 along y, heights 0-0.25 m.
std::vector<mc::Surface> tiles(const Pose& world_T_camera, int i0, int i1, int j0, int j1) {
  std::vector<mc::Surface> out;
  for (int i = i0; i < i1; ++i)
    for (int j = j0; j < j1; ++j) {
      const double x = 0.5 + 0.5 * i, y = -1.25 + 0.5 * j, z = 0.05 * ((i + 2 * j) % 6);
      out.push_back(horizontal_rectangle(x - 0.15, x + 0.15, y - 0.15, y + 0.15, z, world_T_camera));
    }
  return out;
}

double map_update_median_ms() {
  // the pose below is deliberately centimetres off: an odometry allowed that error (drift_floor),
  // so that the timed update aligns, the work it measures
  mc::SurfaceMapParams poor_odometry;
  poor_odometry.drift_floor = 0.2;
  poor_odometry.odometry_noise_position = 0.05;  // per frame: the filter's prediction counts for little
  poor_odometry.odometry_noise_rotation = 0.05;
  mc::SurfaceMap base(poor_odometry);
  const Pose p0 = camera_at(0, 0, 0);
  base.update(tiles(p0, 0, 10, 0, 6), p0, 0);
  require(base.surfaces().size() >= 50, "the map holds " + std::to_string(base.surfaces().size()) + " surfaces");
  // The robot moved 0.2 m forward; its pose estimate says 3 cm more, 1 cm aside and 0.03 rad of yaw.
  const Pose truth = camera_at(0.2, 0, 0), reported = camera_at(0.23, 0.01, 0.03);
  const std::vector<mc::Surface> seen = tiles(truth, 1, 6, 2, 4);
  std::vector<double> ms;
  for (int r = 0; r < 300; ++r) {
    mc::SurfaceMap map = base;
    const auto t0 = Clock::now();
    const mc::MapUpdate u = map.update(seen, reported, 1);
    ms.push_back(ms_since(t0));
    require(u.aligned, "the frame was not aligned: " + u.note);
    require(u.matched > 3, "only " + std::to_string(u.matched) + " matches");
    require((map.world_T_camera().p - truth.p).norm() < 1e-3, "the alignment missed the true pose");
    if (r == 0 && std::getenv("MC_BENCH_VERBOSE"))
      std::fprintf(stderr, "map update: %d observed, %d matched, %d rounds, %d directions observed, %.2g m off\n",
                   u.observed, u.matched, u.iterations, u.observed_directions,
                   (map.world_T_camera().p - truth.p).norm());
  }
  return quantile(ms, 0.5);
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  const std::string cfg = MC_CONFIG_DIR;
  const mc::PinholeCamera cam = mc::PinholeCamera::from_fov(640, 480, mc::test::kXtionHfov);
  const mc::DepthSensorModel sensor;  // noise and distortion on
  const mc::DepthMultipliers mult = mc::test::learn_flat_floor_multipliers(cfg, sensor);

  std::vector<double> sim_ms;
  const std::vector<Frame> frames = render_frames(cfg, cam, sensor, sim_ms);
  require(frames.size() >= 60, "only " + std::to_string(frames.size()) + " frames");

  mc::SurfaceSegmenter seg;
  // Every step at the frame's resolution (the defaults run normals and flood fill at half): the
  // figure without that choice, timed on the same frames.
  mc::SegmentationParams full;
  full.analysis_scale = 1;
  full.normal_window = 7;
  full.normal_offset = 3;
  full.flood_angle = 0.10;
  mc::SurfaceSegmenter seg_full(full);
  mc::test::PclPlaneBaseline pcl;
  std::vector<mc::Surface> surfaces;
  std::vector<mc::test::PclPlane> planes;
  seg.segment(cam, frames[0].mm.data(), 0.001, frames[0].up, &mult, surfaces);  // warm up
  pcl.extract(cam, frames[0].mm.data(), 0.001, planes);
  std::vector<double> ours, theirs, ours_full;
  std::vector<mc::SegmentationTimes> stages;
  size_t pcl_planes = 0;
  for (int pass = 0; pass < 4; ++pass) {
    for (const Frame& f : frames) {
      auto t0 = Clock::now();
      seg.segment(cam, f.mm.data(), 0.001, f.up, &mult, surfaces);
      ours.push_back(ms_since(t0));
      stages.push_back(seg.times());
      t0 = Clock::now();
      pcl.extract(cam, f.mm.data(), 0.001, planes);
      theirs.push_back(ms_since(t0));
      if (pass == 1) {  // one pass is plenty for a median
        std::vector<mc::Surface> full_surfaces;
        t0 = Clock::now();
        seg_full.segment(cam, f.mm.data(), 0.001, f.up, &mult, full_surfaces);
        ours_full.push_back(ms_since(t0));
      }
      if (pass) continue;
      if (std::getenv("MC_BENCH_VERBOSE"))
        std::fprintf(stderr, "%s: %zu surfaces in %.1f ms, PCL %zu planes in %.1f ms\n", f.name.c_str(),
                     surfaces.size(), ours.back(), planes.size(), theirs.back());
      require(surfaces.size() > 3, f.name + ": " + std::to_string(surfaces.size()) + " surfaces found");
      // With the neck turned PCL may join two treads through the riser between them (its normals,
      // smoothed over more than the riser's height in the image, turn by less than 3 deg per
      // pixel there): a few frames give it 2 or 3 planes.
      require(planes.size() > 1, f.name + ": PCL found " + std::to_string(planes.size()) + " planes");
      pcl_planes += planes.size();
    }
  }
  require(pcl_planes > 3 * frames.size(),
          "PCL found " + std::to_string(pcl_planes) + " planes in " + std::to_string(frames.size()) + " frames");
  const double our_median = quantile(ours, 0.5), pcl_median = quantile(theirs, 0.5);
  std::printf("BENCH perception_frame_640x480_median %.3f ms\n", our_median);
  std::printf("BENCH perception_frame_640x480_p95 %.3f ms\n", quantile(ours, 0.95));
  // Where the frame's time goes: each step's median.
  auto stage = [&](const char* name, double mc::SegmentationTimes::*field) {
    std::vector<double> v;
    for (const auto& st : stages) v.push_back(st.*field);
    std::printf("BENCH perception_step_%s_median %.3f ms\n", name, quantile(v, 0.5));
  };
  stage("convert", &mc::SegmentationTimes::convert);
  stage("undistort", &mc::SegmentationTimes::undistort);
  stage("smooth", &mc::SegmentationTimes::smooth);
  stage("back_project", &mc::SegmentationTimes::back_project);
  stage("normals", &mc::SegmentationTimes::normals);
  stage("flood", &mc::SegmentationTimes::flood);
  stage("grow", &mc::SegmentationTimes::grow);
  stage("boundary", &mc::SegmentationTimes::boundary);
  std::printf("BENCH pcl_plane_extraction_640x480_median %.3f ms\n", pcl_median);
  std::printf("BENCH perception_frame_speedup_vs_pcl %.2f x\n", pcl_median / our_median);
  std::printf("BENCH perception_frame_full_resolution_median %.3f ms\n", quantile(ours_full, 0.5));
  std::printf("BENCH perception_frame_full_resolution_speedup_vs_pcl %.2f x\n", pcl_median / quantile(ours_full, 0.5));

  int truth = 0, correct = 0;
  std::vector<double> edges;
  for (const auto& s : mc::test::score_scenes(cfg, sensor, &mult)) {
    truth += s.hoover.ground_truth;
    correct += s.hoover.correct;
    edges.insert(edges.end(), s.edge_errors.begin(), s.edge_errors.end());
  }
  require(truth > 0 && !edges.empty(), "no ground-truth regions scored");
  std::printf("BENCH perception_hoover_correct %.1f %%\n", 100.0 * correct / truth);
  std::printf("BENCH perception_edge_error_p95 %.2f mm\n", 1e3 * quantile(edges, 0.95));
  truth = correct = 0;
  edges.clear();
  for (const auto& s : mc::test::score_scenes(cfg, sensor, &mult, full)) {
    truth += s.hoover.ground_truth;
    correct += s.hoover.correct;
    edges.insert(edges.end(), s.edge_errors.begin(), s.edge_errors.end());
  }
  std::printf("BENCH perception_hoover_correct_full_resolution %.1f %%\n", 100.0 * correct / truth);
  std::printf("BENCH perception_edge_error_p95_full_resolution %.2f mm\n", 1e3 * quantile(edges, 0.95));

  std::printf("BENCH map_update_median %.4f ms\n", map_update_median_ms());
  std::printf("BENCH camera_sim_frame_640x480_median %.3f ms\n", quantile(sim_ms, 0.5));
  return 0;
}
