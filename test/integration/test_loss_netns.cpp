// Control over a lossy link (run by netns_loss.sh inside the controller's network namespace):
// bullet_sim in real time in the other namespace, MC_LOSS_PERCENT of the packets lost each way,
// so states reach whole_body_ctrl with gaps and commands reach the simulation with gaps. The
// robot must balance, absorb a push, and climb the paper's stairs from the scene's plan.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>

#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"
#include "pipeline_client.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mc::testing::ChildProcess;

const std::string kUrl = "udpm://239.255.76.67:7811?ttl=1";  // ttl 1: across the veth

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_loss_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// A process in the simulation's namespace.
std::vector<std::string> in_sim_netns(std::vector<std::string> argv) {
  const char* ns = std::getenv("MC_SIM_NETNS");
  argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", ns ? ns : "missing"});
  return argv;
}

struct Stack : mc::testing::PipelineClient {
  const std::string config = MC_CONFIG_DIR;
  ChildProcess ctrl{{MC_WHOLE_BODY_CTRL, "--lcm-url", kUrl, "--config", write("ctrl", "follow_plans: true\n")}};
  ChildProcess planner{
      {MC_CONTACT_PLANNER, "--lcm-url", kUrl, "--config", write("planner", "task_dir: " + config + "/tasks\n")}};
  ChildProcess models{in_sim_netns({MC_MODEL_PUBLISHER, "--lcm-url", kUrl, "--config",
                                    write("models", "urdf: " + config + "/robots/toro/toro.urdf\nrate: 5\n")})};
  ChildProcess sim{in_sim_netns({MC_BULLET_SIM, "--lcm-url", kUrl, "--config",
                                 write("sim", "urdf: " + config + "/robots/toro/toro.urdf\nscene: " + config +
                                                  "/scenes/stairs_paper.yaml\nmode: realtime\n")})};
  Stack() : PipelineClient(kUrl) {}
  // The controller running, then the scene's stance taken again with it: the robot may have
  // fallen before (the simulation runs in real time, and the model reaches the controller over
  // the lossy link), and a fallen controller balances again only after a reset.
  bool start() {
    mc::sim_command_t reset{};
    reset.command = mc::sim_command_t::RESET;
    reset.base_pose.orientation[0] = 1;
    if (!wait([&] { return statuses > 0; }, 20)) return false;
    lcm.publish(mc::channels::SIM_COMMAND, &reset);
    if (!wait([&] { return state.utime > 0 && state.utime < 500000; }, 5)) return false;
    if (!wait([&] { return status.mode == mc::controller_status_t::BALANCING; }, 5)) return false;
    fallen = held = false;  // before the reset does not count
    listen(2.0);            // standing
    return !fallen;
  }
  // Over 2 s the link loses packets: that share of the 1 kHz states (one per ms of simulated
  // time) is missing on this side; binomial, n states at loss p: standard deviation
  // sqrt(n p (1 - p)). A figure at a loss that is not in effect would measure nothing.
  void expect_the_loss_in_effect() {
    const int before = states;
    const int64_t t0 = state.utime;
    listen(2.0);
    const double p = std::atof(std::getenv("MC_LOSS_PERCENT") ? std::getenv("MC_LOSS_PERCENT") : "0") / 100.0;
    const double sent = static_cast<double>(state.utime - t0) / 1000.0;
    const double lost = sent - (states - before);
    EXPECT_GT(sent, 1000.0) << "the simulation is not running in real time";
    EXPECT_NEAR(lost, sent * p, 5 * std::sqrt(sent * p * (1 - p)) + 2) << "the drop rule is not in effect";
  }
  double com_error() const {
    return std::sqrt(status.com_error[0] * status.com_error[0] + status.com_error[1] * status.com_error[1] +
                     status.com_error[2] * status.com_error[2]);
  }
};

TEST(LossNetns, BalancesAndAbsorbsAPushOverALossyLink) {
  Stack s;
  ASSERT_TRUE(s.start()) << "the loop did not start: " << s.status.message;
  s.expect_the_loss_in_effect();
  mc::sim_command_t push{};
  push.command = mc::sim_command_t::PUSH;
  push.link = "pelvis";
  push.wrench.force[0] = 40;
  push.duration = 0.25;
  push.base_pose.orientation[0] = 1;
  s.lcm.publish(mc::channels::SIM_COMMAND, &push);
  s.listen(3.0);
  EXPECT_FALSE(s.fallen) << s.status.message;
  EXPECT_EQ(s.status.mode, mc::controller_status_t::BALANCING) << s.status.message;
  EXPECT_LT(s.com_error(), 0.01);
  EXPECT_GT(s.state.base_pose.position[2], 0.9);
}

TEST(LossNetns, ClimbsThePaperStairsOverALossyLink) {
  Stack s;
  ASSERT_TRUE(s.start()) << "the loop did not start: " << s.status.message;
  s.expect_the_loss_in_effect();
  bool planned = false;
  for (int attempt = 1; attempt <= 20 && !planned; ++attempt) {
    mc::contact_plan_request_t r{};
    r.request_id = attempt, r.mode = mc::contact_plan_request_t::FROM_SCENE, r.seed = 1;
    s.lcm.publish(mc::channels::CONTACT_PLAN_REQUEST, &r);
    // the plan is large (hundreds of kB in many fragments): over the lossy link its multicast
    // copy can be lost like any packet; ask again
    if (!s.wait([&] { return s.plan.request_id == attempt; }, 30)) continue;
    planned = s.plan.status == mc::whole_body_plan_t::OK;
    if (!planned) s.listen(0.5);
  }
  ASSERT_TRUE(planned) << s.plan.message;
  const double duration = s.plan.waypoints.back().time;
  ASSERT_TRUE(s.wait([&] { return s.status.message.find("done") != std::string::npos || s.held || s.fallen; },
                     30 + 1.5 * duration))
      << s.status.message;
  EXPECT_FALSE(s.held) << s.status.message;
  EXPECT_FALSE(s.fallen) << s.status.message;
  s.listen(1.0);
  // the top step of config/scenes/stairs_paper.yaml is at 0.15 m: the pelvis is above it
  EXPECT_GT(s.state.base_pose.position[2], 0.15 + 0.9) << "not on the top step";
  EXPECT_GT(s.state.base_pose.position[0], 0.6);
}

}  // namespace
