// A plan followed in real time on a loaded machine (issue #18): bullet_sim in real time on the
// paper's stairs, model_publisher and whole_body_ctrl over UDP multicast, and six busy threads of
// this process at the services' priority on two cores (a load of eight and more). With 18 the
// simulator itself falls to a fifth of real time and says so (lockstep is the answer there). The plan, made
// here by libmc's planner from the robot's state, puts the left foot on the first step. A late
// state pauses the plan and it goes on once the states flow again: the robot must put its foot
// on the step and neither fall nor hold. Run alone (RUN_SERIAL): the load is the point.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <fstream>

#include "busy_threads.hpp"
#include "child_process.hpp"
#include "mc/convert/plan.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "pipeline_client.hpp"
#include "stairs_fixture.hpp"

namespace {

using mc::testing::ChildProcess;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_load_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

int count(const std::vector<std::string>& reports, const std::string& part) {
  int n = 0;
  for (const auto& r : reports) n += r.find(part) != std::string::npos;
  return n;
}

TEST(PlanUnderLoadUdp, TheFirstStepInRealTimeWithSixBusyThreads) {
  const std::string url = "udpm://239.255.76.67:7787?ttl=0", config = MC_CONFIG_DIR;
  const std::string urdf = config + "/robots/toro/toro.urdf";
  mc::testing::PipelineClient client(url);
  ChildProcess ctrl({MC_WHOLE_BODY_CTRL, "--lcm-url", url, "--config", write("ctrl", "status_period: 0.01\n")});
  ChildProcess models({MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", write("models", "urdf: " + urdf + "\n")});
  ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config",
                    write("sim", "urdf: " + urdf + "\nscene: " + config +
                                     "/scenes/stairs_paper.yaml\nmode: realtime\ncommand_timeout: 1.0\n")});
  ASSERT_TRUE(client.start_loop(2.0)) << "the loop did not start";
  ASSERT_EQ(client.status.mode, mc::controller_status_t::BALANCING) << client.status.message;

  mc::testing::BusyThreads hogs(6);
  // the left foot onto the first step, planned from where the robot stands now
  const mc::Model model = mc::load_urdf_file(urdf);
  const mc::convert::RobotState s = mc::convert::to_state(model, client.state);
  mc::Data d(model);
  mc::forward_kinematics(model, d, s.config);
  mc::ContactSet feet;
  for (const auto& [ee, label] : {std::pair<const char*, const char*>{"l_sole", "L1"}, {"r_sole", "R1"}}) {
    const mc::Pose X = mc::frame_pose(model, d, model.frame(ee));
    feet.push_back(mc::testing::foot_contact(ee, label, X.p, mc::yaw_of(X)));
  }
  const mc::Contact l2 = mc::testing::foot_contact("l_sole", "L2", mc::Vec3(0.36, feet[0].pose.p.y(), 0.05));
  mc::CollisionChecker checker(model, mc::testing::stairs_obstacles(), mc::Configuration::neutral(model));
  mc::SequencePlanOptions o;
  o.stance = mc::testing::toro_stance_options();
  const mc::SequencePlan plan = mc::plan_sequence(model, &checker, mc::build_contact_sequence(feet, {l2}, {}),
                                                  mc::to_com_configuration(model, d, s.config), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  mc::whole_body_plan_t m = mc::convert::to_msg(model, plan);
  m.request_id = 1;
  client.listen(0.05);  // the latest state: planning took a while
  m.utime = client.state.utime;
  m.start_utime = client.state.utime + 200000;
  client.lcm.publish(mc::channels::WHOLE_BODY_PLAN, &m);

  // real time: the plan's motion, its 2 s blend, and the pauses the load costs
  const bool done = client.wait(
      [&] { return client.status.message.find("done") != std::string::npos || client.held || client.fallen; },
      plan.duration + 60);
  hogs.stop();
  EXPECT_TRUE(done) << client.status.message << "\n" << client.all_reports();
  EXPECT_FALSE(client.fallen) << client.all_reports();
  EXPECT_FALSE(client.held) << client.all_reports();
  client.listen(1.0);
  const mc::convert::RobotState end = mc::convert::to_state(model, client.state);
  mc::forward_kinematics(model, d, end.config);
  const mc::Vec3 left = mc::frame_pose(model, d, model.frame("l_sole")).p;
  EXPECT_LT((left - l2.pose.p).norm(), 0.03) << left.transpose();
  EXPECT_GT(end.config.base_position.z(), 0.9) << "fell";
  // every pause the load caused was lifted
  const int paused = count(client.reports, "damping; plan 1 paused at");
  const int resumed = count(client.reports, "plan 1 resumed at");
  EXPECT_EQ(resumed, paused) << client.all_reports();
  std::printf("plan of %.1f s followed under load: %d pauses, %d resumptions\n", plan.duration, paused, resumed);
  EXPECT_EQ(ctrl.stop(), 0);
}

}  // namespace
