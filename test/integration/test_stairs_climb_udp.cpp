// The paper's experiment (Sec. VII) as four processes over UDP multicast: bullet_sim in lockstep
// on the stairs with the handrail, model_publisher, contact_planner planning from the scene's task
// file, and whole_body_ctrl following the plan (grasping and releasing the rail through
// SIM_COMMAND). The robot must end with both feet on the top step within 3 cm of the plan.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <functional>
#include <memory>

#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"
#include "pipeline_client.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mc::testing::ChildProcess;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_climb_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

using Client = mc::testing::PipelineClient;

// The four processes on one multicast group, the loop started from the scene's stance.
struct Climb {
  std::string url, config = MC_CONFIG_DIR;
  Client client;
  std::unique_ptr<ChildProcess> ctrl, planner, models, sim;
  explicit Climb(const std::string& u) : url(u), client(u) {
    start_controller();
    planner = std::make_unique<ChildProcess>(std::vector<std::string>{
        MC_CONTACT_PLANNER, "--lcm-url", url, "--config", write("planner", "task_dir: " + config + "/tasks\n")});
    models = std::make_unique<ChildProcess>(
        std::vector<std::string>{MC_MODEL_PUBLISHER, "--lcm-url", url, "--config",
                                 write("models", "urdf: " + config + "/robots/toro/toro.urdf\nrate: 5\n")});
    sim = std::make_unique<ChildProcess>(std::vector<std::string>{
        MC_BULLET_SIM, "--lcm-url", url, "--config",
        write("sim", "urdf: " + config + "/robots/toro/toro.urdf\nscene: " + config +
                         "/scenes/stairs_paper.yaml\nmode: lockstep\ncommand_timeout: 1.0\n")});
  }
  void start_controller() {
    ctrl = std::make_unique<ChildProcess>(std::vector<std::string>{MC_WHOLE_BODY_CTRL, "--lcm-url", url, "--config",
                                                                   write("ctrl", "follow_plans: true\n")});
  }
  bool start_loop() { return client.start_loop(0.2); }
  // Asks for the scene's plan until the planner has what it needs; "" or why not.
  std::string plan() {
    for (int attempt = 1; attempt <= 20; ++attempt) {
      mc::contact_plan_request_t r{};
      r.request_id = attempt;
      r.mode = mc::contact_plan_request_t::FROM_SCENE;
      r.seed = 1;
      client.lcm.publish(mc::channels::CONTACT_PLAN_REQUEST, &r);
      if (!client.wait([&] { return client.plan.request_id == attempt; }, 60)) return "no answer";
      if (client.plan.status == mc::whole_body_plan_t::OK) return "";
      if (client.plan.message.find("received yet") == std::string::npos) return client.plan.message;
      client.listen(0.5);
    }
    return "the planner never had its inputs";
  }
  // Both soles on the top step within 3 cm of the task's last footsteps, the robot upright.
  void expect_on_the_top_step() {
    client.listen(1.0);  // settle on the final stance
    const mc::Model model = mc::load_urdf_file(config + "/robots/toro/toro.urdf");
    const mc::convert::RobotState s = mc::convert::to_state(model, client.state);
    mc::Data d(model);
    mc::forward_kinematics(model, d, s.config);
    const mc::Vec3 left = mc::frame_pose(model, d, model.frame("l_sole")).p;
    const mc::Vec3 right = mc::frame_pose(model, d, model.frame("r_sole")).p;
    // config/tasks/stairs_paper.yaml: the last footsteps, on the top step
    EXPECT_LT((left - mc::Vec3(0.80, 0.095, 0.15)).norm(), 0.03) << left.transpose();
    EXPECT_LT((right - mc::Vec3(0.80, -0.095, 0.15)).norm(), 0.03) << right.transpose();
    EXPECT_GT(s.config.base_position.z(), 1.0) << "fell";
  }
  bool done(double timeout) {
    return client.wait([&] { return client.status.message.find("done") != std::string::npos || client.held; }, timeout);
  }
};

TEST(StairsClimbUdp, PlannedFromTheSceneAndExecutedInClosedLoop) {
  Climb climb("udpm://239.255.76.67:7791?ttl=0");
  Client& client = climb.client;
  ASSERT_TRUE(climb.start_loop()) << "the loop did not start";
  ASSERT_EQ(climb.plan(), "");
  ASSERT_TRUE(client.wait([&] { return client.status.mode == mc::controller_status_t::FOLLOWING; }, 10))
      << client.status.message;
  const double duration = client.plan.waypoints.back().time;
  // follow it to the end (lockstep runs faster than real time)
  ASSERT_TRUE(climb.done(20 + 2.0 * duration)) << client.status.message;
  EXPECT_FALSE(client.held) << client.status.message;
  climb.expect_on_the_top_step();
  EXPECT_EQ(climb.ctrl->stop(), 0);
}

// kill -9 of whole_body_ctrl a third of the way up. In lockstep the simulation waits for it; the
// restarted controller balances where the robot is, asks the planner for its last plan
// (LAST_PLAN), resumes it from the point the robot is at, and the climb ends on the top step.
TEST(StairsClimbUdp, ARestartedControllerResumesThePlanAndTheClimbCompletes) {
  Climb climb("udpm://239.255.76.67:7792?ttl=0");
  Client& client = climb.client;
  ASSERT_TRUE(climb.start_loop()) << "the loop did not start";
  ASSERT_EQ(climb.plan(), "");
  const int64_t id = client.plan.request_id;
  const double duration = client.plan.waypoints.back().time;
  ASSERT_TRUE(client.wait([&] { return client.status.plan_time > duration / 3; }, 20 + duration))
      << client.status.message;
  EXPECT_EQ(climb.ctrl->stop(SIGKILL), 128 + SIGKILL);
  const double killed_at = client.status.plan_time;
  client.statuses = 0;
  climb.start_controller();
  mc::sim_command_t step{};  // the simulation waits for a command: one tick for the new controller
  step.command = mc::sim_command_t::STEP, step.steps = 1;
  step.base_pose.orientation[0] = 1;
  int polls = 0;
  ASSERT_TRUE(client.wait(
      [&] {
        if (client.statuses == 0 && ++polls % 20 == 0) client.lcm.publish(mc::channels::SIM_COMMAND, &step);
        return client.statuses > 0 && client.status.mode == mc::controller_status_t::FOLLOWING &&
               client.status.plan_request_id == id;
      },
      30))
      << client.status.message << "\n"
      << client.all_reports();
  EXPECT_NE(client.status.message.find("resumed plan " + std::to_string(id)), std::string::npos)
      << client.status.message;
  ASSERT_TRUE(climb.done(20 + 2.0 * (duration - killed_at))) << client.status.message;
  EXPECT_FALSE(client.held) << client.status.message;
  climb.expect_on_the_top_step();
  EXPECT_EQ(climb.ctrl->stop(), 0);
}

}  // namespace
