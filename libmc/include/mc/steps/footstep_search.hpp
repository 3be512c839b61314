// Sec. III-B, Alg. 2: a best-first search for footsteps over the support surfaces. Nodes are
// stances (the foot that just stepped and the one it stepped from); edges are the steps of the
// capability map (step_set.hpp) placed on the surfaces by has_support() (support_index.hpp).
// The queue is ordered by eq. (1):
//   Gamma(N) = f_state(N) + f_path(N)
//   f_state(N) = w0 |x_goal - x_N| + w1 |phi_goal - phi_N|         eq. (2)
//   f_path(N)  = w2 sum over the steps from N_start of |z_i+1 - z_i| eq. (3)
// with x_N and phi_N the stance's midpoint and mean heading. A stance seen before (same foot,
// the same cell of position and yaw, the same surface) is not queued again, so the search ends
// on maps without a path; it also ends at its budget of expansions or time.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mc/steps/step_set.hpp"
#include "mc/steps/support_index.hpp"

namespace mc {

struct FootstepSearchParams {
  // The queue is best-first on Gamma: a step up must cost less (w2 dz) than its progress saves
  // (w0 dx), or the search wanders the lower level before it climbs; w2 / w0 = 0.5 lets a
  // 0.18 m rise on a 0.28 m tread look like progress.
  double w0 = 1.0;  // eq. (2): distance to the goal [1/m]
  double w1 = 0.3;  // eq. (2): heading to the goal [1/rad]
  double w2 = 0.5;  // eq. (3): height changes [1/m]
  Footprint foot;
  double max_tilt = 0.3;          // [rad] steepest surface stood on
  double prune_position = 0.025;  // [m] cells of the duplicate-stance test (the map's grid)
  double prune_yaw = 0.05;        // [rad]
  // Children made nodes per expansion, the cheapest first; the stance is queued again for the
  // others (partial expansion: the same search, without thousands of nodes per stance). 0: all.
  int children_per_expansion = 32;
  // The default budget of a request. Expansions make the plan a function of its inputs alone
  // (lockstep, replay); a wall-clock time_limit > 0 also ends the search, so that on a loaded
  // machine the same request can time out: 0, the default, is none.
  int max_expansions = 20000;
  double time_limit = 0;  // [s]
  std::string check() const;
};

struct FootstepGoal {
  Pose stance;                       // the midpoint between the soles, x forward (z up)
  double position_tolerance = 0.05;  // [m]
  double yaw_tolerance = 0.1;        // [rad]
  int max_expansions = 0;            // 0: the planner's default
  double time_limit = 0;             // [s] of wall clock; 0: the planner's default
};

struct FootPlacement {
  Foot foot = Foot::kLeft;
  Pose sole;
  int64_t surface_id = -1;
};

enum class FootstepStatus { kOk, kNoPath, kTimeout, kInvalidRequest, kNoMap };
const char* to_string(FootstepStatus s);

struct FootstepPlan {
  FootstepStatus status = FootstepStatus::kNoPath;
  std::string message;               // why, when not kOk
  std::vector<FootPlacement> steps;  // in order, the start stance excluded
  double cost = 0;                   // eq. (1) at the goal
  int expansions = 0;
  int64_t validations = 0;  // has_support() calls
  int64_t checks = 0;       // StepCheck calls, and how many refused the step
  int64_t refused = 0;
  double planning_time = 0;  // [s]
};

// A check of one step before the search builds on it, for searches without a capability map:
// the swing sole relative to the stance sole (stance heading frame, mirrored to a left swing
// foot as the step set's candidates are). Returns whether the robot can take it.
using StepCheck = std::function<bool(const StepCandidate& step)>;

// The step from `stance` to `swing` as a left-swing candidate of the step set.
StepCandidate relative_step(const Pose& stance, const Pose& swing, Foot swing_foot);

class FootstepSearch {
 public:
  FootstepSearch(StepSet steps, FootstepSearchParams params);
  const FootstepSearchParams& params() const { return params_; }
  const StepSet& steps() const { return steps_; }

  // From the soles' poses at the start (their headings and positions; they need not be on the
  // map) to the goal over `surfaces`.
  // With `check`, each stance is checked when it is expanded (lazily: most stances generated are
  // never expanded) and a goal stance when it is generated; one that fails is dropped.
  FootstepPlan plan(const SupportIndex& surfaces, const Pose& start_left, const Pose& start_right,
                    const FootstepGoal& goal, const StepCheck& check = nullptr) const;

 private:
  StepSet steps_;
  FootstepSearchParams params_;
};

}  // namespace mc
