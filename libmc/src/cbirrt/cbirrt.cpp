// CBiRRT with J_multi (Sec. V-C) as an OMPL planner, and the OMPL ProjectedStateSpace baseline.
#include "mc/cbirrt/cbirrt.hpp"

#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/Constraint.h>
#include <ompl/base/Planner.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>

namespace mc {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

std::shared_ptr<ob::RealVectorStateSpace> joint_space(const Model& model) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(model.nq());
  ob::RealVectorBounds bounds(model.nq());
  for (int j = 0; j < model.nq(); ++j) {
    const Joint& jt = model.joints[j];
    bounds.setLow(j, jt.has_position_limits ? jt.lower : -M_PI);
    bounds.setHigh(j, jt.has_position_limits ? jt.upper : M_PI);
  }
  space->setBounds(bounds);
  return space;
}

void to_state(const Eigen::VectorXd& q, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < q.size(); ++i) v[i] = q[i];
}

class CBiRRTJmulti : public ob::Planner {
 public:
  CBiRRTJmulti(const ob::SpaceInformationPtr& si, ClosedChain& chain, ChainValidity& validity,
               const CbirrtOptions& options)
      : ob::Planner(si, "CBiRRT_Jmulti"),
        chain_(chain),
        validity_(validity),
        options_(options),
        rng_(options.seed),
        e_(chain.codimension()) {
    specs_.recognizedGoal = ob::GOAL_STATE;
    specs_.directed = false;
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    checkValidity();
    const auto* goal = pdef_->getGoal()->as<ob::GoalState>();
    const int n = static_cast<int>(si_->getStateDimension());
    auto read = [n](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v, n));
    };
    for (Tree* t : {&start_, &goal_}) {
      t->reset(new ompl::NearestNeighborsGNATNoThreadSafety<Motion*>());
      (*t)->setDistanceFunction([](const Motion* a, const Motion* b) { return (a->q - b->q).norm(); });
    }
    add(start_, read(pdef_->getStartState(0)), nullptr, {});
    add(goal_, read(goal->getState()), nullptr, {});
    auto* bounds = &si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    Tree* a = &start_;
    Tree* b = &goal_;
    std::vector<Eigen::VectorXd> bridge;
    // the endpoints may already be within one step: their edge is then the whole path
    if (Motion* s0 = motions_[0].get(), *g0 = motions_[1].get();
        (s0->q - g0->q).norm() <= options_.step && check_edge(s0->q, g0->q, bridge)) {
      join(s0, g0, bridge);
      return ob::PlannerStatus::EXACT_SOLUTION;
    }
    while (!ptc) {
      Eigen::VectorXd q_rand(n);
      for (int j = 0; j < n; ++j)
        q_rand[j] = std::uniform_real_distribution<double>(bounds->low[j], bounds->high[j])(rng_);
      Motion* reached_a = extend(*a, q_rand, ptc);
      if (reached_a) {
        Motion* reached_b = extend(*b, reached_a->q, ptc);
        // the connecting edge is checked like every other edge
        if (reached_b && (reached_b->q - reached_a->q).norm() <= options_.step) {
          Motion* from_start = a == &start_ ? reached_a : reached_b;
          Motion* from_goal = a == &start_ ? reached_b : reached_a;
          if (check_edge(from_start->q, from_goal->q, bridge)) {
            join(from_start, from_goal, bridge);
            return ob::PlannerStatus::EXACT_SOLUTION;
          }
        }
      }
      std::swap(a, b);
    }
    return ob::PlannerStatus::TIMEOUT;
  }

  void clear() override {
    Planner::clear();
    motions_.clear();
    if (start_) start_->clear();
    if (goal_) goal_->clear();
  }

  int nodes() const { return static_cast<int>(motions_.size()); }

  // One constrained step from q toward target (eqs. 21, 22, then the correction), and its edge
  // checked along its length; false when the manifold cannot be reached or the new node or a
  // point of the edge is invalid. `kept`: the edge's points the path must keep (check_edge).
  bool step_toward(const Eigen::VectorXd& q, const Eigen::VectorXd& target, Eigen::VectorXd& out,
                   std::vector<Eigen::VectorXd>& kept) {
    const Eigen::VectorXd d = target - q;
    const double dist = d.norm();
    if (dist < 1e-12) return false;
    Eigen::VectorXd dq = options_.step * d / dist;  // (21)
    if (options_.use_null_space) {
      dq = chain_.project_step(q, dq);  // (22)
      // a step of length epsilon along the manifold: the projection alone shrinks it, to
      // nothing where the target lies off the manifold's tangent space
      const double n = dq.norm();
      if (n < 1e-3 * options_.step) return false;
      dq *= std::min(options_.step, dist) / n;
    }
    out = q + dq;
    if (!chain_.correct(out, options_.manifold_tolerance)) return false;
    if ((out - target).norm() >= dist) return false;         // no progress
    if ((out - q).norm() > 2 * options_.step) return false;  // the correction jumped
    if (!validity_.check(chain_.anchored(out)).empty()) return false;
    return check_edge(q, out, kept);
  }

  // The edge between two valid points a, b on the manifold, along its length: points at most
  // edge_resolution apart are projected and validated; where the chord between consecutive
  // points strays beyond edge_tolerance at its midpoint, the projected midpoint is added
  // (bisection). `kept` gets the points strictly between a and b that a path through the edge
  // must keep: none when the chord a-b itself is within edge_tolerance.
  bool check_edge(const Eigen::VectorXd& a, const Eigen::VectorXd& b, std::vector<Eigen::VectorXd>& kept) {
    kept.clear();
    const double length = (b - a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / options_.edge_resolution - 1e-9)));
    std::vector<Eigen::VectorXd> points{a};
    for (int i = 1; i < pieces; ++i) {
      Eigen::VectorXd p = a + (b - a) * (static_cast<double>(i) / pieces);
      if (!project_valid(p, points.back(), 2 * length / pieces)) return false;
      points.push_back(std::move(p));
    }
    points.push_back(b);
    if (chord_within_tolerance(a, b)) return true;
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      if (i > 0) kept.push_back(points[i]);
      if (!refine(points[i], points[i + 1], kMaxBisections, kept)) return false;
    }
    return true;
  }

  std::vector<Eigen::VectorXd> path;

 private:
  static constexpr int kMaxBisections = 8;
  struct Motion {
    Eigen::VectorXd q;
    Motion* parent;
    std::vector<Eigen::VectorXd> via;  // points kept on the edge from the parent to q, in that order
  };
  using Tree = std::shared_ptr<ompl::NearestNeighbors<Motion*>>;

  Motion* add(Tree& tree, const Eigen::VectorXd& q, Motion* parent, std::vector<Eigen::VectorXd> via) {
    motions_.push_back(std::make_unique<Motion>(Motion{q, parent, std::move(via)}));
    tree->add(motions_.back().get());
    return motions_.back().get();
  }

  // The path start -> from_start -> (bridge) -> from_goal -> goal with every kept edge point.
  void join(Motion* from_start, Motion* from_goal, const std::vector<Eigen::VectorXd>& bridge) {
    path.clear();
    for (Motion* m = from_start; m; m = m->parent) {
      path.push_back(m->q);
      for (auto it = m->via.rbegin(); it != m->via.rend(); ++it) path.push_back(*it);
    }
    std::reverse(path.begin(), path.end());
    path.insert(path.end(), bridge.begin(), bridge.end());
    for (Motion* m = from_goal; m; m = m->parent) {
      path.push_back(m->q);
      for (auto it = m->via.rbegin(); it != m->via.rend(); ++it) path.push_back(*it);
    }
  }

  // Projects p onto the manifold and validates it; false when it cannot be projected, lands
  // farther than `max_jump` from `previous` (another branch of the manifold) or is invalid.
  bool project_valid(Eigen::VectorXd& p, const Eigen::VectorXd& previous, double max_jump) {
    if (!chain_.correct(p, options_.manifold_tolerance)) return false;
    if ((p - previous).norm() > max_jump) return false;
    return validity_.check(chain_.anchored(p)).empty();
  }

  bool chord_within_tolerance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    if (chain_.codimension() == 0) return true;
    chain_.error(0.5 * (a + b), e_);
    return e_.cwiseAbs().maxCoeff() <= options_.edge_tolerance;
  }

  // Bisects a-b until every chord is within edge_tolerance, appending the midpoints in order.
  bool refine(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int depth, std::vector<Eigen::VectorXd>& out) {
    if (chord_within_tolerance(a, b)) return true;
    if (depth == 0) return false;
    Eigen::VectorXd m = 0.5 * (a + b);
    if (!project_valid(m, a, (b - a).norm())) return false;
    if (!refine(a, m, depth - 1, out)) return false;
    out.push_back(m);
    return refine(m, b, depth - 1, out);
  }

  // Constrained extend (CBiRRT): step toward the target until it is reached or stuck; returns
  // the last node added (nullptr when not even one step succeeded).
  Motion* extend(Tree& tree, const Eigen::VectorXd& target, const ob::PlannerTerminationCondition& ptc) {
    Motion probe{target, nullptr, {}};
    Motion* near = tree->nearest(&probe);
    Motion* last = nullptr;
    Eigen::VectorXd next;
    std::vector<Eigen::VectorXd> via;
    while (!ptc && (near->q - target).norm() > options_.step) {
      if (!step_toward(near->q, target, next, via)) break;
      near = last = add(tree, next, near, via);
    }
    if ((near->q - target).norm() <= options_.step) return near;
    return last;
  }

  ClosedChain& chain_;
  ChainValidity& validity_;
  CbirrtOptions options_;
  std::mt19937_64 rng_;
  Eigen::VectorXd e_;
  std::vector<std::unique_ptr<Motion>> motions_;
  Tree start_, goal_;
};

// Shortcuts that stay on the manifold: replace a stretch by a direct constrained extension,
// every edge of it checked as the planner checks its own.
void shortcut(CBiRRTJmulti& planner, std::vector<Eigen::VectorXd>& path, const CbirrtOptions& o, std::mt19937_64& rng) {
  std::vector<Eigen::VectorXd> via;
  for (int attempt = 0; attempt < o.shortcut_attempts && path.size() > 2; ++attempt) {
    std::uniform_int_distribution<size_t> pick(0, path.size() - 1);
    size_t i = pick(rng), j = pick(rng);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    std::vector<Eigen::VectorXd> bridge{path[i]};
    Eigen::VectorXd next;
    bool ok = true;
    while ((bridge.back() - path[j]).norm() > o.step) {
      if (!planner.step_toward(bridge.back(), path[j], next, via) || bridge.size() > j - i) {
        ok = false;
        break;
      }
      bridge.insert(bridge.end(), via.begin(), via.end());
      bridge.push_back(next);
    }
    if (!ok || !planner.check_edge(bridge.back(), path[j], via)) continue;
    bridge.insert(bridge.end(), via.begin(), via.end());
    if (bridge.size() >= j - i) continue;
    std::vector<Eigen::VectorXd> out(path.begin(), path.begin() + static_cast<long>(i));
    out.insert(out.end(), bridge.begin(), bridge.end());
    out.insert(out.end(), path.begin() + static_cast<long>(j), path.end());
    path = std::move(out);
  }
}

// The endpoints are stances of the IK, here re-anchored at this chain's first contact (the other
// contacts move within the IK's 1e-5 m): at a constraint's boundary their e_qp can come out at a
// few mN (2.5 mN on a walk of 0.2 m strides on flat ground). They are accepted up to 10 mN, 1e-5
// of TORO's weight: a plan publishes a stance from the IK's own configuration (e_qp <= 1e-6 N),
// not from this anchoring. Every node CBiRRT adds must meet the 1e-6 N of the validity check.
constexpr double kStanceStabilityTolerance = 1e-2;  // [N]

std::string check_endpoint(ClosedChain& chain, ChainValidity& validity, const char* name, const Eigen::VectorXd& q,
                           double tolerance) {
  Eigen::VectorXd e(chain.codimension());
  chain.error(q, e);
  if (e.size() && e.cwiseAbs().maxCoeff() > 10 * tolerance) return std::string(name) + " is not on the closed chain";
  const std::string why = validity.check(chain.anchored(q), kStanceStabilityTolerance);
  return why.empty() ? "" : std::string(name) + " is invalid: " + why;
}

// The chain, its validity checker and what is wrong with the endpoints ("" when nothing).
struct ChainProblem {
  ClosedChain chain;
  ChainValidity validity;
  std::string problem;
  ChainProblem(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
               const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal, const CbirrtOptions& options)
      : chain(model, contacts), validity(model, contacts, checker) {
    validity.allow_free(options.free_contacts);
    validity.set_force_options(options.force);
    problem = check_endpoint(chain, validity, "start", q_start, options.manifold_tolerance);
    if (problem.empty()) problem = check_endpoint(chain, validity, "goal", q_goal, options.manifold_tolerance);
  }
};

}  // namespace

CbirrtResult plan_cbirrt(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                         const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal, const CbirrtOptions& options) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  CbirrtResult result;
  ChainProblem setup(model, contacts, checker, q_start, q_goal, options);
  ClosedChain& chain = setup.chain;
  ChainValidity& validity = setup.validity;
  result.message = setup.problem;
  if (!result.message.empty()) return result;
  auto si = std::make_shared<ob::SpaceInformation>(joint_space(model));
  si->setStateValidityChecker([](const ob::State*) { return true; });  // checked on every constrained step
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si), goal(si);
  to_state(q_start, start.get());
  to_state(q_goal, goal.get());
  pdef->setStartAndGoalStates(start, goal);
  CBiRRTJmulti planner(si, chain, validity, options);
  planner.setProblemDefinition(pdef);
  planner.setup();
  const auto t0 = Clock::now();
  const int max_nodes = options.max_nodes;
  const ob::PlannerTerminationCondition out_of_nodes(
      [&planner, max_nodes] { return max_nodes > 0 && planner.nodes() - 2 >= max_nodes; });
  const ob::PlannerStatus status = planner.solve(
      ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(options.time_limit), out_of_nodes));
  result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  result.nodes = planner.nodes() - 2;
  result.time_per_node = result.nodes > 0 ? result.planning_time / result.nodes : 0;
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!result.solved) {
    result.message = max_nodes > 0 && result.nodes >= max_nodes
                         ? "no path within " + std::to_string(max_nodes) + " nodes"
                         : "no path within " + std::to_string(options.time_limit) + " s (" +
                               std::to_string(result.nodes) + " nodes)";
    return result;
  }
  result.path = planner.path;
  std::mt19937_64 rng(options.seed + 1);
  shortcut(planner, result.path, options, rng);
  return result;
}

namespace {

class ChainConstraint : public ob::Constraint {
 public:
  ChainConstraint(ClosedChain& chain, double tolerance)
      : ob::Constraint(chain.dimension(), chain.codimension(), tolerance), chain_(chain) {}
  void function(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const override {
    chain_.error(x, out);
    out = -out;  // OMPL wants F(x) = 0 with F = x(y) - x_d
  }
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> out) const override {
    chain_.jacobian(x, out);
  }

 private:
  ClosedChain& chain_;
};

}  // namespace

CbirrtResult plan_ompl_projected(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                                 const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                 const CbirrtOptions& options) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  // OMPL's samplers draw their seeds from one process-wide generator: seeded by the first call
  // (before OMPL made any generator, as in a test process), the baseline's runs are reproducible.
  static std::once_flag seeded;
  std::call_once(seeded, [&] { ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed)); });
  CbirrtResult result;
  ChainProblem setup(model, contacts, checker, q_start, q_goal, options);
  ClosedChain& chain = setup.chain;
  ChainValidity& validity = setup.validity;
  result.message = setup.problem;
  if (!result.message.empty()) return result;
  if (chain.codimension() == 0) {
    result.message = "no closed chain: nothing to project on";
    return result;
  }
  auto constraint = std::make_shared<ChainConstraint>(chain, options.manifold_tolerance);
  auto space = std::make_shared<ob::ProjectedStateSpace>(joint_space(model), constraint);
  space->setDelta(std::min(options.step, options.edge_resolution));  // validity resolution along motions
  auto si = std::make_shared<ob::ConstrainedSpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) {
    const Eigen::VectorXd q = *s->as<ob::ConstrainedStateSpace::StateType>();
    return validity.check(chain.anchored(q)).empty();
  });
  og::SimpleSetup ss(si);
  ob::ScopedState<> start(space), goal(space);
  start->as<ob::ConstrainedStateSpace::StateType>()->copy(q_start);
  goal->as<ob::ConstrainedStateSpace::StateType>()->copy(q_goal);
  ss.setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(options.step);  // its extension step: epsilon, as ours
  ss.setPlanner(planner);
  ss.setup();
  const auto t0 = Clock::now();
  const ob::PlannerStatus status = ss.solve(options.time_limit);
  result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  ob::PlannerData data(si);
  ss.getPlannerData(data);
  result.nodes = std::max(0, static_cast<int>(data.numVertices()) - 2);  // as ours: without start and goal
  result.time_per_node = result.nodes > 0 ? result.planning_time / result.nodes : 0;
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!result.solved) {
    result.message = "no path within " + std::to_string(options.time_limit) + " s";
    return result;
  }
  // The planner's own states, each validated by the checker (OMPL checks the motions between
  // them at delta). Not path.interpolate(): ProjectedStateSpace re-projects along the geodesic
  // at the new fractions, and the states it makes are not validated (some leave the stability
  // region or touch the steps).
  const og::PathGeometric& path = ss.getSolutionPath();
  for (size_t i = 0; i < path.getStateCount(); ++i)
    result.path.push_back(*path.getState(i)->as<ob::ConstrainedStateSpace::StateType>());
  return result;
}

}  // namespace mc
