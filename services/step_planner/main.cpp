// step_planner: footsteps over the support surfaces (Sec. III), on LCM.
//   in:  FOOTSTEP_REQUEST; SURFACE_MAP (surfaces: map) or SCENE (surfaces: scene, the ground
//        truth: the tops of its boxes); ROBOT_MODEL (the capability map must be its robot's)
//   out: FOOTSTEP_PLAN (each step with its surface id), MC_STATUS
// The capability map (scripts/mc capability) is loaded at start; a map built for another model
// than ROBOT_MODEL's is refused with the reason (NO_MAP) until it is rebuilt.
#include "capability_config.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/perception.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/footstep_request_t.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "mc/scene_t.hpp"
#include "mc/steps/capability_map.hpp"
#include "mc/steps/footstep_search.hpp"
#include "mc/surface_map_t.hpp"

namespace {

using mc::rt::Service;

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("capability_map", std::string("robots/toro/capability_map.txt"),
        "the robot's capability map, relative to this file or, by default, config/ (scripts/mc capability makes it)");
  s.add("capability_options", std::string("robots/toro/capability.yaml"),
        "what the map must have been built with (its key), relative to this file or config/");
  s.add("surfaces", std::string("map"), "map (SURFACE_MAP, perceived) or scene (SCENE's box tops, ground truth)");
  s.add("foot.length", 0.18, "[m] of the sole (TORO: its contact rectangle)", 0.01, 1.0);
  s.add("foot.width", 0.09, "[m]", 0.01, 1.0);
  s.add("foot.margin", 0.01, "[m] added on every side: perception errors (Sec. VIII)", 0.0, 0.2);
  s.add("foot.clearance", 0.015,
        "[m] the footprint grown by this stays out from under other surfaces (a toe short of the next riser): at least "
        "the clearance contact_planner's stances keep from what a sole does not stand on (1 cm), and some",
        0.0, 0.2);
  s.add("foot.shin_clearance", 0.04,
        "[m] before a riser taller than foot.shin_height, the toe keeps this much more room: the shank of a bent knee "
        "leans over it",
        0.0, 0.5);
  s.add("foot.shin_height", 0.09, "[m] the shank's lowest point above the sole (TORO: ankle 0.08 m, capsule end)", 0.0,
        1.0);
  s.add("w0", 1.0, "eq. (2): distance to the goal [1/m]", 0.0);
  s.add("w1", 0.3, "eq. (2): heading to the goal [1/rad]", 0.0);
  s.add("w2", 0.5, "eq. (3): height changes [1/m]", 0.0);
  s.add("max_tilt", 0.3, "[rad] steepest surface stood on", 0.0, 1.4);
  s.add("max_expansions", int64_t{20000}, "default budget of a request", 1.0, 1e8);
  s.add("time_limit", 0.0,
        "[s] of wall clock, a default bound of a request besides max_expansions; 0: none, so that a plan depends on "
        "its inputs only (lockstep, replay), never on the machine's load",
        0.0, 600.0);
  return s;
}

// The tops of the scene's boxes (axis-aligned or turned about z; others are left out).
std::vector<mc::StepSurface> scene_tops(const mc::scene_t& m) {
  std::vector<mc::StepSurface> out;
  for (size_t i = 0; i < m.shapes.size(); ++i) {
    const mc::shape_t& s = m.shapes[i];
    if (s.type != mc::shape_t::BOX) continue;
    const mc::Pose p = mc::convert::to_pose(s.pose);
    if (p.R(2, 2) < 0.999) continue;
    const double a = 0.5 * s.size[0], b = 0.5 * s.size[1], c = 0.5 * s.size[2];
    mc::StepSurface t;
    t.id = static_cast<int64_t>(i);
    t.normal = mc::Vec3::UnitZ();
    t.centroid = p * mc::Vec3(0, 0, c);
    t.polygon = {p * mc::Vec3(-a, -b, c), p * mc::Vec3(a, -b, c), p * mc::Vec3(a, b, c), p * mc::Vec3(-a, b, c)};
    out.push_back(t);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service(
      {"step_planner", "Footstep plans (FOOTSTEP_PLAN) over the support surfaces, Sec. III."}, schema(), argc, argv,
      [](Service& svc) {
        const mc::rt::Config& c = svc.config();
        const std::string surfaces_from = c.get<std::string>("surfaces");
        if (surfaces_from != "map" && surfaces_from != "scene")
          throw std::runtime_error("surfaces must be map or scene, not '" + surfaces_from + "'");
        const std::string path = c.path("capability_map");
        mc::CapabilityMap capability;
        try {
          capability = mc::CapabilityMap::load(path);
        } catch (const std::exception& e) {
          throw std::runtime_error(std::string(e.what()) + " (scripts/mc capability makes it)");
        }
        const mc::CapabilityConfig built_with = mc::load_capability_config(c.path("capability_options"));
        mc::FootstepSearchParams p;
        p.foot.length = c.get<double>("foot.length"), p.foot.width = c.get<double>("foot.width");
        p.foot.margin = c.get<double>("foot.margin");
        p.w0 = c.get<double>("w0"), p.w1 = c.get<double>("w1"), p.w2 = c.get<double>("w2");
        p.max_tilt = c.get<double>("max_tilt");
        const double clearance = c.get<double>("foot.clearance");
        const double shin_clearance = c.get<double>("foot.shin_clearance"),
                     shin_height = c.get<double>("foot.shin_height");
        p.max_expansions = static_cast<int>(c.get<int64_t>("max_expansions"));
        p.time_limit = c.get<double>("time_limit");
        const mc::FootstepSearch search(capability.steps(), p);
        svc.log().info("capability map of " + std::to_string(capability.reachable.size()) + " steps from " + path +
                       "; surfaces from " + (surfaces_from == "map" ? "SURFACE_MAP" : "SCENE"));

        std::string model_problem = "no ROBOT_MODEL yet: the capability map's robot is unconfirmed";
        mc::SupportIndex index;
        int64_t surfaces_utime = -1;
        svc.subscribe<mc::robot_model_t>(mc::channels::ROBOT_MODEL, [&](const mc::robot_model_t& m,
                                                                        const mc::rt::Received&) {
          const std::string was = model_problem;
          if (m.content_hash != capability.model_hash)
            model_problem = "the capability map is stale: built for model " + capability.model_hash + ", ROBOT_MODEL " +
                            m.robot_name + " is " + m.content_hash + " (scripts/mc capability rebuilds it)";
          else if (built_with.options.key(m.content_hash, built_with.grid) != capability.key)
            model_problem = "the capability map is stale: built with other options than " + built_with.source +
                            " (scripts/mc capability rebuilds it)";
          else
            model_problem = "";
          if (model_problem != was) {
            if (model_problem.empty())
              svc.set_state(Service::State::kOk, "capability map matches " + m.robot_name);
            else
              svc.report(model_problem);
          }
        });
        if (surfaces_from == "map")
          svc.subscribe<mc::surface_map_t>(mc::channels::SURFACE_MAP,
                                           [&](const mc::surface_map_t& m, const mc::rt::Received&) {
                                             std::vector<mc::StepSurface> s;
                                             for (const mc::MapSurface& ms : mc::convert::from_msg(m))
                                               s.push_back({ms.id, ms.centroid, ms.normal, ms.boundary});
                                             index = mc::SupportIndex(s, p.max_tilt, 0.1, 1.0, clearance);
                                             index.set_shin_clearance(shin_clearance, shin_height);
                                             surfaces_utime = m.utime;
                                           });
        else
          svc.subscribe<mc::scene_t>(mc::channels::SCENE, [&](const mc::scene_t& m, const mc::rt::Received&) {
            index = mc::SupportIndex(scene_tops(m), p.max_tilt, 0.1, 1.0, clearance);
            index.set_shin_clearance(shin_clearance, shin_height);
            surfaces_utime = m.utime;
          });
        svc.subscribe<mc::footstep_request_t>(
            mc::channels::FOOTSTEP_REQUEST, [&](const mc::footstep_request_t& r, const mc::rt::Received&) {
              mc::footstep_plan_t out{};
              out.utime = r.utime;
              out.request_id = r.request_id;
              mc::FootstepPlan plan;
              if (!model_problem.empty()) {
                plan.status = mc::FootstepStatus::kNoMap;
                plan.message = model_problem;
              } else if (surfaces_utime < 0) {
                plan.status = mc::FootstepStatus::kNoMap;
                plan.message = std::string("no ") + (surfaces_from == "map" ? "SURFACE_MAP" : "SCENE") + " yet";
              } else {
                mc::FootstepGoal g;
                g.stance = mc::convert::to_pose(r.goal);
                g.position_tolerance = r.goal_tolerance, g.yaw_tolerance = r.goal_yaw_tolerance;
                g.max_expansions = r.max_expansions, g.time_limit = r.time_limit;
                plan = search.plan(index, mc::convert::to_pose(r.start_left), mc::convert::to_pose(r.start_right), g);
              }
              out.status = static_cast<int8_t>(plan.status);
              out.message = plan.message;
              for (const mc::FootPlacement& f : plan.steps) {
                mc::footstep_t s{};
                s.foot = f.foot == mc::Foot::kLeft ? mc::footstep_t::LEFT : mc::footstep_t::RIGHT;
                s.sole_pose = mc::convert::to_msg(f.sole);
                s.surface_id = f.surface_id;
                out.steps.push_back(s);
              }
              out.num_steps = static_cast<int32_t>(out.steps.size());
              out.cost = plan.cost;
              out.planning_time = plan.planning_time;
              out.expansions = plan.expansions;
              svc.publish(mc::channels::FOOTSTEP_PLAN, out);
              svc.log().info("request " + std::to_string(r.request_id) + ": " + mc::to_string(plan.status) + ", " +
                             std::to_string(out.num_steps) + " steps, " + std::to_string(plan.expansions) +
                             " expansions" + (plan.message.empty() ? "" : ": " + plan.message));
            });
        return svc.run();
      });
}
