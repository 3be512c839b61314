#include "mc/plan/sequence_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "mc/force/centred_wrenches.hpp"
#include "mc/model/centroidal.hpp"
#include "mc/model/kinematics.hpp"

namespace mc {
namespace {

using Clock = std::chrono::steady_clock;

bool has(const ContactSet& s, const Contact& c) {
  return std::any_of(s.begin(), s.end(),
                     [&](const Contact& x) { return x.end_effector == c.end_effector && x.label == c.label; });
}

ContactSet set_union(const ContactSet& a, const ContactSet& b) {
  ContactSet out = a;
  for (const auto& c : b)
    if (!has(out, c)) out.push_back(c);
  return out;
}

ContactSet set_intersection(const ContactSet& a, const ContactSet& b) {
  ContactSet out;
  for (const auto& c : a)
    if (has(b, c)) out.push_back(c);
  return out;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

// An accepted transition: its joint path, the nodes that are the IK's stances, and the stance
// shared with the next set, where the next transition starts.
struct PlannedTransition {
  std::vector<Eigen::VectorXd> path;
  std::map<size_t, ComConfiguration> stances;
  ComConfiguration end;
};

// The set with a unilateral contact first: the anchor of the closed chain.
ContactSet anchored_first(ContactSet s) {
  std::stable_partition(s.begin(), s.end(), [](const Contact& c) { return c.type == Contact::Type::kUnilateral; });
  return s;
}

SequencePlan plan_all_transitions(const Model& model, CollisionChecker* checker, const ContactSequence& sequence,
                                  const ComConfiguration& start, const SequencePlanOptions& options,
                                  Clock::time_point t0);

// Contacts just before or after S_k that are not in it: free end effectors at a path's ends.
std::vector<Contact> free_contacts(const ContactSequence& seq, size_t k) {
  std::vector<Contact> out;
  for (size_t j : {k == 0 ? k : k - 1, std::min(k + 1, seq.size() - 1)})
    for (const auto& c : seq[j])
      if (!has(seq[k], c)) out.push_back(c);
  return out;
}

// The foot that transition k places: its placement before S_k (in S_k-1) and the new one (in
// S_k+1). False when the transition does not move a foot from one placement to another.
bool swing_foot(const ContactSequence& seq, size_t k, Contact& from, Contact& to) {
  if (k == 0 || k + 1 >= seq.size()) return false;
  for (const auto& c : seq[k + 1]) {
    if (c.type != Contact::Type::kUnilateral || has(seq[k], c)) continue;
    for (const auto& old : seq[k - 1])
      if (old.end_effector == c.end_effector && !has(seq[k], old)) {
        from = old, to = c;
        return true;
      }
  }
  return false;
}

// Lift-then-step: two stances on S_k with the swing sole `clearance` above the higher of its
// placements, first over the old one, then over the new one (flat, as placed). CBiRRT then
// plans a lift, a stride and a descent instead of searching for a way over a riser's nose.
// Without the first when it fails (a lift too high for the leg over the old placement); empty
// when the second fails. `why` says which failed and why.
std::vector<ComConfiguration> swing_vias(const Model& model, CollisionChecker* checker, const StanceOptions& options,
                                         const ContactSet& holding, const Contact& from, const Contact& to,
                                         const ComConfiguration& start, double clearance, std::string& why) {
  // The via over the old placement is the one the leg often cannot reach (a lift too high for
  // its joint limits) and the move does without it: few restarts for it.
  StanceOptions over_old = options;
  over_old.max_restarts = std::min(options.max_restarts, 2);
  StanceSolver old_solver(model, over_old), new_solver(model, options);
  old_solver.set_collision_checker(checker);
  new_solver.set_collision_checker(checker);
  const double z = std::max(from.pose.p.z(), to.pose.p.z()) + clearance;
  std::vector<ComConfiguration> vias;
  ComConfiguration seed = start;
  for (const Contact* over : {&from, &to}) {
    Contact via = *over;
    via.label = over->label + "^";
    via.pose.p.z() = z;
    ContactSet frames = holding;
    frames.push_back(via);
    const StanceResult r = (over == &from ? old_solver : new_solver).solve(frames, seed, &seed, &holding);
    if (!r.ok()) {
      why += (why.empty() ? "stance " : "; stance ") + via.label + ": " + r.message;
      if (over == &to) return {};
      continue;  // a lift too high for the leg over the old placement: only the stance over the new one
    }
    vias.push_back(r.y);
    seed = r.y;
  }
  return vias;
}

// Per segment held by one sole, the shift of its centre of pressure that the motion's
// accelerations cause, kept within single_support_cop_share of the CoP margin along each axis of
// the sole. The zero-moment point with angular momentum about the CoM (the quasi-static plan puts
// the CoP under the CoM):
//   dp_x = -(h xddot_c + Ldot_y / m) / g,   dp_y = -(h yddot_c - Ldot_x / m) / g,
// h the CoM's height above the sole and Ldot = A_c (xddot_c, wdot_b, qddot) (centroidal.hpp; the
// velocity products left out), at both ends of the segment.
std::vector<std::vector<PathLimits::LinearBound>> single_support_bounds(const Model& model,
                                                                        const ContactSequence& sequence,
                                                                        const std::vector<PlanWaypoint>& waypoints,
                                                                        const SequencePlanOptions& options,
                                                                        int velocity_size) {
  std::vector<std::vector<PathLimits::LinearBound>> out(waypoints.empty() ? 0 : waypoints.size() - 1);
  const double g = model.gravity.norm(), m = model.total_mass;
  const Eigen::Vector2d shift = options.single_support_cop_share * options.cop_margin;
  if (!(g > 0) || !(m > 0) || !(shift.minCoeff() > 0)) return out;
  Data data(model);
  Eigen::MatrixXd A(3, model.nv());
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const ContactSet& set = sequence[static_cast<size_t>(waypoints[i].phase)];
    if (set.size() != 1 || set[0].type != Contact::Type::kUnilateral) continue;
    const Pose& sole = set[0].pose;
    const Mat3& R_start = waypoints[i - 1].y.base_rotation;  // the path's hip rates are in its axes
    for (const PlanWaypoint* w : {&waypoints[i - 1], &waypoints[i]}) {
      forward_kinematics(model, data, w->config);
      com_jacobian(model, data);
      centroidal_angular_momentum_matrix(model, data, A);
      to_com_jacobian(data, A);
      const double h = w->y.com.z() - sole.p.z();
      if (!(h > 0)) continue;
      Eigen::MatrixXd world = Eigen::MatrixXd::Zero(3, velocity_size);  // dp in world axes
      const auto L = [&](int axis) {
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(velocity_size);
        row.segment<3>(3) = A.row(axis).segment<3>(3) * R_start;
        row.segment(6, model.nq()) = A.row(axis).tail(model.nq());
        return row;
      };
      world.row(0) = -L(1) / (m * g);
      world.row(1) = L(0) / (m * g);
      world(0, 0) -= h / g, world(1, 1) -= h / g;
      PathLimits::LinearBound b;
      b.rows = (sole.R.transpose() * world).topRows(2);
      b.bound = shift;
      b.name = "single-sole CoP shift";
      out[i - 1].push_back(std::move(b));
    }
  }
  return out;
}

// Per segment, where a sole is about to touch down: within touchdown_distance of its placement's
// surface and over the placement at either end of the segment, its approach along the normal is
// at most touchdown_speed, so that the controller's tracking error (a few mm) makes contact softly
// rather than at the descent's speed before the plan loads the sole.
void add_touchdown_bounds(const Model& model, const ContactSequence& sequence,
                          const std::vector<PlanWaypoint>& waypoints, const SequencePlanOptions& options,
                          int velocity_size, std::vector<std::vector<PathLimits::LinearBound>>& out) {
  if (!(options.touchdown_speed > 0) || !(options.touchdown_distance > 0)) return;
  Data data(model);
  Mat6X J(6, model.nv());
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const size_t phase = static_cast<size_t>(waypoints[i].phase);
    if (phase + 1 >= sequence.size()) continue;
    for (const Contact& c : sequence[phase + 1]) {
      if (c.type != Contact::Type::kUnilateral) continue;
      const bool held = std::any_of(sequence[phase].begin(), sequence[phase].end(), [&](const Contact& o) {
        return o.end_effector == c.end_effector && o.label == c.label;
      });
      if (held) continue;  // not a touchdown
      const int frame = model.frame(c.end_effector);
      const Vec3 n = c.pose.R.col(2);
      const Mat3& R_start = waypoints[i - 1].y.base_rotation;
      for (const PlanWaypoint* w : {&waypoints[i - 1], &waypoints[i]}) {
        forward_kinematics(model, data, w->config);
        const Vec3 off = frame_pose(model, data, frame).p - c.pose.p;
        const double height = n.dot(off);
        // over its placement (within the sole's half diagonal), not below its surface
        if (height > options.touchdown_distance || height < -options.touchdown_distance ||
            (off - height * n).norm() > 0.5 * (c.rect_max - c.rect_min).norm())
          continue;
        com_jacobian(model, data);
        frame_jacobian(model, data, frame, Reference::kWorldAligned, J);
        Eigen::MatrixXd Jc = J;
        to_com_jacobian(data, Jc);
        const Eigen::RowVectorXd normal = n.transpose() * Jc.topRows<3>();  // over (xdot_c, w_b, qdot)
        PathLimits::LinearBound b;
        b.of = PathLimits::LinearBound::Of::kVelocity;
        b.rows = Eigen::MatrixXd::Zero(1, velocity_size);
        b.rows.block(0, 0, 1, 3) = normal.head<3>();
        b.rows.block(0, 3, 1, 3) = normal.segment<3>(3) * R_start;
        b.rows.block(0, 6, 1, model.nq()) = normal.tail(model.nq());
        b.bound = Eigen::VectorXd::Constant(1, options.touchdown_speed);
        b.name = "touchdown speed";
        out[i - 1].push_back(std::move(b));
      }
    }
  }
}

// Where the timed path comes to rest: its ends, every stance that ends a transition (the next
// path starts there with other contacts) and every change of the holding set.
std::vector<bool> rest_waypoints(const std::vector<PlanWaypoint>& waypoints, bool through_nodes) {
  std::vector<bool> rest(waypoints.size(), !through_nodes);
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const bool end = i == 0 || i + 1 == waypoints.size();
    const bool change = !end && (waypoints[i + 1].phase != waypoints[i].phase ||
                                 waypoints[i + 1].contact_set != waypoints[i].contact_set ||
                                 waypoints[i - 1].contact_set != waypoints[i].contact_set);
    rest[i] = rest[i] || end || change;
  }
  return rest;
}

}  // namespace

SequencePlan plan_sequence(const Model& model, CollisionChecker* checker, const ContactSequence& sequence,
                           const ComConfiguration& start, const SequencePlanOptions& options) {
  const auto t0 = Clock::now();
  // plan with centres of pressure kept the margin inside every sole and torsion within its share;
  // report the contacts as given
  ContactSequence planning = sequence;
  for (auto& set : planning)
    for (auto& c : set)
      if (c.type == Contact::Type::kUnilateral) {
        c.rect_min += options.cop_margin, c.rect_max -= options.cop_margin;
        c.torsional_friction *= options.torsion_scale;
        c.friction *= options.friction_scale;
        if ((c.rect_min.array() > c.rect_max.array()).any()) {
          SequencePlan plan;
          plan.sequence = sequence;
          plan.message = "contact " + c.label + ": the sole is smaller than twice the CoP margin";
          return plan;
        }
      }
  // ... and, on a single contact, every joint's torque within its share of the limit, at the
  // stances and path nodes
  SequencePlanOptions scaled = options;
  scaled.stance.force.single_contact_torque_scale *= options.single_support_torque_scale;
  scaled.path.force = scaled.stance.force;
  SequencePlan plan = plan_all_transitions(model, checker, planning, start, scaled, t0);
  plan.sequence = sequence;
  plan.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return plan;
}

namespace {

SequencePlan plan_all_transitions(const Model& model, CollisionChecker* checker, const ContactSequence& sequence,
                                  const ComConfiguration& start, const SequencePlanOptions& options,
                                  Clock::time_point t0) {
  SequencePlan plan;
  plan.sequence = sequence;
  if (sequence.size() < 2) {
    plan.message = sequence.empty() ? "empty contact sequence"
                                    : "a contact sequence of one set has no transition to plan (at least two sets)";
    return plan;
  }
  if (const std::string bad = check_sequence(sequence); !bad.empty()) {
    plan.message = "invalid sequence: " + bad;
    return plan;
  }
  auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto elapsed = [&] { return seconds_since(t0); };
  if (checker) {  // a contact must touch the environment: a sole its surface, a hand its rail
    for (const auto& set : sequence)
      for (const auto& c : set) {
        if (!checker->contact_surfaces(c.pose, c.type == Contact::Type::kUnilateral).empty()) continue;
        char at[64];
        std::snprintf(at, sizeof(at), "(%.3f, %.3f, %.3f)", c.pose.p.x(), c.pose.p.y(), c.pose.p.z());
        plan.message =
            "contact " + c.label + " (" + c.end_effector + " at " + at + ") touches nothing in the environment";
        return plan;
      }
  }

  // The start is where the robot stands: refined onto S_0's frames, not moved inside the stable
  // region (the first path does that; a controller refuses a plan that starts away from it).
  StanceOptions at_start = options.stance;
  at_start.robustness.iterations = 0;
  StanceSolver solver(model, at_start);
  solver.set_collision_checker(checker);
  const StanceResult first = solver.solve(sequence[0], start);
  if (!first.ok()) {
    plan.message = "stance for " + describe(sequence[0]) + ": " + first.message;
    return plan;
  }
  // Transition k in round r (the r-th time it is planned anew after backing up): a stance
  // shared by S_k and S_k+1, then CBiRRT's path in S_k from `previous` to it.
  std::mt19937_64 rng(options.stance.seed);
  enum class Outcome { kPlanned, kFailed, kOutOfTime };
  auto plan_transition = [&](size_t k, int round, const ComConfiguration& previous, TransitionStats& stats,
                             PlannedTransition& out, std::string& reason) {
    const ContactSet both = set_union(sequence[k], sequence[k + 1]);
    const ContactSet support = set_intersection(sequence[k], sequence[k + 1]);
    const ContactSet chain_set = anchored_first(sequence[k]);
    for (int attempt = 0; attempt <= options.retries; ++attempt) {
      if (elapsed() > options.time_limit) return Outcome::kOutOfTime;
      // a new initial condition for the IK on every retry (Sec. V-D), further away each time;
      // a round after backing up draws seeds of its own
      const int draw = attempt + round * (options.retries + 1);
      StanceOptions so = options.stance;
      so.seed = options.stance.seed + 7919 * static_cast<uint64_t>(draw) + k;
      StanceSolver retry_solver(model, so);
      retry_solver.set_collision_checker(checker);
      ComConfiguration initial = previous;
      if (attempt + round > 0) {
        std::normal_distribution<double> n(0.0, 0.05 * (attempt + round));
        for (int j = 0; j < model.nq(); ++j) initial.q[j] += n(rng);
      }
      // the weak attraction to the previous stance only on the first attempt of the first round
      ++stats.attempts;
      const auto stance_start = Clock::now();
      const StanceResult shared = retry_solver.solve(both, initial, draw == 0 ? &previous : nullptr, &support);
      stats.stance_time += seconds_since(stance_start);
      stats.stance_iterations += shared.iterations, stats.stance_restarts += shared.restarts;
      if (!shared.ok()) {
        reason = "stance: " + shared.message;
        stats.failures.push_back(reason);
        continue;
      }
      CbirrtOptions po = options.path;
      po.seed = options.path.seed + 104729 * static_cast<uint64_t>(draw) + k;
      po.free_contacts = free_contacts(sequence, k);
      // a foot's move through its lift-then-step stances; directly when they or their paths fail
      std::vector<ComConfiguration> through{previous};
      Contact from, to;
      if (options.swing_clearance > 0 && swing_foot(sequence, k, from, to)) {
        const auto via_start = Clock::now();
        std::string why;
        const auto vias = swing_vias(model, checker, so, sequence[k], from, to, previous, options.swing_clearance, why);
        if (!why.empty())
          stats.failures.push_back("lift-then-step " + why + (vias.empty() ? "; planned directly" : ""));
        through.insert(through.end(), vias.begin(), vias.end());
        stats.stance_time += seconds_since(via_start);
      }
      through.push_back(shared.y);
      // CBiRRT leg by leg through `points`; the path's nodes that are the IK's stances in `at`
      std::map<size_t, ComConfiguration> path_stances;  // node index -> the IK's stance
      std::vector<PathLeg> legs;
      auto plan_through = [&](const std::vector<ComConfiguration>& points, std::map<size_t, ComConfiguration>& at) {
        CbirrtResult joined;
        at = {{0, points[0]}};
        legs.clear();
        for (size_t s = 0; s + 1 < points.size(); ++s) {
          if (options.first_path_nodes > 0) {  // a budget in nodes; only the whole plan's time bounds it
            po.max_nodes = options.first_path_nodes << std::min(attempt, 16);
            po.time_limit = std::max(0.1, options.time_limit - elapsed());
          } else {
            po.time_limit = std::min({options.path.time_limit, options.first_path_time_limit * std::pow(2.0, attempt),
                                      std::max(0.1, options.time_limit - elapsed())});
          }
          CbirrtResult leg = plan_cbirrt(model, chain_set, checker, points[s].q, points[s + 1].q, po);
          if (!leg.solved) return leg;
          legs.push_back(PathLeg{chain_set, po.free_contacts, points[s].q, points[s + 1].q, leg.path.size()});
          joined.path.insert(joined.path.end(), leg.path.begin() + (joined.path.empty() ? 0 : 1), leg.path.end());
          at[joined.path.size() - 1] = points[s + 1];
        }
        joined.solved = true;
        return joined;
      };
      const auto path_start = Clock::now();
      CbirrtResult path = plan_through(through, path_stances);
      // Without the vias when a via's stance cannot be an endpoint; not when a leg's search ran
      // out of time: the direct path has the same shared stance to reach and, over the stairs
      // benchmarks, never found it either; a retry with a new stance is the better use of time.
      if (!path.solved && through.size() > 2 && path.nodes == 0) {
        stats.failures.push_back("path through the lift-then-step stances: " + path.message + "; planned directly");
        path = plan_through({previous, shared.y}, path_stances);
      }
      stats.path_time += seconds_since(path_start);
      if (!path.solved) {
        reason = "path: " + path.message;
        stats.failures.push_back(reason);
        continue;
      }
      out.path = std::move(path.path);
      out.stances = std::move(path_stances);
      out.end = shared.y;
      stats.path_nodes = static_cast<int>(out.path.size());
      stats.legs = std::move(legs);
      return Outcome::kPlanned;
    }
    return Outcome::kFailed;
  };

  // Transitions in order. When one fails from an accepted stance, the one before it is planned
  // anew (new seeds: another shared stance to start from), at most backtrack_depth transitions
  // behind the furthest reached and backtracks times in all (item 3 of issue 15); the failure
  // then names every transition that failed on the way.
  std::vector<PlannedTransition> planned;  // transitions 0 .. k-1, accepted
  std::vector<int> rounds(sequence.size() - 1, 0);
  std::vector<std::string> tried;  // the failures that made the planner back up
  int backtracks = 0;
  size_t furthest = 0;
  for (size_t k = 0; k + 1 < sequence.size();) {
    const std::string transition = describe(sequence[k]) + " -> " + describe(sequence[k + 1]);
    plan.transitions.resize(k);
    plan.transitions.emplace_back();
    TransitionStats& stats = plan.transitions.back();
    stats.name = transition;
    PlannedTransition result;
    std::string reason;
    const Outcome outcome = plan_transition(k, rounds[k], k == 0 ? first.y : planned[k - 1].end, stats, result, reason);
    const std::string after = tried.empty() ? "" : " (backed up after: " + join(tried, "; ") + ")";
    if (outcome == Outcome::kOutOfTime) {
      plan.message = "transition " + std::to_string(k) + " " + transition + ": out of time (" +
                     std::to_string(options.time_limit) + " s)" + after;
      plan.backtracks = backtracks;
      return plan;
    }
    if (outcome == Outcome::kPlanned) {
      planned.resize(k);
      planned.push_back(std::move(result));
      if (options.progress) options.progress(k + 1, sequence.size() - 1, transition);
      furthest = std::max(furthest, ++k);
      continue;
    }
    const std::string failure = "transition " + std::to_string(k) + " " + transition + " failed after " +
                                std::to_string(options.retries + 1) + " attempts: " + reason;
    ++rounds[k];
    if (k > 0 && backtracks < options.backtracks &&
        furthest - (k - 1) <= static_cast<size_t>(options.backtrack_depth)) {
      tried.push_back(failure);
      ++backtracks;
      ++rounds[--k];  // plan the transition before anew
      continue;
    }
    plan.message = failure + after;
    plan.backtracks = backtracks;
    return plan;
  }
  plan.backtracks = backtracks;
  // paths[k]: the joint path in S_k from y_{k-1} to y_k (k = 0: from the start stance); per
  // path, its nodes that are stances of the IK (its ends, lift-then-step vias): published from
  // the IK's configuration, whose e_qp the IK brought to zero, rather than re-anchored
  std::vector<std::vector<Eigen::VectorXd>> paths;
  std::vector<std::map<size_t, ComConfiguration>> stances;
  for (PlannedTransition& t : planned) {
    paths.push_back(std::move(t.path));
    stances.push_back(std::move(t.stances));
  }

  // ----- waypoints: every path node with its configuration and wrenches
  Data data(model);
  ForceDistribution force;
  force.options = options.stance.force;
  std::map<std::string, int> ee_offset;  // layout of F in the min-jerk point
  int f_size = 0;
  for (const auto& s : sequence)
    for (const auto& c : s)
      if (!ee_offset.count(c.end_effector)) ee_offset[c.end_effector] = f_size, f_size += c.dim();
  std::vector<Eigen::VectorXd> points;
  for (size_t k = 0; k < paths.size(); ++k) {
    ClosedChain chain(model, anchored_first(sequence[k]));
    for (size_t i = 0; i < paths[k].size(); ++i) {
      if (k > 0 && i == 0) continue;  // the shared configuration ends the previous path
      const bool last = i + 1 == paths[k].size();
      // the last node is y_k, held by S_k n S_k+1: the contact leaving carries nothing
      const ContactSet holding = last ? set_intersection(sequence[k], sequence[k + 1]) : sequence[k];
      PlanWaypoint w;
      w.phase = static_cast<int>(k);
      w.contact_set = static_cast<int>(last && holding.size() == sequence[k + 1].size() ? k + 1 : k);
      if (const auto it = stances[k].find(i); it != stances[k].end()) {
        w.y = it->second;
        w.config = from_com_configuration(model, data, w.y);
      } else {
        w.config = chain.anchored(paths[k][i]);
        w.y = to_com_configuration(model, data, w.config);
      }
      com_jacobian(model, data);
      // F^d with the soles' centres of pressure kept central where the stance allows
      const std::vector<Eigen::VectorXd> wrenches = centred_quasi_static(force, model, data, holding);
      // wrenches in the order of the waypoint's set (a contact not holding carries none)
      for (const auto& c : sequence[static_cast<size_t>(w.contact_set)]) {
        Eigen::VectorXd F = Eigen::VectorXd::Zero(c.dim());
        for (size_t h = 0; h < holding.size(); ++h)
          if (holding[h].label == c.label && holding[h].end_effector == c.end_effector) F = wrenches[h];
        w.wrenches.push_back(F);
      }
      Eigen::VectorXd p = Eigen::VectorXd::Zero(3 + 4 + model.nq() + f_size);
      const Eigen::Quaterniond q(w.y.base_rotation);
      p.head<3>() = w.y.com;
      p.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
      p.segment(7, model.nq()) = w.y.q;
      for (size_t c = 0; c < holding.size(); ++c)
        p.segment(7 + model.nq() + ee_offset[holding[c].end_effector], holding[c].dim()) = wrenches[c];
      points.push_back(p);
      plan.waypoints.push_back(w);
    }
  }
  // ----- the final set loaded at the last stance, its wrenches within the planning margins (a
  // controller left to load it spreads the load over the full soles and cones: the climbs ended
  // with the soles' centres of pressure 57 to 80 mm behind their centres, past the 50 mm margin)
  const size_t last_set = sequence.size() - 1;
  if (!plan.waypoints.empty() && plan.waypoints.back().contact_set != static_cast<int>(last_set)) {
    PlanWaypoint w = plan.waypoints.back();
    forward_kinematics(model, data, w.config);
    com_jacobian(model, data);
    w.phase = w.contact_set = static_cast<int>(last_set);
    w.wrenches = centred_quasi_static(force, model, data, sequence[last_set]);
    Eigen::VectorXd p = points.back();
    p.tail(f_size).setZero();
    for (size_t c = 0; c < sequence[last_set].size(); ++c)
      p.segment(7 + model.nq() + ee_offset[sequence[last_set][c].end_effector], sequence[last_set][c].dim()) =
          w.wrenches[c];
    points.push_back(p);
    plan.waypoints.push_back(w);
  }
  // ----- timing: minimum jerk in [y, F] within the limits (Sec. VI), through the path's nodes
  PathLayout layout;
  layout.euclidean(3).rotation().euclidean(model.nq()).euclidean(f_size);
  const int nv = layout.velocity_size();
  PathLimits limits;
  limits.max_velocity.resize(nv), limits.max_acceleration.resize(nv);
  limits.max_velocity << Eigen::Vector3d::Constant(options.com_velocity),
      Eigen::Vector3d::Constant(options.hip_velocity), Eigen::VectorXd::Constant(model.nq(), options.joint_velocity),
      Eigen::VectorXd::Constant(f_size, options.force_rate);
  limits.max_acceleration << Eigen::Vector3d::Constant(options.com_acceleration),
      Eigen::Vector3d::Constant(options.hip_acceleration),
      Eigen::VectorXd::Constant(model.nq(), options.joint_acceleration),
      Eigen::VectorXd::Constant(f_size, options.force_acceleration);
  limits.time_scale = options.time_scale;
  limits.segment_bounds = single_support_bounds(model, sequence, plan.waypoints, options, nv);
  add_touchdown_bounds(model, sequence, plan.waypoints, options, nv, limits.segment_bounds);
  const MinimumJerkPath timing =
      MinimumJerkPath::through(layout, points, rest_waypoints(plan.waypoints, options.through_nodes), limits);
  // what sets the motion's duration, segment by segment
  const std::vector<MinimumJerkPath::Binding> binding = timing.binding_limits(limits);
  for (size_t k = 0; k < binding.size(); ++k) {
    const MinimumJerkPath::Binding& b = binding[k];
    std::string what = "nothing (a segment moving nothing)";
    if (b.kind == MinimumJerkPath::Binding::Kind::kBound) {
      what = limits.segment_bounds[k][static_cast<size_t>(b.index)].name;
    } else if (b.kind != MinimumJerkPath::Binding::Kind::kMinDuration) {
      const bool velocity = b.kind == MinimumJerkPath::Binding::Kind::kVelocity;
      const int i = b.index, nq = model.nq();
      what = i < 3 ? "CoM" : i < 6 ? "hip" : i < 6 + nq ? "joint" : "force";
      what += velocity ? (i < 6 + nq ? " velocity" : " rate") : " acceleration";
    }
    plan.motion_bound_by[what] += timing.waypoint_times()[k + 1] - timing.waypoint_times()[k];
  }
  for (size_t i = 0; i < plan.waypoints.size(); ++i) {
    PlanWaypoint& w = plan.waypoints[i];
    const Eigen::VectorXd& v = timing.velocities()[i];
    w.time = timing.waypoint_times()[i];
    w.com_velocity = v.head<3>();
    w.hip_angular_velocity = w.y.base_rotation * v.segment<3>(3);  // world axes
    w.joint_velocity = v.segment(6, model.nq());
  }
  plan.duration = timing.duration();
  plan.ok = true;
  return plan;
}

}  // namespace
}  // namespace mc
