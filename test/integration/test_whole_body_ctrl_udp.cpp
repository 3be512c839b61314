// whole_body_ctrl closing the loop with bullet_sim over UDP multicast, in lockstep (the
// simulator advances one tick per ROBOT_COMMAND, the controller answers every state) and in
// real time: the robot balances and recovers from a 40 N push at the hip.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <vector>

#include "busy_threads.hpp"
#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mc::testing::ChildProcess;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_wbc_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

struct Client {
  lcm::LCM lcm;
  mc::controller_status_t status{};
  int statuses = 0;
  mc::robot_state_t state{};
  std::vector<std::string> reports;  // MC_STATUS messages of whole_body_ctrl
  explicit Client(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<mc::service_status_t, Client*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, Client* c) {
          if (s->name == "whole_body_ctrl") c->reports.push_back(s->message);
        },
        this);
    lcm.subscribeFunction<mc::controller_status_t, Client*>(
        mc::channels::CONTROLLER_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::controller_status_t* s, Client* c) {
          c->status = *s;
          ++c->statuses;
        },
        this);
    lcm.subscribeFunction<mc::robot_state_t, Client*>(
        mc::channels::EST_ROBOT_STATE,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::robot_state_t* s, Client* c) { c->state = *s; },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && Clock::now() < end) lcm.handleTimeout(10);
    return pred();
  }
  bool reported(const std::string& part) const {
    for (const auto& r : reports)
      if (r.find(part) != std::string::npos) return true;
    return false;
  }
  double com_error() const {
    return std::sqrt(status.com_error[0] * status.com_error[0] + status.com_error[1] * status.com_error[1] +
                     status.com_error[2] * status.com_error[2]);
  }
};

void balance_and_push(const std::string& url, const std::string& scene, const std::string& mode) {
  Client client(url);
  const std::string urdf = std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf";
  ChildProcess ctrl(
      {MC_WHOLE_BODY_CTRL, "--lcm-url", url, "--config", write("ctrl", "status_period: 0.01\nmax_state_age: 0.005\n")});
  ChildProcess models(
      {MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", write("models", "urdf: " + urdf + "\nrate: 5\n")});
  ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config",
                    write("sim", "urdf: " + urdf + "\nscene: " + MC_CONFIG_DIR + "/scenes/" + scene +
                                     ".yaml\nmode: " + mode + "\ncommand_timeout: 1.0\n")});
  // start the loop once the controller has the model: a RESET publishes the first state
  mc::sim_command_t reset{};
  reset.command = mc::sim_command_t::RESET;
  reset.base_pose.orientation[0] = 1;
  bool running = false;
  for (int attempt = 0; attempt < 20 && !running; ++attempt) {
    client.lcm.publish(mc::channels::SIM_COMMAND, &reset);
    running = client.wait([&] { return client.statuses > 0; }, 0.5);
  }
  ASSERT_TRUE(running) << "the loop did not start";
  // in real time the robot sagged under the simulator's damping until the controller had the
  // model: start again from the scene, with the controller running (it takes the stance anew)
  const int64_t before_reset = client.state.utime;
  client.lcm.publish(mc::channels::SIM_COMMAND, &reset);
  ASSERT_TRUE(client.wait([&] { return client.state.utime < before_reset || before_reset < 200000; }, 5));
  // 3 s of simulated time standing
  ASSERT_TRUE(client.wait([&] { return client.state.utime >= 3000000; }, 120)) << client.state.utime;
  EXPECT_EQ(client.status.mode, mc::controller_status_t::BALANCING) << client.status.message;
  EXPECT_LT(client.com_error(), 0.005);
  EXPECT_GT(client.state.base_pose.position[2], 0.9);
  EXPECT_GT(client.status.compute_time, 0.0);
  EXPECT_EQ(client.status.num_contacts, 2);
  // a 40 N push at the hip from behind for 0.25 s
  mc::sim_command_t push{};
  push.command = mc::sim_command_t::PUSH;
  push.link = "pelvis";
  push.wrench.force[0] = 40;
  push.duration = 0.25;
  push.base_pose.orientation[0] = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &push);
  double peak = 0;
  const int64_t t_push = client.state.utime;
  ASSERT_TRUE(client.wait(
      [&] {
        peak = std::max(peak, client.com_error());
        return client.state.utime >= t_push + 2250000;
      },
      120));
  EXPECT_GT(peak, 0.002) << "the push did not move the robot";
  EXPECT_LT(client.com_error(), 0.01);
  EXPECT_GT(client.state.base_pose.position[2], 0.9) << "fell";
  EXPECT_EQ(client.status.mode, mc::controller_status_t::BALANCING) << client.status.message;
  EXPECT_EQ(ctrl.stop(), 0);
}

TEST(WholeBodyCtrlUdp, BalancesInLockstepAndRecoversFromAPush) {
  balance_and_push("udpm://239.255.76.67:7781?ttl=0", "flat", "lockstep");
}

// One closed-loop run in lockstep from a RESET with the simulator paused: 1 s of balancing. The
// raw bytes of the state at t = 1 s. With `record`, lcm-logger records every channel meanwhile.
std::vector<uint8_t> lockstep_state_at_one_second(const std::string& url, bool record) {
  Client client(url);
  std::vector<uint8_t> at_one_second;
  client.lcm.subscribeFunction<std::vector<uint8_t>*>(
      mc::channels::EST_ROBOT_STATE,
      [](const lcm::ReceiveBuffer* rb, const std::string&, std::vector<uint8_t>* out) {
        mc::robot_state_t s;
        s.decode(rb->data, 0, static_cast<int>(rb->data_size));
        const auto* p = static_cast<const uint8_t*>(rb->data);
        if (s.utime == 1000000) out->assign(p, p + rb->data_size);
      },
      &at_one_second);
  const std::string urdf = std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf";
  const std::string log = "/tmp/mc_wbc_record_" + std::to_string(getpid()) + ".lcmlog";
  std::unique_ptr<ChildProcess> logger;
  if (record) logger = std::make_unique<ChildProcess>(mc::testing::lcm_logger_command(url, log));
  ChildProcess ctrl({MC_WHOLE_BODY_CTRL, "--lcm-url", url, "--config", write("ctrl", "status_period: 0.01\n")});
  ChildProcess models(
      {MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", write("models", "urdf: " + urdf + "\nrate: 5\n")});
  ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config",
                    write("sim", "urdf: " + urdf + "\nscene: " + MC_CONFIG_DIR +
                                     "/scenes/flat.yaml\nmode: lockstep\ncommand_timeout: 1.0\n")});
  mc::sim_command_t c{};
  c.base_pose.orientation[0] = 1;
  c.command = mc::sim_command_t::RESET;
  bool running = false;
  for (int attempt = 0; attempt < 20 && !running; ++attempt) {
    client.lcm.publish(mc::channels::SIM_COMMAND, &c);
    running = client.wait([&] { return client.statuses > 0; }, 0.5);
  }
  EXPECT_TRUE(running) << "the loop did not start";
  // whatever ran so far ran for however long the wall clock allowed: pause, reset, go
  for (int8_t command : {mc::sim_command_t::PAUSE, mc::sim_command_t::RESET, mc::sim_command_t::RESUME}) {
    c.command = command;
    client.lcm.publish(mc::channels::SIM_COMMAND, &c);
    client.wait([] { return false; }, 0.3);
  }
  c.command = mc::sim_command_t::STEP, c.steps = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &c);
  EXPECT_TRUE(client.wait([&] { return !at_one_second.empty(); }, 60)) << client.state.utime;
  EXPECT_EQ(client.status.mode, mc::controller_status_t::BALANCING) << client.status.message;
  EXPECT_EQ(ctrl.stop(), 0);
  if (logger) {
    EXPECT_EQ(logger->stop(), 0);
    std::ifstream f(log, std::ios::ate | std::ios::binary);
    EXPECT_GT(static_cast<long>(f.tellg()), 1000000L) << "lcm-logger recorded nothing";
    std::remove(log.c_str());
  }
  return at_one_second;
}

// Lockstep takes its time from the messages only, so what else runs cannot change a run:
// recording every channel (a load that once turned a climb into a hold) leaves the state after
// 1 s of balancing bit-identical.
TEST(WholeBodyCtrlUdp, LockstepRunsAreIdenticalWithEveryChannelRecorded) {
  const std::vector<uint8_t> plain = lockstep_state_at_one_second("udpm://239.255.76.67:7784?ttl=0", false);
  const std::vector<uint8_t> recorded = lockstep_state_at_one_second("udpm://239.255.76.67:7784?ttl=0", true);
  ASSERT_FALSE(plain.empty());
  EXPECT_EQ(plain, recorded);
}

// The same paced by the wall clock, on the paper's stairs scene (commands arrive a tick late).
TEST(WholeBodyCtrlUdp, BalancesInRealTimeOnTheStairsSceneAndRecoversFromAPush) {
  balance_and_push("udpm://239.255.76.67:7782?ttl=0", "stairs_paper", "realtime");
}

// ... and with the machine loaded: six busy threads of this process, at the services' priority,
// on two cores (a load of eight and more). Run alone (RUN_SERIAL): the load is the point.
TEST(WholeBodyCtrlUdpLoaded, BalancesInRealTimeWithSixBusyThreadsAndRecoversFromAPush) {
  mc::testing::BusyThreads hogs(6);
  balance_and_push("udpm://239.255.76.67:7786?ttl=0", "stairs_paper", "realtime");
}

// bullet_sim publishing its state at 100 Hz: every state comes 10 ms after the previous one,
// beyond max_state_age (5 ms), and the controller damps and says why on CONTROLLER_STATUS and
// MC_STATUS. A plan for another robot is refused with the reason on MC_STATUS and CONTROLLER_STATUS.
TEST(WholeBodyCtrlUdp, DampsOnLateStatesAndRefusesAPlanForAnotherRobotSayingWhy) {
  const std::string url = "udpm://239.255.76.67:7783?ttl=0";
  Client client(url);
  const std::string urdf = std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf";
  ChildProcess ctrl({MC_WHOLE_BODY_CTRL, "--lcm-url", url, "--config", write("ctrl_late", "status_period: 0.001\n")});
  ChildProcess models(
      {MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", write("models_late", "urdf: " + urdf + "\nrate: 5\n")});
  ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config",
                    write("sim_late", "urdf: " + urdf + "\nscene: " + MC_CONFIG_DIR +
                                          "/scenes/flat.yaml\nmode: realtime\nstate_rate: 100\n")});
  ASSERT_TRUE(client.wait([&] { return client.status.mode == mc::controller_status_t::DAMPING; }, 30))
      << "mode " << int(client.status.mode) << ": " << client.status.message;
  EXPECT_EQ(client.status.message, "state 10.0 ms after the previous one (at most 5.0): damping");
  EXPECT_TRUE(client.wait([&] { return client.reported("state 10.0 ms after the previous one"); }, 5));

  mc::whole_body_plan_t plan{};
  plan.request_id = 5;
  plan.robot_name = "atlas";
  plan.status = mc::whole_body_plan_t::OK;
  client.lcm.publish(mc::channels::WHOLE_BODY_PLAN, &plan);
  EXPECT_TRUE(
      client.wait([&] { return client.reported("plan 5 refused: plan for robot 'atlas', the model is 'toro'"); }, 5));
  EXPECT_EQ(client.status.mode, mc::controller_status_t::DAMPING) << "the refused plan changed the mode";
  // ... and on CONTROLLER_STATUS, for the sender to see without parsing MC_STATUS's text
  EXPECT_TRUE(client.wait([&] { return client.status.refused_plan_request_id == 5; }, 5));
  EXPECT_EQ(client.status.refusal, "plan 5 refused: plan for robot 'atlas', the model is 'toro'");
  EXPECT_EQ(ctrl.stop(), 0);
}

}  // namespace
