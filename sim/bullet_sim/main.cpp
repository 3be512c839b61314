// bullet_sim: the robot and its terrain in Bullet, on LCM.
//   in:  ROBOT_COMMAND (joint torques, optional PD targets), SIM_COMMAND
//   out: EST_ROBOT_STATE (up to 1 kHz), SCENE (1 Hz), MC_STATUS
// Modes: realtime (paced by the wall clock) or lockstep (one tick per ROBOT_COMMAND, N ticks
// per SIM_COMMAND STEP), for deterministic tests faster than real time.
#include <cstdio>
#include <map>
#include <random>

#include "mc/joint_command_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/plausibility.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/scene_t.hpp"
#include "mc/sim_command_t.hpp"
#include "sim_world.hpp"

namespace {

using mc::rt::Service;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("urdf", std::string(), "robot URDF, relative to this file (required)");
  s.add("scene", std::string(), "scene YAML, relative to this file (required)");
  s.add("mode", std::string("realtime"), "realtime or lockstep");
  s.add("timestep", 0.001, "physics step [s]", 1e-5, 0.01);
  s.add("state_rate", 1000.0, "EST_ROBOT_STATE rate [Hz] (at most 1/timestep)", 1.0, 100000.0);
  s.add("divergence.max_base_distance", 1000.0, "[m] the base farther from the origin: diverged, stopped", 1.0);
  s.add("divergence.velocity_factor", 100.0,
        "a joint faster than this times its URDF limit: diverged (a light limb can swing at 10x its limit)", 1.0);
  s.add("solver_iterations", int64_t{100}, "contact solver iterations at most", 1.0, 10000.0);
  s.add("solver_residual", 1e-6, "the solver stops early below this squared velocity residual", 0.0);
  s.add("solver_sor", 1.0, "over-relaxation of the Gauss-Seidel contact solver", 0.1, 1.9);
  s.add("contact.warm_start", 0.85, "contacts start from this fraction of the last step's impulses; 0: off", 0.0, 1.0);
  s.add("contact.stiffness", 3e6, "[N/m] per contact point; 0: rigid contacts (which bounce under load)", 0.0);
  s.add("contact.damping", 1e4, "[N s/m] per contact point", 0.0);
  s.add("contact.erp", 0.6, "penetration recovery per step of rigid contacts (0.2 lets loaded soles creep)", 0.0, 1.0);
  s.add("contact.friction_anchors", true, "contacts stick where made until friction breaks");
  s.add("contact.link_space", true,
        "the robot's contacts solved in its contact links' spatial bases (the same solution, 1.5x faster); "
        "false: Bullet's own rows and sweeps");
  s.add("robot_friction", 1.0, "multiplies each scene shape's friction", 0.0);
  s.add("self_collision", false, "robot links collide with each other");
  s.add("fixed_base", false, "hold the base in place");
  s.add("grasp_tolerance", 0.03, "[m] a grasp frame must be this close to the rail", 0.0);
  s.add("grasp_frames", std::vector<std::string>{"l_grasp", "r_grasp"},
        "hand frames; their bodies pass through graspable shapes (the gripper closes around them)");
  s.add("command_timeout", 0.05, "[s] of simulated time without ROBOT_COMMAND before the safe behaviour", 0.001);
  s.add("timeout_behaviour", std::string("damp"), "damp (tau = -d qdot) or limp (tau = 0)");
  s.add("timeout_damping", 5.0, "[N m s/rad] of the damp behaviour", 0.0);
  s.add("ft_sensors", std::vector<std::string>{}, "frames of the 6-axis force/torque sensors");
  s.add("imu_frame", std::string(), "frame of the IMU (default: the root link)");
  s.add("noise.seed", int64_t{1}, "seed of the state noise");
  s.add("noise.base_position", 0.0, "[m] standard deviation of the base position noise", 0.0);
  s.add("noise.base_orientation", 0.0, "[rad] standard deviation of the base orientation noise", 0.0);
  s.add("noise.base_drift", 0.0, "[m/sqrt(s)] random-walk drift of the base position", 0.0);
  s.add("noise.joint_position", 0.0, "[rad] standard deviation of the joint encoder noise", 0.0);
  return s;
}

struct Sim {
  Service& svc;
  mc::Model model;
  mc::Scene scene;
  std::unique_ptr<mc::SimWorld> world;
  mc::Data data;
  bool lockstep = false;
  bool paused = false;
  static constexpr int64_t kStepsAtOnce = 1000;
  int64_t pending_steps = 0;  // of STEP commands, not yet simulated
  bool diverged = false;      // the physics produced an implausible state: nothing runs until a RESET
  mc::PlausibilityLimits plausible;
  int state_every = 1;
  int64_t tick = 0;
  // latest command, by joint index
  Eigen::VectorXd tau_ff, q_target, v_target, kp, kd;
  double last_command_time = -1e9;
  bool timed_out = false;
  bool damp_on_timeout = true;
  double timeout = 0.05, timeout_damping = 5;
  std::vector<int> ft_frames;
  int imu_frame = 0;
  std::mt19937_64 rng;
  double noise_position = 0, noise_orientation = 0, noise_drift = 0, noise_joint = 0;
  mc::Vec3 drift = mc::Vec3::Zero();
  int64_t clamped_total = 0;
  double last_clamp_report = -1e9;

  Sim(Service& s, mc::Model m, mc::Scene sc) : svc(s), model(std::move(m)), scene(std::move(sc)), data(model) {}

  void zero_command() {
    const int n = model.nq();
    tau_ff = q_target = v_target = kp = kd = Eigen::VectorXd::Zero(n);
  }

  // Joint torques of this tick from the latest command (or the timeout behaviour).
  Eigen::VectorXd torques(const mc::SimState& s) {
    const double t = world->time();
    if (t - last_command_time > timeout) {
      if (!timed_out) {
        timed_out = true;
        char buf[96];
        std::snprintf(buf, sizeof(buf), "no ROBOT_COMMAND for %.3g s: joints %s", timeout,
                      damp_on_timeout ? "damped" : "limp");
        svc.report(buf);
      }
      return damp_on_timeout ? Eigen::VectorXd(-timeout_damping * s.nu.tail(model.nq()))
                             : Eigen::VectorXd::Zero(model.nq());
    }
    return tau_ff + kp.cwiseProduct(q_target - s.config.q) + kd.cwiseProduct(v_target - s.nu.tail(model.nq()));
  }

  void advance(int ticks) {
    mc::SimState s = world->state();
    for (int i = 0; i < ticks && !diverged; ++i) {
      const int clamped = world->set_joint_torques(torques(s));
      world->step();
      ++tick;
      s = world->state();  // once per tick: the check below and the next tick's torques
      // a state no robot can be in is the physics diverging: reported, never published
      if (const std::string why = mc::implausible_state(model, s.config, s.nu, plausible); !why.empty()) {
        diverged = true;
        char at[64];
        std::snprintf(at, sizeof(at), "simulation diverged at t = %.3f s: ", world->time());
        svc.set_state(Service::State::kError, at + why + "; stopped until a RESET");
        return;
      }
      if (clamped) {
        clamped_total += clamped;
        if (world->time() - last_clamp_report > 1.0) {
          last_clamp_report = world->time();
          svc.report("clamped joint torques to their limits (" + std::to_string(clamped_total) + " times so far)");
        }
      }
      if (tick % state_every == 0) publish_state();
    }
  }

  void advance_pending() {
    const int64_t n = std::min(pending_steps, kStepsAtOnce);
    pending_steps -= n;
    advance(static_cast<int>(n));
  }

  double gauss(double sigma) { return sigma > 0 ? std::normal_distribution<double>(0, sigma)(rng) : 0.0; }

  void publish_state() {
    const mc::SimState s = world->state();
    mc::forward_kinematics(model, data, s.config);
    mc::robot_state_t m{};
    m.utime = static_cast<int64_t>(std::llround(s.time * 1e6));
    m.robot_name = model.name;
    // base pose with noise and drift (the estimator's errors), twist as simulated
    if (noise_drift > 0)
      for (int k = 0; k < 3; ++k) drift[k] += gauss(noise_drift * std::sqrt(world->config().timestep * state_every));
    const mc::Vec3 p =
        s.config.base_position + drift + mc::Vec3(gauss(noise_position), gauss(noise_position), gauss(noise_position));
    const Eigen::Quaterniond q = (Eigen::Quaterniond(mc::exp_so3(mc::Vec3(
                                      gauss(noise_orientation), gauss(noise_orientation), gauss(noise_orientation)))) *
                                  s.config.base_orientation)
                                     .normalized();
    for (int k = 0; k < 3; ++k) m.base_pose.position[k] = p[k];
    m.base_pose.orientation[0] = q.w(), m.base_pose.orientation[1] = q.x();
    m.base_pose.orientation[2] = q.y(), m.base_pose.orientation[3] = q.z();
    for (int k = 0; k < 3; ++k) m.base_twist.linear[k] = s.nu[k], m.base_twist.angular[k] = s.nu[3 + k];
    m.num_joints = model.nq();
    const Eigen::VectorXd& tau = world->joint_torques();  // as applied, after clamping
    for (int j = 0; j < model.nq(); ++j) {
      m.joint_name.push_back(model.joints[j].name);
      m.joint_position.push_back(s.config.q[j] + gauss(noise_joint));
      m.joint_velocity.push_back(s.nu[6 + j]);
      m.joint_effort.push_back(tau[j]);
    }
    m.num_ft_sensors = static_cast<int32_t>(ft_frames.size());
    for (int f : ft_frames) {
      m.ft_sensor_name.push_back(model.frames[f].name);
      const auto w = world->sensor_wrench(f);
      mc::wrench_t wr;
      for (int k = 0; k < 3; ++k) wr.force[k] = w[k], wr.torque[k] = w[3 + k];
      m.ft_wrench.push_back(wr);
    }
    const mc::Pose imu = mc::frame_pose(model, data, imu_frame);
    const Eigen::Quaterniond qi(imu.R);
    m.imu.frame = model.frames[imu_frame].name;
    m.imu.orientation[0] = qi.w(), m.imu.orientation[1] = qi.x(), m.imu.orientation[2] = qi.y(),
    m.imu.orientation[3] = qi.z();
    const mc::Vec3 w_imu = imu.R.transpose() * s.nu.segment<3>(3);
    const mc::Vec3 a_imu = imu.R.transpose() * (s.base_acceleration - world->config().gravity);  // specific force
    for (int k = 0; k < 3; ++k) m.imu.angular_velocity[k] = w_imu[k], m.imu.linear_acceleration[k] = a_imu[k];
    for (const auto& c : world->contacts()) {
      mc::link_contact_t lc;
      lc.link = c.link;
      lc.other = c.other;
      for (int k = 0; k < 3; ++k) lc.position[k] = c.position[k], lc.normal[k] = c.normal[k];
      lc.normal_force = c.normal_force;
      if (m.num_link_contacts < 256) m.link_contacts.push_back(lc), ++m.num_link_contacts;
    }
    svc.publish(mc::channels::EST_ROBOT_STATE, m);
  }

  void publish_scene() {
    mc::scene_t m{};
    m.utime = static_cast<int64_t>(std::llround(world->time() * 1e6));
    m.name = scene.name;
    for (const auto& s : scene.shapes) {
      mc::shape_t out{};
      out.name = s.name;
      out.type = s.type == mc::SceneShape::Type::kBox ? mc::shape_t::BOX : mc::shape_t::CYLINDER;
      const Eigen::Quaterniond q(s.pose.R);
      for (int k = 0; k < 3; ++k) out.pose.position[k] = s.pose.p[k], out.size[k] = s.size[k];
      out.pose.orientation[0] = q.w(), out.pose.orientation[1] = q.x(), out.pose.orientation[2] = q.y(),
      out.pose.orientation[3] = q.z();
      out.friction = s.friction;
      out.graspable = s.graspable;
      m.shapes.push_back(out);
    }
    m.num_shapes = static_cast<int32_t>(m.shapes.size());
    svc.publish(mc::channels::SCENE, m);
  }

  // Checks done before a command is accepted (the runtime already checked sizes and numbers).
  std::string check_command(const mc::joint_command_t& c) const {
    if (!c.robot_name.empty() && c.robot_name != model.name)
      return "command for robot '" + c.robot_name + "', simulating '" + model.name + "'";
    for (int i = 0; i < c.num_joints; ++i) {
      if (model.joint_index(c.joint_name[i]) < 0) return "unknown joint name '" + c.joint_name[i] + "'";
      if (c.kp[i] < 0 || c.kd[i] < 0) return "negative gain for joint '" + c.joint_name[i] + "'";
      // a torque no controller means (beyond 10 times the joint's limit) is refused, not clamped
      const mc::Joint& joint = model.joints[static_cast<size_t>(model.joint_index(c.joint_name[i]))];
      if (joint.effort_limit > 0 && std::fabs(c.torque[i]) > plausible.effort_factor * joint.effort_limit)
        return "torque of " + c.joint_name[i] + " " + std::to_string(c.torque[i]) + " N m is beyond " +
               std::to_string(plausible.effort_factor) + " times its limit";
    }
    return "";
  }

  void on_command(const mc::joint_command_t& c) {
    zero_command();
    for (int i = 0; i < c.num_joints; ++i) {
      const int j = model.joint_index(c.joint_name[i]);
      tau_ff[j] = c.torque[i], q_target[j] = c.position[i], v_target[j] = c.velocity[i];
      kp[j] = c.kp[i], kd[j] = c.kd[i];
    }
    last_command_time = world->time();
    if (timed_out) {
      timed_out = false;
      svc.set_state(Service::State::kOk, "ROBOT_COMMAND resumed");
    }
    if (lockstep && !paused) advance(1);
  }

  void on_sim_command(const mc::sim_command_t& c) {
    switch (c.command) {
      case mc::sim_command_t::RESET: {
        if (!c.reset_to_state) {
          world->reset();
        } else {
          mc::Configuration cfg = mc::Configuration::neutral(model);
          for (int k = 0; k < 3; ++k) cfg.base_position[k] = c.base_pose.position[k];
          cfg.base_orientation = Eigen::Quaterniond(c.base_pose.orientation[0], c.base_pose.orientation[1],
                                                    c.base_pose.orientation[2], c.base_pose.orientation[3]);
          for (int i = 0; i < c.num_joints; ++i) {
            const int j = model.joint_index(c.joint_name[i]);
            if (j < 0) return svc.report("RESET refused: unknown joint name '" + c.joint_name[i] + "'");
            cfg.q[j] = c.joint_position[i];
          }
          world->reset(cfg);
        }
        tick = 0;
        diverged = false;
        pending_steps = 0;
        zero_command();
        last_command_time = 0;  // a fresh timeout window
        svc.set_state(Service::State::kOk, "reset");
        publish_state();
        return;
      }
      case mc::sim_command_t::PAUSE: paused = true; return;
      case mc::sim_command_t::RESUME: paused = false; return;
      case mc::sim_command_t::STEP:
        if (!lockstep) return svc.report("STEP refused: the simulator runs in real time (mode: lockstep to step)");
        // at most kStepsAtOnce now; the rest in chunks between messages, so that a STEP of
        // 1e8 ticks cannot stop the heartbeat or the commands for an hour
        pending_steps += c.steps;
        advance_pending();
        return;
      case mc::sim_command_t::PUSH: {
        const int f = model.frame_index(c.link);
        if (f < 0) return svc.report("PUSH refused: no link '" + c.link + "'");
        if (!(c.duration > 0)) return svc.report("PUSH refused: the duration must be positive");
        world->push(model.frames[f].body, mc::Vec3(c.wrench.force[0], c.wrench.force[1], c.wrench.force[2]),
                    mc::Vec3(c.wrench.torque[0], c.wrench.torque[1], c.wrench.torque[2]), c.duration);
        return;
      }
      case mc::sim_command_t::GRASP: {
        const std::string err = world->grasp(c.link, c.target);
        if (!err.empty()) return svc.report("GRASP refused: " + err);
        svc.log().info(c.link + " grasps " + c.target);
        return;
      }
      case mc::sim_command_t::RELEASE: {
        const std::string err = world->release(c.link);
        if (!err.empty()) return svc.report("RELEASE refused: " + err);
        return;
      }
    }
  }
};

int run(Service& svc) {
  const auto& cfg = svc.config();
  if (cfg.get<std::string>("urdf").empty()) throw std::runtime_error("config key 'urdf' is not set");
  if (cfg.get<std::string>("scene").empty()) throw std::runtime_error("config key 'scene' is not set");
  const std::string mode = cfg.get<std::string>("mode");
  if (mode != "realtime" && mode != "lockstep")
    throw std::runtime_error("mode must be realtime or lockstep, not '" + mode + "'");
  const std::string behaviour = cfg.get<std::string>("timeout_behaviour");
  if (behaviour != "damp" && behaviour != "limp") throw std::runtime_error("timeout_behaviour must be damp or limp");

  Sim sim(svc, mc::load_urdf_file(cfg.path("urdf")), mc::load_scene(cfg.path("scene")));
  for (const auto& [name, q] : sim.scene.joint_positions)
    if (sim.model.joint_index(name) < 0)
      throw std::runtime_error(cfg.path("scene") + ": robot.joints: unknown joint '" + name + "'");
  for (const auto& f : sim.scene.stand_on)
    if (sim.model.frame_index(f) < 0)
      throw std::runtime_error(cfg.path("scene") + ": robot.stand_on: unknown frame '" + f + "'");
  mc::SimConfig sc;
  sc.timestep = cfg.get<double>("timestep");
  sc.solver_iterations = static_cast<int>(cfg.get<int64_t>("solver_iterations"));
  sc.solver_residual = cfg.get<double>("solver_residual");
  sc.solver_sor = cfg.get<double>("solver_sor");
  sc.contact_warm_start = cfg.get<double>("contact.warm_start");
  sc.contact_stiffness = cfg.get<double>("contact.stiffness");
  sc.contact_damping = cfg.get<double>("contact.damping");
  sc.contact_erp = cfg.get<double>("contact.erp");
  sc.friction_anchors = cfg.get<bool>("contact.friction_anchors");
  sc.link_space_contacts = cfg.get<bool>("contact.link_space");
  sc.robot_friction = cfg.get<double>("robot_friction");
  sc.self_collision = cfg.get<bool>("self_collision");
  sc.fixed_base = cfg.get<bool>("fixed_base");
  sc.grasp_tolerance = cfg.get<double>("grasp_tolerance");
  sc.grasp_frames = cfg.get<std::vector<std::string>>("grasp_frames");
  sim.world = std::make_unique<mc::SimWorld>(sim.model, sim.scene, sc);
  sim.lockstep = mode == "lockstep";
  sim.plausible.max_base_distance = cfg.get<double>("divergence.max_base_distance");
  sim.plausible.velocity_factor = cfg.get<double>("divergence.velocity_factor");
  sim.state_every = std::max(1, static_cast<int>(std::lround(1.0 / (cfg.get<double>("state_rate") * sc.timestep))));
  sim.timeout = cfg.get<double>("command_timeout");
  sim.damp_on_timeout = behaviour == "damp";
  sim.timeout_damping = cfg.get<double>("timeout_damping");
  for (const auto& f : cfg.get<std::vector<std::string>>("ft_sensors")) sim.ft_frames.push_back(sim.model.frame(f));
  sim.imu_frame = cfg.get<std::string>("imu_frame").empty() ? 0 : sim.model.frame(cfg.get<std::string>("imu_frame"));
  sim.rng.seed(static_cast<uint64_t>(cfg.get<int64_t>("noise.seed")));
  sim.noise_position = cfg.get<double>("noise.base_position");
  sim.noise_orientation = cfg.get<double>("noise.base_orientation");
  sim.noise_drift = cfg.get<double>("noise.base_drift");
  sim.noise_joint = cfg.get<double>("noise.joint_position");
  sim.zero_command();
  sim.last_command_time = 0;

  svc.subscribe<mc::joint_command_t>(
      mc::channels::ROBOT_COMMAND, [&](const mc::joint_command_t& c, const mc::rt::Received&) { sim.on_command(c); },
      [&](const mc::joint_command_t& c) { return sim.check_command(c); });
  svc.subscribe<mc::sim_command_t>(mc::channels::SIM_COMMAND,
                                   [&](const mc::sim_command_t& c, const mc::rt::Received&) { sim.on_sim_command(c); });
  svc.every(1.0, [&] { sim.publish_scene(); });
  sim.publish_scene();
  sim.publish_state();
  svc.log().info("simulating " + sim.model.name + " in " + sim.scene.name + " (" + mode + ")");
  for (const std::string& w : sim.model.warnings) svc.report(cfg.path("urdf") + ": " + w);
  for (const std::string& n : sim.model.notes) svc.log().info(cfg.path("urdf") + ": " + n);

  if (sim.lockstep) {
    svc.every(0.001, [&] {
      if (sim.pending_steps > 0 && !sim.paused) sim.advance_pending();
    });
    return svc.run();
  }
  // Real time: step whenever the wall clock is ahead of simulated time; catch up at most 20
  // ticks at once so that a stall does not turn into a burst.
  const auto start = mc::rt::Clock::now();
  double sim_offset = 0;
  // The pace achieved, over windows of 5 s of the wall clock (a paused window does not count;
  // the first is start-up): slower than 0.9 of real time is said on MC_STATUS.
  double window_wall = -1, window_sim = 0;
  bool slow = false, window_paused = false;
  svc.every(5.0, [&] {
    const double wall = std::chrono::duration<double>(mc::rt::Clock::now() - start).count();
    const double now_sim = sim.world->time();
    if (window_wall >= 0 && !window_paused && !sim.paused) {
      const double factor = (now_sim - window_sim) / (wall - window_wall);
      char text[256];
      if (factor < 0.9) {
        std::snprintf(text, sizeof text,
                      "slower than real time: %.2f s simulated in %.2f s (x%.2f); the controller sees late states "
                      "(a faster machine, or lockstep: scripts/mc demo --lockstep)",
                      now_sim - window_sim, wall - window_wall, factor);
        svc.report(text);
        slow = true;
      } else if (slow && factor >= 0.95) {
        std::snprintf(text, sizeof text, "real time again (x%.2f)", factor);
        svc.set_state(Service::State::kOk, text);
        slow = false;
      }
    }
    window_wall = wall, window_sim = now_sim, window_paused = sim.paused;
  });
  while (!svc.stopping()) {
    const double wall = std::chrono::duration<double>(mc::rt::Clock::now() - start).count();
    if (sim.paused) {
      sim_offset = wall - sim.world->time();
      window_paused = true;
    } else {
      const double behind = wall - sim_offset - sim.world->time();
      const int ticks = std::min(20, static_cast<int>(behind / sc.timestep));
      if (ticks > 0) sim.advance(ticks);
      if (behind > 20 * sc.timestep) sim_offset += behind - 20 * sc.timestep;  // give up on lost time
    }
    svc.spin_once(std::max(0.0, sc.timestep - std::fmod(wall - sim_offset, sc.timestep)));
  }
  return svc.run();
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service({"bullet_sim", "Bullet physics of the robot and its terrain."}, schema(), argc, argv, run);
}
