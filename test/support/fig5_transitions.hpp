// Fig. 5 on real problems: CBiRRT problems taken from a plan of the paper's stairs with the
// handrail (the Fig. 8 sequence), each a path on a closed chain between two stances of the IK:
//   hand_attach  [L1,R1]       -> [L1,R1,H1]  the left hand from the robot's side onto the rail
//   foot_lift    [R1,H1]       -> [L2,R1,H1]  the left sole off L1, to its lift-then-step stance
//   com_shift    [L2,R1,H1]    -> [L2,H1]     the weight off R1 onto the first step and the rail
// (Not [L1,R1,H1] -> [R1,H1], Fig. 5's own CoM shift: with the hand on the rail the stance that
// takes it already holds on [R1,H1], so the IK returns it unchanged and there is no path to plan.)
// Every problem must be far from trivial: |q_goal - q_start| >= 0.2 rad and the CoM or an end
// effector moves at least 3 cm; anything less is an error, never a figure.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mc/cbirrt/closed_chain.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "stairs_fixture.hpp"

namespace mc::testing {

struct Fig5Transition {
  std::string name;
  PathLeg leg;
  double joint_distance = 0;  // |q_goal - q_start| [rad]
  double com_motion = 0;      // [m]
  double largest_motion = 0;  // of the CoM and every end effector, start to goal [m]
  std::string largest_mover;  // "com" or the end effector's frame
};

constexpr double kMinJointDistance = 0.2;  // [rad]
constexpr double kMinMotion = 0.03;        // [m]

// How far the CoM and the end effectors move between the leg's ends (anchored configurations).
inline void measure(const Model& m, Fig5Transition& t) {
  ClosedChain chain(m, t.leg.chain);
  Data a(m), b(m);
  forward_kinematics(m, a, chain.anchored(t.leg.q_start));
  forward_kinematics(m, b, chain.anchored(t.leg.q_goal));
  center_of_mass(m, a);
  center_of_mass(m, b);
  t.joint_distance = (t.leg.q_goal - t.leg.q_start).norm();
  t.com_motion = t.largest_motion = (b.com - a.com).norm();
  t.largest_mover = "com";
  for (const char* ee : {"l_sole", "r_sole", "l_grasp", "r_grasp"}) {
    if (m.frame_index(ee) < 0) continue;
    const double d = (frame_pose(m, b, m.frame(ee)).p - frame_pose(m, a, m.frame(ee)).p).norm();
    if (d > t.largest_motion) t.largest_motion = d, t.largest_mover = ee;
  }
}

// Plans the paper's stairs once (seed 1, as the stairs benchmark's first run) and takes the
// three problems from it. Throws when the plan fails or a problem is trivial.
inline std::vector<Fig5Transition> fig5_transitions(const Model& m, CollisionChecker& checker) {
  SequencePlanOptions o;
  o.stance = toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, paper_stairs_sequence(), crouched_start(m), o);
  if (!plan.ok) throw std::runtime_error("the paper stairs plan failed: " + plan.message);
  const std::pair<const char*, const char*> wanted[] = {{"hand_attach", "[L1,R1] -> [L1,R1,H1]"},
                                                        {"foot_lift", "[R1,H1] -> [L2,R1,H1]"},
                                                        {"com_shift", "[L2,R1,H1] -> [L2,H1]"}};
  std::vector<Fig5Transition> out;
  for (const auto& [name, transition] : wanted) {
    const TransitionStats* stats = nullptr;
    for (const auto& t : plan.transitions)
      if (t.name == transition) stats = &t;
    if (!stats || stats->legs.empty()) throw std::runtime_error(std::string("no transition ") + transition);
    Fig5Transition t;
    t.name = name;
    t.leg = stats->legs.front();
    measure(m, t);
    if (t.joint_distance < kMinJointDistance || t.largest_motion < kMinMotion)
      throw std::runtime_error(std::string("trivial problem ") + name +
                               ": |q_goal - q_start| = " + std::to_string(t.joint_distance) + " rad, largest motion " +
                               std::to_string(t.largest_motion) + " m (" + t.largest_mover + ")");
    out.push_back(t);
  }
  return out;
}

}  // namespace mc::testing
