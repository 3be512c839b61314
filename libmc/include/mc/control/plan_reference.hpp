// The controller's reference along a timed whole-body plan (Sec. VI): between consecutive
// waypoints y = (x_c, R_b, q) follows the minimum-jerk quintic through both waypoints with the
// plan's velocities there (MinimumJerkPath, as the planner timed it; rest to rest where they are
// zero), the free end effectors' poses the same through their waypoint poses; the contact
// wrenches and loads blend with s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,
// tau = (t - t_i) / (t_i+1 - t_i).
//
// Roles: during the segment into waypoint i+1 the balancing set is the set of the phase of
// i+1; a contact present at only one end of the segment has its load ramped (s in, 1 - s out)
// together with its desired wrench, so contacts are made and broken without jerks. Every other
// end effector of the sequence is an interaction end effector following the poses of the
// plan's configurations. A last segment at rest after the plan's final waypoint loads the
// sequence's final set (the planner ends on the stance it shares with the set before).
#pragma once

#include <map>
#include <memory>

#include "mc/control/balance_controller.hpp"
#include "mc/plan/sequence_planner.hpp"

namespace mc {

class PlanReference {
 public:
  static constexpr double kLoadRate = 300;  // [N/s] peak load rate of the final set's ramp-in

  // contact_hold: balancing soles also keep a Cartesian compliance to their contact pose scaled
  // by max(1 - s, contact_hold) (full while a contact is loaded or unloaded): the simulated
  // soles creep about their normal under small torsion otherwise.
  PlanReference(const Model& model, SequencePlan plan, double contact_hold = 0.3);

  double duration() const { return plan_.waypoints.empty() ? 0.0 : plan_.waypoints.back().time; }
  const SequencePlan& plan() const { return plan_; }

  struct Sample {
    BalanceReference reference;
    int segment = 0;      // index of the waypoint the segment starts at
    int phase = 0;        // of the plan
    int contact_set = 0;  // balancing set (index into the sequence)
  };
  // The reference at plan time t (clamped to [0, duration]).
  const Sample& sample(double t);

 private:
  const Model& model_;
  SequencePlan plan_;
  std::vector<std::string> end_effectors_;          // every end effector of the sequence
  std::shared_ptr<const MinimumJerkPath> y_path_;   // [x_c, R_b, q] through the waypoints
  std::shared_ptr<const MinimumJerkPath> ee_path_;  // per end effector [p, R], world
  PathSample y_sample_, ee_sample_;                 // sized once: sample() allocates nothing
  double contact_hold_ = 0.3;
  Sample sample_;
  // sample() allocates nothing: the balancing contacts of each contact set are built once, and
  // sample_.reference.balancing is swapped with the set's when the set changes
  std::vector<std::vector<BalanceReference::Balancing>> balancing_by_set_;
  int sample_set_ = -1;  // the set whose contacts sample_.reference.balancing holds
};

}  // namespace mc
