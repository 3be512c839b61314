// whole_body_ctrl: passivity-based multi-contact balancing (Sec. VI) on LCM, one tick per state.
//   in:  ROBOT_MODEL, EST_ROBOT_STATE (1 kHz), WHOLE_BODY_PLAN
//   out: ROBOT_COMMAND (joint torques), SIM_COMMAND (grasp/release: the gripper), CONTROLLER_STATUS
// Modes: IDLE (no model or state yet), BALANCING (both feet, holding the stance it started in),
// FOLLOWING (a plan), HOLD (plan time frozen after an infeasible QP or a tracking error beyond
// the bounds), DAMPING (state older than max_state_age: joint damping only).
#include <chrono>

#include "mc/control/balance_controller.hpp"
#include "mc/control/plan_follower.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/convert/plan.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/joint_command_t.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

using mc::rt::Service;
using Status = mc::controller_status_t;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("feet", std::vector<std::string>{"l_sole", "r_sole"}, "sole frames balancing when no plan runs");
  s.add("foot.friction", 0.7, "mu of the feet when balancing without a plan", 0.0);
  s.add("foot.rect_min", std::vector<double>{-0.09, -0.045}, "[m] CoP bounds in the sole frame, eq. (9)");
  s.add("foot.rect_max", std::vector<double>{0.09, 0.045}, "[m]");
  s.add("grasp_target", std::string("handrail"), "scene shape the hands grasp");
  s.add("max_state_age", 0.005, "[s] older state (by its utime against the previous one) -> DAMPING", 1e-4);
  s.add("max_outage", 0.1, "[s] a longer gap in the state also drops the plan and re-takes the stance", 1e-4);
  s.add("damping", 5.0, "[N m s/rad] of DAMPING", 0.0);
  s.add("max_com_error", 0.05, "[m] beyond this -> HOLD", 1e-4);
  s.add("max_interaction_error", 0.05, "[m] beyond this -> HOLD", 1e-4);
  s.add("max_qp_residual", 5.0, "[N] residual of eq. (26) beyond this -> HOLD", 0.0);
  s.add("max_plan_start_error", 0.03, "[m] a plan must start within this of the CoM", 1e-4);
  s.add("plan_blend_time", 2.0, "[s] from the current posture to a plan's first waypoint", 0.0, 60.0);
  s.add("follow_plans", true, "execute WHOLE_BODY_PLANs (false: balance only, plans are ignored)");
  s.add("status_every", int64_t{10}, "CONTROLLER_STATUS every N ticks", 1.0, 100000.0);
  return s;
}

struct Controller {
  Service& svc;
  std::shared_ptr<const mc::Model> model;
  std::string model_hash;
  std::unique_ptr<mc::BalanceController> ctrl;
  std::unique_ptr<mc::PlanFollower> follower;
  int64_t plan_id = -1;
  mc::BalanceReference hold_ref;  // BALANCING / HOLD reference
  bool has_hold = false;
  int8_t mode = Status::IDLE;
  std::string mode_message = "waiting for ROBOT_MODEL and EST_ROBOT_STATE";
  int64_t last_utime = -1;
  int64_t tick = 0;
  std::vector<std::string> feet;
  double friction = 0.7;
  Eigen::Vector2d rect_min, rect_max;
  std::string grasp_target;
  double max_outage = 0.1, max_age = 0.005, damping = 5, max_com = 0.05, max_int = 0.05, max_res = 5, max_start = 0.03;
  int status_every = 10;
  bool follow_plans = true;
  double blend_time = 2.0;
  mc::Configuration current;  // of the latest state
  std::vector<mc::GraspEvent> events;

  explicit Controller(Service& s) : svc(s) {}

  void set_mode(int8_t m, const std::string& why) {
    if (m == mode && why == mode_message) return;
    mode = m, mode_message = why;
    if (m == Status::HOLD || m == Status::DAMPING || m == Status::ERROR)
      svc.report(why);
    else
      svc.set_state(Service::State::kOk, why);
  }

  void on_model(const mc::robot_model_t& m) {
    if (model && m.content_hash == model_hash) return;
    try {
      model = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
    } catch (const std::exception& e) {
      return svc.report(std::string("ROBOT_MODEL refused: ") + e.what());
    }
    for (const auto& f : feet)
      if (model->frame_index(f) < 0) return svc.report("config 'feet': no frame '" + f + "' in " + model->name);
    model_hash = m.content_hash;
    ctrl = std::make_unique<mc::BalanceController>(*model);
    follower.reset();
    has_hold = false;
  }

  void on_plan(const mc::whole_body_plan_t& p) {
    if (p.status != mc::whole_body_plan_t::OK) return;  // failures are the planner's to report
    if (!follow_plans) return svc.log().info("plan " + std::to_string(p.request_id) + " ignored (follow_plans: false)");
    if (!model || !has_hold) return svc.report("plan " + std::to_string(p.request_id) + " refused: not balancing yet");
    const mc::convert::DecodedPlan d = mc::convert::to_plan(*model, p);
    if (!d.error.empty()) return svc.report("plan " + std::to_string(p.request_id) + " refused: " + d.error);
    if (d.plan.waypoints.empty()) return svc.report("plan " + std::to_string(p.request_id) + " refused: no waypoints");
    const double off = (d.plan.waypoints.front().y.com - ctrl->data().com).norm();
    if (off > max_start)
      return svc.report("plan " + std::to_string(p.request_id) + " refused: it starts " + std::to_string(off) +
                        " m from the current CoM");
    follower = std::make_unique<mc::PlanFollower>(*model, mc::start_from(*model, d.plan, current, blend_time));
    plan_id = p.request_id;
    set_mode(Status::FOLLOWING, "following plan " + std::to_string(plan_id));
  }

  void hold_here(const mc::Configuration& config) {
    mc::Data d(*model);
    const mc::ComConfiguration y = mc::to_com_configuration(*model, d, config);
    hold_ref = mc::BalanceReference{};
    hold_ref.com = y.com, hold_ref.hip_rotation = y.base_rotation, hold_ref.q = y.q;
    for (const auto& f : feet) {
      mc::BalanceReference::Balancing b;
      b.contact.end_effector = f, b.contact.label = f;
      b.contact.friction = friction, b.contact.min_normal_force = 10;
      b.contact.rect_min = rect_min, b.contact.rect_max = rect_max;
      b.desired = Eigen::VectorXd::Zero(6);
      b.desired[2] = model->total_mass * 9.81 / static_cast<double>(feet.size());
      hold_ref.balancing.push_back(b);
    }
    has_hold = true;
  }

  void send_damping(const mc::convert::RobotState& s, int64_t utime) {
    mc::joint_command_t c{};
    c.utime = utime;
    c.robot_name = model->name;
    c.num_joints = model->nq();
    for (int j = 0; j < model->nq(); ++j) {
      c.joint_name.push_back(model->joints[j].name);
      c.torque.push_back(-damping * s.nu[6 + j]);
    }
    c.position = c.velocity = c.kp = c.kd = std::vector<double>(static_cast<size_t>(model->nq()), 0.0);
    svc.publish(mc::channels::ROBOT_COMMAND, c);
  }

  void on_state(const mc::robot_state_t& m) {
    if (!model) return;
    const auto t0 = std::chrono::steady_clock::now();
    if (const std::string err = mc::convert::check_joints(*model, m); !err.empty())
      return svc.report("EST_ROBOT_STATE refused: " + err);
    const mc::convert::RobotState s = mc::convert::to_state(*model, m);
    current = s.config;
    const double gap = last_utime < 0 ? 0.0 : static_cast<double>(m.utime - last_utime) * 1e-6;
    if (gap < 0) {  // the simulator was reset: take the stance again
      has_hold = false;
      follower.reset();
      svc.log().info("state time went back by " + std::to_string(-gap) + " s (a reset): taking the stance again");
    }
    last_utime = m.utime;
    if (gap > max_age) {
      set_mode(Status::DAMPING, "state " + std::to_string(gap * 1e3) + " ms after the previous one: damping");
      send_damping(s, m.utime);
      if (gap > max_outage) {  // too long to carry on: re-take the stance, drop the plan
        has_hold = false;
        follower.reset();
      }
      return;
    }
    if (mode == Status::DAMPING && has_hold)  // a short outage: carry on
      set_mode(follower ? Status::FOLLOWING : Status::BALANCING, "state flows again");
    if (!has_hold) {
      hold_here(s.config);
      set_mode(Status::BALANCING, "balancing on " + std::to_string(feet.size()) + " feet");
    }
    const mc::BalanceReference* ref = &hold_ref;
    int phase = -1, set = -1;
    if (follower) {
      const mc::PlanReference::Sample& smp = follower->tick(0.001, events);
      for (const auto& e : events) {
        mc::sim_command_t c{};
        c.utime = m.utime;
        c.command = e.grasp ? mc::sim_command_t::GRASP : mc::sim_command_t::RELEASE;
        c.link = e.end_effector, c.target = grasp_target;
        c.base_pose.orientation[0] = 1;
        svc.publish(mc::channels::SIM_COMMAND, c);
      }
      ref = &smp.reference;
      phase = smp.phase, set = smp.contact_set;
    }
    const mc::BalanceOutput& out = ctrl->compute(s.config, s.nu, *ref);
    if (follower && !follower->holding()) {
      std::string why;
      if (!out.ok() && out.qp_residual > max_res) why = "force distribution: " + out.message;
      if (out.com_error.norm() > max_com) why = "CoM error " + std::to_string(out.com_error.norm()) + " m";
      if (out.max_interaction_error > max_int)
        why = "interaction error " + std::to_string(out.max_interaction_error) + " m";
      if (!why.empty()) {
        follower->hold(true);
        set_mode(Status::HOLD,
                 "plan " + std::to_string(plan_id) + " held at " + std::to_string(follower->time()) + " s: " + why);
      }
    }
    if (follower && follower->finished() && mode == Status::FOLLOWING)
      set_mode(Status::FOLLOWING, "plan " + std::to_string(plan_id) + " done; holding its final stance");
    mc::joint_command_t c{};
    c.utime = m.utime;
    c.robot_name = model->name;
    c.num_joints = model->nq();
    for (int j = 0; j < model->nq(); ++j) c.joint_name.push_back(model->joints[j].name);
    c.torque.assign(out.tau.data(), out.tau.data() + out.tau.size());
    c.position = c.velocity = c.kp = c.kd = std::vector<double>(static_cast<size_t>(model->nq()), 0.0);
    svc.publish(mc::channels::ROBOT_COMMAND, c);
    const double compute = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (++tick % status_every == 0) publish_status(m.utime, out, *ref, phase, set, compute);
  }

  void publish_status(int64_t utime, const mc::BalanceOutput& out, const mc::BalanceReference& ref, int phase, int set,
                      double compute) {
    Status st{};
    st.utime = utime;
    st.mode = mode;
    st.message = mode_message.substr(0, 4096);
    st.plan_request_id = follower ? plan_id : -1;
    st.plan_time = follower ? follower->time() : 0.0;
    st.phase = phase, st.contact_set = set;
    for (const auto& b : ref.balancing) {
      st.contact_end_effector.push_back(b.contact.end_effector);
      st.contact_role.push_back(Status::ROLE_BALANCING);
      st.contact_load_scale.push_back(b.load_scale);
    }
    for (const auto& i : ref.interaction) {
      st.contact_end_effector.push_back(i.end_effector);
      st.contact_role.push_back(Status::ROLE_INTERACTION);
      st.contact_load_scale.push_back(0.0);
    }
    st.num_contacts = static_cast<int32_t>(st.contact_end_effector.size());
    for (int k = 0; k < 3; ++k) st.com_error[k] = out.com_error[k], st.hip_orientation_error[k] = out.hip_error[k];
    st.max_interaction_error = out.max_interaction_error;
    st.qp_residual = out.qp_residual;
    st.qp_iterations = out.qp_iterations;
    st.compute_time = compute;
    svc.publish(mc::channels::CONTROLLER_STATUS, st);
  }
};

int run(Service& svc) {
  const auto& cfg = svc.config();
  Controller c(svc);
  c.feet = cfg.get<std::vector<std::string>>("feet");
  if (c.feet.empty()) throw std::runtime_error("config key 'feet' lists no frame");
  c.friction = cfg.get<double>("foot.friction");
  const auto& lo = cfg.get<std::vector<double>>("foot.rect_min");
  const auto& hi = cfg.get<std::vector<double>>("foot.rect_max");
  if (lo.size() != 2 || hi.size() != 2 || lo[0] >= hi[0] || lo[1] >= hi[1])
    throw std::runtime_error("config keys foot.rect_min/rect_max: two numbers each, min below max");
  c.rect_min = Eigen::Vector2d(lo[0], lo[1]), c.rect_max = Eigen::Vector2d(hi[0], hi[1]);
  c.grasp_target = cfg.get<std::string>("grasp_target");
  c.max_age = cfg.get<double>("max_state_age");
  c.max_outage = cfg.get<double>("max_outage");
  c.damping = cfg.get<double>("damping");
  c.max_com = cfg.get<double>("max_com_error");
  c.max_int = cfg.get<double>("max_interaction_error");
  c.max_res = cfg.get<double>("max_qp_residual");
  c.max_start = cfg.get<double>("max_plan_start_error");
  c.status_every = static_cast<int>(cfg.get<int64_t>("status_every"));
  c.follow_plans = cfg.get<bool>("follow_plans");
  c.blend_time = cfg.get<double>("plan_blend_time");
  svc.subscribe<mc::robot_model_t>(mc::channels::ROBOT_MODEL,
                                   [&](const mc::robot_model_t& m, const mc::rt::Received&) { c.on_model(m); });
  svc.subscribe<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE,
                                   [&](const mc::robot_state_t& m, const mc::rt::Received&) { c.on_state(m); });
  svc.subscribe<mc::whole_body_plan_t>(mc::channels::WHOLE_BODY_PLAN,
                                       [&](const mc::whole_body_plan_t& p, const mc::rt::Received&) { c.on_plan(p); });
  return svc.run();
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service({"whole_body_ctrl", "Passivity-based multi-contact balancing at 1 kHz."}, schema(), argc,
                             argv, run);
}
