// The viewer's side of its test and benchmark: the page opened in headless Chromium by
// test/viewer/page_info.cjs, and a feed publishing a viewer_world.hpp world over LCM.
#pragma once

#include <sys/wait.h>
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "mc/channels.hpp"
#include "viewer_world.hpp"

namespace mc::testing {

// Runs page_info.cjs against the viewer on `port`; its JSON line into `out`; its exit code.
// `output` names the screenshot and JSON written to the build tree's test/ directory.
// `steps`: MC_VIEWER_STEPS of page_info.cjs (a JSON array of {do, until}).
inline int page_info(int port, const std::string& condition, const std::string& output, nlohmann::json& out,
                     bool reconnect = false, double timeout = 90, double settle = 0, const std::string& steps = "") {
  const std::string base = std::string(MC_BUILD_DIR) + "/test/" + output;
  std::string cmd = "NODE_PATH=" MC_SOURCE_DIR "/services/viewer/web/node_modules ";
  if (!steps.empty()) {
    std::ofstream(base + ".steps") << steps;
    cmd += "MC_VIEWER_STEPS=\"$(cat " + base + ".steps)\" ";
  }
  if (reconnect) cmd += "MC_VIEWER_RECONNECT=1 ";
  cmd += "node " MC_SOURCE_DIR "/test/viewer/page_info.cjs http://127.0.0.1:" + std::to_string(port) + "/ \"" +
         condition + "\" " + base + ".png " + std::to_string(timeout) + " " + std::to_string(settle) + " > " + base +
         ".json";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(base + ".json");
  std::string line;
  std::getline(in, line);
  if (!line.empty()) out = nlohmann::json::parse(line, nullptr, false);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Publishes the world until destroyed: the geometry every second (as services republish it), a
// depth image at 5 Hz,
// states at `state_hz` walking the base to x = 0.5 at 0.25 m/s then standing, the controller
// balancing at 50 Hz.
class WorldFeed {
 public:
  WorldFeed(const std::string& url, const Model& model, const scene_t& scene, const surface_map_t& surfaces,
            const footstep_plan_t& steps, const whole_body_plan_t& plan, double state_hz)
      : thread_([=, &model] {
          lcm::LCM out(url);
          const auto t0 = std::chrono::steady_clock::now();
          const auto period = std::chrono::duration<double>(1.0 / state_hz);
          const int every_second = static_cast<int>(state_hz),
                    every_50hz = std::max(1, static_cast<int>(state_hz / 50));
          for (int k = 0; !stop_; ++k) {
            const double t = k / state_hz;
            if (k % every_second == 0) {
              out.publish(channels::SCENE, &scene);
              out.publish(channels::SURFACE_MAP, &surfaces);
              out.publish(channels::FOOTSTEP_PLAN, &steps);
              out.publish(channels::WHOLE_BODY_PLAN, &plan);
            }
            if (k % std::max(1, every_second / 5) == 0) {  // the camera at 5 Hz
              const depth_image_t d = depth_message(static_cast<int64_t>(t * 1e6));
              out.publish(channels::CAMERA_DEPTH, &d);
            }
            const double x = std::min(0.5, 0.25 * t);
            const robot_state_t s = state_message(model, static_cast<int64_t>(t * 1e6), x, x < 0.5 ? t : 0);
            out.publish(channels::EST_ROBOT_STATE, &s);
            if (k % every_50hz == 0) {
              const controller_status_t c = controller_message(s.utime);
              out.publish(channels::CONTROLLER_STATUS, &c);
            }
            std::this_thread::sleep_until(
                t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (k + 1)));
          }
        }) {}
  ~WorldFeed() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The ROBOT_MODEL hash heard on `url` ("" after `timeout_ms`).
inline std::string model_hash(const std::string& url, int timeout_ms = 5000) {
  lcm::LCM lcm(url);
  std::string hash;
  lcm.subscribeFunction<robot_model_t, std::string*>(
      channels::ROBOT_MODEL,
      [](const lcm::ReceiveBuffer*, const std::string&, const robot_model_t* m, std::string* h) {
        *h = m->content_hash;
      },
      &hash);
  for (int i = 0; i < timeout_ms / 100 && hash.empty(); ++i) lcm.handleTimeout(100);
  return hash;
}

inline int urdf_links(const std::string& path) {
  std::ifstream in(path);
  const std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int n = 0;
  for (size_t at = urdf.find("<link "); at != std::string::npos; at = urdf.find("<link ", at + 1)) ++n;
  return n;
}

}  // namespace mc::testing
