// The planner's terrain families of issue 15 in closed loop: each case planned as bench_plan_family
// plans it (footsteps from TORO's capability map, surfaces as solids, hand candidates along the
// rails, plan_sequence), then executed by the balancing controller in the Bullet simulation at
// 1 kHz on the same solids (rails graspable), from the simulated robot's own start.
//   BENCH climb_family_<family>_success    %  of the cases planned: no fall, no controller failure,
//                                             every loaded contact sliding <= 1 cm, both soles
//                                             within 3 cm of their last footholds
//   BENCH climb_family_<family>_planned    1  cases with a plan (the others fail in the planner:
//                                             bench_plan_family measures that)
//   BENCH climb_family_<family>_max_slide  m  over the cases executed
//   BENCH climb_family_<family>_motion_median s of the plans executed
// Every case is printed with its drawn parameters and, when it fails, the reason.
// Usage: bench_climb_family URDF CAPABILITY_YAML CAPABILITY_MAP
// Environment: MC_CLIMB_FAMILY_CASES (default 10 per family), MC_CLIMB_FAMILY (one family),
// MC_CLIMB_FAMILY_SEED (one seed), MC_BENCH_VERBOSE (each case's contact sets), MC_CLIMB_FAMILY_AT_REST (plans at rest
// at every node, to compare), MC_CLIMB_FAMILY_NO_HANDS (the feet alone).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "closed_loop_fixture.hpp"
#include "family_bench.hpp"
#include "mc/families/terrain_problem.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "stairs_fixture.hpp"

namespace {

// The simulated world of a problem: its solids and rails (graspable), the robot at its start.
mc::Scene scene_of(const mc::Model& model, const mc::TerrainProblem& p, double friction) {
  mc::Scene s;
  s.name = "terrain_family";
  for (const mc::Obstacle& o : p.obstacles) {
    mc::SceneShape shape;
    shape.name = o.name;
    shape.type = o.type == mc::Obstacle::Type::kCylinder ? mc::SceneShape::Type::kCylinder : mc::SceneShape::Type::kBox;
    shape.pose = o.pose;
    shape.size = o.size;
    shape.friction = friction;
    shape.graspable = o.type == mc::Obstacle::Type::kCylinder;
    s.shapes.push_back(shape);
  }
  mc::Data d(model);
  const mc::Configuration c = mc::from_com_configuration(model, d, p.start);
  s.base_position = c.base_position;
  s.base_orientation = c.base_orientation;
  for (size_t j = 0; j < model.joints.size(); ++j) s.joint_positions[model.joints[j].name] = c.q[static_cast<int>(j)];
  return s;
}

// The last foothold of each foot among the footsteps (or its start).
const mc::Contact* last_of(const mc::TerrainProblem& p, const std::string& foot) {
  const mc::Contact* last = nullptr;
  for (const mc::Contact& c : p.initial)
    if (c.end_effector == foot) last = &c;
  for (const mc::Contact& c : p.footsteps)
    if (c.end_effector == foot) last = &c;
  return last;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_climb_family URDF CAPABILITY_YAML CAPABILITY_MAP\n");
    return 2;
  }
  const std::string urdf = argv[1];
  try {
    const mc::testing::FamilyBench bench(urdf, argv[2], argv[3]);
    const mc::Model& model = bench.model;
    mc::TerrainProblemOptions options;
    options.sequence.use_hands = std::getenv("MC_CLIMB_FAMILY_NO_HANDS") == nullptr;
    const int cases = mc::testing::env_int("MC_CLIMB_FAMILY_CASES", 10),
              only_seed = mc::testing::env_int("MC_CLIMB_FAMILY_SEED", 0);
    const char* only_family = std::getenv("MC_CLIMB_FAMILY");

    for (const std::string& family : mc::terrain_families()) {
      if (only_family && family != only_family) continue;
      int planned = 0, climbed = 0;
      double worst_slide = 0;
      std::vector<double> motions;
      for (int seed = 1; seed <= cases; ++seed) {
        if (only_seed && seed != only_seed) continue;
        const mc::TerrainCase t = mc::make_terrain(family, static_cast<uint64_t>(seed), bench.ranges);
        const std::string what = family + " seed " + std::to_string(seed) + " (" + t.description + ")";
        if (const std::string why = mc::testing::trivial_case(t); !why.empty()) {  // it would measure nothing
          std::fprintf(stderr, "bench_climb_family: %s: %s\n", what.c_str(), why.c_str());
          return 1;
        }
        const mc::FootstepPlan steps = mc::testing::case_footsteps(bench.search, bench.params, t);
        if (steps.status != mc::FootstepStatus::kOk) {
          std::printf("NOT PLANNED %s: footsteps: %s\n", what.c_str(), steps.message.c_str());
          continue;
        }
        const mc::TerrainProblem problem = mc::terrain_problem(model, t, steps.steps, bench.standing, options);
        if (!problem.error.empty()) {
          std::printf("NOT PLANNED %s: %s\n", what.c_str(), problem.error.c_str());
          continue;
        }
        mc::testing::ClosedLoop loop(scene_of(model, problem, options.friction));
        mc::CollisionChecker checker(model, problem.obstacles, mc::Configuration::neutral(model));
        checker.set_sole_rectangle(options.sole_min, options.sole_max);
        mc::SequencePlanOptions o;
        o.stance = mc::testing::toro_stance_options();
        o.stance.seed = o.path.seed = static_cast<uint64_t>(seed);
        o.time_limit = 120;  // contact_planner's max_time_limit
        o.through_nodes = std::getenv("MC_CLIMB_FAMILY_AT_REST") == nullptr;
        mc::Data d(model);
        const mc::ComConfiguration start = mc::to_com_configuration(model, d, loop.sim.state().config);
        const mc::SequencePlan plan = mc::plan_sequence(model, &checker, problem.sequence, start, o);
        if (!plan.ok) {
          std::printf("NOT PLANNED %s: %s\n", what.c_str(), plan.message.c_str());
          continue;
        }
        ++planned;
        motions.push_back(plan.duration);
        if (std::getenv("MC_BENCH_VERBOSE"))
          for (size_t k = 0; k < problem.sequence.size(); ++k) {
            std::printf("  set %zu:", k);
            for (const mc::Contact& c : problem.sequence[k])
              std::printf(" %s (%.3f, %.3f, %.3f)", c.label.c_str(), c.pose.p.x(), c.pose.p.y(), c.pose.p.z());
            std::printf("\n");
          }
        const auto r = loop.follow(plan);
        const mc::Contact* left = last_of(problem, options.left_sole);
        const mc::Contact* right = last_of(problem, options.right_sole);
        std::string why;
        if (r.fell)
          why = "fell";
        else if (!r.failure.empty())
          why = r.failure;
        else if (r.max_slide > 0.01)
          why = "a contact slid " + std::to_string(r.max_slide) + " m";
        else if ((r.final_left.p - left->pose.p).norm() > 0.03 || (r.final_right.p - right->pose.p).norm() > 0.03)
          why = "the soles ended " + std::to_string((r.final_left.p - left->pose.p).norm()) + " and " +
                std::to_string((r.final_right.p - right->pose.p).norm()) + " m from their footholds";
        climbed += why.empty();
        worst_slide = std::max(worst_slide, r.max_slide);
        std::printf("%s %s: %zu contact sets, %.1f s of motion, slide %.4f m, residual of (26) at most %.2f N%s%s\n",
                    why.empty() ? "CLIMBED" : "FAILED", what.c_str(), problem.sequence.size(), plan.duration,
                    r.max_slide, r.max_qp_residual, why.empty() ? "" : ": ", why.c_str());
        std::fflush(stdout);
      }
      if (planned == 0) {
        std::printf("BENCH climb_family_%s_planned 0 1\n", family.c_str());
        continue;
      }
      std::printf("BENCH climb_family_%s_success %.1f %%\n", family.c_str(), 100.0 * climbed / planned);
      std::printf("BENCH climb_family_%s_planned %d 1\n", family.c_str(), planned);
      std::printf("BENCH climb_family_%s_max_slide %.4f m\n", family.c_str(), worst_slide);
      std::printf("BENCH climb_family_%s_motion_median %.1f s\n", family.c_str(), mc::testing::median(motions));
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_climb_family: %s\n", e.what());
    return 1;
  }
}
