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

#include <chrono>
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
      : ob::Planner(si, "CBiRRT_Jmulti"), chain_(chain), validity_(validity), options_(options), rng_(options.seed) {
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
    add(start_, read(pdef_->getStartState(0)), nullptr);
    add(goal_, read(goal->getState()), nullptr);
    auto* bounds = &si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    Tree* a = &start_;
    Tree* b = &goal_;
    while (!ptc) {
      Eigen::VectorXd q_rand(n);
      for (int j = 0; j < n; ++j)
        q_rand[j] = std::uniform_real_distribution<double>(bounds->low[j], bounds->high[j])(rng_);
      Motion* reached_a = extend(*a, q_rand, ptc);
      if (reached_a) {
        Motion* reached_b = extend(*b, reached_a->q, ptc);
        if (reached_b && (reached_b->q - reached_a->q).norm() <= options_.step) {
          Motion* from_start = a == &start_ ? reached_a : reached_b;
          Motion* from_goal = a == &start_ ? reached_b : reached_a;
          path.clear();
          for (Motion* m = from_start; m; m = m->parent) path.insert(path.begin(), m->q);
          for (Motion* m = from_goal; m; m = m->parent) path.push_back(m->q);
          return ob::PlannerStatus::EXACT_SOLUTION;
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

  // One constrained step from q toward target (eqs. 21, 22, then the correction); false when
  // the manifold cannot be reached or the new node is invalid.
  bool step_toward(const Eigen::VectorXd& q, const Eigen::VectorXd& target, Eigen::VectorXd& out) {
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
    return validity_.check(chain_.anchored(out)).empty();
  }

  std::vector<Eigen::VectorXd> path;

 private:
  struct Motion {
    Eigen::VectorXd q;
    Motion* parent;
  };
  using Tree = std::shared_ptr<ompl::NearestNeighbors<Motion*>>;

  Motion* add(Tree& tree, const Eigen::VectorXd& q, Motion* parent) {
    motions_.push_back(std::make_unique<Motion>(Motion{q, parent}));
    tree->add(motions_.back().get());
    return motions_.back().get();
  }

  // Constrained extend (CBiRRT): step toward the target until it is reached or stuck; returns
  // the last node added (nullptr when not even one step succeeded).
  Motion* extend(Tree& tree, const Eigen::VectorXd& target, const ob::PlannerTerminationCondition& ptc) {
    Motion probe{target, nullptr};
    Motion* near = tree->nearest(&probe);
    Motion* last = nullptr;
    Eigen::VectorXd next;
    while (!ptc && (near->q - target).norm() > options_.step) {
      if (!step_toward(near->q, target, next)) break;
      near = last = add(tree, next, near);
    }
    if ((near->q - target).norm() <= options_.step) return near;
    return last;
  }

  ClosedChain& chain_;
  ChainValidity& validity_;
  CbirrtOptions options_;
  std::mt19937_64 rng_;
  std::vector<std::unique_ptr<Motion>> motions_;
  Tree start_, goal_;
};

// Shortcuts that stay on the manifold: replace a stretch by a direct constrained extension.
void shortcut(CBiRRTJmulti& planner, std::vector<Eigen::VectorXd>& path, const CbirrtOptions& o, std::mt19937_64& rng) {
  for (int attempt = 0; attempt < o.shortcut_attempts && path.size() > 2; ++attempt) {
    std::uniform_int_distribution<size_t> pick(0, path.size() - 1);
    size_t i = pick(rng), j = pick(rng);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    std::vector<Eigen::VectorXd> bridge{path[i]};
    Eigen::VectorXd next;
    bool ok = true;
    while ((bridge.back() - path[j]).norm() > o.step) {
      if (!planner.step_toward(bridge.back(), path[j], next) || bridge.size() > j - i) {
        ok = false;
        break;
      }
      bridge.push_back(next);
    }
    if (!ok || bridge.size() >= j - i) continue;
    std::vector<Eigen::VectorXd> out(path.begin(), path.begin() + static_cast<long>(i));
    out.insert(out.end(), bridge.begin(), bridge.end());
    out.insert(out.end(), path.begin() + static_cast<long>(j), path.end());
    path = std::move(out);
  }
}

// The endpoints are stances of the IK, here re-anchored at this chain's first contact (the other
// contacts move within the IK's 1e-5 m): at a constraint's boundary their e_qp can come out at a
// few 1e-4 N. They are accepted up to 1 mN: a plan publishes a stance from the IK's own
// configuration (e_qp <= 1e-6 N), not from this anchoring. Every node CBiRRT adds must meet the
// 1e-6 N of the validity check.
constexpr double kStanceStabilityTolerance = 1e-3;  // [N]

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
  const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(options.time_limit));
  result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  result.nodes = planner.nodes() - 2;
  result.time_per_node = result.nodes > 0 ? result.planning_time / result.nodes : 0;
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!result.solved) {
    result.message =
        "no path within " + std::to_string(options.time_limit) + " s (" + std::to_string(result.nodes) + " nodes)";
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
  explicit ChainConstraint(ClosedChain& chain)
      : ob::Constraint(chain.dimension(), chain.codimension(), 1e-5), chain_(chain) {}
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
  auto constraint = std::make_shared<ChainConstraint>(chain);
  auto space = std::make_shared<ob::ProjectedStateSpace>(joint_space(model), constraint);
  space->setDelta(options.step);
  auto si = std::make_shared<ob::ConstrainedSpaceInformation>(space);
  int checks = 0;
  si->setStateValidityChecker([&](const ob::State* s) {
    ++checks;
    const Eigen::VectorXd q = *s->as<ob::ConstrainedStateSpace::StateType>();
    return validity.check(chain.anchored(q)).empty();
  });
  og::SimpleSetup ss(si);
  ob::ScopedState<> start(space), goal(space);
  start->as<ob::ConstrainedStateSpace::StateType>()->copy(q_start);
  goal->as<ob::ConstrainedStateSpace::StateType>()->copy(q_goal);
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<og::RRTConnect>(si, true));
  ss.setup();
  const auto t0 = Clock::now();
  const ob::PlannerStatus status = ss.solve(options.time_limit);
  result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  ob::PlannerData data(si);
  ss.getPlannerData(data);
  result.nodes = static_cast<int>(data.numVertices());
  result.time_per_node = result.nodes > 0 ? result.planning_time / result.nodes : 0;
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!result.solved) {
    result.message = "no path within " + std::to_string(options.time_limit) + " s";
    return result;
  }
  og::PathGeometric& path = ss.getSolutionPath();
  for (size_t i = 0; i < path.getStateCount(); ++i)
    result.path.push_back(*path.getState(i)->as<ob::ConstrainedStateSpace::StateType>());
  (void)checks;
  return result;
}

}  // namespace mc
