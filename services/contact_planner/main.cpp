// contact_planner: whole-body multi-contact plans (Sec. V, VI) on LCM.
//   in:  ROBOT_MODEL, SCENE, EST_ROBOT_STATE, CONTACT_PLAN_REQUEST, FOOTSTEP_PLAN (kept for requests naming one),
//        SURFACE_MAP (terrain: map - the perceived surfaces are the terrain, see map_terrain.hpp)
//   out: WHOLE_BODY_PLAN (one per request, also for rejected or failed ones), MC_STATUS
// Requests are planned one at a time on a worker thread, in arrival order, so the service keeps
// answering (heartbeat, progress, more requests queued) while it plans. The same seed and the
// same inputs give the same plan.
#include <deque>
#include <filesystem>
#include <future>
#include <mutex>

#include "map_terrain.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/convert/plan.hpp"
#include "mc/convert/scene.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/surface_map_t.hpp"
#include "plan_task.hpp"

namespace {

using mc::rt::Service;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("task_dir", std::string("tasks"), "directory of the FROM_SCENE tasks SCENE.yaml, relative to this file");
  s.add("terrain", std::string("scene"),
        "scene: SCENE's shapes are the terrain; map: SURFACE_MAP's surfaces, a patch under each sole and "
        "SCENE's graspable shapes and map.affordances (nothing else of SCENE)");
  s.add("map.friction", 0.7, "friction assumed of perceived surfaces", 0.0, 10.0);
  s.add("map.floor_thickness", 0.1, "[m] the surfaces' solids reach this far below the lowest one", 0.001, 10.0);
  s.add("map.affordances", std::vector<std::string>{},
        "SCENE shapes kept in map mode when present, besides the graspable ones");
  s.add("queue", int64_t{4}, "requests waiting at most; more are refused", 1.0, 1000.0);
  s.add("start_lead", 0.1,
        "[s] of state time between a plan's publication and its start (whole_body_plan_t.start_utime): room for its "
        "delivery",
        0.0, 10.0);
  s.add("max_state_age", 0.0, "[s] refuse to plan from an older EST_ROBOT_STATE; 0 = any age", 0.0);
  s.add("time_limit", 30.0, "[s] default wall-clock budget of a plan", 0.1, 3600.0);
  s.add("max_time_limit", 120.0, "[s] a request's time_limit is capped to this", 0.1, 3600.0);
  s.add("feet.left_frame", std::string("l_sole"), "sole frame of the left foot");
  s.add("feet.right_frame", std::string("r_sole"), "sole frame of the right foot");
  s.add("feet.rect_min", std::vector<double>{-0.1, -0.05}, "[m] sole rectangle (x, y), sole frame, eq. (9)");
  s.add("feet.rect_max", std::vector<double>{0.1, 0.05}, "[m]");
  s.add("feet.friction_margin", 0.875, "plans assume this fraction of a surface's friction", 0.0, 1.0);
  s.add("feet.torsional_friction", 0.02, "[m] mu~ of eq. (8)", 0.0);
  s.add("feet.min_normal_force", 10.0, "[N] f_z^min of eq. (6)", 0.0);
  s.add("feet.surface_tolerance", 0.005, "[m] a sole this close to a shape stands on it", 0.0);
  s.add("hands.grasp_tolerance", 0.05, "[m] a hand contact this close to a shape holds it", 0.0);
  s.add("hands.left_frame", std::string("l_grasp"), "grasp frame of the left hand");
  s.add("hands.right_frame", std::string("r_grasp"), "grasp frame of the right hand");
  s.add("hands.spacing", 0.2,
        "[m] between hand candidates along a graspable cylinder, for requests and tasks that give none", 0.05, 10.0);
  s.add("hands.reach", 0.85, "[m] horizontal reach from the feet to a usable hand candidate", 0.0);
  s.add("hands.use", true, "use hand candidates where they help");
  s.add("stance.singular_joints", std::vector<std::string>{"l_knee", "r_knee"}, "joints kept off their zero");
  s.add("stance.cop_margin", std::vector<double>{0.05, 0.025},
        "[m] (x, y) stances keep each sole's centre of pressure this far inside it", 0.0);
  s.add("stance.friction_scale", mc::SequencePlanOptions{}.friction_scale,
        "stances keep tangential forces within this share of the friction cone (its inscribed octagon)", 0.01, 1.0);
  s.add("stance.single_support_torque_scale", 0.8,
        "on one contact, stances and path nodes keep each joint's torque within this share of its limit (the rest is "
        "the controller's)",
        0.01, 1.0);
  const mc::StanceOptions::Robustness robust;
  s.add("stance.robustness.cop_scale", robust.cop_scale,
        "stances move on toward ones held with each sole's CoP rectangle (inside cop_margin) scaled by this about its "
        "centre (1: stances on the margin)",
        0.0, 1.0);
  s.add("stance.robustness.friction_scale", robust.friction_scale, "... its friction scaled by this", 0.0, 1.0);
  s.add("stance.robustness.torque_scale", robust.torque_scale, "... and every joint's torque limit by this", 0.0, 1.0);
  s.add("stance.robustness.iterations", int64_t{robust.iterations}, "steps of that pass at most (0: none)", 0.0,
        1000.0);
  s.add("stance.max_restarts", int64_t{8}, "IK restarts with growing perturbations", 0.0, 1000.0);
  s.add("path.swing_clearance", 0.05,
        "[m] a moving foot goes through stances with its sole this far above the higher placement; 0: none", 0.0);
  s.add("path.epsilon", 0.05, "[rad] CBiRRT step, eq. (21)", 1e-4, 1.0);
  s.add("path.null_space", true, "project steps into the null space of J_multi, eq. (22)");
  s.add("path.time_limit", 5.0, "[s] per path (only with path.first_nodes: 0)", 0.01);
  s.add("path.first_nodes", int64_t{10000},
        "CBiRRT nodes of a transition's first attempt, doubling per retry: plans independent of the machine's "
        "load; 0: a time budget instead (path.time_limit)",
        0.0, 1e8);
  s.add("retries", int64_t{4}, "new IK seeds per failed transition", 0.0, 100.0);
  s.add("backtrack_depth", int64_t{2},
        "a transition failing after its retries has the ones before it planned anew, this far behind the furthest "
        "reached",
        0.0, 100.0);
  s.add("backtracks", int64_t{4}, "transitions planned anew per plan at most; 0: no backtracking", 0.0, 1000.0);
  s.add("timing.com_velocity", 0.1, "[m/s]", 1e-6);
  s.add("timing.com_acceleration", 0.5, "[m/s^2]", 1e-6);
  s.add("timing.hip_velocity", 0.3, "[rad/s]", 1e-6);
  s.add("timing.hip_acceleration", 1.0, "[rad/s^2]", 1e-6);
  s.add("timing.joint_velocity", 0.5, "[rad/s]", 1e-6);
  s.add("timing.joint_acceleration", 2.0, "[rad/s^2]", 1e-6);
  s.add("timing.force_rate", 300.0, "[N/s]", 1e-6);
  s.add("timing.force_acceleration", 1500.0, "[N/s^2]", 1e-6);
  s.add("timing.time_scale", 1.0, "> 1 slows the motion down", 0.01, 100.0);
  s.add("timing.single_support_cop_share", 0.25,
        "on one sole the motion's accelerations may move the CoP by this share of stance.cop_margin (CoM and angular "
        "momentum); 0: no limit",
        0.0, 1.0);
  s.add("timing.through_nodes", true,
        "move through the path's nodes, at rest only at stances (false: rest at every node)");
  s.add("timing.touchdown_distance", 0.01, "[m] within this of its tread a sole touching down ...", 0.0, 1.0);
  s.add("timing.touchdown_speed", 0.02, "[m/s] ... approaches it at most this fast (0: no limit)", 0.0, 10.0);
  return s;
}

// What a plan needs, fixed when it is queued: later messages do not change a running plan.
struct Job {
  mc::contact_plan_request_t request;
  std::shared_ptr<const mc::Model> model;
  std::string model_hash;
  std::shared_ptr<mc::CollisionChecker> checker;
  mc::PlanTask task;
  mc::SequencePlanOptions options;
  int64_t state_utime = 0;  // of the EST_ROBOT_STATE planned from
};

struct Planner {
  Service& svc;
  mc::FootContactOptions feet;
  mc::SequencePlanOptions options;
  std::string task_dir;
  size_t max_queue = 4;
  double max_state_age = 0, max_time_limit = 120;
  int64_t start_lead_us = 100000;  // a plan starts this long after the latest state time at its publication

  std::shared_ptr<const mc::Model> model;
  std::string model_hash;
  mc::scene_t scene;
  bool has_scene = false;
  std::shared_ptr<mc::CollisionChecker> checker;  // for `model` in `scene`
  const mc::rt::Latest<mc::robot_state_t>* state = nullptr;
  bool map_terrain = false;  // terrain: map
  mc::MapTerrainOptions map_options;
  const mc::rt::Latest<mc::surface_map_t>* surface_map = nullptr;

  mc::whole_body_plan_t last_plan;  // the last successful plan, for LAST_PLAN requests
  bool has_last_plan = false;
  std::deque<Job> queue;
  std::future<mc::SequencePlan> running;
  Job current;
  std::mutex progress_mutex;
  std::string progress;
  std::string reported_progress;

  explicit Planner(Service& s) : svc(s) {}

  // When whole_body_ctrl is to start a plan published now: in state time, after a lead.
  int64_t start_time() const { return state->has() ? state->get().utime + start_lead_us : 0; }

  void on_model(const mc::robot_model_t& m) {
    if (model && m.content_hash == model_hash) return;
    try {
      model = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
    } catch (const std::exception& e) {
      return svc.report(std::string("ROBOT_MODEL refused: ") + e.what());
    }
    for (const std::string& w : model->warnings) svc.report("ROBOT_MODEL " + m.robot_name + ": " + w);
    model_hash = m.content_hash;
    checker.reset();
    svc.log().info("model " + model->name + " (hash " + model_hash + ")");
    announce();
  }

  // Says once both the model and the scene are known (tests and operators wait for it).
  void announce() {
    if (model && has_scene && !running.valid())
      svc.set_state(Service::State::kOk, "ready: model " + model->name + ", scene " + scene.name);
  }

  void on_scene(const mc::scene_t& s) {
    mc::scene_t copy = s;
    copy.utime = scene.utime;
    if (has_scene && copy.getEncodedSize() == scene.getEncodedSize()) {
      std::vector<uint8_t> a(static_cast<size_t>(copy.getEncodedSize())), b(a.size());
      copy.encode(a.data(), 0, static_cast<int>(a.size()));
      scene.encode(b.data(), 0, static_cast<int>(b.size()));
      if (a == b) return;
    }
    scene = s;
    has_scene = true;
    checker.reset();
    svc.log().info("scene " + s.name + " with " + std::to_string(s.num_shapes) + " shapes");
    announce();
  }

  mc::whole_body_plan_t answer(const mc::contact_plan_request_t& r, int8_t status, const std::string& message) const {
    mc::whole_body_plan_t p{};
    p.utime = r.utime;  // a time from the messages: a replay answers the same
    p.request_id = r.request_id;
    p.status = status;
    p.message = message.substr(0, 4096);
    if (model) p.robot_name = model->name, p.model_hash = model_hash;
    return p;
  }

  void refuse(const mc::contact_plan_request_t& r, const std::string& why) {
    svc.report("request " + std::to_string(r.request_id) + " refused: " + why);
    svc.publish(mc::channels::WHOLE_BODY_PLAN, answer(r, mc::whole_body_plan_t::INVALID_REQUEST, why));
  }

  // The last FOOTSTEP_PLANs heard, for FROM_FOOTSTEPS requests that name one.
  std::deque<mc::footstep_plan_t> footstep_plans;
  static constexpr size_t kFootstepPlansKept = 16;
  void on_footstep_plan(const mc::footstep_plan_t& f) {
    footstep_plans.push_back(f);
    if (footstep_plans.size() > kFootstepPlansKept) footstep_plans.pop_front();
  }

  void on_request(const mc::contact_plan_request_t& request) {
    mc::contact_plan_request_t r = request;
    if (r.mode == mc::contact_plan_request_t::FROM_FOOTSTEPS && r.num_footsteps == 0 && r.footstep_plan_id != 0) {
      const mc::footstep_plan_t* named = nullptr;
      for (const auto& f : footstep_plans)
        if (f.request_id == r.footstep_plan_id) named = &f;
      if (!named)
        return refuse(r, "FROM_FOOTSTEPS names FOOTSTEP_PLAN " + std::to_string(r.footstep_plan_id) +
                             ", which has not been heard (the planner keeps the last " +
                             std::to_string(kFootstepPlansKept) + ")");
      if (named->status != mc::footstep_plan_t::OK)
        return refuse(
            r, "FOOTSTEP_PLAN " + std::to_string(r.footstep_plan_id) + " has no steps to take: " + named->message);
      r.footsteps = named->steps;
      r.num_footsteps = named->num_steps;
    }
    if (r.mode == mc::contact_plan_request_t::LAST_PLAN) {  // the last plan again, unchanged
      if (!has_last_plan) return refuse(r, "LAST_PLAN: no plan has been made yet");
      mc::whole_body_plan_t again = last_plan;
      again.start_utime = start_time();
      svc.log().info("request " + std::to_string(r.request_id) + ": plan " + std::to_string(again.request_id) +
                     " sent again");
      svc.publish(mc::channels::WHOLE_BODY_PLAN, again);
      return;
    }
    if (!model) return refuse(r, "no ROBOT_MODEL received yet");
    if (!has_scene) return refuse(r, "no SCENE received yet");
    if (!state->has()) return refuse(r, "no EST_ROBOT_STATE received yet");
    if (max_state_age > 0 && state->age() > max_state_age)
      return refuse(r, "EST_ROBOT_STATE is " + std::to_string(state->age()) + " s old");
    if (const std::string err = mc::convert::check_joints(*model, state->get()); !err.empty())
      return refuse(r, "EST_ROBOT_STATE: " + err);
    if (queue.size() >= max_queue)
      return refuse(r, "busy: " + std::to_string(queue.size()) + " requests are waiting already");
    const mc::convert::RobotState now = mc::convert::to_state(*model, state->get());
    // The terrain: the SCENE's, or in map mode this request's own from the map as it is now.
    mc::scene_t terrain;
    if (map_terrain) {
      if (!surface_map->has()) return refuse(r, "terrain: map, and no SURFACE_MAP received yet");
      if (const std::string err = terrain_now(now, terrain); !err.empty()) return refuse(r, err);
    }
    const mc::scene_t& world = map_terrain ? terrain : scene;
    auto job_checker = map_terrain ? nullptr : checker;
    if (!job_checker) {
      job_checker = std::make_shared<mc::CollisionChecker>(*model, mc::convert::to_obstacles(world),
                                                           mc::Configuration::neutral(*model));
      job_checker->set_contact_tolerances(feet.surface_tolerance, feet.grasp_tolerance);  // the config's, everywhere
      job_checker->set_sole_rectangle(feet.rect_min, feet.rect_max);
      if (!map_terrain) checker = job_checker;
    }
    Job job;
    job.request = r;
    job.state_utime = state->get().utime;
    job.model = model;
    job.model_hash = model_hash;
    job.checker = job_checker;
    job.task = mc::make_plan_task(*model, *job_checker, world, now, r, task_dir, feet);
    if (!job.task.error.empty()) return refuse(r, job.task.error);
    if (job.task.sequence.size() < 2)
      return refuse(r, std::to_string(job.task.sequence.size()) +
                           " contact set(s): a plan needs at least two (one set has no transition to plan)");
    job.options = options;
    job.options.stance.seed = job.options.path.seed = static_cast<uint64_t>(r.seed);
    if (r.time_limit > 0) job.options.time_limit = std::min(r.time_limit, max_time_limit);
    svc.log().info("request " + std::to_string(r.request_id) + ": " + std::to_string(job.task.sequence.size()) +
                   " contact sets, seed " + std::to_string(r.seed));
    queue.push_back(std::move(job));
    start_next();
  }

  // Map mode: SURFACE_MAP's surfaces, a patch under each sole (from the state's kinematics) and
  // the SCENE's graspable shapes.
  std::string terrain_now(const mc::convert::RobotState& now, mc::scene_t& out) {
    mc::Data data(*model);
    mc::forward_kinematics(*model, data, now.config);
    std::vector<mc::Pose> soles;
    for (const std::string& f : {feet.left_frame, feet.right_frame}) {
      const int frame = model->frame_index(f);
      if (frame < 0) return "the model has no foot frame '" + f + "'";
      soles.push_back(mc::frame_pose(*model, data, model->frame(f)));
    }
    std::vector<std::string> notes;
    mc::terrain_from_map(surface_map->get(), scene, soles, map_options, out, notes);
    std::string line = "terrain from SURFACE_MAP:";
    for (const auto& sh : out.shapes) {
      char buf[160];
      std::snprintf(buf, sizeof buf, " %s at (%.3f, %.3f, %.3f), (%.2f, %.2f, %.2f);", sh.name.c_str(),
                    sh.pose.position[0], sh.pose.position[1], sh.pose.position[2], sh.size[0], sh.size[1], sh.size[2]);
      line += buf;
    }
    for (const std::string& n : notes) line += " left out " + n + ";";
    svc.log().info(line);
    return "";
  }

  void start_next() {
    if (running.valid() || queue.empty()) return;
    current = std::move(queue.front());
    queue.pop_front();
    mc::SequencePlanOptions o = current.options;
    const int64_t id = current.request.request_id;
    o.progress = [this, id](size_t done, size_t total, const std::string& transition) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress = "request " + std::to_string(id) + ": transition " + std::to_string(done) + "/" +
                 std::to_string(total) + " " + transition + " planned";
    };
    const Job* job = &current;
    running = std::async(std::launch::async, [job, o] {
      // whatever the planner throws is this request's failure, answered like any other
      try {
        return mc::plan_sequence(*job->model, job->checker.get(), job->task.sequence, job->task.start, o);
      } catch (const std::exception& e) {
        mc::SequencePlan failed;
        failed.sequence = job->task.sequence;
        failed.message = std::string("internal error: ") + e.what();
        return failed;
      }
    });
  }

  // Main thread: progress and finished plans.
  void poll() {
    {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (progress != reported_progress) {
        reported_progress = progress;
        svc.set_state(svc.state(), progress);
      }
    }
    if (!running.valid() || running.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    const mc::SequencePlan plan = running.get();
    mc::whole_body_plan_t msg;
    try {
      msg = mc::convert::to_msg(*current.model, plan);
    } catch (const std::exception& e) {
      msg = answer(current.request, mc::whole_body_plan_t::FAILED, std::string("internal error: ") + e.what());
    }
    const bool ok = plan.ok && msg.status == mc::whole_body_plan_t::OK;
    msg.utime = current.state_utime;
    msg.start_utime = ok ? start_time() : 0;
    msg.request_id = current.request.request_id;
    msg.model_hash = current.model_hash;
    const std::string id = "request " + std::to_string(current.request.request_id);
    if (ok) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s planned: %d waypoints, %.2f s of motion, in %.2f s", id.c_str(),
                    msg.num_waypoints, plan.duration, plan.planning_time);
      svc.set_state(Service::State::kOk, buf);
      svc.log().info(buf);
    } else {
      if (plan.message.find("out of time") != std::string::npos) msg.status = mc::whole_body_plan_t::TIMEOUT;
      svc.report(id + " failed: " + (plan.ok ? msg.message : plan.message));
    }
    svc.publish(mc::channels::WHOLE_BODY_PLAN, msg);
    if (ok) last_plan = msg, has_last_plan = true;
    start_next();
  }
};

int run(Service& svc) {
  const auto& cfg = svc.config();
  Planner p(svc);
  p.task_dir = cfg.path("task_dir");
  if (std::error_code ec; !std::filesystem::is_directory(p.task_dir, ec))
    throw std::runtime_error("config key 'task_dir': no directory " + p.task_dir);
  p.max_queue = static_cast<size_t>(cfg.get<int64_t>("queue"));
  p.start_lead_us = static_cast<int64_t>(cfg.get<double>("start_lead") * 1e6);
  const std::string terrain = cfg.get<std::string>("terrain");
  if (terrain != "scene" && terrain != "map")
    throw std::runtime_error("config key 'terrain': '" + terrain + "' is neither scene nor map");
  p.map_terrain = terrain == "map";
  p.map_options.friction = cfg.get<double>("map.friction");
  p.map_options.floor_thickness = cfg.get<double>("map.floor_thickness");
  p.map_options.affordances = cfg.get<std::vector<std::string>>("map.affordances");
  p.max_state_age = cfg.get<double>("max_state_age");
  p.max_time_limit = cfg.get<double>("max_time_limit");
  auto vec2 = [&](const std::string& key) {
    const auto& v = cfg.get<std::vector<double>>(key);
    if (v.size() != 2) throw std::runtime_error("config key '" + key + "' needs 2 numbers");
    return Eigen::Vector2d(v[0], v[1]);
  };
  p.feet.left_frame = cfg.get<std::string>("feet.left_frame");
  p.feet.right_frame = cfg.get<std::string>("feet.right_frame");
  p.feet.rect_min = vec2("feet.rect_min");
  p.feet.rect_max = vec2("feet.rect_max");
  p.map_options.sole_min = p.feet.rect_min, p.map_options.sole_max = p.feet.rect_max;
  if ((p.feet.rect_min.array() >= p.feet.rect_max.array()).any())
    throw std::runtime_error("config keys feet.rect_min/rect_max: an empty rectangle");
  p.feet.friction_margin = cfg.get<double>("feet.friction_margin");
  p.feet.torsional_friction = cfg.get<double>("feet.torsional_friction");
  p.feet.min_normal_force = cfg.get<double>("feet.min_normal_force");
  p.feet.surface_tolerance = cfg.get<double>("feet.surface_tolerance");
  p.feet.grasp_tolerance = cfg.get<double>("hands.grasp_tolerance");
  p.feet.left_hand = cfg.get<std::string>("hands.left_frame");
  p.feet.right_hand = cfg.get<std::string>("hands.right_frame");
  p.feet.grasp_spacing = cfg.get<double>("hands.spacing");
  p.feet.sequence.hand_reach = cfg.get<double>("hands.reach");
  p.feet.sequence.use_hands = cfg.get<bool>("hands.use");
  mc::SequencePlanOptions& o = p.options;
  o.stance.singular_joints = cfg.get<std::vector<std::string>>("stance.singular_joints");
  o.stance.max_restarts = static_cast<int>(cfg.get<int64_t>("stance.max_restarts"));
  o.cop_margin = vec2("stance.cop_margin");
  o.stance.robustness.cop_scale = cfg.get<double>("stance.robustness.cop_scale");
  o.stance.robustness.friction_scale = cfg.get<double>("stance.robustness.friction_scale");
  o.stance.robustness.torque_scale = cfg.get<double>("stance.robustness.torque_scale");
  o.stance.robustness.iterations = static_cast<int>(cfg.get<int64_t>("stance.robustness.iterations"));
  o.friction_scale = cfg.get<double>("stance.friction_scale");
  o.single_support_torque_scale = cfg.get<double>("stance.single_support_torque_scale");
  o.swing_clearance = cfg.get<double>("path.swing_clearance");
  o.path.step = cfg.get<double>("path.epsilon");
  o.path.use_null_space = cfg.get<bool>("path.null_space");
  o.path.time_limit = cfg.get<double>("path.time_limit");
  o.first_path_nodes = static_cast<int>(cfg.get<int64_t>("path.first_nodes"));
  o.retries = static_cast<int>(cfg.get<int64_t>("retries"));
  o.backtrack_depth = static_cast<int>(cfg.get<int64_t>("backtrack_depth"));
  o.backtracks = static_cast<int>(cfg.get<int64_t>("backtracks"));
  o.time_limit = cfg.get<double>("time_limit");
  o.com_velocity = cfg.get<double>("timing.com_velocity");
  o.com_acceleration = cfg.get<double>("timing.com_acceleration");
  o.single_support_cop_share = cfg.get<double>("timing.single_support_cop_share");
  o.hip_velocity = cfg.get<double>("timing.hip_velocity");
  o.hip_acceleration = cfg.get<double>("timing.hip_acceleration");
  o.joint_velocity = cfg.get<double>("timing.joint_velocity");
  o.joint_acceleration = cfg.get<double>("timing.joint_acceleration");
  o.force_rate = cfg.get<double>("timing.force_rate");
  o.force_acceleration = cfg.get<double>("timing.force_acceleration");
  o.time_scale = cfg.get<double>("timing.time_scale");
  o.through_nodes = cfg.get<bool>("timing.through_nodes");
  o.touchdown_distance = cfg.get<double>("timing.touchdown_distance");
  o.touchdown_speed = cfg.get<double>("timing.touchdown_speed");

  svc.subscribe<mc::robot_model_t>(mc::channels::ROBOT_MODEL,
                                   [&](const mc::robot_model_t& m, const mc::rt::Received&) { p.on_model(m); });
  svc.subscribe<mc::scene_t>(mc::channels::SCENE,
                             [&](const mc::scene_t& s, const mc::rt::Received&) { p.on_scene(s); });
  p.state = &svc.keep_latest<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE);
  p.surface_map = &svc.keep_latest<mc::surface_map_t>(mc::channels::SURFACE_MAP);
  svc.subscribe<mc::footstep_plan_t>(
      mc::channels::FOOTSTEP_PLAN,
      [&](const mc::footstep_plan_t& f, const mc::rt::Received&) { p.on_footstep_plan(f); });
  svc.subscribe<mc::contact_plan_request_t>(
      mc::channels::CONTACT_PLAN_REQUEST,
      [&](const mc::contact_plan_request_t& r, const mc::rt::Received&) { p.on_request(r); });
  svc.every(0.02, [&] { p.poll(); });
  const int rc = svc.run();
  if (p.running.valid()) p.running.wait();  // bounded by the plan's time limit
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service({"contact_planner", "Whole-body multi-contact plans through contact sequences."}, schema(),
                             argc, argv, run);
}
