#include "mc/control/plan_follower.hpp"

#include <algorithm>

namespace mc {

SequencePlan start_from(const Model& model, SequencePlan plan, const Configuration& current, double blend_time) {
  if (plan.waypoints.empty() || !(blend_time > 0)) return plan;
  PlanWaypoint first = plan.waypoints.front();
  Data data(model);
  first.config = current;
  first.y = to_com_configuration(model, data, current);
  for (auto& w : plan.waypoints) w.time += blend_time;
  plan.waypoints.insert(plan.waypoints.begin(), first);
  plan.duration += blend_time;
  return plan;
}

const PlanReference::Sample& PlanFollower::at_rest(const PlanReference::Sample& moving) {
  still_ = moving;  // the same shapes tick after tick: no allocation once the first is made
  still_.reference.com_velocity.setZero();
  still_.reference.hip_angular_velocity.setZero();
  for (auto& i : still_.reference.interaction) i.velocity.setZero();
  return still_;
}

const PlanReference::Sample& PlanFollower::tick(double dt, std::vector<GraspEvent>& events) {
  events.clear();
  const bool frozen = holding_ || paused_;
  if (started_ && !frozen) time_ = std::min(time_ + dt, reference_.duration());
  started_ = true;
  const PlanReference::Sample& s = frozen ? at_rest(reference_.sample(time_)) : reference_.sample(time_);
  // labels by pointer into the plan's own contacts: no string is copied on a plain tick
  now_.clear();
  auto held = [](const std::vector<const std::string*>& labels, const std::string& label) {
    return std::any_of(labels.begin(), labels.end(), [&](const std::string* l) { return *l == label; });
  };
  for (const auto& b : s.reference.balancing)
    if (b.contact.type == Contact::Type::kBilateral) {
      now_.push_back(&b.contact.label);
      if (!held(grasped_, b.contact.label))
        events.push_back({true, b.contact.end_effector, b.contact.label, b.contact.target});
    }
  for (const std::string* label : grasped_)
    if (!held(now_, *label)) {
      std::string ee, target;
      for (const auto& set : reference_.plan().sequence)
        for (const auto& c : set)
          if (c.label == *label) ee = c.end_effector, target = c.target;
      events.push_back({false, ee, *label, target});
    }
  // the labels point into the reference's contacts of each set, which live as long as it does
  grasped_.swap(now_);
  return s;
}

}  // namespace mc
