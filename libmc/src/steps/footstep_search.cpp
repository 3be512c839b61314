#include "mc/steps/footstep_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <sstream>
#include <unordered_set>

namespace mc {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  return std::remainder(a, 2 * kPi);
}

// wrap() for |a| < 3 pi (differences of yaws and their means), without remainder()'s cost.
double wrap_near(double a) {
  if (a > kPi) return a - 2 * kPi;
  if (a < -kPi) return a + 2 * kPi;
  return a;
}

struct Node {
  FootPlacement foot;    // the foot that stepped last (the stance foot of the next step)
  double yaw = 0;        // yaw_of(foot.sole), computed once
  bool checked = false;  // by the StepCheck
  int parent = -1;
  int64_t other = -1;  // index of the node of the other foot (the parent), -1 for the start
  double path = 0;     // f_path, eq. (3)
  double cost = 0;     // Gamma, eq. (1)
};

struct Child {  // a step of a stance being expanded: its Gamma and column of the step set
  double cost;
  int k;
};

struct Open {
  double cost;
  int node;
  bool operator<(const Open& o) const { return cost > o.cost || (cost == o.cost && node > o.node); }  // min-heap
};

}  // namespace

const char* to_string(FootstepStatus s) {
  switch (s) {
    case FootstepStatus::kOk: return "OK";
    case FootstepStatus::kNoPath: return "NO_PATH";
    case FootstepStatus::kTimeout: return "TIMEOUT";
    case FootstepStatus::kInvalidRequest: return "INVALID_REQUEST";
    case FootstepStatus::kNoMap: return "NO_MAP";
  }
  return "?";
}

StepCandidate relative_step(const Pose& stance, const Pose& swing, Foot swing_foot) {
  const double yaw = yaw_of(stance), c = std::cos(yaw), s = std::sin(yaw);
  const Vec3 d = swing.p - stance.p;
  StepCandidate step{c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z(), wrap(yaw_of(swing) - yaw)};
  if (swing_foot == Foot::kRight) step.dy = -step.dy, step.dyaw = -step.dyaw;
  return step;
}

std::string FootstepSearchParams::check() const {
  std::ostringstream e;
  if (!(w0 >= 0 && w1 >= 0 && w2 >= 0))
    e << "weights w0, w1, w2 must be >= 0";
  else if (const std::string f = foot.check(); !f.empty())
    e << f;
  else if (!(max_tilt >= 0 && max_tilt < 1.5))
    e << "max_tilt must be in [0, 1.5) rad";
  else if (!(prune_position > 0 && prune_yaw > 0))
    e << "prune_position and prune_yaw must be > 0";
  else if (max_expansions < 1)
    e << "max_expansions must be >= 1";
  else if (!(time_limit >= 0))
    e << "time_limit must be >= 0 (0: none)";
  else if (children_per_expansion < 0)
    e << "children_per_expansion must be >= 0 (0: all)";
  return e.str();
}

FootstepSearch::FootstepSearch(StepSet steps, FootstepSearchParams params) : steps_(std::move(steps)), params_(params) {
  if (std::string err = params_.check(); !err.empty()) throw std::invalid_argument("footstep search: " + err);
  if (std::string err = steps_.check(); !err.empty()) throw std::invalid_argument("footstep search: " + err);
}

FootstepPlan FootstepSearch::plan(const SupportIndex& map, const Pose& start_left, const Pose& start_right,
                                  const FootstepGoal& goal, const StepCheck& check) const {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  FootstepPlan out;
  auto finish = [&](FootstepStatus s, const std::string& why) {
    out.status = s;
    out.message = why;
    out.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  };
  auto finite = [](const Pose& p) { return p.p.allFinite() && p.R.allFinite(); };
  if (!finite(start_left) || !finite(start_right) || !finite(goal.stance))
    return finish(FootstepStatus::kInvalidRequest, "a start sole or the goal pose is not finite");
  if (!(goal.position_tolerance > 0) || !(goal.yaw_tolerance > 0))
    return finish(FootstepStatus::kInvalidRequest, "the goal tolerances must be > 0");
  if ((start_left.p - start_right.p).head<2>().norm() > 2 * steps_.reach() + 0.5)
    return finish(FootstepStatus::kInvalidRequest, "the start soles are farther apart than any stance");
  if (map.empty()) return finish(FootstepStatus::kNoMap, "no support surfaces");
  const int budget = goal.max_expansions > 0 ? goal.max_expansions : params_.max_expansions;
  const double time_limit = goal.time_limit > 0 ? goal.time_limit : params_.time_limit;
  const Vec3 goal_xy(goal.stance.p.x(), goal.stance.p.y(), 0);
  const double goal_yaw = yaw_of(goal.stance);

  std::vector<Node> nodes;
  std::priority_queue<Open> open;
  std::unordered_set<uint64_t> seen;
  // A stance of the left and right sole (their yaws given: yaw_of is an atan2).
  struct Stance {
    const Pose& l;
    double yl;
    const Pose& r;
    double yr;
    double mean_yaw() const { return yr + 0.5 * wrap_near(yl - yr); }
  };
  auto state_cost = [&](const Stance& s) {  // eq. (2) at the stance's midpoint and mean heading
    const double dx = goal_xy.x() - 0.5 * (s.l.p.x() + s.r.p.x()), dy = goal_xy.y() - 0.5 * (s.l.p.y() + s.r.p.y());
    return params_.w0 * std::sqrt(dx * dx + dy * dy) + params_.w1 * std::fabs(wrap_near(goal_yaw - s.mean_yaw()));
  };
  auto at_goal = [&](const Stance& s) {  // Alg. 2: norm(N_new - N_goal) <= thr, in 3D
    const Vec3 mid = 0.5 * (s.l.p + s.r.p);
    return (goal.stance.p - mid).norm() <= goal.position_tolerance &&
           std::fabs(wrap_near(goal_yaw - s.mean_yaw())) <= goal.yaw_tolerance;
  };
  // Duplicate stances: a node is its stance foot's frame (Sec. III-B), on the pruning grid.
  auto key = [&](const FootPlacement& f, double yaw) {
    auto cell = [](double v, double r) { return static_cast<uint64_t>(std::llround(v / r)) & 0xfffff; };
    uint64_t k = static_cast<uint64_t>(f.foot);
    k = (k << 20) | cell(f.sole.p.x(), params_.prune_position);
    k = (k << 20) | cell(f.sole.p.y(), params_.prune_position);
    k = (k << 10) | (cell(yaw + kPi, params_.prune_yaw) & 0x3ff);
    return k ^ (static_cast<uint64_t>(f.surface_id) * 0x9E3779B97F4A7C15ull);
  };
  const double start_yl = yaw_of(start_left), start_yr = yaw_of(start_right);
  if (at_goal({start_left, start_yl, start_right, start_yr})) return finish(FootstepStatus::kOk, "");
  if (const std::string why =
          map.unreachable(start_left.p, start_right.p, goal.stance.p, steps_.reach(),
                          steps_.min_dz() - steps_.z_resolution(), steps_.max_dz() + steps_.z_resolution());
      !why.empty())
    return finish(FootstepStatus::kNoPath, why);
  // Two starts: the right foot stands and the left steps first, or the other way.
  const FootPlacement left{Foot::kLeft, start_left, -1}, right{Foot::kRight, start_right, -1};
  nodes.reserve(1 << 16);
  std::vector<Child> children;
  for (const FootPlacement& stance : {right, left}) {
    Node n;
    n.foot = stance;
    n.yaw = stance.foot == Foot::kLeft ? start_yl : start_yr;
    n.other = -1;
    n.cost = state_cost({start_left, start_yl, start_right, start_yr});
    nodes.push_back(n);
  }
  nodes[0].other = 1, nodes[1].other = 0;  // each start's other foot is the other start
  open.push({nodes[0].cost, 0});
  open.push({nodes[1].cost, 1});

  auto distance = [&](const Pose& a, const Pose& b) {
    const Vec3 mid = 0.5 * (a.p + b.p);
    return (goal_xy - Vec3(mid.x(), mid.y(), 0)).norm();
  };
  double closest = distance(start_left, start_right);
  while (!open.empty()) {
    if (out.expansions >= budget)
      return finish(FootstepStatus::kNoPath, "no path within " + std::to_string(budget) + " expansions");
    if (time_limit > 0 && (out.expansions & 63) == 0 &&
        std::chrono::duration<double>(Clock::now() - t0).count() > time_limit)
      return finish(FootstepStatus::kTimeout, "no path within " + std::to_string(time_limit) + " s (" +
                                                  std::to_string(out.expansions) + " expansions)");
    const int best = open.top().node;
    open.pop();
    ++out.expansions;
    const Node cur = nodes[best];
    auto refuse = [&](const Node& n) {  // the checked step from n's other foot to n's foot
      ++out.checks;
      const bool ok = check(relative_step(nodes[n.other].foot.sole, n.foot.sole, n.foot.foot));
      out.refused += !ok;
      return !ok;
    };
    if (check && cur.parent >= 0 && !cur.checked) {  // once: a stance comes back for more children
      if (refuse(cur)) continue;
      nodes[best].checked = true;
    }
    const Pose& stance = cur.foot.sole;
    const Foot swing = other(cur.foot.foot);
    const bool left_swing = swing == Foot::kLeft;
    const double stance_yaw = cur.yaw, c = std::cos(stance_yaw), s = std::sin(stance_yaw);
    const std::vector<StepColumn>& columns = steps_.columns(swing);
    // The step of column k placed on the surfaces (has_support), with the new foot's yaw.
    auto place = [&](const StepColumn& col, Placement& pl, double& yaw) {
      const double x = stance.p.x() + c * col.dx - s * col.dy, y = stance.p.y() + s * col.dx + c * col.dy;
      const double half = 0.5 * steps_.z_resolution();
      // cos and sin of stance_yaw + dyaw by the sum formulas
      if (!map.has_support(x, y, c * col.cos_dyaw - s * col.sin_dyaw, s * col.cos_dyaw + c * col.sin_dyaw,
                           stance.p.z() + col.dz_min - half, stance.p.z() + col.dz_max + half, params_.foot, pl))
        return false;
      // On a level surface the sole's heading is the step's; on a tilted one its x axis is the
      // heading projected onto the plane, whose azimuth differs a little.
      yaw = pl.sole.R(2, 2) > 1 - 1e-12 ? wrap_near(stance_yaw + col.dyaw) : yaw_of(pl.sole);
      return true;
    };
    auto stance_of = [&](const Placement& pl, double yaw) {
      return Stance{left_swing ? pl.sole : stance, left_swing ? yaw : cur.yaw, left_swing ? stance : pl.sole,
                    left_swing ? cur.yaw : yaw};
    };
    // Every supported step to a stance not seen before, with its Gamma (eq. (1)).
    children.clear();
    for (size_t k = 0; k < columns.size(); ++k) {
      Placement pl;
      double yaw = 0;
      ++out.validations;
      if (!place(columns[k], pl, yaw) || seen.count(key({swing, pl.sole, pl.surface_id}, yaw))) continue;
      const double path = cur.path + params_.w2 * std::fabs(pl.sole.p.z() - stance.p.z());
      children.push_back({state_cost(stance_of(pl, yaw)) + path, static_cast<int>(k)});
    }
    // Partial expansion: the cheapest children become nodes now, and the stance goes back on the
    // queue at the cost of the cheapest one left, so that every child is queued before the search
    // would have popped it had they all been queued at once (the same order of expansions,
    // without building the thousands of nodes a map's step set makes per stance).
    const size_t take = params_.children_per_expansion > 0
                            ? std::min(children.size(), static_cast<size_t>(params_.children_per_expansion))
                            : children.size();
    auto cheaper = [](const Child& a, const Child& b) { return a.cost < b.cost || (a.cost == b.cost && a.k < b.k); };
    std::partial_sort(children.begin(), children.begin() + static_cast<long>(take), children.end(), cheaper);
    for (size_t t = 0; t < take; ++t) {
      Placement pl;
      Node n;
      place(columns[static_cast<size_t>(children[t].k)], pl, n.yaw);
      n.foot = {swing, pl.sole, pl.surface_id};
      n.parent = best;
      n.other = best;
      if (!seen.insert(key(n.foot, n.yaw)).second) continue;  // two columns of this stance on one cell
      n.path = cur.path + params_.w2 * std::fabs(pl.sole.p.z() - stance.p.z());
      n.cost = children[t].cost;
      nodes.push_back(n);
      const int id = static_cast<int>(nodes.size()) - 1;
      const Stance st = stance_of(pl, n.yaw);
      if (at_goal(st) && !(check && refuse(n))) {
        // Backward traversal of the graph.
        for (int k = id; nodes[k].parent >= 0; k = nodes[k].parent) out.steps.push_back(nodes[k].foot);
        std::reverse(out.steps.begin(), out.steps.end());
        out.cost = n.cost;
        return finish(FootstepStatus::kOk, "");
      }
      closest = std::min(closest, distance(st.l, st.r));
      open.push({n.cost, id});
    }
    if (take < children.size()) {
      const Child next = *std::min_element(children.begin() + static_cast<long>(take), children.end(), cheaper);
      open.push({next.cost, best});
    }
  }
  std::ostringstream why;
  why << "no stance reaches the goal: every reachable stance searched (" << out.expansions
      << " expansions), the closest " << closest << " m from it";
  return finish(FootstepStatus::kNoPath, why.str());
}

}  // namespace mc
