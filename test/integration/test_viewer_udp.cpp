// The viewer over real LCM and in a real browser: model_publisher and the test publish a scene of
// config/scenes with its surfaces, footsteps, a plan, states and statuses; the viewer serves them;
// Debian's headless Chromium (puppeteer-core, SwiftShader WebGL) opens the page, and what the page
// shows (window.mcViewer.info()) must be what was published. Screenshots go to build/test/.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <lcm/eventlog.h>

#include "child_process.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/service_status_t.hpp"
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
    EXPECT_EQ(i["contacts"].get<int>(), 2);
    // a cone of the ground's friction (stairs_paper.yaml: 0.8), none for what the SCENE does not name
    ASSERT_EQ(i["coneMu"].size(), 1u) << i["coneMu"].dump();
    EXPECT_NEAR(i["coneMu"][0].get<double>(), 0.8, 1e-9);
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

// A log of `seconds` of the world: the geometry at the start, states at 100 Hz with the base at
// x = 0.05 t, the controller's status at 10 Hz, a simulator's heartbeat at 1 Hz.
std::string write_log(const mc::Model& model, const std::string& urdf_text, const mc::Scene& scene, double seconds) {
  const std::string path = std::string(MC_BUILD_DIR) + "/test/viewer_playback.lcmlog";
  std::remove(path.c_str());
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "w");
  int64_t n = 0;
  const int64_t t0 = 1700000000000000;
  auto write = [&](const std::string& channel, const auto& msg, double t) {
    std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm_eventlog_event_t ev{};
    ev.eventnum = n++;
    ev.timestamp = t0 + static_cast<int64_t>(t * 1e6);
    ev.channellen = static_cast<int32_t>(channel.size());
    ev.datalen = static_cast<int32_t>(bytes.size());
    ev.channel = const_cast<char*>(channel.c_str());
    ev.data = bytes.data();
    lcm_eventlog_write_event(log, &ev);
  };
  mc::robot_model_t rm{};
  rm.robot_name = model.name;
  rm.urdf = urdf_text;
  rm.content_hash = "0123456789abcdef";
  write(mc::channels::ROBOT_MODEL, rm, 0);
  write(mc::channels::SCENE, mc::testing::scene_message(scene), 0);
  const mc::surface_map_t surfaces = mc::testing::surface_message(scene, t0);
  write(mc::channels::SURFACE_MAP, surfaces, 0);
  write(mc::channels::FOOTSTEP_PLAN, mc::testing::footstep_message(surfaces), 0);
  write(mc::channels::WHOLE_BODY_PLAN, mc::testing::plan_message(model, rm.content_hash, 300, 3.0), 0.001);
  for (int k = 0; k <= static_cast<int>(seconds * 100); ++k) {
    const double t = k * 0.01;
    write(mc::channels::EST_ROBOT_STATE,
          mc::testing::state_message(model, t0 + static_cast<int64_t>(t * 1e6), 0.05 * t, t), t);
    if (k % 10 == 0) write(mc::channels::CONTROLLER_STATUS, mc::testing::controller_message(t0 + k * 10000), t);
    if (k % 100 == 0) {
      mc::service_status_t st{};
      st.utime = t0 + static_cast<int64_t>(t * 1e6);
      st.name = "bullet_sim";
      st.host = "recorded";
      st.message = "simulating";
      write(mc::channels::MC_STATUS, st, t);
    }
  }
  lcm_eventlog_destroy(log);
  return path;
}

TEST(ViewerUdp, PlaysALogItselfWithPauseSeekAndSpeedAndPublishesNothing) {
  const mc::Model model = mc::load_urdf_file(kUrdf);
  std::ifstream in(kUrdf);
  const std::string urdf_text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const mc::Scene scene = mc::load_scene(MC_CONFIG_DIR "/scenes/stairs_paper.yaml");
  const int surfaces = mc::testing::surface_message(scene, 0).num_surfaces;
  const std::string log = write_log(model, urdf_text, scene, 10.0);
  const int port = kHttpPort + 4;
  mc::testing::ChildProcess viewer(
      {MC_VIEWER, "--lcm-url", kUrl, "--config",
       write_file("viewer_log.yaml", "port: " + std::to_string(port) + "\nlog: " + log + "\nstatus_period: 0.2\n")});
  ASSERT_TRUE(viewer.started());
  // Whatever the viewer would put on the bus besides its heartbeat (and LCM's own self test).
  lcm::LCM bus(kUrl);
  std::vector<std::string> heard;
  bus.subscribeFunction<std::vector<std::string>*>(
      "^(?!MC_STATUS$|LCM_SELF_TEST$).*",
      [](const lcm::ReceiveBuffer*, const std::string& ch, std::vector<std::string>* h) { h->push_back(ch); }, &heard);
  std::atomic<bool> stop{false};
  std::thread listener([&] {
    while (!stop) bus.handleTimeout(50);
  });

  std::ostringstream cond;
  cond << "i.playback && Math.abs(i.playback.duration - 10) < 0.011 && i.links == " << mc::testing::urdf_links(kUrdf)
       << " && i.surfaces == " << surfaces << " && i.stances > 0 && i.statesApplied > 5";
  // Pause; seek to 5 s (the map must be there again, the robot where it was at 5 s); then 4x
  // from 8 s to the end.
  const std::string steps = R"js([
    {"do": "window.mcViewer.command({cmd: 'pause'})", "until": "!i.playback.playing"},
    {"do": "window.mcViewer.command({cmd: 'seek', time: 5})",
     "until": "i.base && Math.abs(i.base[0] - 0.25) < 0.0011 && Math.abs(i.playback.time - 5) < 0.01"},
    {"do": "window.mcViewer.command({cmd: 'seek', time: 8}); window.mcViewer.command({cmd: 'speed', value: 4}); window.mcViewer.command({cmd: 'play'})",
     "until": "!i.playback.playing && i.playback.time > 9.99 && i.base && i.base[0] > 0.4999"}
  ])js";
  nlohmann::json out;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = mc::testing::page_info(port, cond.str(), "viewer_playback", out, false, 90, 0, steps);
  stop = true;
  listener.join();
  ASSERT_EQ(rc, 0) << out.dump();
  ASSERT_EQ(out["steps"].size(), 3u);
  const nlohmann::json& paused = out["steps"][0];
  const nlohmann::json& at5 = out["steps"][1];
  EXPECT_LT(paused["playback"]["time"].get<double>(), 10.0);
  EXPECT_EQ(at5["surfaces"].get<int>(), surfaces);
  EXPECT_EQ(at5["mode"].get<std::string>(), "balancing");
  EXPECT_EQ(out["playback"]["speed"].get<double>(), 4.0);
  EXPECT_TRUE(out["services"].dump().find("bullet_sim") != std::string::npos) << "the recorded heartbeats";
  // 2 s of log at 4x took about half a second, not 2 s: well under the whole test's time.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
  EXPECT_TRUE(heard.empty()) << "the viewer published on the bus while playing a log, first on " << heard[0];
  EXPECT_EQ(viewer.stop(), 0);
}

TEST(ViewerUdp, RefusesALogThatIsNotOneWithTheReason) {
  const std::string bad = write_file("not_a_log.lcmlog", "hello");
  const std::string out = std::string(MC_BUILD_DIR) + "/test/viewer_bad_log.txt";
  const std::string cmd =
      std::string(MC_VIEWER) + " --lcm-url '" + kUrl + "' --config " +
      write_file("viewer_bad.yaml", "port: " + std::to_string(kHttpPort + 5) + "\nlog: " + bad + "\n") + " > " + out +
      " 2>&1";
  EXPECT_NE(WEXITSTATUS(std::system(cmd.c_str())), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("is not an LCM log"), std::string::npos) << text;
}

}  // namespace
