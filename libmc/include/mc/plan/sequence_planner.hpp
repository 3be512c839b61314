// Joint-level plans through a contact sequence (Sec. V-D) and their timing (Sec. VI).
//
// For sets S_0 .. S_K, consecutive sets share one configuration y_k that has the frames of
// S_k u S_k+1 and is held by S_k n S_k+1 (found by the stance IK). Between y_k-1 and y_k the
// robot stays in S_k; CBiRRT with J_multi plans that path on S_k's closed chain (moving an end
// effector to its next contact, or moving the CoM). When a stance or a path fails, the step is
// retried with new IK seeds and larger perturbations; when its retries fail, the planner backs up
// and plans the transitions before it anew (a bounded depth and number of times); a failed plan
// names the transitions that failed and the constraint. The result is timed by a minimum-jerk
// interpolation of [y, F].
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mc/cbirrt/cbirrt.hpp"
#include "mc/plan/contact_sequence.hpp"
#include "mc/plan/min_jerk.hpp"
#include "mc/stance/hierarchical_ik.hpp"

namespace mc {

struct SequencePlanOptions {
  StanceOptions stance;
  CbirrtOptions path;
  int retries = 4;  // new IK seeds per failed transition
  // When a transition fails after its retries, the one before it is planned anew (other seeds,
  // so another stance to start from), reaching back at most backtrack_depth transitions behind
  // the furthest one reached, and at most `backtracks` times per plan; 0: no backtracking.
  int backtrack_depth = 2;
  int backtracks = 4;
  // CBiRRT's budget on a transition's first attempt [s], doubling with each retry up to
  // path.time_limit: a path between two stances takes tens of milliseconds, or, when a stance
  // sits in a pocket of its chain's manifold, is not found in any time; new stances are cheaper.
  double first_path_time_limit = 1.0;
  // > 0: the budget of a transition's first attempt in CBiRRT nodes instead (doubling with each
  // retry), and no time limit per path: the plan is then a function of its inputs and seeds
  // alone, whatever the load of the machine (a run in lockstep, a replay); time_limit still
  // bounds the whole plan and fails it with that reason. 10 000 nodes take 0.5-1 s here.
  int first_path_nodes = 10000;
  double time_limit = 30.0;  // [s] for the whole plan
  // min-jerk limits: CoM [m/s, m/s^2], hip [rad/s, rad/s^2], joints, forces [N/s, N/s^2]
  double com_velocity = 0.1, com_acceleration = 0.5;
  double hip_velocity = 0.3, hip_acceleration = 1.0;
  double joint_velocity = 0.5, joint_acceleration = 2.0;
  double force_rate = 300, force_acceleration = 1500;
  double time_scale = 1.0;
  // The motion goes through the path's nodes, coming to rest only at stances that end a
  // transition and where the holding set changes; false: at rest at every node (slower).
  bool through_nodes = true;
  // Every stance and path node keeps each sole's centre of pressure this far inside its
  // rectangle (x, y) [m], so that a controller can hold it; the plan reports the contacts as
  // given, whose wrenches then satisfy the full rectangles with that margin to spare.
  Eigen::Vector2d cop_margin = Eigen::Vector2d(0.05, 0.025);
  // ... and their torsion within this share of mu~ of eq. (8): the balancing controller allows a
  // sole only a quarter of it (BalanceGains::torsional_friction_scale), and a plan counting on
  // more made it shift the centre of pressure to the sole's edge to find the missing yaw moment.
  double torsion_scale = 0.25;
  // ... and their tangential forces within this share of the friction cone (7): a stance at the
  // cone's edge left the controller no room for its compliance forces, and the sole crept. With
  // (7) as the inscribed octagon (Contact::FrictionModel) that is 0.85 to 0.92 of mu f_z by
  // direction; the paper's pyramid at 0.85 had admitted up to 1.2 of it along the diagonals.
  double friction_scale = 0.92;
  // ... and, where a single contact holds the robot, each joint's torque within this share of its
  // limit (17), at every stance and path node. On one sole eq. (26) fixes the contact wrench, so
  // a joint the plan loads to its limit leaves the controller no torque for its compliance
  // wrench and the swing leg's momentum: a stance on one foot with the knee at 97 % of its limit
  // held the perceived climb at its first lift (residual of (26) 5.1 N). With more contacts the
  // controller can shift load between them, and the plans keep the full limits.
  double single_support_torque_scale = 0.8;
  // On a single sole the CoM's horizontal acceleration a moves the centre of pressure by h a / g
  // (the linear inverted pendulum, h the CoM's height above the sole), and the rate of the angular
  // momentum about the CoM by Ldot / (m g): segments held by one sole are slowed until that shift
  // stays within this share of cop_margin, per axis of the sole. The
  // quasi-static plan is otherwise not followable on one foot: the CoP the motion needs runs
  // past the sole's edge (the controller's residual of eq. (26) on every lift). Of TORO's 25 mm
  // lateral margin the controller keeps 10 mm (BalanceGains::cop_margin); the quarter leaves
  // 9 mm for its hip compliance and the swing leg's momentum (at 0.5 the CoP reached the edge).
  double single_support_cop_share = 0.25;
  // A sole touching down approaches its placement, within touchdown_distance of it [m] along the
  // surface's normal, at most at touchdown_speed [m/s]: the controller's swing sole runs a few mm
  // ahead of its reference, and one coming down at 34 mm/s touched 0.3 s before the plan loaded
  // it (residual of eq. (26) 2.8 N on the flat walk). 0: no limit.
  double touchdown_distance = 0.01, touchdown_speed = 0.02;
  // A foot moving between placements goes through two stances with its sole this far above the
  // higher of them [m], over the old placement, then over the new (lift-then-step); 0: none.
  double swing_clearance = 0.05;
  // Called after each planned transition (done of total), e.g. to report progress.
  std::function<void(size_t done, size_t total, const std::string& transition)> progress;
};

struct PlanWaypoint {
  double time = 0;      // [s] from the start
  int contact_set = 0;  // index into the sequence of the set holding the robot
  int phase = 0;        // index of the path (transition) it belongs to
  ComConfiguration y;
  Configuration config;
  // the motion's velocity here: ydot (hip angular velocity in world axes); zero at rest
  Vec3 com_velocity = Vec3::Zero(), hip_angular_velocity = Vec3::Zero();
  Eigen::VectorXd joint_velocity;         // nq, or empty: zero
  std::vector<Eigen::VectorXd> wrenches;  // per contact of sequence[contact_set], same order, contact frames
};

// One CBiRRT problem of a plan: a path on the closed chain of `chain` (anchor first, contacts
// as planned, i.e. with the plan's margins) between two stances, with the free end effectors'
// contacts at its ends. Enough to plan that path again (benchmarks, debugging).
struct PathLeg {
  std::vector<Contact> chain;
  std::vector<Contact> free_contacts;
  Eigen::VectorXd q_start, q_goal;
  size_t path_points = 0;
};

// How a transition S_k -> S_k+1 was planned.
struct TransitionStats {
  std::string name;                                // "[L1,R1] -> [L1,R1,H1]"
  int attempts = 0;                                // stance + path tries, at most retries + 1
  double stance_time = 0;                          // [s] in the stance IK, all attempts
  int stance_iterations = 0, stance_restarts = 0;  // of the IK, all attempts
  double path_time = 0;                            // [s] in CBiRRT, all attempts
  int path_nodes = 0;                              // of the path kept
  std::vector<PathLeg> legs;                       // the paths kept: one, or one per lift-then-step leg
  std::vector<std::string> failures;               // why each failed attempt failed
};

struct SequencePlan {
  bool ok = false;
  std::string message;  // on failure: the transition and the constraint
  ContactSequence sequence;
  std::vector<PlanWaypoint> waypoints;       // the path nodes, timed
  double planning_time = 0;                  // [s]
  std::vector<TransitionStats> transitions;  // those accepted, in order, and the one that failed
  int backtracks = 0;                        // transitions planned anew after a later one failed
  double duration = 0;                       // [s] of the motion
  // [s] of the motion per limit that sets its segments' durations ("joint velocity", "CoM
  // acceleration", "force rate", "single-sole CoP shift", "touchdown speed", ...)
  std::map<std::string, double> motion_bound_by;
};

// `start`: the robot's configuration, which must hold S_0's frames (it is refined by the IK).
SequencePlan plan_sequence(const Model& model, CollisionChecker* checker, const ContactSequence& sequence,
                           const ComConfiguration& start, const SequencePlanOptions& options);

}  // namespace mc
