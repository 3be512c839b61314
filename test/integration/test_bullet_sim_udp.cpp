// bullet_sim as a process over UDP multicast, in lockstep: stepping, determinism across runs,
// the state's noise model, rejection of bad commands with reasons, the command timeout.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <functional>
#include <random>
#include <thread>

#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/joint_command_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::string write_config(
    const std::string& name, const std::string& scene, const std::string& mode = "lockstep",
    const std::string& more = "noise: {seed: 3, base_position: 0.001, base_orientation: 0.001, base_drift: 0.001}\n") {
  const std::string path = "/tmp/mc_bullet_sim_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "urdf: " << MC_CONFIG_DIR << "/robots/toro/toro.urdf\n"
                      << "scene: " << MC_CONFIG_DIR << "/scenes/" << scene << ".yaml\n"
                      << "mode: " << mode << "\nft_sensors: [l_ankle_ft, r_ankle_ft, l_wrist_ft, r_wrist_ft]\n"
                      << "imu_frame: pelvis\n"
                      << more;
  return path;
}

struct SimProcess : mc::testing::ChildProcess {
  SimProcess(const std::string& url, const std::string& config)
      : ChildProcess({MC_BULLET_SIM, "--lcm-url", url, "--config", config}) {
    EXPECT_TRUE(started());
  }
};

struct Client {
  lcm::LCM lcm;
  std::vector<std::vector<uint8_t>> states;  // raw EST_ROBOT_STATE payloads
  mc::robot_state_t last_state{};
  std::vector<mc::service_status_t> statuses;
  int scenes = 0;
  mc::scene_t scene{};

  explicit Client(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<Client*>(
        mc::channels::EST_ROBOT_STATE,
        [](const lcm::ReceiveBuffer* rb, const std::string&, Client* c) {
          const auto* p = static_cast<const uint8_t*>(rb->data);
          c->states.emplace_back(p, p + rb->data_size);
          c->last_state.decode(rb->data, 0, static_cast<int>(rb->data_size));
        },
        this);
    lcm.subscribeFunction<mc::service_status_t, Client*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, Client* c) {
          if (s->name == "bullet_sim") c->statuses.push_back(*s);
        },
        this);
    lcm.subscribeFunction<mc::scene_t, Client*>(
        mc::channels::SCENE,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::scene_t* s, Client* c) {
          c->scene = *s;
          ++c->scenes;
        },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout = 5.0) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && Clock::now() < end) lcm.handleTimeout(10);
    return pred();
  }
  bool says(const std::string& text) {
    return wait([&] {
      for (const auto& s : statuses)
        if (s.message.find(text) != std::string::npos) return true;
      return false;
    });
  }
  void step(int n) {
    mc::sim_command_t c{};
    c.command = mc::sim_command_t::STEP;
    c.steps = n;
    c.base_pose.orientation[0] = 1;
    lcm.publish(mc::channels::SIM_COMMAND, &c);
  }
  void command(const std::vector<std::string>& names, const std::vector<double>& tau) {
    mc::joint_command_t c{};
    c.robot_name = "toro";
    c.num_joints = static_cast<int32_t>(names.size());
    c.joint_name = names;
    c.torque = tau;
    c.position = c.velocity = c.kp = c.kd = std::vector<double>(names.size(), 0.0);
    lcm.publish(mc::channels::ROBOT_COMMAND, &c);
  }
};

TEST(BulletSimUdp, LockstepStepsPublishesStateAndScene) {
  const std::string url = "udpm://239.255.76.67:7761?ttl=0";
  Client client(url);
  SimProcess sim(url, write_config("step", "stairs_paper"));
  ASSERT_TRUE(client.wait([&] { return client.scenes > 0 && !client.states.empty(); })) << "no SCENE or state";
  EXPECT_EQ(client.scene.name, "stairs_paper");
  EXPECT_EQ(client.last_state.utime, 0);
  client.step(25);
  ASSERT_TRUE(client.wait([&] { return client.last_state.utime == 25000; })) << client.last_state.utime;
  EXPECT_EQ(client.last_state.num_joints, 27);
  EXPECT_EQ(client.last_state.num_ft_sensors, 4);
  EXPECT_EQ(client.last_state.imu.frame, "pelvis");
  EXPECT_GT(client.last_state.num_link_contacts, 0);  // standing on the ground
  EXPECT_EQ(sim.stop(), 0);
}

// The state's noise model has the configured statistics. The base is held fixed, so the
// reported base position is the true one plus the noise (and the drift): from 1000 ticks the
// sample standard deviation is within 15% of the configured one (its own relative error is
// 1/sqrt(2 N) = 2.2%), the mean within 5 standard errors of the truth. Joint positions move by
// ~1e-4 rad per tick under the timeout's damping, so their tick-to-tick differences have
// sqrt(2) times the encoder noise. The drift is a random walk: its increments per tick have
// base_drift * sqrt(dt). The IMU on the held pelvis reads no rotation and g upwards.
using States = std::vector<mc::robot_state_t>;

States sample_states(const std::string& url, const std::string& name, const std::string& noise) {
  Client client(url);
  SimProcess sim(url, write_config(name, "flat", "lockstep", "fixed_base: true\nnoise: " + noise + "\n"));
  States out;
  EXPECT_TRUE(client.wait([&] { return !client.states.empty(); }));
  for (int tick = 5; tick <= 1000; tick += 5) {  // a few ticks at a time: a burst of 1000 states overflows the socket
    client.step(5);
    EXPECT_TRUE(client.wait([&] { return client.last_state.utime == tick * 1000; })) << client.last_state.utime;
  }
  for (const auto& raw : client.states) {
    mc::robot_state_t s;
    s.decode(raw.data(), 0, static_cast<int>(raw.size()));
    out.push_back(s);
  }
  EXPECT_EQ(sim.stop(), 0);
  return out;
}

double sample_std(const std::vector<double>& x, double* mean = nullptr) {
  double m = 0, v = 0;
  for (double e : x) m += e;
  m /= x.size();
  for (double e : x) v += (e - m) * (e - m);
  if (mean) *mean = m;
  return std::sqrt(v / (x.size() - 1));
}

TEST(BulletSimUdp, StateNoiseAndDriftHaveTheConfiguredStatisticsAndTheImuReadsRest) {
  const std::string url = "udpm://239.255.76.67:7765?ttl=0";
  // consecutive ticks only (a datagram lost on the way would join two increments)
  const auto increments = [](const States& sample, const std::function<double(const mc::robot_state_t&)>& f) {
    std::vector<double> d;
    for (size_t i = 1; i < sample.size(); ++i)
      if (sample[i].utime - sample[i - 1].utime == 1000) d.push_back(f(sample[i]) - f(sample[i - 1]));
    return d;
  };
  const States drifting = sample_states(url, "drift", "{seed: 5, base_drift: 0.01}");
  ASSERT_GE(drifting.size(), 900u);
  const auto base_y = [](const mc::robot_state_t& s) { return s.base_pose.position[1]; };
  EXPECT_NEAR(sample_std(increments(drifting, base_y)), 0.01 * std::sqrt(0.001), 0.15 * 0.01 * std::sqrt(0.001));
  // the IMU on the held pelvis (no IMU noise configured): no rotation, and the specific force
  // of standing still, g upwards, in its own frame
  const mc::imu_t& imu = drifting.back().imu;
  // (0, 0, 9.81) rotated by the inverse of the unit quaternion (w, u): v + 2 w (v x u) + 2 u x (u x v)
  const double w = imu.orientation[0], u[3] = {imu.orientation[1], imu.orientation[2], imu.orientation[3]};
  const auto cross = [](const double* a, const double* b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const double g[3] = {0, 0, 9.81};
  const std::array<double, 3> gu = cross(g, u), ug = cross(u, g), uug = cross(u, ug.data());
  double up[3];
  for (int k = 0; k < 3; ++k) up[k] = g[k] + 2 * w * gu[k] + 2 * uug[k];
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(imu.angular_velocity[k], 0, 1e-9);
    EXPECT_NEAR(imu.linear_acceleration[k], up[k], 1e-6);
  }
  // the held base position, up to the first tick's drift (3e-4 m)
  const double truth = drifting.front().base_pose.position[0];

  const States noisy = sample_states(url, "noise", "{seed: 5, base_position: 0.002, joint_position: 0.01}");
  ASSERT_GE(noisy.size(), 900u);
  std::vector<double> x;
  for (const auto& s : noisy) x.push_back(s.base_pose.position[0]);
  double mean = 0;
  EXPECT_NEAR(sample_std(x, &mean), 0.002, 0.15 * 0.002);
  EXPECT_NEAR(mean, truth, 5 * 0.002 / std::sqrt(double(x.size())) + 0.0015);  // zero-mean noise
  const auto knee = [](const mc::robot_state_t& s) { return s.joint_position[3]; };
  EXPECT_NEAR(sample_std(increments(noisy, knee)), std::sqrt(2.0) * 0.01, 0.15 * std::sqrt(2.0) * 0.01);
}

// The same commands give the same trajectory, to the bit, in two separate runs.
std::vector<uint8_t> run_sequence(const std::string& url) {
  Client client(url);
  SimProcess sim(url, write_config("det", "flat"));
  EXPECT_TRUE(client.wait([&] { return !client.states.empty(); }));
  std::vector<std::string> names;
  for (const char* j : {"l_knee", "r_knee", "l_hip_pitch", "r_hip_pitch", "waist_yaw"}) names.push_back(j);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 15);
  for (int k = 1; k <= 300; ++k) {
    std::vector<double> tau;
    for (size_t j = 0; j < names.size(); ++j) tau.push_back(n(rng));
    client.command(names, tau);
    // closed loop: wait for the tick this command caused
    EXPECT_TRUE(client.wait([&] { return client.last_state.utime == k * 1000; })) << "tick " << k;
  }
  sim.stop();
  return client.states.back();
}

TEST(BulletSimUdp, LockstepRunsAreBitIdentical) {
  const auto a = run_sequence("udpm://239.255.76.67:7762?ttl=0");
  const auto b = run_sequence("udpm://239.255.76.67:7762?ttl=0");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(BulletSimUdp, BadCommandsAreRejectedWithReasonsAndTheSimKeepsRunning) {
  const std::string url = "udpm://239.255.76.67:7763?ttl=0";
  Client client(url);
  SimProcess sim(url, write_config("bad", "stairs_paper"));
  ASSERT_TRUE(client.wait([&] { return !client.states.empty(); }));

  client.command({"l_knee"}, {std::nan("")});
  EXPECT_TRUE(client.says("rejected a message on ROBOT_COMMAND: invalid: torque[0] is not finite"));
  client.command({"l_kneee"}, {1.0});
  EXPECT_TRUE(client.says("ROBOT_COMMAND: invalid: unknown joint name 'l_kneee'"));

  mc::sim_command_t grasp{};
  grasp.command = mc::sim_command_t::GRASP;
  grasp.link = "l_grasp";
  grasp.target = "handrail";
  grasp.base_pose.orientation[0] = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &grasp);
  EXPECT_TRUE(client.says("GRASP refused: l_grasp is "));  // standing: the rail is out of reach
  mc::sim_command_t push = grasp;
  push.command = mc::sim_command_t::PUSH;
  push.link = "tail";
  push.duration = 0.1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &push);
  EXPECT_TRUE(client.says("PUSH refused: no link 'tail'"));

  // still serving; and no command for 0.1 s of simulated time (a few ticks at a time: a burst of
  // 100 states can overflow the socket on a loaded machine and lose the last one)
  for (int tick = 5; tick <= 100; tick += 5) {
    client.step(5);
    EXPECT_TRUE(client.wait([&] { return client.last_state.utime == tick * 1000; })) << client.last_state.utime;
  }
  EXPECT_TRUE(client.says("no ROBOT_COMMAND for 0.05 s: joints damped")) << [&] {
    std::string all;
    for (const auto& st : client.statuses) all += st.message + "\n";
    return all;
  }();
  EXPECT_EQ(sim.stop(), 0);
}

// A state no robot can be in (here a base 5 m out where 2 m is the configured bound, as a base at
// 5e28 m once was after a fall) is the physics diverging: reported as ERROR and never published;
// nothing runs until a RESET, after which the simulation serves again.
TEST(BulletSimUdp, ADivergedStateIsReportedNotPublished) {
  const std::string url = "udpm://239.255.76.67:7766?ttl=0";
  Client client(url);
  SimProcess sim(url, write_config("diverge", "flat", "lockstep", "divergence: {max_base_distance: 2.0}\n"));
  ASSERT_TRUE(client.wait([&] { return !client.states.empty(); }));
  mc::sim_command_t reset{};
  reset.command = mc::sim_command_t::RESET;
  reset.reset_to_state = true;
  reset.base_pose.position[0] = 5, reset.base_pose.position[2] = 1;
  reset.base_pose.orientation[0] = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &reset);
  ASSERT_TRUE(client.wait([&] { return client.last_state.base_pose.position[0] == 5; }));
  const size_t published = client.states.size();
  client.step(10);
  EXPECT_TRUE(client.says("simulation diverged at t = 0.001 s: the base's distance from the origin"));
  EXPECT_TRUE(client.says("stopped until a RESET"));
  client.step(10);
  client.wait([] { return false; }, 0.3);
  EXPECT_EQ(client.states.size(), published) << "a diverged state was published";
  EXPECT_EQ(client.statuses.back().state, mc::service_status_t::ERROR);
  reset.reset_to_state = false;  // the scene's initial state
  client.lcm.publish(mc::channels::SIM_COMMAND, &reset);
  client.step(5);
  EXPECT_TRUE(client.wait([&] { return client.last_state.utime == 5000; })) << client.last_state.utime;
  EXPECT_EQ(sim.stop(), 0);
}

TEST(BulletSimUdp, RealTimeModeFollowsTheWallClockAndPauses) {
  const std::string url = "udpm://239.255.76.67:7764?ttl=0";
  Client client(url);
  SimProcess sim(url, write_config("rt", "flat", "realtime"));
  ASSERT_TRUE(client.wait([&] { return client.last_state.utime > 100000; }));
  const auto t0 = Clock::now();
  const int64_t u0 = client.last_state.utime;
  const int scenes0 = client.scenes;
  client.wait([] { return false; }, 2.5);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double simulated = (client.last_state.utime - u0) * 1e-6;
  EXPECT_NEAR(simulated / wall, 1.0, 0.1) << simulated << " s simulated in " << wall << " s";
  // SCENE at 1 Hz: two or three of them in 2.5 s
  EXPECT_GE(client.scenes - scenes0, 2);
  EXPECT_LE(client.scenes - scenes0, 3);
  mc::sim_command_t pause{};
  pause.command = mc::sim_command_t::PAUSE;
  pause.base_pose.orientation[0] = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &pause);
  client.wait([] { return false; }, 0.2);
  const int64_t paused_at = client.last_state.utime;
  client.wait([] { return false; }, 0.5);
  EXPECT_EQ(client.last_state.utime, paused_at) << "time went on while paused";
  pause.command = mc::sim_command_t::RESUME;
  client.lcm.publish(mc::channels::SIM_COMMAND, &pause);
  EXPECT_TRUE(client.wait([&] { return client.last_state.utime > paused_at + 100000; }));
  EXPECT_EQ(sim.stop(), 0);
}

// A machine too slow for real time (here: the simulator stopped for 2 s of a 5 s window) is
// said on MC_STATUS with the pace achieved and what to do; once the pace is back, so is OK.
TEST(BulletSimUdp, RealTimeModeSaysWhenTheMachineIsTooSlow) {
  const std::string url = "udpm://239.255.76.67:7767?ttl=0";
  Client client(url);
  SimProcess sim(url, write_config("slow", "flat", "realtime", "fixed_base: true\n"));  // no controller here
  ASSERT_TRUE(client.wait([&] { return client.last_state.utime > 100000; }));
  auto said = [&](const std::string& text) {
    for (const auto& s : client.statuses)
      if (s.message.find(text) != std::string::npos) return true;
    return false;
  };
  client.wait([] { return false; }, 5.5);  // past the start-up window
  EXPECT_FALSE(said("slower than real time")) << "an idle machine keeps real time";
  kill(sim.pid(), SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(sim.pid(), SIGCONT);
  ASSERT_TRUE(client.wait([&] { return said("slower than real time"); }, 8.0));
  for (const auto& s : client.statuses)
    if (s.message.find("slower than real time") != std::string::npos) {
      EXPECT_EQ(s.state, mc::service_status_t::DEGRADED);
      EXPECT_NE(s.message.find("scripts/mc demo --lockstep"), std::string::npos) << s.message;
      double simulated = 0, wall = 0;
      ASSERT_EQ(std::sscanf(s.message.c_str(), "slower than real time: %lf s simulated in %lf s", &simulated, &wall), 2)
          << s.message;
      EXPECT_NEAR(wall - simulated, 2.0, 0.5) << s.message;  // the 2 s stopped, less what it caught up
      break;
    }
  EXPECT_TRUE(client.wait([&] { return said("real time again"); }, 12.0));
  EXPECT_EQ(sim.stop(), 0);
}

}  // namespace
