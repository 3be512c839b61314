// camera_sim: the robot's head depth camera, rendered from the scene and the robot's own links.
//   in:  ROBOT_MODEL (the camera is a frame of it), SCENE, EST_ROBOT_STATE (the pose at exposure)
//   out: CAMERA_DEPTH (depth_image_t, uint16 mm, the true optical-frame pose or a drifting one)
// Exposures follow the state's time, not the wall clock: a frame when a state's utime reaches
// the next exposure, so lockstep and replayed runs render the same frames. Rendering and the
// sensor model are mc_perception's (depth_renderer.hpp, depth_sensor_model.hpp), on a worker
// thread; exposures are rendered in order, and reported when rendering falls behind.
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <random>
#include <thread>

#include "mc/convert/geometry.hpp"
#include "mc/convert/perception.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/robot_primitives.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/scene_t.hpp"

namespace {

using mc::rt::Service;
constexpr double kDeg = 3.14159265358979323846 / 180;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("camera_frame", std::string("head_camera_optical"), "optical frame of the camera in ROBOT_MODEL's URDF");
  s.add("width", int64_t{640}, "[px]", 16.0, 4096.0);
  s.add("height", int64_t{480}, "[px]", 16.0, 4096.0);
  s.add("horizontal_fov", 58.0, "[deg] (Asus Xtion: 58)", 10.0, 170.0);
  s.add("rate", 30.0, "[Hz] of exposures, in the state's time", 0.1, 1000.0);
  s.add("compress", false, "zlib the pixels (ENCODING_ZLIB_U16)");
  s.add("robot_in_view", true, "render the robot's own links");
  s.add("sensor.min_range", 0.5, "[m] no return nearer (Xtion data sheet)", 0.0);
  s.add("sensor.max_range", 4.5, "[m] no return farther (Xtion data sheet)", 0.01);
  s.add("sensor.noise", true, "axial noise of Nguyen et al. 2012, eq. 2");
  s.add("sensor.noise_a", 0.0012, "[m] sigma = a + b (z - z0)^2 + c / sqrt(z) theta^2 / (pi/2 - theta)^2", 0.0);
  s.add("sensor.noise_b", 0.0019, "[1/m]", 0.0);
  s.add("sensor.noise_z0", 0.4, "[m]", 0.0);
  s.add("sensor.noise_c", 0.0001, "[m^1.5]", 0.0);
  s.add("sensor.baseline", 0.075, "[m] projector-camera baseline (Khoshelham and Elberink 2012)", 0.001);
  s.add("sensor.disparity_focal", 580.0, "[px] focal length of the disparity (Khoshelham and Elberink 2012)", 1.0);
  s.add("sensor.disparity_subpixel", 8.0, "disparity steps per pixel; 0: no quantisation", 0.0);
  s.add("sensor.max_incidence", 80.0, "[deg] no return at more grazing angles", 1.0, 90.0);
  s.add("sensor.edge_jump", 0.03, "a neighbour nearer by this fraction of z is a depth edge", 0.0);
  s.add("sensor.edge_dropout", 0.5, "probability of no return on the far side of a depth edge", 0.0, 1.0);
  s.add("sensor.distortion", true, "smooth multiplicative distortion (what CLAMS calibrates)");
  s.add("sensor.distortion_k0", 0.0, "depth * (1 + (k0 + k1 z) rho^2), rho = 1 at the image corners", -0.5, 0.5);
  s.add("sensor.distortion_k1", 0.008, "[1/m]", -0.5, 0.5);
  s.add("sensor.seed", int64_t{1}, "seed of the noise (the same seed renders the same frames)");
  s.add("pose_drift.position", 0.0, "[m/sqrt(s)] random walk of the published camera_pose (tests the map's alignment)",
        0.0);
  s.add("pose_drift.yaw", 0.0, "[rad/sqrt(s)] random walk of its yaw", 0.0);
  s.add("pose_drift.seed", int64_t{7}, "seed of the drift");
  return s;
}

struct Camera {
  Service& svc;
  std::string frame_name;
  mc::PinholeCamera camera;
  mc::DepthSensorModel sensor;
  bool compress = false, robot_in_view = true;
  double period = 1.0 / 30;
  double drift_position = 0, drift_yaw = 0;
  std::mt19937_64 drift_rng;
  mc::Pose drift;

  std::shared_ptr<const mc::Model> model;
  std::unique_ptr<mc::Data> data;
  std::string model_hash;
  int camera_frame = -1;
  std::vector<mc::RenderPrimitive> scene;
  std::string scene_name;
  int64_t scene_utime = -1;

  int64_t next_exposure = -1, last_state_utime = -1, last_exposure_utime = -1;
  uint64_t frame = 0;

  // Rendering runs on a worker thread, so that this thread keeps reading the 1 kHz states
  // (LCM's receive queue is about 1 MB: a thread that stops reading for a render loses states).
  struct Exposure {
    int64_t utime = 0;
    uint64_t frame = 0;
    mc::Pose world_T_optical, published_pose;
    std::vector<mc::RenderPrimitive> primitives;
  };
  std::mutex mu;
  std::condition_variable cv;
  std::deque<Exposure> exposures;
  std::vector<mc::depth_image_t> rendered;
  int64_t dropped = 0;
  std::string failure;  // why the last exposure that failed did
  bool stop = false;
  static constexpr size_t kMaxQueue = 8;
  std::thread worker;

  explicit Camera(Service& s) : svc(s) {}
  ~Camera() {
    {
      std::lock_guard<std::mutex> l(mu);
      stop = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }
  void start() {
    worker = std::thread([this] { render_loop(); });
  }

  void render_loop() {
    mc::DepthRenderer renderer;
    mc::DepthView view;
    std::vector<uint16_t> depth;
    for (;;) {
      Exposure e;
      {
        std::unique_lock<std::mutex> l(mu);
        cv.wait(l, [&] { return stop || !exposures.empty(); });
        if (stop) return;
        e = std::move(exposures.front());
        exposures.pop_front();
      }
      mc::depth_image_t msg;
      try {
        renderer.render(camera, e.world_T_optical, e.primitives, view);
        sensor.apply(camera, view, e.frame, 0.001, depth);
        mc::convert::to_msg(camera, depth, 0.001, compress, msg);
      } catch (const std::exception& ex) {  // out of memory, zlib: this exposure is lost, reported
        std::lock_guard<std::mutex> l(mu);
        ++dropped;
        failure = ex.what();
        continue;
      }
      msg.utime = e.utime;
      msg.camera_name = frame_name;
      msg.camera_pose = mc::convert::to_msg(e.published_pose);
      std::lock_guard<std::mutex> l(mu);
      rendered.push_back(std::move(msg));
    }
  }

  // Publishes what the worker rendered (on this thread: the Service is not thread-safe).
  void publish_rendered() {
    std::vector<mc::depth_image_t> out;
    int64_t lost = 0;
    std::string why;
    {
      std::lock_guard<std::mutex> l(mu);
      out.swap(rendered);
      std::swap(lost, dropped);
      std::swap(why, failure);
    }
    if (lost)
      svc.report(std::to_string(lost) + " exposures dropped: " +
                 (why.empty() ? std::string("rendering fell behind the state's time") : "rendering failed: " + why));
    for (const auto& m : out) svc.publish(mc::channels::CAMERA_DEPTH, m);
  }

  void on_model(const mc::robot_model_t& m) {
    if (model && m.content_hash == model_hash) return;
    try {
      auto loaded = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
      const int f = loaded->frame_index(frame_name);
      if (f < 0) return svc.report("ROBOT_MODEL " + m.robot_name + " has no frame '" + frame_name + "' (camera_frame)");
      model = std::move(loaded);
      data = std::make_unique<mc::Data>(*model);
      camera_frame = f;
      model_hash = m.content_hash;
      svc.set_state(Service::State::kOk, "camera on " + frame_name + " of " + m.robot_name);
    } catch (const std::exception& e) {
      svc.report(std::string("ROBOT_MODEL refused: ") + e.what());
    }
  }

  void on_scene(const mc::scene_t& m) {
    scene = mc::convert::to_primitives(m);  // every SCENE (1 Hz): a scene may change under its name
    scene_name = m.name;
    scene_utime = m.utime;
  }

  void on_state(const mc::robot_state_t& s) {
    if (!model || scene_name.empty()) return;
    if (s.utime < last_state_utime) {  // time went back: a new run or a replay
      svc.log().info("EST_ROBOT_STATE time went back from " + std::to_string(last_state_utime) + " to " +
                     std::to_string(s.utime) + " us: exposures start again");
      next_exposure = -1;
      last_exposure_utime = -1;  // a new run: the drift and the noise start again
      drift = mc::Pose();
      frame = 0;
    }
    last_state_utime = s.utime;
    if (next_exposure >= 0 && s.utime < next_exposure) return;
    const int64_t period_us = static_cast<int64_t>(std::llround(period * 1e6));
    next_exposure = next_exposure < 0 ? s.utime + period_us : next_exposure + period_us;
    if (next_exposure <= s.utime) next_exposure = s.utime + period_us;  // the states came late
    if (const std::string err = mc::convert::check_joints(*model, s); !err.empty())
      return svc.report("EST_ROBOT_STATE refused: " + err);
    const mc::convert::RobotState st = mc::convert::to_state(*model, s);
    mc::forward_kinematics(*model, *data, st.config);
    Exposure e;
    e.utime = s.utime;
    e.frame = frame++;
    e.world_T_optical = mc::frame_pose(*model, *data, camera_frame);
    e.primitives = scene;
    if (robot_in_view) mc::robot_primitives(*model, *data, static_cast<int>(scene.size()), 0.0, e.primitives);
    walk_drift(last_exposure_utime < 0 ? 0.0
                                       : std::max(0.0, 1e-6 * static_cast<double>(s.utime - last_exposure_utime)));
    last_exposure_utime = s.utime;
    e.published_pose = drift * e.world_T_optical;
    {
      std::lock_guard<std::mutex> l(mu);
      if (exposures.size() >= kMaxQueue) exposures.pop_front(), ++dropped;
      exposures.push_back(std::move(e));
    }
    cv.notify_one();
  }

  // The published pose's error: a random walk in position and yaw (none by default).
  void walk_drift(double dt) {
    if (drift_position <= 0 && drift_yaw <= 0) return;
    std::normal_distribution<double> n(0.0, 1.0);
    const double sp = drift_position * std::sqrt(dt), sy = drift_yaw * std::sqrt(dt);
    drift.p += sp * mc::Vec3(n(drift_rng), n(drift_rng), n(drift_rng));
    drift.R = Eigen::AngleAxisd(sy * n(drift_rng), mc::Vec3::UnitZ()).toRotationMatrix() * drift.R;
  }
};

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service(
      {"camera_sim", "Renders the robot's depth camera (CAMERA_DEPTH) from SCENE, ROBOT_MODEL and EST_ROBOT_STATE."},
      schema(), argc, argv, [](Service& svc) {
        const mc::rt::Config& c = svc.config();
        Camera cam(svc);
        cam.frame_name = c.get<std::string>("camera_frame");
        cam.camera = mc::PinholeCamera::from_fov(static_cast<int>(c.get<int64_t>("width")),
                                                 static_cast<int>(c.get<int64_t>("height")),
                                                 c.get<double>("horizontal_fov") * kDeg);
        cam.period = 1.0 / c.get<double>("rate");
        cam.compress = c.get<bool>("compress");
        cam.robot_in_view = c.get<bool>("robot_in_view");
        mc::DepthSensorModel& m = cam.sensor;
        m.min_range = c.get<double>("sensor.min_range"), m.max_range = c.get<double>("sensor.max_range");
        m.noise = c.get<bool>("sensor.noise");
        m.noise_a = c.get<double>("sensor.noise_a"), m.noise_b = c.get<double>("sensor.noise_b");
        m.noise_z0 = c.get<double>("sensor.noise_z0"), m.noise_c = c.get<double>("sensor.noise_c");
        m.baseline = c.get<double>("sensor.baseline"), m.disparity_focal = c.get<double>("sensor.disparity_focal");
        m.disparity_subpixel = c.get<double>("sensor.disparity_subpixel");
        m.max_incidence = c.get<double>("sensor.max_incidence") * kDeg;
        m.edge_jump = c.get<double>("sensor.edge_jump"), m.edge_dropout = c.get<double>("sensor.edge_dropout");
        m.distortion = c.get<bool>("sensor.distortion");
        m.distortion_k0 = c.get<double>("sensor.distortion_k0"),
        m.distortion_k1 = c.get<double>("sensor.distortion_k1");
        m.seed = static_cast<uint64_t>(c.get<int64_t>("sensor.seed"));
        if (const std::string err = m.check(); !err.empty()) throw std::runtime_error("sensor model: " + err);
        if (const std::string err = cam.camera.check(); !err.empty()) throw std::runtime_error("camera: " + err);
        cam.drift_position = c.get<double>("pose_drift.position");
        cam.drift_yaw = c.get<double>("pose_drift.yaw");
        cam.drift_rng.seed(static_cast<uint64_t>(c.get<int64_t>("pose_drift.seed")));

        svc.subscribe<mc::robot_model_t>(
            mc::channels::ROBOT_MODEL, [&](const mc::robot_model_t& m2, const mc::rt::Received&) { cam.on_model(m2); });
        svc.subscribe<mc::scene_t>(mc::channels::SCENE,
                                   [&](const mc::scene_t& s, const mc::rt::Received&) { cam.on_scene(s); });
        svc.subscribe<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE,
                                         [&](const mc::robot_state_t& s, const mc::rt::Received&) { cam.on_state(s); });
        cam.start();
        svc.every(0.002, [&] { cam.publish_rendered(); });
        svc.log().info("camera " + std::to_string(cam.camera.width) + "x" + std::to_string(cam.camera.height) + " at " +
                       std::to_string(1.0 / cam.period) + " Hz on frame " + cam.frame_name);
        return svc.run();
      });
}
