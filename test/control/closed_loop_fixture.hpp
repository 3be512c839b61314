// The balancing controller closing the loop around the Bullet simulation in one process, tick
// by tick at 1 kHz (the services do the same over LCM).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>

#include "mc/control/balance_controller.hpp"
#include "mc/control/plan_follower.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "scene.hpp"
#include "scene_obstacles.hpp"
#include "sim_world.hpp"
#include "stairs_fixture.hpp"

namespace mc::testing {

inline Contact sole_contact(const std::string& ee, const std::string& label) {
  Contact c;
  c.end_effector = ee, c.label = label;
  c.friction = 0.7, c.torsional_friction = 0.02, c.min_normal_force = 10;
  return c;
}

inline SimConfig sim_config() {
  SimConfig c;
  c.grasp_frames = {"l_grasp", "r_grasp"};
  return c;
}

struct ClosedLoop {
  Model model;
  Scene scene;
  SimWorld sim;
  BalanceController controller;
  BalanceReference reference;
  double fell_height = 0.5;  // [m] the pelvis less than this above the lower sole: fallen

  // Whether the robot has fallen: its pelvis near its soles (standing it is 0.85 m above them),
  // measured from the soles so that a robot at the foot of a descent has not.
  bool fallen(const Configuration& config) {
    Data d(model);
    forward_kinematics(model, d, config);
    const double lower =
        std::min(frame_pose(model, d, model.frame("l_sole")).p.z(), frame_pose(model, d, model.frame("r_sole")).p.z());
    return config.base_position.z() - lower < fell_height;
  }

  explicit ClosedLoop(const std::string& scene_name)
      : ClosedLoop(load_scene(std::string(MC_CONFIG_DIR) + "/scenes/" + scene_name + ".yaml")) {}
  explicit ClosedLoop(Scene world)
      : model(load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf")),
        scene(std::move(world)),
        sim(model, scene, sim_config()),
        controller(model) {
    sim.reset();
  }

  std::vector<Obstacle> obstacles() const { return scene_obstacles(scene); }

  // Both feet balancing, the current CoM, hip and posture as the reference.
  void hold_current_stance() {
    const SimState s = sim.state();
    Data d(model);
    const ComConfiguration y = to_com_configuration(model, d, s.config);
    reference = BalanceReference{};
    reference.com = y.com, reference.hip_rotation = y.base_rotation, reference.q = y.q;
    for (const auto& [ee, label] : {std::pair<const char*, const char*>{"l_sole", "L1"}, {"r_sole", "R1"}}) {
      BalanceReference::Balancing b;
      b.contact = sole_contact(ee, label);
      b.desired = Eigen::VectorXd::Zero(6);
      b.desired[2] = 0.5 * model.total_mass * 9.81;
      reference.balancing.push_back(b);
    }
  }

  Vec3 com() {
    Data d(model);
    forward_kinematics(model, d, sim.state().config);
    center_of_mass(model, d);
    return d.com;
  }

  struct FollowResult {
    bool fell = false;
    std::string failure;         // a grasp refused, the QP failing, ...
    double max_slide = 0;        // [m] largest drift of a fully loaded balancing contact
    double max_com_error = 0;    // [m]
    double max_qp_residual = 0;  // [N] largest residual of eq. (26), and the plan time it came at
    double max_qp_residual_time = 0;
    Pose final_left, final_right;  // sole poses at the end
  };

  // The planner's plan for `seq` from the robot's current configuration.
  SequencePlan plan(const ContactSequence& seq, const std::vector<Obstacle>& obstacles) {
    CollisionChecker checker(model, obstacles, Configuration::neutral(model));
    SequencePlanOptions o;
    o.stance = toro_stance_options();
    Data d(model);
    return plan_sequence(model, &checker, seq, to_com_configuration(model, d, sim.state().config), o);
  }

  // Feet where the robot stands now, as contacts L1, R1.
  ContactSet current_feet() {
    Data d(model);
    forward_kinematics(model, d, sim.state().config);
    ContactSet out;
    for (const auto& [ee, label] : {std::pair<const char*, const char*>{"l_sole", "L1"}, {"r_sole", "R1"}}) {
      Contact c = sole_contact(ee, label);
      const Pose X = frame_pose(model, d, model.frame(ee));
      c.pose.p = X.p;
      c.pose.R = Eigen::AngleAxisd(yaw_of(X), Vec3::UnitZ()).toRotationMatrix();
      out.push_back(c);
    }
    return out;
  }

  // Follows the plan at 1 kHz, then holds its end for `settle` seconds.
  FollowResult follow(const SequencePlan& plan, double settle = 1.0) {
    FollowResult r;
    PlanFollower follower(model, plan);
    std::vector<GraspEvent> events;
    std::map<std::string, Vec3> anchor;  // fully loaded contacts: where they were when loaded
    Data d(model);
    const int ticks = static_cast<int>((follower.reference().duration() + settle) / 0.001);
    for (int i = 0; i < ticks; ++i) {
      const PlanReference::Sample& s = follower.tick(0.001, events);
      for (const auto& e : events) {
        const std::string err = e.grasp ? sim.grasp(e.end_effector, e.target) : sim.release(e.end_effector);
        if (!err.empty() && r.failure.empty()) r.failure = (e.grasp ? "grasp " : "release ") + e.label + ": " + err;
      }
      reference = s.reference;
      const SimState st = sim.state();
      forward_kinematics(model, d, st.config);
      std::map<std::string, Vec3> still;
      for (const auto& b : reference.balancing) {
        if (b.load_scale < 1.0) continue;
        const Vec3 p = frame_pose(model, d, model.frame(b.contact.end_effector)).p;
        const auto it = anchor.find(b.contact.label);
        still[b.contact.label] = it == anchor.end() ? p : it->second;
        const double slide = (p - still[b.contact.label]).norm();
        if (slide > r.max_slide && std::getenv("MC_TRACE_SLIDE") && slide > 0.01) {
          int phase = 0;
          for (const auto& w : plan.waypoints)
            if (w.time <= follower.time()) phase = w.phase;
          const Vec3 dp = p - still[b.contact.label];
          std::fprintf(stderr, "t %.2f phase %d %s slides %.3f m (%.3f %.3f %.3f) (load %.2f)\n", follower.time(),
                       phase, b.contact.label.c_str(), slide, dp.x(), dp.y(), dp.z(), b.load_scale);
        }
        r.max_slide = std::max(r.max_slide, slide);
      }
      anchor = still;
      const BalanceOutput& out = controller.compute(st.config, st.nu, reference);
      r.max_com_error = std::max(r.max_com_error, out.com_error.norm());
      if (out.qp_residual > r.max_qp_residual) {
        r.max_qp_residual = out.qp_residual;
        r.max_qp_residual_time = follower.time();
      }
      if (out.status == ForceDistributionResult::Status::kFailed && r.failure.empty())
        r.failure = "controller: " + out.message;
      sim.set_joint_torques(out.tau);
      sim.step();
      if (fallen(st.config)) {
        r.fell = true;
        break;
      }
    }
    forward_kinematics(model, d, sim.state().config);
    r.final_left = frame_pose(model, d, model.frame("l_sole"));
    r.final_right = frame_pose(model, d, model.frame("r_sole"));
    return r;
  }

  // Runs `ticks` control ticks; `each` may change the reference per tick. Returns false on a fall.
  bool run(int ticks, const std::function<void(int)>& each = nullptr) {
    for (int i = 0; i < ticks; ++i) {
      if (each) each(i);
      const SimState s = sim.state();
      const BalanceOutput& out = controller.compute(s.config, s.nu, reference);
      sim.set_joint_torques(out.tau);
      sim.step();
      if (fallen(s.config)) return false;
    }
    return true;
  }
};

}  // namespace mc::testing
