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

const PlanReference::Sample& PlanFollower::tick(double dt, std::vector<GraspEvent>& events) {
  events.clear();
  if (started_ && !holding_) time_ = std::min(time_ + dt, reference_.duration());
  started_ = true;
  const PlanReference::Sample& s = reference_.sample(time_);
  std::vector<std::string> now;
  for (const auto& b : s.reference.balancing)
    if (b.contact.type == Contact::Type::kBilateral) {
      now.push_back(b.contact.label);
      if (std::find(grasped_.begin(), grasped_.end(), b.contact.label) == grasped_.end())
        events.push_back({true, b.contact.end_effector, b.contact.label});
    }
  for (const auto& label : grasped_)
    if (std::find(now.begin(), now.end(), label) == now.end()) {
      std::string ee;
      for (const auto& set : reference_.plan().sequence)
        for (const auto& c : set)
          if (c.label == label) ee = c.end_effector;
      events.push_back({false, ee, label});
    }
  grasped_ = now;
  return s;
}

}  // namespace mc
