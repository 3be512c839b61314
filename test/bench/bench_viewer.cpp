// The viewer in headless Chromium (SwiftShader WebGL, no GPU) with the paper's stairs, their
// surfaces, footsteps and a 3000-waypoint plan shown, states at 1 kHz as from the simulator. BENCH:
//  - viewer_fps: frames the page draws per second over 8 s;
//  - viewer_state_to_screen_latency_p50: from the viewer receiving a state to the frame that
//    shows it drawn (one clock: the same machine);
//  - viewer_bytes_per_s_per_browser: the state stream (at most 60 states/s);
//  - viewer_geometry_messages_per_browser: model, scene, map, steps, plan, joint names, each
//    once although republished every second.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "mc/model/urdf_loader.hpp"
#include "viewer_session.hpp"

int main() {
  const std::string url = "udpm://239.255.76.67:7852?ttl=0", urdf = MC_CONFIG_DIR "/robots/toro/toro.urdf";
  const int port = 18853;
  const mc::Model model = mc::load_urdf_file(urdf);
  const mc::Scene scene = mc::load_scene(MC_CONFIG_DIR "/scenes/stairs_paper.yaml");
  const mc::scene_t scene_msg = mc::testing::scene_message(scene);
  const mc::surface_map_t surfaces = mc::testing::surface_message(scene, 1000);
  const mc::footstep_plan_t steps = mc::testing::footstep_message(surfaces);
  const std::string dir = std::string(MC_BUILD_DIR) + "/test/";
  std::ofstream(dir + "bench_viewer_model.yaml") << "urdf: " << urdf << "\nrate: 5\n";
  std::ofstream(dir + "bench_viewer.yaml") << "port: " << port << "\n";
  mc::testing::ChildProcess publisher(
      {MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", dir + "bench_viewer_model.yaml"});
  mc::testing::ChildProcess viewer({MC_VIEWER, "--lcm-url", url, "--config", dir + "bench_viewer.yaml"});
  const std::string hash = mc::testing::model_hash(url);
  if (hash.empty()) {
    std::fprintf(stderr, "bench_viewer: no ROBOT_MODEL\n");
    return 1;
  }
  const mc::whole_body_plan_t plan = mc::testing::plan_message(model, hash, 3000, 30.0);
  mc::testing::WorldFeed feed(url, model, scene_msg, surfaces, steps, plan, 1000);
  // Not trivial: everything on screen before the clock starts.
  std::ostringstream cond;
  cond << "i.links > 30 && i.shapes == " << scene_msg.num_shapes << " && i.surfaces == " << surfaces.num_surfaces
       << " && i.footsteps == " << steps.num_steps << " && i.stances > 0 && i.statesApplied > 30";
  nlohmann::json info;
  if (mc::testing::page_info(port, cond.str(), "bench_viewer", info, false, 90, 8) != 0) {
    std::fprintf(stderr, "bench_viewer: the page did not show the world: %s\n", info.dump().c_str());
    return 1;
  }
  int geometry = 0;
  for (const char* t : {"model", "scene", "surfaces", "footsteps", "plan", "joint_names"})
    geometry += info["received"].value(t, 0);
  std::printf("BENCH viewer_fps %.1f fps\n", info["fps"].get<double>());
  std::printf("BENCH viewer_state_to_screen_latency_p50 %.1f ms\n", info["latencyP50Ms"].get<double>());
  std::printf("BENCH viewer_bytes_per_s_per_browser %.0f B_s\n", info["stateBytesPerS"].get<double>());
  std::printf("BENCH viewer_geometry_messages_per_browser %d 1\n", geometry);
  return 0;
}
