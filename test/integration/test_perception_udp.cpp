// The perception pipeline as processes over UDP multicast: model_publisher, bullet_sim (lockstep,
// the base held on the paper's stairs), camera_sim and surface_mapper. 30 Hz of depth images
// with none lost in transport, the treads mapped where the scene has them (undistorted by the
// multipliers `scripts/mc calibrate` learns), bad images and states refused with the reason while
// the map goes on, and the same images giving the same map in two fresh mappers.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <thread>

#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/joint_command_t.hpp"
#include "mc/obstacle_map_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/surface_map_t.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kConfig = MC_CONFIG_DIR;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_perception_udp_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

struct Client {
  lcm::LCM lcm;
  std::vector<std::vector<uint8_t>> depth_raw;
  std::vector<int64_t> depth_utime;
  std::vector<std::vector<uint8_t>> map_raw;
  mc::surface_map_t map{};
  int obstacle_maps = 0, occupied = 0;
  int64_t last_state_utime = 0;
  mc::robot_state_t state{};
  std::vector<double> hold;  // the first state's joint positions: the posture held
  std::vector<mc::service_status_t> mapper_status, camera_status;

  explicit Client(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<Client*>(
        mc::channels::CAMERA_DEPTH,
        [](const lcm::ReceiveBuffer* rb, const std::string&, Client* c) {
          const auto* p = static_cast<const uint8_t*>(rb->data);
          c->depth_raw.emplace_back(p, p + rb->data_size);
          mc::depth_image_t m;
          m.decode(rb->data, 0, static_cast<int>(rb->data_size));
          c->depth_utime.push_back(m.utime);
        },
        this);
    lcm.subscribeFunction<Client*>(
        mc::channels::EST_ROBOT_STATE,
        [](const lcm::ReceiveBuffer* rb, const std::string&, Client* c) {
          c->state.decode(rb->data, 0, static_cast<int>(rb->data_size));
          c->last_state_utime = c->state.utime;
          if (c->hold.empty()) {
            c->hold = c->state.joint_position;
            for (size_t j = 0; j < c->hold.size(); ++j)  // looking 0.35 rad further down: the first step in view
              if (c->state.joint_name[j] == "neck_pitch") c->hold[j] = 0.35;
          }
        },
        this);
    lcm.subscribeFunction<Client*>(
        mc::channels::SURFACE_MAP,
        [](const lcm::ReceiveBuffer* rb, const std::string&, Client* c) {
          const auto* p = static_cast<const uint8_t*>(rb->data);
          c->map_raw.emplace_back(p, p + rb->data_size);
          c->map.decode(rb->data, 0, static_cast<int>(rb->data_size));
        },
        this);
    lcm.subscribeFunction<mc::obstacle_map_t, Client*>(
        mc::channels::OBSTACLE_MAP,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::obstacle_map_t* m, Client* c) {
          ++c->obstacle_maps;
          c->occupied = 0;
          for (int8_t v : m->occupied) c->occupied += v != 0;
        },
        this);
    lcm.subscribeFunction<mc::service_status_t, Client*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, Client* c) {
          if (s->name == "surface_mapper") c->mapper_status.push_back(*s);
          if (s->name == "camera_sim") c->camera_status.push_back(*s);
        },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout = 10.0) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && Clock::now() < end) lcm.handleTimeout(5);
    return pred();
  }
  static bool said(const std::vector<mc::service_status_t>& st, const std::string& text) {
    for (const auto& s : st)
      if (s.message.find(text) != std::string::npos) return true;
    return false;
  }
  // Holds the first posture by the simulator's joint PD (the base is fixed), then steps.
  void step(int n) {
    if (!hold.empty()) {
      const mc::joint_command_t j = mc::convert::pd_hold_command(state, hold, 400.0, 20.0);
      lcm.publish(mc::channels::ROBOT_COMMAND, &j);
    }
    mc::sim_command_t c{};
    c.command = mc::sim_command_t::STEP;
    c.steps = n;
    c.base_pose.orientation[0] = 1;
    lcm.publish(mc::channels::SIM_COMMAND, &c);
  }
};

// The head camera's multipliers, made once by `scripts/mc calibrate` (a neck sweep over flat
// ground, on its own LCM URL): the mapper undistorts the stairs with what it learned there.
const std::string& multipliers() {
  static const std::string path = [] {
    const std::string out = "/tmp/mc_perception_udp_multipliers_" + std::to_string(getpid()) + ".txt";
    const std::string cmd = "MC_BUILD_DIR=" MC_BUILD_DIR
                            " MC_CALIBRATION_URL='udpm://239.255.76.67:7825?ttl=0' bash " MC_SOURCE_DIR
                            "/scripts/calibrate.sh --frames 120 --out " +
                            out + " >/tmp/mc_perception_udp_calibrate.log 2>&1";
    return std::system(cmd.c_str()) == 0 ? out : std::string();
  }();
  return path;
}

std::string mapper_config(const std::string& name, const std::string& queue) {
  return write(name, "queue: " + queue + "\nmultipliers: " + multipliers() + "\n");
}

struct Tread {
  double x, z;
};
const Tread kTreads[] = {{0.36, 0.05}, {0.58, 0.10}, {0.80, 0.15}};  // config/scenes/stairs_paper.yaml

TEST(PerceptionUdp, ThirtyHertzOfDepthNoneLostTreadsMappedBadImagesRefusedReplaysTheSame) {
  const std::string url = "udpm://239.255.76.67:7821?ttl=0";
  const std::string sim_cfg = write("sim", "urdf: " + kConfig + "/robots/toro/toro.urdf\nscene: " + kConfig +
                                               "/scenes/stairs_paper.yaml\nmode: lockstep\nfixed_base: true\n");
  const std::string model_cfg = write("model", "urdf: " + kConfig + "/robots/toro/toro.urdf\nrate: 2.0\n");
  ASSERT_FALSE(multipliers().empty()) << "scripts/mc calibrate failed: /tmp/mc_perception_udp_calibrate.log";
  // lcm-logger records the images for the replay below; it is up once its file exists.
  const std::string log = "/tmp/mc_perception_udp_" + std::to_string(getpid()) + ".lcmlog";
  std::remove(log.c_str());
  mc::testing::ChildProcess logger({"/usr/bin/lcm-logger", "--lcm-url=" + url, "--quiet", "-c", "CAMERA_DEPTH", log});
  for (int i = 0; i < 200 && !std::ifstream(log).good(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(std::ifstream(log).good()) << "lcm-logger did not start";
  Client client(url);
  // The mapper first, subscribed (its first heartbeat comes after its subscriptions) before
  // camera_sim exists: camera_sim may render the simulator's first state before any tick, and
  // that image must reach the mapper too.
  mc::testing::ChildProcess mapper({MC_SURFACE_MAPPER, "--lcm-url", url, "--config", mapper_config("live", "latest")});
  ASSERT_TRUE(client.wait([&] { return !client.mapper_status.empty(); }, 20.0)) << "surface_mapper did not start";
  mc::testing::ChildProcess model({MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", model_cfg});
  mc::testing::ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config", sim_cfg});
  // The schema's defaults are config/services/camera_sim.yaml's; zlib makes an image ~4x fewer
  // datagrams (two cores, five processes: fewer chances to lose one).
  mc::testing::ChildProcess camera({MC_CAMERA_SIM, "--lcm-url", url, "--config", write("camera", "compress: true\n")});
  // camera_sim needs ROBOT_MODEL and SCENE before it renders: step until the first image.
  ASSERT_TRUE(client.wait([&] { return !client.camera_status.empty(); }, 20.0)) << "camera_sim did not start";
  for (int i = 0; i < 2000 && client.depth_utime.empty(); ++i) {
    client.step(1);
    client.wait([] { return false; }, 0.01);
  }
  ASSERT_FALSE(client.depth_utime.empty()) << "no CAMERA_DEPTH";
  const size_t first = client.depth_utime.size();
  // 60 exposures at the camera's 30 Hz, paced in real time.
  const int frames = 60;
  for (int f = 0; f < frames; ++f) {
    const auto due = Clock::now() + std::chrono::microseconds(33333);
    client.step(33);  // and the hold command's tick: 34 ms, one exposure (two now and then: 1/30 s < 34 ms)
    client.wait([&] { return client.depth_utime.size() >= first + f + 1; }, 2.0);
    while (Clock::now() < due) client.lcm.handleTimeout(1);
  }
  // Exposures on the grid of 1/30 s from the first, in the state's time: each at the first
  // state at or after its instant (1 ms ticks), none skipped. The 34 states of a step arrive in a
  // burst, more than LCM holds per subscription by default (30: the runtime asks for 1000); a
  // state still lost on the way would delay one exposure by a tick or two, never the grid.
  ASSERT_TRUE(client.wait([&] { return client.depth_utime.size() > first + frames / 2; }));
  const int64_t u0 = client.depth_utime.front();
  int64_t last_k = 0, late = 0;
  for (size_t i = 1; i < client.depth_utime.size(); ++i) {
    // Instant k is at k/30 s exactly (integer maths: no drift of a rounded period).
    const int64_t t = client.depth_utime[i] - u0, k = t * 30 / 1000000, instant = (k * 1000000 + 29) / 30;
    const int64_t offset = t - (instant + 999) / 1000 * 1000;  // after the first 1 ms tick at or after it
    EXPECT_EQ(k, last_k + 1) << "image " << i << " at " << t << " us: an exposure skipped or doubled";
    EXPECT_LE(offset, 3000) << "image " << i << " at " << t << " us: late for its instant " << instant;
    late += offset >= 1000;
    last_k = k;
  }
  const int64_t expected = (client.last_state_utime - u0) * 30 / 1000000 + 1;
  EXPECT_NEAR(static_cast<double>(client.depth_utime.size()), static_cast<double>(expected), 1.0)
      << "one image per exposure up to the last state";
  std::printf("%zu exposures, %lld a tick or more late (states lost on the way)\n", client.depth_utime.size(),
              static_cast<long long>(late));
  // Every image reached the mapper: processed + dropped (latest wins while it is busy; four
  // processes share two cores here) == sent.
  long long processed = 0, dropped = 0;
  ASSERT_TRUE(client.wait(
      [&] {
        if (client.mapper_status.empty()) return false;
        processed = dropped = 0;
        std::sscanf(client.mapper_status.back().message.c_str(), "%lld frames, %lld dropped", &processed, &dropped);
        return processed + dropped == static_cast<long long>(client.depth_utime.size());
      },
      5.0))
      << (client.mapper_status.empty() ? "no status" : client.mapper_status.back().message) << " for "
      << client.depth_utime.size() << " images";
  EXPECT_EQ(client.map_raw.size(), static_cast<size_t>(processed)) << "a map per processed image";
  std::printf("%lld images mapped, %lld dropped while busy\n", processed, dropped);
  // The treads, where the scene has them.
  for (const Tread& t : kTreads) {
    bool found = false;
    for (const auto& s : client.map.surfaces) {
      // Undistorted by the multipliers: heights within 5 mm (0.2 % of the 1.7 m range left by
      // the calibration, plus noise averaged over thousands of pixels).
      if (std::hypot(s.centroid[0] - t.x, s.centroid[1]) > 0.03 || std::fabs(s.centroid[2] - t.z) > 0.005) continue;
      found = true;
      EXPECT_GT(s.normal[2], std::cos(0.05));
      EXPECT_NEAR(s.area, 0.22 * 0.70, 0.02);
      EXPECT_GE(s.observation_count, processed / 2);  // seen in most of the images mapped
    }
    if (!found)
      for (const auto& s : client.map.surfaces)
        std::printf("mapped %lld at %.3f %.3f %.3f, area %.3f, %d views\n", static_cast<long long>(s.id), s.centroid[0],
                    s.centroid[1], s.centroid[2], s.area, s.observation_count);
    EXPECT_TRUE(found) << "tread at x " << t.x;
  }
  EXPECT_GE(client.obstacle_maps, 2);
  EXPECT_GT(client.occupied, 10);

  // A bad image is refused with the reason; the map goes on.
  mc::depth_image_t bad;
  mc::depth_image_t good;
  good.decode(client.depth_raw.back().data(), 0, static_cast<int>(client.depth_raw.back().size()));
  bad = good;
  bad.encoding = mc::depth_image_t::ENCODING_RAW_U16;
  bad.data.assign(static_cast<size_t>(good.width) * good.height, 0);  // half the pixels' bytes
  bad.size = static_cast<int32_t>(bad.data.size());
  const size_t maps = client.map_raw.size();
  int bad_images = 0;
  auto refused = [&](const mc::depth_image_t& m, const std::string& reason) {
    client.lcm.publish(mc::channels::CAMERA_DEPTH, &m);
    ++bad_images;
    EXPECT_TRUE(client.wait([&] { return Client::said(client.mapper_status, reason); }, 5.0)) << reason;
  };
  refused(bad, "307200 bytes of pixels for 640x480 (expected 614400)");
  mc::depth_image_t dark = good;  // nothing in range
  dark.encoding = mc::depth_image_t::ENCODING_RAW_U16;
  dark.data.assign(static_cast<size_t>(good.width) * good.height * 2, 0);
  dark.size = static_cast<int32_t>(dark.data.size());
  refused(dark, "has no returns");
  mc::depth_image_t nan = good;
  nan.fx = std::nan("");
  refused(nan, "rejected a message on CAMERA_DEPTH");
  mc::depth_image_t jumped = good;
  jumped.utime += 33333;
  jumped.camera_pose.position[0] += 2.0;
  refused(jumped, "the camera pose jumped 2.000 m");
  EXPECT_EQ(client.map_raw.size(), maps) << "no map from a refused image";
  // The next image jumps back (skipped as well, the reference taken anew); then maps again.
  client.step(34);
  client.step(34);
  EXPECT_TRUE(client.wait([&] { return client.map_raw.size() > maps; }, 5.0)) << "the mapper stopped";
  const std::vector<uint8_t> live_map = client.map_raw.back();
  // A state with a joint the model does not have: camera_sim names it and renders on.
  mc::robot_state_t odd = client.state;
  odd.utime += 1000000;
  odd.joint_name[0] = "tail_wag";
  client.lcm.publish(mc::channels::EST_ROBOT_STATE, &odd);
  EXPECT_TRUE(client.wait([&] { return Client::said(client.camera_status, "unknown joint name 'tail_wag'"); }, 5.0));
  // camera_sim's images, not our bad ones, less the one after the jump (it jumps back: skipped)
  const size_t good_images = client.depth_raw.size() - bad_images - 1;
  logger.stop();
  mapper.stop();
  camera.stop();
  sim.stop();
  model.stop();

  // Replay: lcm-logplayer plays the recorded images (and our bad one) into two fresh mappers
  // (queue: all); their maps are byte-identical, and the live one's when it dropped none.
  std::vector<std::vector<uint8_t>> finals;
  for (int run = 0; run < 2; ++run) {
    const std::string rurl = "udpm://239.255.76.67:" + std::to_string(7822 + run) + "?ttl=0";
    mc::testing::ChildProcess m({MC_SURFACE_MAPPER, "--lcm-url", rurl, "--config", mapper_config("replay", "all")});
    Client c(rurl);
    c.wait([&] { return !c.mapper_status.empty(); }, 5.0);  // it is up
    mc::testing::ChildProcess player({"/usr/bin/lcm-logplayer", "--lcm-url=" + rurl, log});
    ASSERT_TRUE(c.wait([&] { return c.map_raw.size() >= good_images; }, 30.0))
        << c.map_raw.size() << " of " << good_images;
    finals.push_back(c.map_raw.back());
    // These mappers never heard a robot state: they say the self filter is off.
    EXPECT_TRUE(Client::said(c.mapper_status, "no EST_ROBOT_STATE near the images' time"));
  }
  std::remove(log.c_str());
  EXPECT_EQ(finals[0], finals[1]) << "the same images, the same map";
  if (dropped == 0) {
    EXPECT_EQ(finals[0], live_map) << "the live mapper's map (it dropped none)";
  }
}

}  // namespace
