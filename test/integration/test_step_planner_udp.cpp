// step_planner as a process over UDP multicast: footsteps up the paper's stairs from the SCENE's
// box tops (bullet_sim publishes the scene), a goal off the map answered NO_PATH with the reason,
// and a capability map of another robot model refused as stale (NO_MAP).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>

#include "box_steps.hpp"
#include "capability_config.hpp"
#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/convert/perception.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/footstep_request_t.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/steps/capability_map.hpp"
#include "mc/surface_map_t.hpp"
#include "mc/whole_body_plan_t.hpp"
#include "model_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kConfig = MC_CONFIG_DIR;

// A capability map of TORO's steps as a box (forward -0.1..0.35 m, aside 0.15..0.35 m, +-0.2 m,
// turning +-0.3 rad): the service reads any map with the right key; building the real one takes
// twenty minutes. `key` empty: the key of TORO's options (config/robots/toro/capability.yaml).
std::string write_map(const std::string& key = "", const std::string& name = "map") {
  mc::CapabilityMap m;
  m.model_hash = mc::read_robot_model(kConfig + "/robots/toro/toro.urdf").content_hash;  // as model_publisher
  const mc::CapabilityConfig toro = mc::load_capability_config(kConfig + "/robots/toro/capability.yaml");
  m.key = key.empty() ? toro.options.key(m.model_hash, toro.grid) : key;
  m.reachable = mc::test::box_step_candidates();
  m.validated = static_cast<int64_t>(m.reachable.size());
  const std::string path = "/tmp/mc_step_planner_udp_" + name + "_" + std::to_string(getpid()) + ".txt";
  m.save(path);
  return path;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_step_planner_udp_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

struct Client {
  lcm::LCM lcm;
  std::vector<mc::footstep_plan_t> plans;
  std::vector<mc::service_status_t> status;
  explicit Client(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<mc::footstep_plan_t, Client*>(
        mc::channels::FOOTSTEP_PLAN,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::footstep_plan_t* p, Client* c) {
          c->plans.push_back(*p);
        },
        this);
    lcm.subscribeFunction<mc::service_status_t, Client*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, Client* c) {
          if (s->name == "step_planner") c->status.push_back(*s);
        },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout = 10.0) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && Clock::now() < end) lcm.handleTimeout(10);
    return pred();
  }
  bool said(const std::string& text) {
    return wait([&] {
      for (const auto& s : status)
        if (s.message.find(text) != std::string::npos) return true;
      return false;
    });
  }
  mc::footstep_plan_t ask(int64_t id, double goal_x, double goal_z) {
    mc::footstep_request_t r{};
    r.request_id = id;
    r.start_left.position[1] = 0.095, r.start_right.position[1] = -0.095;  // the scene's start stance
    r.start_left.orientation[0] = r.start_right.orientation[0] = r.goal.orientation[0] = 1;
    r.goal.position[0] = goal_x, r.goal.position[2] = goal_z;
    r.goal_tolerance = 0.05, r.goal_yaw_tolerance = 0.1;
    const size_t before = plans.size();
    lcm.publish(mc::channels::FOOTSTEP_REQUEST, &r);
    EXPECT_TRUE(wait([&] { return plans.size() > before; })) << "no FOOTSTEP_PLAN for request " << id;
    return plans.empty() ? mc::footstep_plan_t{} : plans.back();
  }
};

TEST(StepPlannerUdp, StepsUpThePaperStairsRefusesAGoalOffTheMapAndAStaleMap) {
  const std::string url = "udpm://239.255.76.67:7827?ttl=0";
  const std::string map = write_map();
  const std::string cfg = write("planner", "capability_map: " + map + "\nsurfaces: scene\n");
  const std::string sim_cfg = write("sim", "urdf: " + kConfig + "/robots/toro/toro.urdf\nscene: " + kConfig +
                                               "/scenes/stairs_paper.yaml\nmode: lockstep\nfixed_base: true\n");
  const std::string model_cfg = write("model", "urdf: " + kConfig + "/robots/toro/toro.urdf\nrate: 2.0\n");
  auto model = std::make_unique<mc::testing::ChildProcess>(
      std::vector<std::string>{MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", model_cfg});
  mc::testing::ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config", sim_cfg});
  mc::testing::ChildProcess planner({MC_STEP_PLANNER, "--lcm-url", url, "--config", cfg});
  Client client(url);
  ASSERT_TRUE(client.said("capability map matches toro")) << "model_publisher's hash is the map's";

  // The top step of config/scenes/stairs_paper.yaml: step_3, x 0.69-0.91, z 0.15.
  mc::footstep_plan_t plan;
  ASSERT_TRUE(client.wait([&] {
    plan = client.ask(1, 0.80, 0.15);
    if (plan.status != mc::footstep_plan_t::NO_MAP) return true;
    client.wait([] { return false; }, 0.1);  // the SCENE arrives at 1 Hz
    return false;
  }));
  ASSERT_EQ(plan.status, mc::footstep_plan_t::OK) << plan.message;
  ASSERT_GE(plan.num_steps, 3);
  const auto& last = plan.steps.back();
  EXPECT_NEAR(last.sole_pose.position[2], 0.15, 1e-9) << "on the top step";
  EXPECT_EQ(last.surface_id, 3) << "the SCENE's fourth shape, step_3";
  bool on_each[4] = {false, false, false, false};
  for (const auto& s : plan.steps)
    if (s.surface_id >= 0 && s.surface_id < 4) on_each[s.surface_id] = true;
  EXPECT_TRUE(on_each[1] || on_each[2]) << "it climbs the steps, it does not jump them";

  const mc::footstep_plan_t off = client.ask(2, 30.0, 0.0);
  EXPECT_EQ(off.status, mc::footstep_plan_t::NO_PATH);
  EXPECT_NE(off.message.find("from the nearest support surface"), std::string::npos) << off.message;

  // Another robot: the map is stale.
  model->stop();
  model.reset();
  mc::robot_model_t other{};
  other.robot_name = "toro";
  other.urdf = "<robot name='toro'/>";
  other.content_hash = "0123456789abcdef";
  client.lcm.publish(mc::channels::ROBOT_MODEL, &other);
  EXPECT_TRUE(client.said("the capability map is stale"));
  const mc::footstep_plan_t stale = client.ask(3, 0.80, 0.15);
  EXPECT_EQ(stale.status, mc::footstep_plan_t::NO_MAP);
  EXPECT_NE(stale.message.find("scripts/mc capability"), std::string::npos) << stale.message;
  planner.stop();

  // The right robot, but a map built with other options (another key): stale too.
  mc::testing::ChildProcess model2({MC_MODEL_PUBLISHER, "--lcm-url", url, "--config", model_cfg});
  mc::testing::ChildProcess planner2(
      {MC_STEP_PLANNER, "--lcm-url", url, "--config",
       write("planner_other", "capability_map: " + write_map("0123456789abcdef", "other") + "\nsurfaces: scene\n")});
  EXPECT_TRUE(client.said("built with other options than"));
  const mc::footstep_plan_t other_options = client.ask(4, 0.80, 0.15);
  EXPECT_EQ(other_options.status, mc::footstep_plan_t::NO_MAP);
  EXPECT_NE(other_options.message.find("capability.yaml"), std::string::npos) << other_options.message;
}

// Over the perceived map: NO_MAP until a SURFACE_MAP arrives, then footsteps onto its surfaces,
// each step naming the map surface it stands on.
TEST(StepPlannerUdp, PlansOverTheSurfaceMapItHears) {
  const std::string url = "udpm://239.255.76.67:7815?ttl=0";
  mc::testing::ChildProcess model({MC_MODEL_PUBLISHER, "--lcm-url", url, "--config",
                                   write("model3", "urdf: " + kConfig + "/robots/toro/toro.urdf\nrate: 2.0\n")});
  mc::testing::ChildProcess planner(
      {MC_STEP_PLANNER, "--lcm-url", url, "--config",
       write("planner3", "capability_map: " + write_map("", "map3") + "\nsurfaces: map\n")});
  Client client(url);
  ASSERT_TRUE(client.said("capability map matches toro"));
  const mc::footstep_plan_t none = client.ask(1, 0.80, 0.10);
  EXPECT_EQ(none.status, mc::footstep_plan_t::NO_MAP);
  EXPECT_NE(none.message.find("no SURFACE_MAP yet"), std::string::npos) << none.message;
  // The ground, then two treads of 0.05 m rise, as surface_mapper publishes them (world frame).
  auto rect = [](int64_t id, double x0, double x1, double y0, double y1, double z) {
    mc::MapSurface m;
    m.id = id;
    m.boundary = {mc::Vec3(x0, y0, z), mc::Vec3(x1, y0, z), mc::Vec3(x1, y1, z), mc::Vec3(x0, y1, z)};
    m.centroid = mc::Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
    m.area = (x1 - x0) * (y1 - y0);
    m.observations = 5;
    m.complete = true;
    return m;
  };
  const mc::surface_map_t map = mc::convert::to_msg(
      {rect(101, -0.5, 0.3, -0.6, 0.6, 0.0), rect(102, 0.3, 0.6, -0.5, 0.5, 0.05), rect(103, 0.6, 1.2, -0.6, 0.6, 0.1)},
      1000);
  mc::footstep_plan_t plan;
  ASSERT_TRUE(client.wait([&] {
    client.lcm.publish(mc::channels::SURFACE_MAP, &map);
    client.wait([] { return false; }, 0.1);
    plan = client.ask(2, 0.90, 0.10);
    return plan.status != mc::footstep_plan_t::NO_MAP;
  }));
  ASSERT_EQ(plan.status, mc::footstep_plan_t::OK) << plan.message;
  EXPECT_EQ(plan.steps.back().surface_id, 103) << "on the second tread";
  bool on_first = false;
  for (const auto& st : plan.steps) {
    EXPECT_TRUE(st.surface_id >= 101 && st.surface_id <= 103) << st.surface_id;
    on_first |= st.surface_id == 102;
    const double z = st.surface_id == 101 ? 0.0 : st.surface_id == 102 ? 0.05 : 0.1;
    EXPECT_NEAR(st.sole_pose.position[2], z, 1e-9) << "on its surface's plane";
  }
  EXPECT_TRUE(on_first) << "up the first tread, not over it";
}

// The two planners together: a FROM_FOOTSTEPS request that names step_planner's FOOTSTEP_PLAN
// onto the first step (contact_planner keeps the plans it hears) comes back as a whole-body
// plan; one naming a plan never heard, or one without a path, is refused with the reason.
TEST(StepPlannerUdp, ItsFootstepsBecomeAWholeBodyPlan) {
  const std::string url = "udpm://239.255.76.67:7828?ttl=0";
  const std::string map = write_map();
  mc::testing::ChildProcess model({MC_MODEL_PUBLISHER, "--lcm-url", url, "--config",
                                   write("model2", "urdf: " + kConfig + "/robots/toro/toro.urdf\nrate: 2.0\n")});
  mc::testing::ChildProcess sim({MC_BULLET_SIM, "--lcm-url", url, "--config",
                                 write("sim2", "urdf: " + kConfig + "/robots/toro/toro.urdf\nscene: " + kConfig +
                                                   "/scenes/stairs_paper.yaml\nmode: lockstep\n")});
  mc::testing::ChildProcess steps({MC_STEP_PLANNER, "--lcm-url", url, "--config",
                                   write("planner2", "capability_map: " + map + "\nsurfaces: scene\n")});
  mc::testing::ChildProcess contacts({MC_CONTACT_PLANNER, "--lcm-url", url, "--config",
                                      write("contacts", "task_dir: " + kConfig +
                                                            "/tasks\nretries: 1\nstance: {max_restarts: 2, "
                                                            "singular_joints: [l_knee, r_knee]}\n")});
  Client client(url);
  std::vector<mc::whole_body_plan_t> plans;
  client.lcm.subscribeFunction<mc::whole_body_plan_t, std::vector<mc::whole_body_plan_t>*>(
      mc::channels::WHOLE_BODY_PLAN,
      [](const lcm::ReceiveBuffer*, const std::string&, const mc::whole_body_plan_t* p,
         std::vector<mc::whole_body_plan_t>* out) { out->push_back(*p); },
      &plans);
  ASSERT_TRUE(client.said("capability map matches toro"));
  // The simulator publishes its state on a command (lockstep): the contact planner needs one.
  mc::sim_command_t reset{};
  reset.command = mc::sim_command_t::RESET;
  reset.base_pose.orientation[0] = 1;
  client.lcm.publish(mc::channels::SIM_COMMAND, &reset);
  client.wait([] { return false; }, 1.0);

  mc::footstep_plan_t steps_plan;  // onto step_1 (x 0.25-0.47, z 0.05)
  ASSERT_TRUE(client.wait([&] {
    steps_plan = client.ask(1, 0.36, 0.05);
    if (steps_plan.status != mc::footstep_plan_t::NO_MAP) return true;
    client.wait([] { return false; }, 0.1);
    return false;
  }));
  ASSERT_EQ(steps_plan.status, mc::footstep_plan_t::OK) << steps_plan.message;
  const mc::footstep_plan_t no_path = client.ask(2, 30.0, 0.0);
  ASSERT_EQ(no_path.status, mc::footstep_plan_t::NO_PATH);
  auto ask_contacts = [&](int64_t id, int64_t footstep_plan) {
    mc::contact_plan_request_t r{};
    r.utime = 1;
    r.request_id = id;
    r.mode = mc::contact_plan_request_t::FROM_FOOTSTEPS;
    r.footstep_plan_id = footstep_plan;  // no footsteps of its own: the named plan's
    r.seed = 1;
    r.time_limit = 60;
    const size_t before = plans.size();
    client.lcm.publish(mc::channels::CONTACT_PLAN_REQUEST, &r);
    EXPECT_TRUE(client.wait([&] { return plans.size() > before; }, 90.0)) << "no WHOLE_BODY_PLAN for " << id;
    return plans.empty() ? mc::whole_body_plan_t{} : plans.back();
  };
  const mc::whole_body_plan_t unknown = ask_contacts(5, 999);
  EXPECT_EQ(unknown.status, mc::whole_body_plan_t::INVALID_REQUEST);
  EXPECT_NE(unknown.message.find("names FOOTSTEP_PLAN 999, which has not been heard"), std::string::npos)
      << unknown.message;
  const mc::whole_body_plan_t pathless = ask_contacts(6, 2);
  EXPECT_EQ(pathless.status, mc::whole_body_plan_t::INVALID_REQUEST);
  EXPECT_NE(pathless.message.find("FOOTSTEP_PLAN 2 has no steps to take: " + no_path.message), std::string::npos)
      << pathless.message;
  const mc::whole_body_plan_t whole = ask_contacts(7, steps_plan.request_id);
  EXPECT_EQ(whole.request_id, 7);
  EXPECT_EQ(whole.status, mc::whole_body_plan_t::OK) << whole.message;
}

}  // namespace
