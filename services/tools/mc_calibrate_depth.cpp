// mc_calibrate_depth: the CLAMS depth multipliers of a robot's depth camera (Sec. II, step 1).
//
//   mc_calibrate_depth learn LOG OUT     learns them from a recorded sequence and writes OUT
//   mc_calibrate_depth sweep URL FRAMES  drives a lockstep bullet_sim (base fixed) on URL: holds
//                                        the posture by joint PD and sweeps the neck, one step
//                                        per camera exposure, until FRAMES images were seen
//
// learn reads CAMERA_DEPTH (measured depth and the camera's true pose), SCENE (the known
// surfaces) and, for leaving the robot's own pixels out, ROBOT_MODEL and EST_ROBOT_STATE.
// `scripts/mc calibrate` records such a log with sweep and runs learn.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "mc/channels.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/perception.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/joint_command_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/perception/depth_calibration.hpp"
#include "mc/perception/robot_primitives.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/sim_command_t.hpp"

namespace {

template <class T>
bool decode(const lcm::LogEvent* e, T& msg) {
  return msg.decode(e->data, 0, e->datalen) == e->datalen;
}

int usage() {
  std::fprintf(stderr,
               "usage: mc_calibrate_depth learn LOG OUT\n"
               "       mc_calibrate_depth sweep LCM_URL FRAMES\n");
  return 2;
}

int learn(const std::string& log_path, const std::string& out) {
  lcm::LogFile log(log_path, "r");
  if (!log.good()) return std::fprintf(stderr, "mc_calibrate_depth: cannot read %s\n", log_path.c_str()), 1;
  std::unique_ptr<mc::DepthCalibration> calibration;
  mc::scene_t scene;
  bool have_scene = false;
  std::shared_ptr<mc::Model> model;
  std::unique_ptr<mc::Data> data;
  std::string model_hash;
  mc::robot_state_t state;
  bool have_state = false;
  int skipped = 0;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    const std::string ch = e->channel;
    if (ch == mc::channels::SCENE) {
      have_scene = decode(e, scene);
    } else if (ch == mc::channels::ROBOT_MODEL) {
      mc::robot_model_t m;
      if (!decode(e, m) || m.content_hash == model_hash) continue;
      try {
        model = std::make_shared<mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
        data = std::make_unique<mc::Data>(*model);
        model_hash = m.content_hash;
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "mc_calibrate_depth: ROBOT_MODEL refused: %s\n", ex.what());
      }
    } else if (ch == mc::channels::EST_ROBOT_STATE) {
      have_state = decode(e, state);
    } else if (ch == mc::channels::CAMERA_DEPTH) {
      mc::depth_image_t m;
      mc::PinholeCamera cam;
      std::vector<uint16_t> depth;
      if (!decode(e, m) || !mc::convert::from_msg(m, cam, depth).empty() || !have_scene) {
        ++skipped;
        continue;
      }
      if (!calibration) calibration = std::make_unique<mc::DepthCalibration>(cam);
      if (cam.width != calibration->camera().width || cam.height != calibration->camera().height) {
        ++skipped;
        continue;
      }
      std::vector<mc::RenderPrimitive> primitives = mc::convert::to_primitives(scene);
      const int first_robot = static_cast<int>(primitives.size());
      if (model && have_state && mc::convert::check_joints(*model, state).empty()) {
        mc::forward_kinematics(*model, *data, mc::convert::to_state(*model, state).config);
        mc::robot_primitives(*model, *data, first_robot, 0.02, primitives);
      }
      calibration->add(depth.data(), m.depth_unit, mc::convert::to_pose(m.camera_pose), primitives, first_robot);
    }
  }
  if (!calibration || calibration->frames() == 0)
    return std::fprintf(stderr, "mc_calibrate_depth: %s has no CAMERA_DEPTH after a SCENE\n", log_path.c_str()), 1;
  const mc::DepthMultipliers mult = calibration->result();
  const std::string comment =
      "learned by mc_calibrate_depth from " + std::to_string(calibration->frames()) + " frames of " + log_path;
  mult.save(out, comment);
  std::printf("mc_calibrate_depth: %d frames (%d skipped), %lld pixels -> %s\n", calibration->frames(), skipped,
              static_cast<long long>(calibration->samples()), out.c_str());
  return 0;
}

int sweep(const std::string& url, int frames) {
  lcm::LCM lcm(url);
  if (!lcm.good()) return std::fprintf(stderr, "mc_calibrate_depth: cannot open LCM at %s\n", url.c_str()), 1;
  struct State {
    mc::robot_state_t last;
    bool have = false;
    int images = 0;
  } st;
  lcm.subscribeFunction<mc::robot_state_t, State*>(
      mc::channels::EST_ROBOT_STATE,
      [](const lcm::ReceiveBuffer*, const std::string&, const mc::robot_state_t* m, State* s) {
        s->last = *m;
        s->have = true;
      },
      &st);
  lcm.subscribeFunction<State*>(
      mc::channels::CAMERA_DEPTH, [](const lcm::ReceiveBuffer*, const std::string&, State* s) { ++s->images; }, &st);
  std::vector<double> hold;
  auto step = [&](int ticks, double pitch, double yaw) {
    if (st.have) {
      if (hold.empty()) hold = st.last.joint_position;
      std::vector<double> q = hold;
      for (size_t j = 0; j < q.size(); ++j) {
        if (st.last.joint_name[j] == "neck_pitch") q[j] = pitch;
        if (st.last.joint_name[j] == "neck_yaw") q[j] = yaw;
      }
      const mc::joint_command_t c = mc::convert::pd_hold_command(st.last, q, 400.0, 20.0);
      lcm.publish(mc::channels::ROBOT_COMMAND, &c);
    }
    mc::sim_command_t s{};
    s.command = mc::sim_command_t::STEP;
    s.steps = ticks;
    s.base_pose.orientation[0] = 1;
    lcm.publish(mc::channels::SIM_COMMAND, &s);
  };
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::seconds(60 + frames);
  // Until camera_sim has the model and the scene, small steps; then the sweep: the neck from
  // 0.3 rad up to 0.8 rad down and back, turning left and right, each pose held for 10 frames
  // (the PD settles), so that every pixel sees the floor at many depths.
  while (st.images == 0 && Clock::now() < deadline) {
    step(1, 0.0, 0.0);
    lcm.handleTimeout(10);
  }
  int seen = 0;
  while (st.images < frames && Clock::now() < deadline) {
    const double phase = 2 * M_PI * (seen / 10) * 10.0 / frames;
    const double pitch = 0.25 - 0.55 * std::cos(phase), yaw = 0.4 * std::sin(2 * phase);
    const int before = st.images;
    step(33, pitch, yaw);
    const auto wait_until = Clock::now() + std::chrono::seconds(2);
    while (st.images == before && Clock::now() < wait_until) lcm.handleTimeout(5);
    seen = st.images;
  }
  while (lcm.handleTimeout(50) > 0) {
  }
  if (st.images < frames)
    return std::fprintf(stderr, "mc_calibrate_depth: only %d of %d images (is camera_sim running on %s?)\n", st.images,
                        frames, url.c_str()),
           1;
  std::printf("mc_calibrate_depth: %d images over the neck sweep\n", st.images);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return usage();
  const std::string cmd = argv[1];
  try {
    if (cmd == "learn") return learn(argv[2], argv[3]);
    if (cmd == "sweep") return sweep(argv[2], std::atoi(argv[3]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc_calibrate_depth: %s\n", e.what());
    return 1;
  }
  return usage();
}
