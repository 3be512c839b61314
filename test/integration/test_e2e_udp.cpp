// Fig. 1 end to end over UDP multicast, in lockstep, on a short course: eight processes
// (bullet_sim, model_publisher, camera_sim, surface_mapper, step_planner, contact_planner on the
// perceived terrain, whole_body_ctrl, mission). The robot is given a goal stance on a 0.05 m step
// 0.5 m ahead that it only knows from its camera: it must end standing on the step, with every
// footstep on a surface of SURFACE_MAP, without the controller ever holding or falling. A goal
// on no perceived surface fails with the reason and leaves the robot balanced where it is.
// lcm-logger records the run; each service, fed the recording's inputs on its clock by
// `scripts/mc replay LOG --only SERVICE --check`, publishes exactly what it published.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "capability_config.hpp"
#include "child_process.hpp"
#include "mc/channels.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/mission_goal_t.hpp"
#include "mc/mission_status_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/steps/capability_map.hpp"
#include "mc/surface_map_t.hpp"
#include "model_file.hpp"
#include "pipeline_client.hpp"

namespace {

using mc::testing::ChildProcess;
const std::string kConfig = MC_CONFIG_DIR;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mc_e2e_" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// TORO's steps as a box under the key step_planner expects (the real map takes twenty minutes to
// build): strides of at most 0.25 m, shorter than box_steps.hpp's 0.35 m, which the stance IK
// accepts but the balancing controller of a quasi-static plan does not always follow.
std::string write_capability_map() {
  mc::CapabilityMap m;
  m.model_hash = mc::read_robot_model(kConfig + "/robots/toro/toro.urdf").content_hash;
  const mc::CapabilityConfig toro = mc::load_capability_config(kConfig + "/robots/toro/capability.yaml");
  m.key = toro.options.key(m.model_hash, toro.grid);
  for (double dx = -0.05; dx <= 0.25 + 1e-9; dx += 0.025)
    for (double dy = 0.175; dy <= 0.25 + 1e-9; dy += 0.025)
      for (double dz = -0.1; dz <= 0.1 + 1e-9; dz += 0.025)
        for (double dyaw = -0.2; dyaw <= 0.2 + 1e-9; dyaw += 0.1) m.reachable.push_back({dx, dy, dz, dyaw});
  m.validated = static_cast<int64_t>(m.reachable.size());
  const std::string path = "/tmp/mc_e2e_capability_" + std::to_string(getpid()) + ".txt";
  m.save(path);
  return path;
}

// The course: flat ground and one 0.05 m step from x = 0.25 to 0.65; the robot at x = -0.2 with
// its neck pitched down (the head camera sees the step from the start).
const char* kScene = R"(name: e2e_short_step
robot:
  base_position: [-0.2, 0, 0]
  joints: {neck_pitch: 0.25, l_hip_pitch: -0.15, l_knee: 0.3, l_ankle_pitch: -0.15,
           r_hip_pitch: -0.15, r_knee: 0.3, r_ankle_pitch: -0.15, l_elbow: -0.3, r_elbow: -0.3}
  stand_on: [l_sole, r_sole]
shapes:
  - {name: ground, type: box, position: [0, 0, -0.05], size: [20, 20, 0.1], friction: 0.8}
  - {name: step, type: box, position: [0.45, 0, 0.025], size: [0.4, 1.0, 0.05], friction: 0.8}
)";

struct Pipeline {
  std::string url;
  mc::testing::PipelineClient client;
  std::string log_path = "/tmp/mc_e2e_" + std::to_string(getpid()) + ".lcmlog";
  std::unique_ptr<ChildProcess> logger;        // first, so that the log holds every service's first heartbeat
  std::map<std::string, std::string> configs;  // service -> its config file, for the replay checks
  std::vector<std::unique_ptr<ChildProcess>> processes;
  std::vector<mc::mission_status_t> mission;
  std::vector<mc::footstep_plan_t> footsteps;
  mc::surface_map_t map{};

  explicit Pipeline(const std::string& u) : url(u), client(u) {
    const std::string urdf = kConfig + "/robots/toro/toro.urdf";
    const std::string scene = write("scene", kScene);
    logger = std::make_unique<ChildProcess>(mc::testing::lcm_logger_command(url, log_path));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto start = [&](const char* exe, const std::string& name, const std::string& config) {
      const std::string path = write(name, config);
      configs[std::string(exe).substr(std::string(exe).rfind('/') + 1)] = path;
      processes.push_back(
          std::make_unique<ChildProcess>(std::vector<std::string>{exe, "--lcm-url", url, "--config", path}));
    };
    start(MC_WHOLE_BODY_CTRL, "ctrl", "follow_plans: true\n");
    start(MC_MODEL_PUBLISHER, "models", "urdf: " + urdf + "\nrate: 5\n");
    start(MC_SURFACE_MAPPER, "mapper", "multipliers: ''\nobstacles: {enabled: false}\n");
    // No distortion: the test's camera needs no calibration (the mapper has no multipliers).
    start(MC_CAMERA_SIM, "camera", "rate: 10\nsensor: {distortion: false}\n");
    start(MC_STEP_PLANNER, "steps",
          "capability_map: " + write_capability_map() + "\ncapability_options: " + kConfig +
              "/robots/toro/capability.yaml\nsurfaces: map\n");
    start(MC_CONTACT_PLANNER, "contacts",
          "task_dir: /tmp\nterrain: map\nfeet: {surface_tolerance: 0.01}\nretries: 2\n"
          "stance: {singular_joints: [l_knee, r_knee]}\n"
          // a plan's start a second after the planner's latest state: one arriving after its
          // start would start on arrival, a tick no replay reproduces
          "start_lead: 1.0\n");
    start(MC_MISSION, "mission", "map_settle: 0.5\nanswer_timeout: 120\n");
    start(MC_BULLET_SIM, "sim", "urdf: " + urdf + "\nscene: " + scene + "\nmode: lockstep\ncommand_timeout: 1.0\n");
    client.lcm.subscribeFunction<mc::mission_status_t, Pipeline*>(
        mc::channels::MISSION_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::mission_status_t* s, Pipeline* p) {
          p->mission.push_back(*s);
        },
        this);
    client.lcm.subscribeFunction<mc::footstep_plan_t, Pipeline*>(
        mc::channels::FOOTSTEP_PLAN,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::footstep_plan_t* f, Pipeline* p) {
          p->footsteps.push_back(*f);
        },
        this);
    client.lcm.subscribeFunction<mc::surface_map_t, Pipeline*>(
        mc::channels::SURFACE_MAP,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::surface_map_t* m, Pipeline* p) { p->map = *m; },
        this);
  }

  bool start_loop() { return client.start_loop(0.5); }

  // Hundreds of MB of depth images: removed unless MC_KEEP_LOGS is set
  ~Pipeline() {
    if (!std::getenv("MC_KEEP_LOGS")) std::remove(log_path.c_str());
  }

  // The services stopped, and the recording closed (lcm-logger ends its log on SIGINT).
  void stop() {
    for (auto& process : processes) process->stop();
    logger->stop(SIGINT);
  }

  // Gives the goal until the mission says it has it, then waits for REACHED or FAILED.
  mc::mission_status_t go(int64_t id, double x, double z, double timeout) {
    mc::mission_goal_t g{};
    g.goal_id = id;
    g.goal.position[0] = x, g.goal.position[2] = z;
    g.goal.orientation[0] = 1;
    g.seed = 1;
    auto mine = [&] { return !mission.empty() && mission.back().goal_id == id; };
    for (int k = 0; k < 40 && !mine(); ++k) {
      client.lcm.publish(mc::channels::MISSION_GOAL, &g);
      client.wait(mine, 0.5);
    }
    client.wait(
        [&] {
          return mine() && (mission.back().state == mc::mission_status_t::REACHED ||
                            mission.back().state == mc::mission_status_t::FAILED);
        },
        timeout);
    return mission.empty() ? mc::mission_status_t{} : mission.back();
  }

  void soles(mc::Vec3& left, mc::Vec3& right) const {
    const mc::Model model = mc::load_urdf_file(kConfig + "/robots/toro/toro.urdf");
    const mc::convert::RobotState s = mc::convert::to_state(model, client.state);
    mc::Data d(model);
    mc::forward_kinematics(model, d, s.config);
    left = mc::frame_pose(model, d, model.frame("l_sole")).p;
    right = mc::frame_pose(model, d, model.frame("r_sole")).p;
  }
};

struct ReplayCheck {
  int exit_code = -1;
  std::string output;
  int64_t identical = -1;  // "identical: N messages"
};

// `scripts/mc replay LOG --only SERVICE --check --config CONFIG`
ReplayCheck replay_check(const std::string& log, const std::string& service, const std::string& config) {
  const std::string command = "MC_BUILD_DIR=" MC_BUILD_DIR " " MC_SCRIPT " replay " + log + " --only " + service +
                              " --check --config " + config + " --timeout 300 2>&1";
  ReplayCheck c;
  std::FILE* f = popen(command.c_str(), "r");
  if (!f) return c;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) c.output.append(buf, n);
  const int status = pclose(f);
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::smatch m;
  if (std::regex_search(c.output, m, std::regex("identical: ([0-9]+) messages")) ||
      std::regex_search(c.output, m, std::regex("inconclusive: .*: ([0-9]+) messages identical up to there")))
    c.identical = std::stoll(m[1]);
  return c;
}

TEST(EndToEndUdp, SeesTheStepPlansItsFootstepsOnTheMapStandsOnItAndReplaysIdentically) {
  Pipeline p("udpm://239.255.76.67:7831?ttl=0");
  ASSERT_TRUE(p.start_loop()) << "the loop did not start";
  // the goal once contact_planner has the model and the scene (a plan asked before is refused)
  auto planner_ready = [&] {
    for (const std::string& r : p.client.reports)
      if (r.rfind("contact_planner: ready", 0) == 0) return true;
    return false;
  };
  ASSERT_TRUE(p.client.wait(planner_ready, 30)) << p.client.all_reports();
  const mc::mission_status_t done = p.go(1, 0.45, 0.05, 400);
  std::string steps;
  for (const auto& f : p.footsteps)
    for (const auto& s : f.steps)
      steps += (s.foot == mc::footstep_t::LEFT ? " L(" : " R(") + std::to_string(s.sole_pose.position[0]) + ", " +
               std::to_string(s.sole_pose.position[1]) + ", " + std::to_string(s.sole_pose.position[2]) + ")";
  ASSERT_EQ(done.state, mc::mission_status_t::REACHED) << done.message << "\nfootsteps:" << steps << "\n"
                                                       << p.client.all_reports();
  EXPECT_GE(done.steps_taken, 2);
  EXPECT_FALSE(p.client.held) << p.client.status.message;
  EXPECT_FALSE(p.client.fallen);
  // Every footstep planned stands on a surface the mapper perceived (no SCENE shape has a map id).
  std::set<int64_t> ids;
  for (const auto& s : p.map.surfaces) ids.insert(s.id);
  int planned = 0;
  for (const auto& f : p.footsteps)
    for (const auto& s : f.steps) {
      ++planned;
      EXPECT_TRUE(ids.count(s.surface_id)) << "a footstep on surface " << s.surface_id << ", not in SURFACE_MAP";
    }
  EXPECT_GE(planned, 2);
  // Both soles on the step (its top at 0.05 m, x 0.25-0.65), within the planner's tolerance.
  p.client.listen(1.0);
  mc::Vec3 left, right;
  p.soles(left, right);
  for (const mc::Vec3& s : {left, right}) {
    EXPECT_NEAR(s.z(), 0.05, 0.01) << s.transpose();
    EXPECT_GT(s.x(), 0.25) << s.transpose();
    EXPECT_LT(s.x(), 0.65) << s.transpose();
  }
  EXPECT_LT((0.5 * (left + right) - mc::Vec3(0.45, 0, 0.05)).head<2>().norm(), 0.12 + 1e-9);

  // A goal 1 m above the step, on no perceived surface and with none nearer it: FAILED with the
  // reason before any footstep search (which would search the whole floor), the robot balanced
  // where it is.
  const mc::mission_status_t far = p.go(2, 0.45, 1.05, 120);
  EXPECT_EQ(far.state, mc::mission_status_t::FAILED);
  EXPECT_NE(far.message.find("the goal is on no perceived surface yet, and no perceived surface is nearer it"),
            std::string::npos)
      << far.message;
  EXPECT_NE(far.message.find("holds its stance"), std::string::npos) << far.message;
  p.client.listen(1.0);
  mc::Vec3 left2, right2;
  p.soles(left2, right2);
  EXPECT_LT((left2 - left).norm(), 0.01);
  EXPECT_LT((right2 - right).norm(), 0.01);
  EXPECT_FALSE(p.client.fallen);

  // Each service again, alone, fed the recording's inputs on its clock: what it publishes is
  // what it published, byte for byte (planning times aside). The least each must have published
  // for the check to prove something: the footstep plan, a contact plan, the mission's
  // statuses, the maps of the walk. (whole_body_ctrl's check is tools.replay_check's, which
  // records again when lcm-logger lost a state early. A map whose image's state the recording
  // lost is inconclusive from there: the replay's self filter reads another state.)
  p.stop();
  const std::vector<std::pair<std::string, int64_t>> services = {
      {"step_planner", 1}, {"contact_planner", 1}, {"mission", 10}, {"surface_mapper", 50}};
  for (const auto& [service, least] : services) {
    const ReplayCheck c = replay_check(p.log_path, service, p.configs.at(service));
    // identical (0), or identical up to an input lcm-logger lost (2, inconclusive) after enough
    EXPECT_TRUE(c.exit_code == 0 || c.exit_code == 2) << service << ":\n" << c.output;
    EXPECT_GE(c.identical, least) << service << ":\n" << c.output;
    // the verdict and the summary, for the replay benchmark too (test/bench/replay_check.sh)
    std::istringstream lines(c.output);
    for (std::string line; std::getline(lines, line);)
      for (const char* verdict : {"identical: ", "diverged: ", "inconclusive: ", "summary: "})
        if (line.rfind(verdict, 0) == 0) std::printf("%s: %s\n", service.c_str(), line.c_str());
  }
}

}  // namespace
