// whole_body_ctrl: passivity-based multi-contact balancing (Sec. VI) on LCM, one tick per state.
//   in:  ROBOT_MODEL, EST_ROBOT_STATE (1 kHz), WHOLE_BODY_PLAN
//   out: ROBOT_COMMAND (joint torques), SIM_COMMAND (grasp/release: the gripper), CONTROLLER_STATUS
// The modes and safety rules are mc::Supervisor's (libmc/include/mc/control/supervisor.hpp);
// this adapter decodes messages for it, publishes what it commands and reports mode changes.
#include <algorithm>
#include <chrono>
#include <optional>

#include "mc/contact_plan_request_t.hpp"
#include "mc/control/supervisor.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/convert/plan.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/joint_command_t.hpp"
#include "mc/model/plausibility.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

using mc::rt::Service;
using Status = mc::controller_status_t;

std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

// The balance gains of eq. (28); the defaults are BalanceGains' (TORO's, 76 kg).
void add_gains(mc::rt::ConfigSchema& s) {
  const mc::BalanceGains g;
  s.add("gains.com_stiffness", to_vector(g.com_stiffness), "[N/m] K_t of the CoM (x, y, z)");
  s.add("gains.com_damping", to_vector(g.com_damping), "[N s/m] D_t");
  s.add("gains.hip_stiffness", to_vector(g.hip_stiffness), "[N m/rad] K_r of the hip orientation (x, y, z)");
  s.add("gains.hip_damping", to_vector(g.hip_damping), "[N m s/rad] D_r");
  s.add("gains.interaction_stiffness", g.interaction_stiffness, "[N/m] K_i of an end effector not balancing", 0.0);
  s.add("gains.interaction_damping", g.interaction_damping, "[N s/m]", 0.0);
  s.add("gains.interaction_rot_stiffness", g.interaction_rot_stiffness, "[N m/rad]", 0.0);
  s.add("gains.interaction_rot_damping", g.interaction_rot_damping, "[N m s/rad]", 0.0);
  s.add("gains.joint_stiffness", g.joint_stiffness, "K_q of a joint per N m of its effort limit [1/rad]", 0.0);
  s.add("gains.joint_damping", g.joint_damping, "D_q of a joint per N m of its effort limit [s/rad]", 0.0);
  s.add("gains.ramp_weight", g.ramp_weight, "w_ramp of a contact being loaded or unloaded", 0.0);
  s.add("gains.cop_margin", to_vector(g.cop_margin), "[m] the centre of pressure kept this far inside a sole (x, y)");
  s.add("gains.torsional_friction_scale", g.torsional_friction_scale, "scales mu~ of eq. (8)", 0.0, 1.0);
  s.add("gains.cop_edge_force_share", g.cop_weights.edge_force_share,
        "a sole's moment putting its CoP on its edge at its planned load weighs as much as this share of m g in "
        "force (0: every moment alike)",
        0.0, 10.0);
  s.add("gains.cop_min_normal_share", g.cop_weights.min_normal_share, "... with the load at least this share of m g",
        1e-4, 1.0);
}

mc::BalanceGains read_gains(const mc::rt::Config& cfg) {
  auto vec = [&](const std::string& key, int n) {
    const auto& v = cfg.get<std::vector<double>>(key);
    if (static_cast<int>(v.size()) != n || std::any_of(v.begin(), v.end(), [](double x) { return !(x >= 0); }))
      throw std::runtime_error("config key '" + key + "': " + std::to_string(n) + " numbers >= 0");
    return Eigen::Map<const Eigen::VectorXd>(v.data(), n).eval();
  };
  mc::BalanceGains g;
  g.com_stiffness = vec("gains.com_stiffness", 3), g.com_damping = vec("gains.com_damping", 3);
  g.hip_stiffness = vec("gains.hip_stiffness", 3), g.hip_damping = vec("gains.hip_damping", 3);
  g.interaction_stiffness = cfg.get<double>("gains.interaction_stiffness");
  g.interaction_damping = cfg.get<double>("gains.interaction_damping");
  g.interaction_rot_stiffness = cfg.get<double>("gains.interaction_rot_stiffness");
  g.interaction_rot_damping = cfg.get<double>("gains.interaction_rot_damping");
  g.joint_stiffness = cfg.get<double>("gains.joint_stiffness");
  g.joint_damping = cfg.get<double>("gains.joint_damping");
  g.ramp_weight = cfg.get<double>("gains.ramp_weight");
  g.cop_margin = vec("gains.cop_margin", 2);
  g.torsional_friction_scale = cfg.get<double>("gains.torsional_friction_scale");
  g.cop_weights.edge_force_share = cfg.get<double>("gains.cop_edge_force_share");
  g.cop_weights.min_normal_share = cfg.get<double>("gains.cop_min_normal_share");
  return g;
}

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  add_gains(s);
  s.add("feet", std::vector<std::string>{"l_sole", "r_sole"}, "sole frames balancing when no plan runs");
  s.add("foot.friction", 0.7, "mu of the feet when balancing without a plan", 0.0);
  s.add("foot.min_normal_force", 10.0, "[N] f_z^min of eq. (6) of the feet when balancing without a plan", 0.0);
  s.add("foot.rect_min", std::vector<double>{-0.09, -0.045}, "[m] CoP bounds in the sole frame, eq. (9)");
  s.add("foot.rect_max", std::vector<double>{0.09, 0.045}, "[m]");
  s.add("grasp_target", std::string("handrail"), "scene shape the hands grasp when a plan's contact names none");
  s.add("max_state_age", 0.005, "[s] older state (by its utime against the previous one) -> DAMPING", 1e-4);
  s.add("max_outage", 0.1, "[s] a longer gap in the state also drops the plan and re-takes the stance", 1e-4);
  s.add("plan_pause", 0.3,
        "[s] of state time on time after a late state before a plan it paused goes on (0: a late state does not pause "
        "the plan)",
        0.0, 60.0);
  s.add("damping", 5.0, "[N m s/rad] of DAMPING", 0.0);
  s.add("max_com_error", 0.05, "[m] beyond this -> HOLD", 1e-4);
  s.add("max_interaction_error", 0.05, "[m] beyond this -> HOLD", 1e-4);
  s.add(
      "max_qp_residual", 0.0,
      "[N] residual of eq. (26) beyond this pauses the plan (0: residual_com_offset times the smallest CoM stiffness)",
      0.0);
  s.add("residual_com_offset", 0.005, "[m] CoM offset whose compliance force is the default max_qp_residual", 0.0);
  s.add("max_residual_pause", 1.0, "[s] of state time with the residual beyond max_qp_residual -> HOLD", 0.0);
  s.add("max_plan_start_error", 0.03, "[m] a plan must start within this of the CoM", 1e-4);
  s.add("plan_blend_time", 2.0, "[s] from the current posture to a plan's first waypoint", 0.0, 60.0);
  s.add("fall.max_tilt", 1.0, "[rad] base tilt from the vertical beyond this -> FALLEN", 0.05, 3.2);
  s.add("fall.min_com_height_ratio", 0.5, "CoM over the lowest sole below this share of the stance's -> FALLEN", 0.0,
        1.0);
  s.add("plausible.max_base_distance", 1000.0, "[m] a state whose base is farther from the origin is refused", 1.0);
  s.add("plausible.velocity_factor", 100.0,
        "a joint velocity beyond this times its URDF limit is refused (light wrists reach 30x while settling)", 1.0);
  s.add("resume_plan", true,
        "once balancing after a start, ask the planner for its last plan and resume it where the robot is");
  s.add("follow_plans", true, "execute WHOLE_BODY_PLANs (false: balance only, plans are ignored)");
  s.add("status_period", 0.01,
        "[s] of state time between CONTROLLER_STATUS messages (by the states' time, not their count: a lost "
        "state does not shift the ones after it)",
        1e-6, 100.0);
  return s;
}

int8_t to_status_mode(mc::ControlMode m) {
  switch (m) {
    case mc::ControlMode::kIdle: return Status::IDLE;
    case mc::ControlMode::kBalancing: return Status::BALANCING;
    case mc::ControlMode::kFollowing: return Status::FOLLOWING;
    case mc::ControlMode::kHold: return Status::HOLD;
    case mc::ControlMode::kDamping: return Status::DAMPING;
    case mc::ControlMode::kFallen: return Status::FALLEN;
  }
  return Status::ERROR;
}

struct Controller {
  Service& svc;
  mc::SupervisorConfig config;
  mc::BalanceGains gains;
  std::string grasp_target;
  mc::PlausibilityLimits plausible;
  static constexpr int64_t kLastPlanRequest = -1;  // request id of the LAST_PLAN request after a start
  bool resume_plan = true, asked_last_plan = false, awaiting_last_plan = false;
  int64_t refused_id = -1;
  std::string refusal;
  int64_t status_period_us = 10000, status_slot = -1;
  bool follow_plans = true;
  std::shared_ptr<const mc::Model> model;
  std::string model_hash;
  std::unique_ptr<mc::Supervisor> supervisor;
  struct Pending {  // a plan waiting for its start_utime
    mc::SequencePlan plan;
    int64_t request_id = 0, start_utime = 0;
    bool resuming = false;
  };
  std::optional<Pending> pending;
  int64_t last_state_utime = 0;

  explicit Controller(Service& s) : svc(s) {}

  void on_model(const mc::robot_model_t& m) {
    if (model && m.content_hash == model_hash) return;
    try {
      auto loaded = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
      auto sup = std::make_unique<mc::Supervisor>(*loaded, config, gains);
      supervisor.reset();  // it refers to the old model
      model = std::move(loaded), supervisor = std::move(sup);
    } catch (const std::exception& e) {
      return svc.report(std::string("ROBOT_MODEL refused: ") + e.what());
    }
    model_hash = m.content_hash;
    for (const std::string& w : model->warnings) svc.report("ROBOT_MODEL " + m.robot_name + ": " + w);
  }

  // A plan not started: reported on MC_STATUS and in every CONTROLLER_STATUS until the next one,
  // so that whoever sent it learns of it without parsing status text.
  void refuse(int64_t id, const std::string& why) {
    refused_id = id, refusal = why.substr(0, 4096);
    svc.report(why);
  }

  void on_plan(const mc::whole_body_plan_t& p) {
    const bool resuming = awaiting_last_plan;
    if (p.status != mc::whole_body_plan_t::OK) {                         // failures are the planner's to report
      if (p.request_id == kLastPlanRequest) awaiting_last_plan = false;  // no plan to resume
      return;
    }
    awaiting_last_plan = false;
    const std::string name = "plan " + std::to_string(p.request_id);
    if (!follow_plans) return svc.log().info(name + " ignored (follow_plans: false)");
    if (!supervisor) return refuse(p.request_id, name + " refused: no ROBOT_MODEL yet");
    mc::convert::DecodedPlan d = mc::convert::to_plan(*model, p);
    if (!d.error.empty()) return refuse(p.request_id, name + " refused: " + d.error);
    // Started at its start_utime in state time, not on arrival: the same tick in a replay.
    if (p.start_utime > last_state_utime) {
      pending = Pending{std::move(d.plan), p.request_id, p.start_utime, resuming};
      return;
    }
    if (p.start_utime > 0)
      svc.log().info(name + " arrived " + std::to_string((last_state_utime - p.start_utime) / 1000) +
                     " ms after its start time: started now (a replay may start it at another tick)");
    start(d.plan, p.request_id, resuming);
  }

  // the plan the planner made last, asked for after a start: the robot may be part of the way
  void start(const mc::SequencePlan& plan, int64_t id, bool resuming) {
    if (const std::string err = resuming ? supervisor->resume(plan, id) : supervisor->follow(plan, id); !err.empty())
      return refuse(id, resuming ? err + "; balancing where the robot is" : err);
    report_mode();
  }

  void report_mode() {
    if (!supervisor->take_change()) return;
    const mc::ControlMode m = supervisor->mode();
    if (m == mc::ControlMode::kFallen)
      svc.set_state(Service::State::kError, supervisor->message());
    else if (m == mc::ControlMode::kHold || m == mc::ControlMode::kDamping)
      svc.report(supervisor->message());
    else
      svc.set_state(Service::State::kOk, supervisor->message());
  }

  void on_state(const mc::robot_state_t& m) {
    if (!supervisor) return;
    if (m.utime < last_state_utime) pending.reset();  // time went back: a new run
    last_state_utime = m.utime;
    if (pending && m.utime >= pending->start_utime) {
      Pending p = std::move(*pending);
      pending.reset();
      start(p.plan, p.request_id, p.resuming);
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (const std::string err = mc::convert::check_joints(*model, m); !err.empty())
      return svc.report("EST_ROBOT_STATE refused: " + err);
    const mc::convert::RobotState s = mc::convert::to_state(*model, m);
    // never act on a state no robot can be in (a corrupted message, a simulation that diverged)
    if (const std::string err = mc::implausible_state(*model, s.config, s.nu, plausible); !err.empty())
      return svc.report("EST_ROBOT_STATE refused: " + err);
    const mc::ControlTick& out = supervisor->tick(static_cast<double>(m.utime) * 1e-6, s.config, s.nu);
    report_mode();
    if (resume_plan && follow_plans && !asked_last_plan && supervisor->mode() == mc::ControlMode::kBalancing) {
      mc::contact_plan_request_t r{};  // a restart resumes the plan it was following
      r.utime = m.utime, r.request_id = kLastPlanRequest, r.mode = mc::contact_plan_request_t::LAST_PLAN;
      svc.publish(mc::channels::CONTACT_PLAN_REQUEST, r);
      asked_last_plan = awaiting_last_plan = true;
    }
    for (const auto& e : out.events) {
      mc::sim_command_t c{};
      c.utime = m.utime;
      c.command = e.grasp ? mc::sim_command_t::GRASP : mc::sim_command_t::RELEASE;
      // the shape the plan holds; the configured one for plans that do not name it
      c.link = e.end_effector, c.target = e.target.empty() ? grasp_target : e.target;
      c.base_pose.orientation[0] = 1;
      svc.publish(mc::channels::SIM_COMMAND, c);
    }
    mc::joint_command_t c{};
    c.utime = m.utime;
    c.robot_name = model->name;
    c.num_joints = model->nq();
    for (int j = 0; j < model->nq(); ++j) c.joint_name.push_back(model->joints[j].name);
    c.torque.assign(out.tau.data(), out.tau.data() + out.tau.size());
    c.position = c.velocity = c.kp = c.kd = std::vector<double>(static_cast<size_t>(model->nq()), 0.0);
    svc.publish(mc::channels::ROBOT_COMMAND, c);
    const double compute = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (const int64_t slot = m.utime / status_period_us; slot != status_slot) {
      status_slot = slot;
      publish_status(m.utime, out, compute);
    }
  }

  void publish_status(int64_t utime, const mc::ControlTick& out, double compute) {
    Status st{};
    st.utime = utime;
    st.mode = to_status_mode(supervisor->mode());
    st.message = supervisor->message().substr(0, 4096);
    const mc::PlanFollower* f = supervisor->follower();
    st.plan_request_id = f ? supervisor->plan_id() : -1;
    st.plan_time = f ? f->time() : 0.0;
    st.phase = out.phase, st.contact_set = out.contact_set;
    st.refused_plan_request_id = refused_id, st.refusal = refusal;
    if (out.reference) {
      for (const auto& b : out.reference->balancing) {
        st.contact_end_effector.push_back(b.contact.end_effector);
        st.contact_role.push_back(Status::ROLE_BALANCING);
        st.contact_load_scale.push_back(b.load_scale);
      }
      for (const auto& i : out.reference->interaction) {
        st.contact_end_effector.push_back(i.end_effector);
        st.contact_role.push_back(Status::ROLE_INTERACTION);
        st.contact_load_scale.push_back(0.0);
      }
    }
    st.num_contacts = static_cast<int32_t>(st.contact_end_effector.size());
    if (out.output) {
      for (int k = 0; k < 3; ++k)
        st.com_error[k] = out.output->com_error[k], st.hip_orientation_error[k] = out.output->hip_error[k];
      st.max_interaction_error = out.output->max_interaction_error;
      st.qp_residual = out.output->qp_residual;
      st.qp_iterations = out.output->qp_iterations;
    }
    st.compute_time = compute;
    svc.publish(mc::channels::CONTROLLER_STATUS, st);
  }
};

int run(Service& svc) {
  const auto& cfg = svc.config();
  Controller c(svc);
  mc::SupervisorConfig& sc = c.config;
  sc.feet = cfg.get<std::vector<std::string>>("feet");
  if (sc.feet.empty()) throw std::runtime_error("config key 'feet' lists no frame");
  sc.foot_friction = cfg.get<double>("foot.friction");
  sc.foot_min_normal_force = cfg.get<double>("foot.min_normal_force");
  c.gains = read_gains(cfg);
  const auto& lo = cfg.get<std::vector<double>>("foot.rect_min");
  const auto& hi = cfg.get<std::vector<double>>("foot.rect_max");
  if (lo.size() != 2 || hi.size() != 2 || lo[0] >= hi[0] || lo[1] >= hi[1])
    throw std::runtime_error("config keys foot.rect_min/rect_max: two numbers each, min below max");
  sc.foot_rect_min = Eigen::Vector2d(lo[0], lo[1]), sc.foot_rect_max = Eigen::Vector2d(hi[0], hi[1]);
  sc.max_state_age = cfg.get<double>("max_state_age");
  sc.max_outage = cfg.get<double>("max_outage");
  sc.plan_pause = cfg.get<double>("plan_pause");
  sc.damping = cfg.get<double>("damping");
  sc.max_com_error = cfg.get<double>("max_com_error");
  sc.max_interaction_error = cfg.get<double>("max_interaction_error");
  sc.max_qp_residual = cfg.get<double>("max_qp_residual");
  sc.residual_com_offset = cfg.get<double>("residual_com_offset");
  sc.max_residual_pause = cfg.get<double>("max_residual_pause");
  sc.max_plan_start_error = cfg.get<double>("max_plan_start_error");
  sc.plan_blend_time = cfg.get<double>("plan_blend_time");
  sc.max_tilt = cfg.get<double>("fall.max_tilt");
  sc.min_com_height_ratio = cfg.get<double>("fall.min_com_height_ratio");
  c.plausible.max_base_distance = cfg.get<double>("plausible.max_base_distance");
  c.plausible.velocity_factor = cfg.get<double>("plausible.velocity_factor");
  c.grasp_target = cfg.get<std::string>("grasp_target");
  c.status_period_us = std::max<int64_t>(1, static_cast<int64_t>(cfg.get<double>("status_period") * 1e6 + 0.5));
  c.follow_plans = cfg.get<bool>("follow_plans");
  c.resume_plan = cfg.get<bool>("resume_plan");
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
