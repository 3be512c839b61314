// Paths between stances on a closed-chain contact set: CBiRRT with J_multi (Sec. V-C).
//
// Bidirectional trees from the two stances grow toward random joint configurations by steps
// of size epsilon (eq. 21), each projected into the null space of J_multi (eq. 22) and then
// corrected back onto the closed-chain manifold; every node satisfies the joint limits, is
// collision free and quasi-statically stable (ChainValidity). The trees connect greedily;
// the path is then shortcut by extensions that stay on the manifold. Built on OMPL: its
// state space, nearest-neighbour structure and planner interface (OMPL headers stay in the
// .cpp files).
//
// Edges: every edge of a tree and the one that connects the trees is checked along its length
// before it is used: points at most edge_resolution apart on it are projected onto the
// manifold and validated, and wherever the straight chord between two consecutive path points
// strays more than edge_tolerance from the manifold (measured at its midpoint) the projected
// midpoint is kept in the path. So every point of the returned path lies on the manifold to
// manifold_tolerance and every chord between consecutive points to edge_tolerance.
//
// For comparison, in the same code base:
//   - use_null_space = false: the standard CBiRRT of Berenson et al. (IJRR 2011): extend in
//     joint space, then project onto the manifold (the paper's "pure CBiRRT");
//   - plan_ompl_projected(): stock OMPL ProjectedStateSpace + RRTConnect on the same
//     closed-chain constraint (our analytic J_multi as its Jacobian), its range = epsilon and
//     its projection tolerance = ours.
#pragma once

#include <string>
#include <vector>

#include "mc/cbirrt/closed_chain.hpp"

namespace mc {

struct CbirrtOptions {
  double step = 0.05;                // epsilon of eq. (21) [rad]
  bool use_null_space = true;        // eq. (22)
  double time_limit = 5.0;           // [s]
  int max_nodes = 0;                 // > 0: also stop after this many nodes (a budget load cannot change)
  uint64_t seed = 1;                 // same seed, same path
  double manifold_tolerance = 1e-5;  // [m, rad] of every path point
  double edge_resolution = 0.05;     // [rad] between the points an edge is validated at (OMPL's delta)
  double edge_tolerance = 1e-4;      // [m, rad] of a chord between consecutive path points
  int shortcut_attempts = 50;
  std::vector<Contact> free_contacts;  // of free end effectors that start or end the path in contact
  ForceDistributionOptions force;      // of every node's stability check (e.g. its torque limits' scale)
};

struct CbirrtResult {
  bool solved = false;
  std::vector<Eigen::VectorXd> path;  // joint configurations, start to goal, each on the manifold
  double planning_time = 0;           // [s]
  int nodes = 0;                      // added to both trees (start and goal not counted)
  double time_per_node = 0;           // [s] planning time / nodes
  std::string message;
};

// contacts[0] anchors the base. q_start and q_goal must lie on the chain and be valid.
CbirrtResult plan_cbirrt(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                         const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal, const CbirrtOptions& options);

// Baseline: OMPL's ProjectedStateSpace with RRTConnect, as its users set it up: range =
// options.step, projection tolerance = options.manifold_tolerance, the space's delta (its
// validity resolution along a motion) = min(step, edge_resolution); the path is OMPL's,
// interpolated along its geodesics. nodes: vertices of its trees.
CbirrtResult plan_ompl_projected(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                                 const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                 const CbirrtOptions& options);

}  // namespace mc
