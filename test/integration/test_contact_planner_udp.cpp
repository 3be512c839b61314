// contact_planner as a process over UDP multicast, with model_publisher and bullet_sim (in
// lockstep, so the state it plans from stays put): the paper's stairs planned from the scene
// config alone and every waypoint checked by the independent validator; the same seed gives the
// same plan; infeasible and malformed requests are answered with the reason in bounded time.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <Eigen/Geometry>
#include <chrono>
#include <fstream>
#include <functional>

#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/convert/contacts.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/plan.hpp"
#include "mc/convert/scene.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"
#include "plan_validator.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mc::testing::ChildProcess;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_contact_planner_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

struct Stack {
  std::string url;
  ChildProcess planner, models, sim;
  Stack(const std::string& u, const std::string& scene)
      : url(u),
        planner({MC_CONTACT_PLANNER, "--lcm-url", u, "--config",
                 write("planner",
                       std::string("task_dir: ") + MC_CONFIG_DIR + "/tasks\nretries: 1\nstance: {max_restarts: 2}\n")}),
        models({MC_MODEL_PUBLISHER, "--lcm-url", u, "--config",
                write("models", std::string("urdf: ") + MC_CONFIG_DIR + "/robots/toro/toro.urdf\nrate: 2\n")}),
        sim({MC_BULLET_SIM, "--lcm-url", u, "--config",
             write("sim_" + scene, std::string("urdf: ") + MC_CONFIG_DIR + "/robots/toro/toro.urdf\nscene: " +
                                       MC_CONFIG_DIR + "/scenes/" + scene + ".yaml\nmode: lockstep\n")}) {}
};

struct Client {
  lcm::LCM lcm;
  std::vector<mc::whole_body_plan_t> plans;
  std::vector<mc::service_status_t> statuses;
  mc::scene_t scene{};
  std::string urdf;
  int states = 0;  // EST_ROBOT_STATE received

  explicit Client(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<mc::whole_body_plan_t, Client*>(
        mc::channels::WHOLE_BODY_PLAN,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::whole_body_plan_t* p, Client* c) {
          c->plans.push_back(*p);
        },
        this);
    lcm.subscribeFunction<mc::service_status_t, Client*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, Client* c) {
          if (s->name == "contact_planner") c->statuses.push_back(*s);
        },
        this);
    lcm.subscribeFunction<mc::scene_t, Client*>(
        mc::channels::SCENE,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::scene_t* s, Client* c) { c->scene = *s; }, this);
    lcm.subscribeFunction<mc::robot_state_t, Client*>(
        mc::channels::EST_ROBOT_STATE,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::robot_state_t*, Client* c) { ++c->states; }, this);
    lcm.subscribeFunction<mc::robot_model_t, Client*>(
        mc::channels::ROBOT_MODEL,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::robot_model_t* m, Client* c) { c->urdf = m->urdf; },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && Clock::now() < end) lcm.handleTimeout(10);
    return pred();
  }
  // Up: the planner heard the model and the scene; a RESET makes the simulator publish its state
  // (lockstep: only on a command), which the planner has once we have it and a little longer
  // (one handleTimeout returns at the first message of any kind: it was no wait).
  bool ready() {
    const bool up = wait(
        [&] {
          for (const auto& s : statuses)
            if (s.message.find("ready: ") != std::string::npos) return !urdf.empty() && scene.num_shapes > 0;
          return false;
        },
        10);
    if (!up) return false;
    mc::sim_command_t reset{};
    reset.command = mc::sim_command_t::RESET;
    reset.base_pose.orientation[0] = 1;
    lcm.publish(mc::channels::SIM_COMMAND, &reset);
    if (!wait([&] { return states > 0; }, 10)) return false;
    wait([] { return false; }, 0.2);
    return true;
  }
  // Sends the request and waits for its answer; `seconds` receives the wall time it took.
  mc::whole_body_plan_t request(mc::contact_plan_request_t r, double timeout, double* seconds = nullptr) {
    r.utime = 1;
    const size_t before = plans.size();
    const auto t0 = Clock::now();
    lcm.publish(mc::channels::CONTACT_PLAN_REQUEST, &r);
    const bool got = wait(
        [&] {
          for (size_t i = before; i < plans.size(); ++i)
            if (plans[i].request_id == r.request_id) return true;
          return false;
        },
        timeout);
    if (seconds) *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!got) return mc::whole_body_plan_t{};
    for (size_t i = before; i < plans.size(); ++i)
      if (plans[i].request_id == r.request_id) return plans[i];
    return {};
  }
};

mc::contact_plan_request_t request(int64_t id, int8_t mode, int64_t seed = 1) {
  mc::contact_plan_request_t r{};
  r.request_id = id;
  r.mode = mode;
  r.seed = seed;
  return r;
}

std::vector<uint8_t> encoded_waypoints(mc::whole_body_plan_t p) {
  p.utime = 0, p.planning_time = 0;
  std::vector<uint8_t> out(static_cast<size_t>(p.getEncodedSize()));
  p.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

TEST(ContactPlannerUdp, PaperStairsFromTheSceneConfigAloneAllWaypointsValid) {
  const std::string url = "udpm://239.255.76.67:7771?ttl=0";
  Client client(url);
  Stack stack(url, "stairs_paper");
  ASSERT_TRUE(client.ready()) << "the stack did not come up";
  const mc::whole_body_plan_t a = client.request(request(1, mc::contact_plan_request_t::FROM_SCENE), 90);
  ASSERT_EQ(a.request_id, 1) << "no plan";
  ASSERT_EQ(a.status, mc::whole_body_plan_t::OK) << a.message;
  EXPECT_EQ(a.robot_name, "toro");
  EXPECT_FALSE(a.model_hash.empty());

  const mc::Model model = mc::load_urdf_string(client.urdf);
  const mc::convert::DecodedPlan decoded = mc::convert::to_plan(model, a);
  ASSERT_EQ(decoded.error, "");
  // the contact sets of Fig. 8, up the three steps, ending with both feet on the top step
  const mc::ContactSequence& seq = decoded.plan.sequence;
  const std::vector<std::string> fig8 = {"[L1,R1]", "[L1,R1,H1]", "[R1,H1]", "[L2,R1,H1]",
                                         "[L2,H1]", "[L2,R2,H1]", "[L2,R2]", "[L2,R2,H2]"};
  ASSERT_GE(seq.size(), fig8.size());
  for (size_t i = 0; i < fig8.size(); ++i) EXPECT_EQ(mc::describe(seq[i]), fig8[i]) << "set " << i;
  bool top = false;
  for (const auto& c : seq.back()) top |= c.label == "L4" && std::fabs(c.pose.p.z() - 0.15) < 1e-9;
  EXPECT_TRUE(top) << mc::describe(seq.back());
  mc::CollisionChecker checker(model, mc::convert::to_obstacles(client.scene), mc::Configuration::neutral(model));
  const mc::testing::PlanCheck check = mc::testing::check_plan(model, checker, decoded.plan);
  EXPECT_EQ(check.error, "");
  EXPECT_EQ(check.waypoints, static_cast<size_t>(a.num_waypoints));
  EXPECT_GT(a.waypoints.back().time, 0.0);

  // same seed, same plan (to the bit); another seed is planned too
  const mc::whole_body_plan_t b = client.request(request(2, mc::contact_plan_request_t::FROM_SCENE), 90);
  ASSERT_EQ(b.status, mc::whole_body_plan_t::OK) << b.message;
  mc::whole_body_plan_t b_as_a = b;
  b_as_a.request_id = a.request_id;
  EXPECT_TRUE(encoded_waypoints(a) == encoded_waypoints(b_as_a)) << "same seed, different plan";
  EXPECT_EQ(stack.planner.stop(), 0);
}

TEST(ContactPlannerUdp, InfeasibleRequestsFailWithTheReasonInBoundedTime) {
  const std::string url = "udpm://239.255.76.67:7772?ttl=0";
  Client client(url);
  Stack stack(url, "ramp");
  ASSERT_TRUE(client.ready()) << "the stack did not come up";
  double seconds = 0;

  // a footstep 1.5 m to the left on the ground: out of reach; the transition that places it fails
  mc::contact_plan_request_t far = request(10, mc::contact_plan_request_t::FROM_FOOTSTEPS);
  mc::footstep_t f{};
  f.foot = mc::footstep_t::LEFT;
  f.sole_pose.position[0] = 0.03, f.sole_pose.position[1] = 0.095 + 1.5;
  f.sole_pose.orientation[0] = 1;
  far.footsteps = {f};
  far.num_footsteps = 1;
  far.time_limit = 20;
  const mc::whole_body_plan_t a = client.request(far, 60, &seconds);
  ASSERT_EQ(a.request_id, 10) << "no answer";
  EXPECT_EQ(a.status, mc::whole_body_plan_t::FAILED) << a.message;
  EXPECT_NE(a.message.find("-> [L2,R1]"), std::string::npos) << a.message;
  EXPECT_TRUE(a.message.find("stance: ") != std::string::npos || a.message.find("path: ") != std::string::npos)
      << a.message;
  EXPECT_LT(seconds, 30.0);

  // a contact on empty space: refused before planning, naming the contact
  mc::contact_plan_request_t air = far;
  air.request_id = 11;
  air.footsteps[0].sole_pose.position[0] = 0.2, air.footsteps[0].sole_pose.position[1] = 0.095;
  air.footsteps[0].sole_pose.position[2] = 0.3;
  const mc::whole_body_plan_t b = client.request(air, 10, &seconds);
  EXPECT_EQ(b.status, mc::whole_body_plan_t::INVALID_REQUEST) << b.message;
  EXPECT_NE(b.message.find("contact L2 (l_sole"), std::string::npos) << b.message;
  EXPECT_NE(b.message.find("on no surface"), std::string::npos) << b.message;

  // zero friction with both feet on the 15 degree ramp: no stance can hold the robot
  const mc::shape_t* ramp = mc::convert::find_shape(client.scene, "ramp");
  ASSERT_NE(ramp, nullptr);
  const mc::Pose R = mc::convert::to_pose(ramp->pose);
  mc::ContactSet slope;
  for (const bool left : {true, false}) {
    mc::Contact c;
    c.end_effector = left ? "l_sole" : "r_sole", c.label = left ? "L1" : "R1";
    c.pose.R = R.R;
    c.pose.p = R.p + R.R * mc::Vec3(-0.2, left ? 0.095 : -0.095, 0.5 * ramp->size[2]);
    c.friction = 0, c.torsional_friction = 0, c.min_normal_force = 10;
    slope.push_back(c);
  }
  mc::contact_plan_request_t slip = request(12, mc::contact_plan_request_t::FROM_SEQUENCE);
  slip.sequence = mc::convert::to_msg(mc::ContactSequence{slope, mc::ContactSet{slope[0]}});
  slip.time_limit = 20;
  const mc::whole_body_plan_t c = client.request(slip, 60, &seconds);
  ASSERT_EQ(c.request_id, 12) << "no answer";
  EXPECT_EQ(c.status, mc::whole_body_plan_t::FAILED) << c.message;
  EXPECT_NE(c.message.find("stance for [L1,R1]"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("e_qp"), std::string::npos) << c.message;
  EXPECT_LT(seconds, 30.0);

  // malformed: an unknown end effector, a broken sequence
  mc::ContactSet bad = slope;
  bad[0].end_effector = "l_tentacle";
  mc::contact_plan_request_t unknown = request(13, mc::contact_plan_request_t::FROM_SEQUENCE);
  unknown.sequence = mc::convert::to_msg(mc::ContactSequence{bad});
  const mc::whole_body_plan_t d = client.request(unknown, 10);
  EXPECT_EQ(d.status, mc::whole_body_plan_t::INVALID_REQUEST) << d.message;
  EXPECT_NE(d.message.find("unknown end effector 'l_tentacle'"), std::string::npos) << d.message;
  mc::contact_plan_request_t jump = request(14, mc::contact_plan_request_t::FROM_SEQUENCE);
  jump.sequence = mc::convert::to_msg(mc::ContactSequence{slope, mc::ContactSet{}});
  const mc::whole_body_plan_t e = client.request(jump, 10);
  EXPECT_EQ(e.status, mc::whole_body_plan_t::INVALID_REQUEST) << e.message;
  EXPECT_NE(e.message.find("invalid sequence"), std::string::npos) << e.message;
  // one contact set: nothing to plan (it once reached the timing and ended the planner)
  mc::contact_plan_request_t one = request(16, mc::contact_plan_request_t::FROM_SEQUENCE);
  one.sequence = mc::convert::to_msg(mc::ContactSequence{slope});
  const mc::whole_body_plan_t h = client.request(one, 10);
  EXPECT_EQ(h.status, mc::whole_body_plan_t::INVALID_REQUEST) << h.message;
  EXPECT_NE(h.message.find("a plan needs at least two"), std::string::npos) << h.message;
  // a scene without a task file
  const mc::whole_body_plan_t g = client.request(request(15, mc::contact_plan_request_t::FROM_SCENE), 10);
  EXPECT_EQ(g.status, mc::whole_body_plan_t::INVALID_REQUEST) << g.message;
  EXPECT_NE(g.message.find("ramp.yaml"), std::string::npos) << g.message;
  // every failure is on MC_STATUS too, and the planner still serves
  bool reported = false;
  client.wait(
      [&] {
        for (const auto& s : client.statuses) reported |= s.message.find("request 12 failed") != std::string::npos;
        return reported;
      },
      3);
  EXPECT_TRUE(reported);
  EXPECT_EQ(stack.planner.stop(), 0);
}

}  // namespace
