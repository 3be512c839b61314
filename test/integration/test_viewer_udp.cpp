// The viewer over real LCM and in a real browser: model_publisher and the test publish a scene of
// config/scenes with its surfaces, footsteps, a plan, states and statuses; the viewer serves them;
// Debian's headless Chromium (puppeteer-core, SwiftShader WebGL) opens the page, and what the page
// shows (window.mcViewer.info()) must be what was published. Screenshots go to build/test/.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "mc/model/urdf_loader.hpp"
#include "viewer_session.hpp"

namespace {

const std::string kUrl = "udpm://239.255.76.67:7851?ttl=0";
constexpr int kHttpPort = 18851;
const std::string kUrdf = MC_CONFIG_DIR "/robots/toro/toro.urdf";

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(MC_BUILD_DIR) + "/test/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ViewerUdp, TwoBrowsersShowWhatWasPublishedAndAReconnectGetsItAllAgain) {
  const mc::Model model = mc::load_urdf_file(kUrdf);
  const mc::Scene scene = mc::load_scene(MC_CONFIG_DIR "/scenes/stairs_paper.yaml");
  const mc::scene_t scene_msg = mc::testing::scene_message(scene);
  const mc::surface_map_t surfaces = mc::testing::surface_message(scene, 1000);
  const mc::footstep_plan_t steps = mc::testing::footstep_message(surfaces);
  mc::testing::ChildProcess publisher({MC_MODEL_PUBLISHER, "--lcm-url", kUrl, "--config",
                                       write_file("viewer_model.yaml", "urdf: " + kUrdf + "\nrate: 5\n")});
  mc::testing::ChildProcess viewer(
      {MC_VIEWER, "--lcm-url", kUrl, "--config",
       write_file("viewer.yaml", "port: " + std::to_string(kHttpPort) + "\nstatus_period: 0.2\n")});
  ASSERT_TRUE(publisher.started() && viewer.started());
  const std::string hash = mc::testing::model_hash(kUrl);  // the plan's ghosts need it
  ASSERT_FALSE(hash.empty()) << "no ROBOT_MODEL";
  const mc::whole_body_plan_t plan = mc::testing::plan_message(model, hash, 900, 9.0);
  mc::testing::WorldFeed feed(kUrl, model, scene_msg, surfaces, steps, plan, 200);

  std::ostringstream cond;
  cond << "i.links == " << mc::testing::urdf_links(kUrdf) << " && i.shapes == " << scene_msg.num_shapes
       << " && i.surfaces == " << surfaces.num_surfaces << " && i.footsteps == " << steps.num_steps
       << " && i.stances > 0 && i.planPoints > 0 && i.mode == 'balancing' && i.base && Math.abs(i.base[0] - 0.5) < 1e-4"
       << " && i.services.includes('model_publisher') && i.statesApplied > 20 && i.depthPoints == 4800";
  // Two browsers at once, the second dropping its connection and getting everything again.
  nlohmann::json a, b;
  int rc_b = -1;
  std::thread second([&] { rc_b = mc::testing::page_info(kHttpPort, cond.str(), "viewer_reconnect", b, true); });
  const int rc_a = mc::testing::page_info(kHttpPort, cond.str(), "viewer_stairs", a);
  second.join();
  ASSERT_EQ(rc_a, 0) << a.dump();
  ASSERT_EQ(rc_b, 0) << b.dump();
  for (const nlohmann::json* j : {&a, &b}) {
    const nlohmann::json& i = *j;
    EXPECT_TRUE(i["pageErrors"].empty()) << i["pageErrors"].dump();
    ASSERT_EQ(i["surfaceIds"].size(), static_cast<size_t>(surfaces.num_surfaces));
    EXPECT_EQ(i["surfaceIds"][0].get<int64_t>(), surfaces.surfaces[0].id);
    EXPECT_EQ(i["joints"].get<int>(), model.nq());
    // The robot's root link where the state put it: its world transform in the scene graph
    // (the state's 5 decimals).
    const auto p = i["robotWorldPosition"];
    EXPECT_NEAR(p[0].get<double>(), 0.5, 1e-4);
    EXPECT_NEAR(p[1].get<double>(), 0.0, 1e-4);
    EXPECT_NEAR(p[2].get<double>(), 1.0, 1e-4);
    // The CoM the viewer computed from the state: over the robot, below its base.
    ASSERT_TRUE(i["com"].is_array());
    EXPECT_LT(std::hypot(i["com"][0].get<double>() - 0.5, i["com"][1].get<double>()), 0.3);
    EXPECT_LT(i["com"][2].get<double>(), 1.0);
    // CAMERA_DEPTH as every 8th pixel's point in the world: the wall 2 m ahead of the camera.
    EXPECT_NEAR(i["depthMean"][0].get<double>(), 2.0, 1e-3);
    EXPECT_NEAR(i["depthMean"][1].get<double>(), 0.0, 5e-3);
    EXPECT_NEAR(i["depthMean"][2].get<double>(), 1.5, 5e-3);
  }
  EXPECT_GE(b["connections"].get<int>(), 2);
  EXPECT_GE(b["received"]["model"].get<int>(), 2) << "the model again after the reconnect";
  // Geometry once per connection: the map and scene, republished every second unchanged, are not sent again.
  EXPECT_EQ(a["received"]["surfaces"].get<int>(), 1) << a["received"].dump();
  EXPECT_EQ(a["received"]["scene"].get<int>(), 1) << a["received"].dump();
  EXPECT_EQ(viewer.stop(), 0);
}

TEST(ViewerUdp, RefusesAPortInUseWithTheReason) {
  mc::testing::ChildProcess first({MC_VIEWER, "--lcm-url", kUrl, "--config",
                                   write_file("viewer_a.yaml", "port: " + std::to_string(kHttpPort + 1) + "\n")});
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  const std::string log = std::string(MC_BUILD_DIR) + "/test/viewer_second.log";
  const std::string cmd = std::string(MC_VIEWER) + " --lcm-url '" + kUrl + "' --config " +
                          write_file("viewer_b.yaml", "port: " + std::to_string(kHttpPort + 1) + "\n") + " > " + log +
                          " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(WEXITSTATUS(rc), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("cannot listen on 127.0.0.1:" + std::to_string(kHttpPort + 1)), std::string::npos) << text;
}

}  // namespace
