// Following a plan in time: the reference of each tick and the grasp events the hands need
// (the gripper closes when a bilateral contact becomes a balancing one and opens when it
// leaves), and a safe hold that freezes plan time.
#pragma once

#include <string>
#include <vector>

#include "mc/control/plan_reference.hpp"

namespace mc {

struct GraspEvent {
  bool grasp = true;  // false: release
  std::string end_effector, label;
  std::string target;  // the obstacle the contact holds, as planned ("" unknown)
};

// The plan with a first segment of `blend_time` seconds from the robot's current configuration
// to the plan's first waypoint (same contacts and wrenches): a plan computed a while ago, or
// from an estimate, starts where the robot is, with its arms and posture as they are now.
SequencePlan start_from(const Model& model, SequencePlan plan, const Configuration& current, double blend_time);

class PlanFollower {
 public:
  PlanFollower(const Model& model, SequencePlan plan) : reference_(model, std::move(plan)) {
    grasped_.reserve(8), now_.reserve(8);
  }

  // Advances plan time by dt (not while holding or paused) and returns the reference; `events`
  // receives the grasps and releases due at this tick. Frozen, the reference is the plan's at
  // that instant at rest (no feed-forward velocity): a waypoint of a quasi-static plan.
  const PlanReference::Sample& tick(double dt, std::vector<GraspEvent>& events);

  // Holding stops plan time for good (a new plan may take over); a pause until it is lifted.
  void hold(bool on) { holding_ = on; }
  bool holding() const { return holding_; }
  void pause(bool on) { paused_ = on; }
  bool paused() const { return paused_; }
  double time() const { return time_; }
  bool finished() const { return time_ >= reference_.duration(); }
  const PlanReference& reference() const { return reference_; }

 private:
  const PlanReference::Sample& at_rest(const PlanReference::Sample& moving);

  PlanReference reference_;
  double time_ = 0;
  bool holding_ = false, paused_ = false;
  bool started_ = false;
  PlanReference::Sample still_;  // the frozen reference, at rest
  // labels of the bilateral contacts held now (pointing into the reference's contacts, which
  // stay where they are while it lives), and the same for the tick being computed
  std::vector<const std::string*> grasped_, now_;
};

}  // namespace mc
