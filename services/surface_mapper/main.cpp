// surface_mapper: depth images to the map of flat support surfaces (Sec. II) and obstacles.
//   in:  CAMERA_DEPTH; ROBOT_MODEL and EST_ROBOT_STATE for the self filter (optional)
//   out: SURFACE_MAP (world frame, stable ids), OBSTACLE_MAP (voxels), MC_STATUS
// A worker thread segments (SurfaceSegmenter), maps (SurfaceMap) and fills the obstacle grid
// (ObstacleGrid); the LCM thread hands it frames and publishes what it made. queue: latest hands
// over only the newest frame (a live camera: frames that arrive while one is processed are
// dropped and counted on MC_STATUS); queue: all keeps every frame in order (replay, tests: the
// same log gives the same map).
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "mc/convert/geometry.hpp"
#include "mc/convert/perception.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/perception/body_free_space.hpp"
#include "mc/perception/robot_primitives.hpp"
#include "mc/perception/self_filter.hpp"
#include "mc/perception/surface_segmenter.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/runtime/service.hpp"

namespace {

using mc::rt::Service;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("multipliers", std::string(),
        "CLAMS depth multipliers file, relative to this file ('' = none; `scripts/mc calibrate` writes it)");
  s.add("queue", std::string("latest"), "latest (drop frames while busy) or all (every frame, in order)");
  s.add("max_queue", int64_t{64}, "frames held at most with queue: all (the oldest is dropped)", 1.0, 10000.0);
  s.add("max_state_age", 0.05, "[s] the self filter uses the robot's state within this of the image time", 0.0);
  s.add("state_history", 2.0,
        "[s] of EST_ROBOT_STATE kept to find the state of an image (a camera rendering behind the state, in "
        "lockstep, delivers images this late)",
        0.01, 60.0);
  s.add("self_filter.padding", 0.03, "[m] the robot's shapes inflated by this are taken out of the images", 0.0, 0.5);
  s.add("self_filter.dilate", int64_t{2}, "[px] and the pixels this close to them", 0.0, 50.0);
  s.add("max_camera_speed", 3.0, "[m/s] a camera pose moving faster between frames jumped: the frame is skipped", 0.01);
  s.add("max_camera_turn_rate", 6.0, "[rad/s] likewise for its rotation", 0.01);
  s.add("segmentation.analysis_scale", int64_t{2},
        "normals and the flood fill on the image downsampled by this (1, 2 or 4; 1: full resolution)", 1.0, 4.0);
  s.add("segmentation.normal_window", int64_t{3}, "[analysis px] box of the normals' means (odd)", 3.0, 31.0);
  s.add("segmentation.normal_offset", int64_t{2}, "[analysis px] from a pixel to the means its tangents join", 1.0,
        15.0);
  s.add("segmentation.flood_angle", 0.12, "[rad] Alg. 1: neighbours' normals within this", 0.01, 1.5);
  s.add("segmentation.min_cluster_fraction", 0.01, "of the image's pixels, for a cluster of interest", 1e-5, 0.5);
  s.add("segmentation.max_tilt", 0.35, "[rad] of a support surface from horizontal", 0.01, 1.5);
  s.add("segmentation.merge_angle", 0.05,
        "[rad] touching pieces of one plane whose normals are this close are one surface (region_merging.cpp)", 0.0,
        1.5);
  s.add("map.bins", int64_t{72}, "angular bins of a fused boundary", 8.0, 4096.0);
  s.add("map.gain", 0.2, "low-pass gain of a new observation (the paper's 1/5)", 0.01, 1.0);
  s.add("map.match_distance", 0.25, "[m] centroids closer may match", 0.001);
  s.add("map.match_angle", 0.25, "[rad] normals closer may match", 0.001, 3.14);
  s.add("map.max_correction", 0.25, "[m] and [rad]: a larger alignment is refused", 0.001);
  s.add("map.drift_floor", 0.01, "[m] and [rad]: an alignment may take the camera this far from its odometry", 0.0);
  s.add("map.drift_per_metre", 0.02, "... plus this much per metre the camera travelled", 0.0);
  s.add("map.tilt_from_odometry", true,
        "the camera pose's roll and pitch do not drift (an IMU observes gravity): the alignment corrects position "
        "and yaw only; false: all six");
  s.add("map.odometry_noise_position", 0.0005,
        "[m] per frame: the camera pose prediction's noise (plus drift_per_metre^2 per metre moved), the filter's "
        "process noise (surface_map.hpp)",
        1e-9);
  s.add("map.odometry_noise_rotation", 0.0005, "[rad] per frame: the same for its rotation", 1e-9);
  s.add("obstacles.enabled", true, "fill and publish OBSTACLE_MAP");
  s.add("obstacles.every", int64_t{3}, "insert every n-th frame into the grid", 1.0, 1000.0);
  s.add("obstacles.publish_every", int64_t{15}, "publish OBSTACLE_MAP every n-th frame", 1.0, 1000.0);
  s.add("obstacles.resolution", 0.05, "[m] voxel edge", 0.005, 1.0);
  s.add("obstacles.size", std::vector<double>{6.0, 6.0, 2.5}, "[m] of the grid, centred on the first camera");
  s.add("obstacles.z_min", -0.25, "[m] world height of the grid's floor");
  s.add("obstacles.self_padding", 0.03, "[m] inflation of the robot's links for the self filter", 0.0);
  s.add("body_clip.below", 0.04,
        "[m] a surface cannot reach over a part of the robot whose lowest point is this far under its plane "
        "(body_free_space.hpp)",
        0.0, 1.0);
  s.add(
      "body_clip.margin", 0.015,
      "[m] kept between such a surface's boundary and the body's footprint: more than the clearance contact_planner's "
      "stances keep (7.5 mm), so the stance the robot stands in is one it accepts",
      0.0, 0.2);
  s.add("map.publish_after", int64_t{2},
        "a surface is published once seen in this many frames (one frame's segment may be spurious): every "
        "consumer of SURFACE_MAP sees the same confirmed surfaces",
        1.0, 1e6);
  return s;
}

struct Job {
  mc::depth_image_t image;
  std::shared_ptr<const mc::Model> model;
  std::optional<mc::robot_state_t> state;  // for the self filter
};

struct Output {
  std::optional<mc::surface_map_t> surfaces;
  std::optional<mc::obstacle_map_t> obstacles;
  std::string problem;  // reported on MC_STATUS (degraded)
  std::string event;    // announced on MC_STATUS (ok)
};

class Mapper {
 public:
  Mapper(mc::SegmentationParams seg, mc::SurfaceMapParams map, mc::ObstacleGridParams grid, bool obstacles,
         int obstacles_every, int publish_every, mc::DepthMultipliers multipliers, double max_speed,
         double max_turn_rate, mc::SelfFilterParams self, double self_padding, mc::BodyClipParams body_clip,
         int publish_after)
      : segmenter_(seg),
        self_(self),
        self_padding_(self_padding),
        map_(map),
        grid_(grid),
        obstacles_(obstacles),
        obstacles_every_(obstacles_every),
        publish_every_(publish_every),
        multipliers_(std::move(multipliers)),
        max_speed_(max_speed),
        max_turn_rate_(max_turn_rate),
        body_clip_(body_clip),
        publish_after_(publish_after) {}

  // One frame; throws nothing: problems come back in Output::problem.
  Output process(const Job& job) {
    Output out;
    const mc::depth_image_t& m = job.image;
    mc::PinholeCamera cam;
    if (std::string err = mc::convert::from_msg(m, cam, depth_); !err.empty()) {
      out.problem = "CAMERA_DEPTH at " + std::to_string(m.utime) + " refused: " + err;
      return out;
    }
    const std::string at = "CAMERA_DEPTH at " + std::to_string(m.utime) + " us";
    if (std::none_of(depth_.begin(), depth_.end(), [](uint16_t d) { return d != 0; })) {
      out.problem = at + " has no returns (covered, or nothing in range): map unchanged";
      return out;
    }
    const mc::Pose world_T_camera = mc::convert::to_pose(m.camera_pose);
    if (last_pose_ && m.utime < last_utime_) {  // a new run (a reset) or a replay from its start
      map_.clear();
      grid_.clear();
      last_pose_.reset();
      out.event = at + ": the images' time went back, a new run: the map starts again";
    }
    // A pose that jumps between two frames is not the camera moving: skip the frame, and take
    // the new pose as the reference of the motion from here (the alignment corrects the rest).
    if (last_pose_) {
      const double dt = std::max(1e-3, 1e-6 * static_cast<double>(m.utime - last_utime_));
      const double moved = (world_T_camera.p - last_pose_->p).norm();
      const double turned = Eigen::AngleAxisd(last_pose_->R.transpose() * world_T_camera.R).angle();
      last_pose_ = world_T_camera, last_utime_ = m.utime;
      if (moved > max_speed_ * dt + 0.01 || turned > max_turn_rate_ * dt + 0.01) {
        map_.rebase(world_T_camera);
        char why[200];
        std::snprintf(why, sizeof why, " skipped: the camera pose jumped %.3f m and %.3f rad in %.3f s", moved, turned,
                      dt);
        out.problem = at + why + "; map unchanged";
        return out;
      }
    } else {
      last_pose_ = world_T_camera, last_utime_ = m.utime;
    }
    const mc::DepthMultipliers* mult = nullptr;
    if (!multipliers_.empty()) {
      if (multipliers_.width() == cam.width && multipliers_.height() == cam.height) {
        mult = &multipliers_;
      } else if (!told_multipliers_) {
        told_multipliers_ = true;
        out.problem = "depth multipliers are for " + std::to_string(multipliers_.width()) + "x" +
                      std::to_string(multipliers_.height()) + ", the images are " + std::to_string(cam.width) + "x" +
                      std::to_string(cam.height) + ": not undistorted";
      }
    }
    self_filter(job, cam, world_T_camera, m.depth_unit, out);
    try {
      segmenter_.segment(cam, depth_.data(), m.depth_unit, world_T_camera.R.transpose() * mc::Vec3::UnitZ(), mult,
                         surfaces_);
      // a surface the robot hides in part is not seen whole (its centroid would pull the alignment)
      if (self_ran_)
        mc::mark_occluded_by(self_.silhouette(), cam.width, cam.height, kSilhouetteRadius,
                             segmenter_.params().occluded_share, surfaces_);
    } catch (const std::exception& e) {
      out.problem = "CAMERA_DEPTH at " + std::to_string(m.utime) + " refused: " + e.what();
      return out;
    }
    const mc::MapUpdate up = map_.update(surfaces_, world_T_camera, m.utime);
    last_update_ = up;
    std::vector<mc::MapSurface> world = map_.world_surfaces();
    clip_to_body(job, world);
    std::vector<mc::MapSurface> confirmed;
    for (const mc::MapSurface& w : world)
      if (w.observations >= publish_after_) confirmed.push_back(w);
    out.surfaces = mc::convert::to_msg(confirmed, m.utime);
    ++frames_;
    // The obstacles where the map is: the camera pose after the alignment.
    if (obstacles_ && (frames_ - 1) % obstacles_every_ == 0) insert_obstacles(job, map_.world_T_camera(), world, out);
    if (obstacles_ && grid_.initialised() && (frames_ - 1) % publish_every_ == 0)
      out.obstacles = mc::convert::to_msg(grid_, m.utime);
    return out;
  }

  const mc::MapUpdate& last_update() const { return last_update_; }
  int64_t self_pixels() const { return self_pixels_; }
  size_t map_size() const { return map_.surfaces().size(); }

 private:
  // The robot's own body out of the image (self_filter.hpp), at the state nearest the image.
  void self_filter(const Job& job, const mc::PinholeCamera& cam, const mc::Pose& world_T_camera, double depth_unit,
                   Output& out) {
    self_ran_ = false;
    if (!job.model || !job.state) return;
    try {
      if (const std::string err = mc::convert::check_joints(*job.model, *job.state); !err.empty())
        throw std::invalid_argument(err);
      mc::Data data(*job.model);
      mc::forward_kinematics(*job.model, data, mc::convert::to_state(*job.model, *job.state).config);
      self_shapes_.clear();  // robot_primitives appends: this frame's shapes only
      mc::robot_primitives(*job.model, data, 0, self_padding_, self_shapes_);
      self_pixels_ = self_.apply(cam, world_T_camera, self_shapes_, depth_unit, depth_.data());
      self_ran_ = true;
    } catch (const std::exception& e) {
      out.problem = std::string("self filter off for this frame: ") + e.what();
    }
  }

  // The robot's body at the image's state is free space: no surface reaches over it
  // (body_free_space.hpp). The fused map keeps its boundaries; what is published is clipped.
  void clip_to_body(const Job& job, std::vector<mc::MapSurface>& world) {
    if (!job.model || !job.state || !mc::convert::check_joints(*job.model, *job.state).empty()) return;
    mc::Data data(*job.model);
    mc::forward_kinematics(*job.model, data, mc::convert::to_state(*job.model, *job.state).config);
    body_.clear();
    mc::robot_primitives(*job.model, data, 0, 0.0, body_);
    mc::clip_surfaces_to_body(world, body_, body_clip_);
  }

  void insert_obstacles(const Job& job, const mc::Pose& world_T_camera, const std::vector<mc::MapSurface>& world,
                        Output& out) {
    // The self filter: the robot's links at the state nearest the image.
    robot_.clear();
    if (!job.state && !told_no_state_) {
      told_no_state_ = true;
      out.problem =
          "no EST_ROBOT_STATE near the images' time (or no ROBOT_MODEL): the robot's own links are not "
          "filtered out of OBSTACLE_MAP";
    }
    if (job.model && job.state) {
      try {
        if (const std::string err = mc::convert::check_joints(*job.model, *job.state); !err.empty())
          throw std::invalid_argument(err);
        mc::Data data(*job.model);
        mc::forward_kinematics(*job.model, data, mc::convert::to_state(*job.model, *job.state).config);
        mc::robot_primitives(*job.model, data, 0, 0.0, robot_);
      } catch (const std::exception& e) {
        out.problem = std::string("self filter off for this frame: ") + e.what();
      }
    }
    support_.clear();
    labels_.clear();
    mc::add_support_planes(surfaces_, world_T_camera, support_);
    for (const mc::Surface& s : surfaces_) labels_.push_back(s.label);
    mc::add_support_planes(world, support_);
    grid_.insert(segmenter_.cloud(), segmenter_.normals(), segmenter_.labels(), labels_, support_, world_T_camera,
                 robot_);
  }

  mc::SurfaceSegmenter segmenter_;
  mc::SelfFilter self_;
  std::vector<mc::RenderPrimitive> self_shapes_;
  double self_padding_ = 0.03;
  int64_t self_pixels_ = 0;
  bool self_ran_ = false;                      // this frame's silhouette is the self filter's
  static constexpr int kSilhouetteRadius = 2;  // [px] a boundary this close to the silhouette runs along it
  mc::SurfaceMap map_;
  mc::ObstacleGrid grid_;
  bool obstacles_;
  int obstacles_every_, publish_every_;
  mc::DepthMultipliers multipliers_;
  std::vector<uint16_t> depth_;
  std::vector<mc::Surface> surfaces_;
  std::vector<mc::RenderPrimitive> robot_;
  std::vector<mc::SupportPlane> support_;
  std::vector<int32_t> labels_;
  mc::MapUpdate last_update_;
  int64_t frames_ = 0;
  std::optional<mc::Pose> last_pose_;
  int64_t last_utime_ = 0;
  bool told_multipliers_ = false, told_no_state_ = false;
  double max_speed_, max_turn_rate_;  // [m/s], [rad/s] of the camera; faster is a jump
  mc::BodyClipParams body_clip_;
  int publish_after_ = 2;                  // seen in this many frames before it is published
  std::vector<mc::RenderPrimitive> body_;  // the robot's links at the image's state, unpadded
};

// The worker thread and its two hand-overs.
class Worker {
 public:
  Worker(Mapper& mapper, bool keep_all, size_t max_queue) : mapper_(mapper), keep_all_(keep_all), max_(max_queue) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Worker() {
    {
      std::lock_guard<std::mutex> l(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void submit(Job job) {
    {
      std::lock_guard<std::mutex> l(mu_);
      if (!keep_all_) {
        dropped_ += static_cast<int64_t>(jobs_.size());
        jobs_.clear();
      } else if (jobs_.size() >= max_) {
        jobs_.pop_front();
        ++dropped_;
      }
      jobs_.push_back(std::move(job));
    }
    cv_.notify_one();
  }
  std::vector<Output> take() {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<Output> out;
    out.swap(outbox_);
    return out;
  }
  struct Stats {
    int64_t processed = 0, dropped = 0;
    double last_ms = 0;
    int observed = 0, map_size = 0, observed_directions = 0, directions = 6;
    bool aligned = false;
  };
  Stats stats() {
    std::lock_guard<std::mutex> l(mu_);
    return {processed_, dropped_, last_ms_, observed_, map_size_, observed_directions_, directions_, aligned_};
  }

 private:
  void loop() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> l(mu_);
        cv_.wait(l, [&] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      const auto t0 = std::chrono::steady_clock::now();
      Output out;
      try {
        out = mapper_.process(job);
      } catch (const std::exception& e) {  // out of memory, or a bug: reported, the service goes on
        out = Output{};
        out.problem = std::string("a frame failed: ") + e.what();
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> l(mu_);
      ++processed_;
      last_ms_ = ms;
      observed_ = mapper_.last_update().observed;
      aligned_ = mapper_.last_update().aligned;
      observed_directions_ = mapper_.last_update().observed_directions;
      directions_ = mapper_.last_update().directions;
      map_size_ = static_cast<int>(mapper_.map_size());
      outbox_.push_back(std::move(out));
    }
  }

  Mapper& mapper_;
  bool keep_all_;
  size_t max_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  std::vector<Output> outbox_;
  bool stop_ = false;
  int64_t processed_ = 0, dropped_ = 0;
  double last_ms_ = 0;
  int observed_ = 0, map_size_ = 0, observed_directions_ = 0, directions_ = 6;
  bool aligned_ = false;
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service(
      {"surface_mapper", "Depth images (CAMERA_DEPTH) to the support surface map (SURFACE_MAP) and OBSTACLE_MAP."},
      schema(), argc, argv, [](Service& svc) {
        const mc::rt::Config& c = svc.config();
        mc::SegmentationParams seg;
        seg.analysis_scale = static_cast<int>(c.get<int64_t>("segmentation.analysis_scale"));
        seg.normal_window = static_cast<int>(c.get<int64_t>("segmentation.normal_window"));
        seg.normal_offset = static_cast<int>(c.get<int64_t>("segmentation.normal_offset"));
        seg.flood_angle = c.get<double>("segmentation.flood_angle");
        seg.min_cluster_fraction = c.get<double>("segmentation.min_cluster_fraction");
        seg.max_tilt = c.get<double>("segmentation.max_tilt");
        seg.merge_angle = c.get<double>("segmentation.merge_angle");
        mc::SurfaceMapParams map;
        map.bins = static_cast<int>(c.get<int64_t>("map.bins"));
        map.gain = c.get<double>("map.gain");
        map.match_distance = c.get<double>("map.match_distance");
        map.match_angle = c.get<double>("map.match_angle");
        map.max_correction = c.get<double>("map.max_correction");
        map.drift_floor = c.get<double>("map.drift_floor");
        map.drift_per_metre = c.get<double>("map.drift_per_metre");
        map.tilt_from_odometry = c.get<bool>("map.tilt_from_odometry");
        map.odometry_noise_position = c.get<double>("map.odometry_noise_position");
        map.odometry_noise_rotation = c.get<double>("map.odometry_noise_rotation");
        mc::ObstacleGridParams grid;
        grid.resolution = c.get<double>("obstacles.resolution");
        const std::vector<double> size = c.get<std::vector<double>>("obstacles.size");
        if (size.size() != 3)
          throw std::runtime_error("obstacles.size must have 3 entries, not " + std::to_string(size.size()));
        grid.size = mc::Vec3(size[0], size[1], size[2]);
        grid.z_min = c.get<double>("obstacles.z_min");
        grid.self_padding = c.get<double>("obstacles.self_padding");
        const std::string queue = c.get<std::string>("queue");
        if (queue != "latest" && queue != "all")
          throw std::runtime_error("queue must be latest or all, not '" + queue + "'");
        mc::DepthMultipliers multipliers;
        if (!c.get<std::string>("multipliers").empty()) {
          const std::string path = c.path("multipliers");
          try {
            multipliers = mc::DepthMultipliers::load(path);
          } catch (const std::exception& e) {  // a missing or broken file stops us, naming it
            throw std::runtime_error(std::string(e.what()) + " (scripts/mc calibrate makes the multipliers)");
          }
          svc.log().info("depth multipliers from " + path);
        } else {
          svc.log().warn("no depth multipliers: depth is not undistorted (scripts/mc calibrate makes them)");
        }
        mc::SelfFilterParams self_params;
        self_params.dilate = static_cast<int>(c.get<int64_t>("self_filter.dilate"));
        Mapper mapper(seg, map, grid, c.get<bool>("obstacles.enabled"),
                      static_cast<int>(c.get<int64_t>("obstacles.every")),
                      static_cast<int>(c.get<int64_t>("obstacles.publish_every")), std::move(multipliers),
                      c.get<double>("max_camera_speed"), c.get<double>("max_camera_turn_rate"), self_params,
                      c.get<double>("self_filter.padding"),
                      mc::BodyClipParams{c.get<double>("body_clip.below"), c.get<double>("body_clip.margin")},
                      static_cast<int>(c.get<int64_t>("map.publish_after")));
        Worker worker(mapper, queue == "all", static_cast<size_t>(c.get<int64_t>("max_queue")));

        std::shared_ptr<const mc::Model> model;
        std::string model_hash;
        std::deque<mc::robot_state_t> states;  // the last state_history seconds, for the state nearest an image
        const auto state_history_us = static_cast<int64_t>(c.get<double>("state_history") * 1e6);
        const double max_state_age = c.get<double>("max_state_age");
        svc.subscribe<mc::robot_model_t>(
            mc::channels::ROBOT_MODEL, [&](const mc::robot_model_t& m, const mc::rt::Received&) {
              if (model && m.content_hash == model_hash) return;
              try {
                model = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
                model_hash = m.content_hash;
              } catch (const std::exception& e) {
                svc.report(std::string("ROBOT_MODEL refused (self filter off): ") + e.what());
              }
            });
        svc.subscribe<mc::robot_state_t>(
            mc::channels::EST_ROBOT_STATE, [&](const mc::robot_state_t& s, const mc::rt::Received&) {
              if (!states.empty() && s.utime < states.back().utime) states.clear();  // a new run
              states.push_back(s);
              while (states.size() > 1 && states.back().utime - states.front().utime > state_history_us)
                states.pop_front();
            });
        svc.subscribe<mc::depth_image_t>(
            mc::channels::CAMERA_DEPTH, [&](const mc::depth_image_t& m, const mc::rt::Received&) {
              Job job;
              job.image = m;
              job.model = model;
              const mc::robot_state_t* best = nullptr;
              for (const auto& s : states)
                if (!best || std::llabs(s.utime - m.utime) < std::llabs(best->utime - m.utime)) best = &s;
              if (best && std::llabs(best->utime - m.utime) <= static_cast<int64_t>(max_state_age * 1e6))
                job.state = *best;
              worker.submit(std::move(job));
            });
        svc.every(0.002, [&] {
          for (Output& o : worker.take()) {
            if (!o.event.empty()) svc.set_state(Service::State::kOk, o.event);
            if (!o.problem.empty()) svc.report(o.problem);
            if (o.surfaces) svc.publish(mc::channels::SURFACE_MAP, *o.surfaces);
            if (o.obstacles) svc.publish(mc::channels::OBSTACLE_MAP, *o.obstacles);
          }
        });
        svc.every(1.0, [&] {
          const Worker::Stats s = worker.stats();
          if (svc.state() != Service::State::kOk || s.processed == 0) return;
          char line[256];
          std::snprintf(line, sizeof line, "%lld frames, %lld dropped; last: %d surfaces seen, %d mapped, %s, %.1f ms",
                        static_cast<long long>(s.processed), static_cast<long long>(s.dropped), s.observed, s.map_size,
                        s.aligned ? ("aligned in " + std::to_string(s.observed_directions) + " of " +
                                     std::to_string(s.directions))
                                        .c_str()
                                  : "pose trusted",
                        s.last_ms);
          svc.set_state(Service::State::kOk, line);
        });
        return svc.run();
      });
}
