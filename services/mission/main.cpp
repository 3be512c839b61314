// mission: Fig. 1 end to end - from a goal stance to the robot standing there, over what it sees.
//   in:  MISSION_GOAL, ROBOT_MODEL, EST_ROBOT_STATE, SURFACE_MAP, FOOTSTEP_PLAN, WHOLE_BODY_PLAN,
//        CONTROLLER_STATUS
//   out: FOOTSTEP_REQUEST, CONTACT_PLAN_REQUEST, MISSION_STATUS, MC_STATUS
// A goal is reached segment by segment, each from a stance the controller holds (both feet
// down, balanced): footsteps from the current soles to the goal on the perceived surfaces
// (step_planner); if the map does not show the goal yet, to the perceived surface nearest it
// (subgoal.hpp: where the way to the goal crosses it); the first steps of that plan to contacts and motion
// (contact_planner, which plans on the same map); executed by whole_body_ctrl; then the map seen from the new stance
// and again. Any failure leaves the robot in the stance it holds, with the reason on MISSION_STATUS and MC_STATUS.
// Waiting for answers is bounded by wall time (planners run in wall time); everything else follows the messages' time:
// the mission steps on EST_ROBOT_STATE (every tick_period of state time) and says its status every status_period of
// it, so that a replay of its inputs gives the same outputs (scripts/mc replay LOG --only mission --check).
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "mc/contact_plan_request_t.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/perception.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/footstep_request_t.hpp"
#include "mc/mission_goal_t.hpp"
#include "mc/mission_status_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/steps/subgoal.hpp"
#include "mc/surface_map_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

using mc::rt::Service;
using Status = mc::mission_status_t;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("goal_tolerance", 0.12, "[m] a stance this close (horizontally) to the goal reaches it", 0.001, 10.0);
  s.add("goal_yaw_tolerance", 0.3, "[rad]", 0.001, 3.2);
  s.add("subgoal_tolerance", 0.15, "[m] of a stance on the way (subgoal.hpp)", 0.001, 10.0);
  s.add("steps_per_segment", int64_t{4}, "footsteps executed before the next look and plan", 1.0, 1000.0);
  s.add("map_settle", 1.0, "[s] of state time the map is given after a stance is reached, before planning", 0.0, 60.0);
  s.add("map_wait", 30.0, "[s] of state time to wait for a first SURFACE_MAP before giving up", 0.1, 3600.0);
  s.add("tick_period", 0.05, "[s] of state time between two steps of the mission", 0.001, 10.0);
  s.add("status_period", 0.5, "[s] of state time between two MISSION_STATUS while a goal is pursued", 0.01, 60.0);
  s.add("step_time_limit", 0.0,
        "[s] wall-clock bound of each footstep request; 0: step_planner's default (its expansions alone, so that the "
        "footsteps depend on the inputs only)",
        0.0, 600.0);
  s.add("answer_timeout", 180.0, "[s] of wall time a planner may take to answer", 1.0, 3600.0);
  s.add("max_segments", int64_t{20}, "segments at most per goal", 1.0, 1000.0);
  s.add("contact_retries", int64_t{1}, "contact plans tried again with the next seed, then with fewer steps", 0.0,
        100.0);
  s.add("subgoal.min_progress", 0.1, "[m] a stance on the way is this much nearer the goal", 0.0, 10.0);
  s.add("subgoal.min_area", 0.04, "[m^2]", 0.0, 100.0);
  s.add("subgoal.stance_margin", 0.15,
        "[m] from a stance on the way to its surface's edges (half the sole's length and some; subgoal.hpp)", 0.0, 2.0);
  s.add("feet.left_frame", std::string("l_sole"), "");
  s.add("feet.right_frame", std::string("r_sole"), "");
  return s;
}

double angle_between(double a, double b) {
  return std::fabs(std::remainder(a - b, 2 * M_PI));
}

struct Mission {
  Service& svc;
  // config
  double goal_tolerance = 0.12, yaw_tolerance = 0.3, subgoal_tolerance = 0.15, map_settle = 1, map_wait = 30,
         answer_timeout = 180, step_time_limit = 0;
  int steps_per_segment = 4, max_segments = 20, contact_retries = 1;
  mc::SubgoalOptions subgoal_options;
  std::string left_frame, right_frame;

  std::shared_ptr<const mc::Model> model;
  std::string model_hash;
  // the latest EST_ROBOT_STATE, kept by the state handler (the mission steps on it)
  struct LatestState {
    mc::robot_state_t s{};
    bool ok = false;
    bool has() const { return ok; }
    const mc::robot_state_t& get() const { return s; }
  } latest_state;
  const LatestState* state = &latest_state;
  int64_t tick_period_us = 50000, status_period_us = 500000, last_tick_utime = -1, last_status_utime = -1;
  bool status_changed = false;  // a MISSION_STATUS is due at the next step
  const mc::rt::Latest<mc::surface_map_t>* map = nullptr;

  // the goal and where its pursuit is
  mc::mission_goal_t goal{};
  bool has_goal = false;
  Status status{};
  int64_t next_id = 1;
  int64_t step_request = 0, contact_request = 0;
  mc::Pose target;  // of the footstep request in flight: the goal or a subgoal
  std::vector<mc::Subgoal> subgoals;
  size_t next_subgoal = 0;
  std::string goal_failure;  // step_planner's reason the goal itself had no path
  mc::footstep_plan_t steps_plan{};
  int steps_requested = 0, contact_attempt = 0;
  double plan_duration = 0, first_lift_offset = -1;
  bool executing_seen = false;
  double goal_state_time = -1, settle_until = -1;
  mc::rt::Clock::time_point waiting_since;
  double waiting_since_state = 0;  // the state time of the last enter()

  explicit Mission(Service& s) : svc(s) { status.goal_id = -1, status.first_lift_latency = -1; }

  double state_time() const { return state->has() ? static_cast<double>(state->get().utime) * 1e-6 : 0.0; }
  double waited() const { return std::chrono::duration<double>(mc::rt::Clock::now() - waiting_since).count(); }
  double waited_state() const { return state_time() - waiting_since_state; }

  // A step at the first state of every tick_period of state time, a status at the first of every
  // status_period and at the step after a change (periods counted from time 0, so that a state
  // lost on the bus moves at most the step or status of its own period, and a plan or controller
  // status arriving a state earlier or later, as another receiver may have heard it, changes no
  // output; a new run, its time going back, starts both again).
  void on_state(const mc::robot_state_t& s) {
    if (latest_state.ok && s.utime < latest_state.s.utime) last_tick_utime = last_status_utime = -1;
    latest_state.s = s, latest_state.ok = true;
    if (last_tick_utime >= 0 && s.utime / tick_period_us == last_tick_utime / tick_period_us) return;
    last_tick_utime = s.utime;
    tick();
    const bool period = last_status_utime < 0 || s.utime / status_period_us != last_status_utime / status_period_us;
    if (status_changed || (has_goal && period)) {
      last_status_utime = s.utime;
      status_changed = false;
      publish_status();
    }
  }

  void on_model(const mc::robot_model_t& m) {
    if (model && m.content_hash == model_hash) return;
    try {
      model = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
    } catch (const std::exception& e) {
      return svc.report(std::string("ROBOT_MODEL refused: ") + e.what());
    }
    model_hash = m.content_hash;
  }

  void publish_status() {
    status.utime = state->has() ? state->get().utime : 0;
    svc.publish(mc::channels::MISSION_STATUS, status);
  }

  void enter(int8_t s, const std::string& message) {
    status.state = s;
    status.message = message.substr(0, 4096);
    waiting_since = mc::rt::Clock::now();
    waiting_since_state = state_time();
    const std::string line = "goal " + std::to_string(goal.goal_id) + ": " + message;
    if (s == Status::FAILED)
      svc.report(line);
    else
      svc.set_state(Service::State::kOk, line);
    svc.log().info(line);
    status_changed = true;  // said at the next step
  }

  void fail(const std::string& why) { enter(Status::FAILED, why + "; the robot holds its stance"); }

  void on_goal(const mc::mission_goal_t& g) {
    // the same goal again (sent until MISSION_STATUS acknowledges it) while it is pursued
    if (has_goal && g.goal_id == goal.goal_id && status.state != Status::REACHED && status.state != Status::FAILED)
      return;
    if (status.state == Status::PLANNING_CONTACTS || status.state == Status::EXECUTING) {
      // a new goal waits for the stance the current segment ends in
      svc.report("goal " + std::to_string(g.goal_id) + " refused: goal " + std::to_string(goal.goal_id) +
                 " is moving the robot; send it again once MISSION_STATUS says REACHED or FAILED");
      return;
    }
    goal = g;
    has_goal = true;
    status = Status{};
    status.goal_id = g.goal_id;
    status.first_lift_latency = -1;
    goal_state_time = state_time();
    settle_until = -1;
    enter(Status::WAITING_FOR_MAP, "waiting for the map");
  }

  // The soles and the stance's midpoint now; false without model or state.
  bool stance(mc::Pose& left, mc::Pose& right) const {
    if (!model || !state->has()) return false;
    const mc::convert::RobotState s = mc::convert::to_state(*model, state->get());
    mc::Data data(*model);
    mc::forward_kinematics(*model, data, s.config);
    if (model->frame_index(left_frame) < 0 || model->frame_index(right_frame) < 0) return false;
    left = mc::frame_pose(*model, data, model->frame(left_frame));
    right = mc::frame_pose(*model, data, model->frame(right_frame));
    return true;
  }

  void request_steps(const mc::Pose& to, double tolerance) {
    mc::Pose l, r;
    if (!stance(l, r)) return fail("no ROBOT_MODEL or EST_ROBOT_STATE to find the soles");
    target = to;
    mc::footstep_request_t q{};
    q.utime = state->get().utime;
    q.request_id = step_request = next_id++ + goal.goal_id * 1000;
    q.start_left = mc::convert::to_msg(l), q.start_right = mc::convert::to_msg(r);
    q.goal = mc::convert::to_msg(to);
    q.goal_tolerance = tolerance;
    q.goal_yaw_tolerance = goal.goal_yaw_tolerance > 0 ? goal.goal_yaw_tolerance : yaw_tolerance;
    q.time_limit = step_time_limit;
    svc.publish(mc::channels::FOOTSTEP_REQUEST, q);
    char buf[160];
    std::snprintf(buf, sizeof(buf), "footsteps to (%.2f, %.2f, %.2f)%s", to.p.x(), to.p.y(), to.p.z(),
                  next_subgoal > 0 ? " on the way (the goal is not on the map yet)" : "");
    enter(Status::PLANNING_STEPS, buf);
  }

  // A stance reached (or the goal just given): at the goal, or plan the next segment.
  void plan_segment() {
    mc::Pose l, r;
    if (!stance(l, r)) return;  // not yet: the tick tries again
    const mc::Pose g = mc::convert::to_pose(goal.goal);
    const mc::Vec3 mid = 0.5 * (l.p + r.p);
    status.distance_to_goal = (mid - g.p).head<2>().norm();
    const double tol = goal.goal_tolerance > 0 ? goal.goal_tolerance : goal_tolerance;
    const double yaw_tol = goal.goal_yaw_tolerance > 0 ? goal.goal_yaw_tolerance : yaw_tolerance;
    const double yaw = std::atan2(l.R(1, 0) + r.R(1, 0), l.R(0, 0) + r.R(0, 0));
    if (status.distance_to_goal <= tol && std::fabs(mid.z() - g.p.z()) <= tol &&
        angle_between(yaw, mc::yaw_of(g)) <= yaw_tol) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "reached: the stance is %.3f m from the goal after %d segments, %d steps",
                    status.distance_to_goal, status.segment, status.steps_taken);
      return enter(Status::REACHED, buf);
    }
    if (status.segment >= max_segments)
      return fail("not at the goal after " + std::to_string(max_segments) + " segments");
    subgoals.clear();
    next_subgoal = 0;
    goal_failure.clear();
    const std::vector<mc::SurfaceSummary> seen = surfaces();
    if (!mc::goal_on_map(seen, g.p, tol)) {  // walk towards it over what is seen (subgoal.hpp)
      goal_failure = "the goal is on no perceived surface yet";
      subgoals = mc::subgoals_toward(seen, mid, g, subgoal_options);
      if (subgoals.empty()) return fail(goal_failure + ", and no perceived surface is nearer it");
      next_subgoal = 1;
      return request_steps(subgoals.front().stance, subgoal_tolerance);
    }
    request_steps(g, tol);
  }

  std::vector<mc::SurfaceSummary> surfaces() const {
    std::vector<mc::SurfaceSummary> s;
    for (const mc::MapSurface& m : mc::convert::from_msg(map->get()))
      s.push_back({m.id, m.centroid, m.normal, m.area, m.boundary});
    return s;
  }

  void on_footstep_plan(const mc::footstep_plan_t& p) {
    if (status.state != Status::PLANNING_STEPS || p.request_id != step_request) return;
    status.last_step_plan_time = p.planning_time;
    if (p.status == mc::footstep_plan_t::NO_MAP) {
      if (waited_state() < map_wait) return enter(Status::WAITING_FOR_MAP, "step_planner has no map yet: " + p.message);
      return fail("step_planner has no map: " + p.message);
    }
    if (p.status == mc::footstep_plan_t::INVALID_REQUEST) return fail("step_planner refused the request: " + p.message);
    if (p.status != mc::footstep_plan_t::OK || p.num_steps == 0) {
      if (p.status == mc::footstep_plan_t::OK) return fail("step_planner says the stance is already at the target");
      if (next_subgoal == 0) {
        goal_failure = p.message;
        mc::Pose l, r;
        if (!stance(l, r)) return fail("no state");
        subgoals = mc::subgoals_toward(surfaces(), 0.5 * (l.p + r.p), mc::convert::to_pose(goal.goal), subgoal_options);
      }
      if (next_subgoal >= subgoals.size())
        return fail("no footstep path to the goal (" + goal_failure + ") nor to any of the " +
                    std::to_string(subgoals.size()) + " perceived surfaces nearer it" +
                    (next_subgoal ? " (last: " + p.message + ")" : ""));
      return request_steps(subgoals[next_subgoal++].stance, subgoal_tolerance);
    }
    steps_plan = p;
    contact_attempt = 0;
    steps_requested = std::min<int>(steps_per_segment, p.num_steps);
    request_contacts();
  }

  void request_contacts() {
    mc::contact_plan_request_t q{};
    q.utime = state->get().utime;
    q.request_id = contact_request = next_id++ + goal.goal_id * 1000;
    q.mode = mc::contact_plan_request_t::FROM_FOOTSTEPS;
    q.footstep_plan_id = steps_plan.request_id;
    q.footsteps.assign(steps_plan.steps.begin(), steps_plan.steps.begin() + steps_requested);
    q.num_footsteps = steps_requested;
    q.seed = goal.seed + contact_attempt;
    svc.publish(mc::channels::CONTACT_PLAN_REQUEST, q);
    enter(Status::PLANNING_CONTACTS, "contacts and motion for " + std::to_string(steps_requested) + " of " +
                                         std::to_string(steps_plan.num_steps) + " footsteps (seed " +
                                         std::to_string(q.seed) + ")");
  }

  void on_whole_body_plan(const mc::whole_body_plan_t& p) {
    if (status.state != Status::PLANNING_CONTACTS || p.request_id != contact_request) return;
    status.last_contact_plan_time = p.planning_time;
    if (p.status != mc::whole_body_plan_t::OK) {
      // the next seed, then fewer steps (the first ones, on the surfaces seen best)
      if (p.status != mc::whole_body_plan_t::INVALID_REQUEST && contact_attempt < contact_retries) {
        ++contact_attempt;
        return request_contacts();
      }
      if (p.status != mc::whole_body_plan_t::INVALID_REQUEST && steps_requested > 1) {
        steps_requested = std::max(1, steps_requested / 2), contact_attempt = 0;
        return request_contacts();
      }
      return fail("contact_planner: " + p.message);
    }
    plan_duration = p.num_waypoints ? p.waypoints.back().time : 0.0;
    first_lift_offset = -1;
    for (const auto& w : p.waypoints) {
      for (const std::string& e : w.end_effector)
        if (e == left_frame || e == right_frame) first_lift_offset = w.time;
      if (first_lift_offset >= 0) break;
    }
    ++status.segment;
    executing_seen = false;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "segment %d: %d footsteps, %.1f s of motion (planned in %.2f s)", status.segment,
                  steps_requested, plan_duration, p.planning_time);
    enter(Status::EXECUTING, buf);
  }

  void on_controller(const mc::controller_status_t& c) {
    if (status.state != Status::EXECUTING) return;
    const double t = static_cast<double>(c.utime) * 1e-6;
    using C = mc::controller_status_t;
    if (c.mode == C::HOLD || c.mode == C::DAMPING || c.mode == C::FALLEN || c.mode == C::ERROR)
      return fail("whole_body_ctrl stopped following segment " + std::to_string(status.segment) + ": " + c.message);
    if (c.refused_plan_request_id == contact_request && !executing_seen) {
      // not started, typically because the robot moved while the plan was made: planned again
      // from where it stands, within the attempts a failed plan has
      const std::string why = "whole_body_ctrl refused segment " + std::to_string(status.segment) + ": " + c.refusal;
      if (contact_attempt >= contact_retries) return fail(why);
      svc.log().warn(why + "; planning it again from the current state");
      ++contact_attempt, --status.segment;
      return request_contacts();
    }
    if (c.plan_request_id != contact_request || c.mode != C::FOLLOWING) {
      if (executing_seen)
        return fail("whole_body_ctrl left segment " + std::to_string(status.segment) + ": " + c.message);
      if (waited() > answer_timeout)
        return fail("whole_body_ctrl did not take segment " + std::to_string(status.segment));
      return;
    }
    if (!executing_seen) {
      executing_seen = true;
      if (status.first_lift_latency < 0 && first_lift_offset >= 0)
        status.first_lift_latency = t - c.plan_time + first_lift_offset - goal_state_time;
    }
    if (c.plan_time >= plan_duration) {
      status.steps_taken += steps_requested;
      settle_until = t + map_settle;
      enter(Status::WAITING_FOR_MAP, "segment " + std::to_string(status.segment) + " done; looking");
    }
  }

  void tick() {
    if (!has_goal) return;
    switch (status.state) {
      case Status::WAITING_FOR_MAP:
        if (!map->has() || map->get().num_surfaces == 0) {
          if (waited_state() > map_wait) fail("no SURFACE_MAP with surfaces within " + std::to_string(map_wait) + " s");
          return;
        }
        if (settle_until >= 0 && state_time() < settle_until) return;
        if (static_cast<double>(map->get().utime) * 1e-6 < settle_until) return;  // a map from the new stance
        return plan_segment();
      default: return;
    }
  }

  // Planners answer in wall time: their answers are awaited in wall time, with or without states.
  void watchdog() {
    if (!has_goal) return;
    if (status.state == Status::PLANNING_STEPS && waited() > answer_timeout)
      fail("no FOOTSTEP_PLAN within " + std::to_string(answer_timeout) + " s");
    else if (status.state == Status::PLANNING_CONTACTS && waited() > answer_timeout)
      fail("no WHOLE_BODY_PLAN within " + std::to_string(answer_timeout) + " s");
  }
};

int run(Service& svc) {
  const auto& c = svc.config();
  Mission m(svc);
  m.goal_tolerance = c.get<double>("goal_tolerance");
  m.yaw_tolerance = c.get<double>("goal_yaw_tolerance");
  m.subgoal_tolerance = c.get<double>("subgoal_tolerance");
  m.steps_per_segment = static_cast<int>(c.get<int64_t>("steps_per_segment"));
  m.map_settle = c.get<double>("map_settle");
  m.map_wait = c.get<double>("map_wait");
  m.answer_timeout = c.get<double>("answer_timeout");
  m.step_time_limit = c.get<double>("step_time_limit");
  m.max_segments = static_cast<int>(c.get<int64_t>("max_segments"));
  m.contact_retries = static_cast<int>(c.get<int64_t>("contact_retries"));
  m.subgoal_options.min_progress = c.get<double>("subgoal.min_progress");
  m.subgoal_options.min_area = c.get<double>("subgoal.min_area");
  m.subgoal_options.stance_margin = c.get<double>("subgoal.stance_margin");
  m.left_frame = c.get<std::string>("feet.left_frame");
  m.right_frame = c.get<std::string>("feet.right_frame");
  svc.subscribe<mc::robot_model_t>(mc::channels::ROBOT_MODEL,
                                   [&](const mc::robot_model_t& x, const mc::rt::Received&) { m.on_model(x); });
  m.tick_period_us = static_cast<int64_t>(c.get<double>("tick_period") * 1e6);
  m.status_period_us = static_cast<int64_t>(c.get<double>("status_period") * 1e6);
  svc.subscribe<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE,
                                   [&](const mc::robot_state_t& x, const mc::rt::Received&) { m.on_state(x); });
  m.map = &svc.keep_latest<mc::surface_map_t>(mc::channels::SURFACE_MAP);
  svc.subscribe<mc::mission_goal_t>(mc::channels::MISSION_GOAL,
                                    [&](const mc::mission_goal_t& g, const mc::rt::Received&) { m.on_goal(g); });
  svc.subscribe<mc::footstep_plan_t>(
      mc::channels::FOOTSTEP_PLAN,
      [&](const mc::footstep_plan_t& p, const mc::rt::Received&) { m.on_footstep_plan(p); });
  svc.subscribe<mc::whole_body_plan_t>(
      mc::channels::WHOLE_BODY_PLAN,
      [&](const mc::whole_body_plan_t& p, const mc::rt::Received&) { m.on_whole_body_plan(p); });
  svc.subscribe<mc::controller_status_t>(
      mc::channels::CONTROLLER_STATUS,
      [&](const mc::controller_status_t& s, const mc::rt::Received&) { m.on_controller(s); });
  svc.every(1.0, [&] { m.watchdog(); });
  svc.set_state(Service::State::kOk, "ready: no goal yet");
  return svc.run();
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service({"mission", "Walks to a goal stance over the perceived surfaces (Fig. 1 end to end)."},
                             schema(), argc, argv, run);
}
