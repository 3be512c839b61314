#include "mc/control/plan_reference.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "mc/model/kinematics.hpp"

namespace mc {

namespace {

// The wrench of `c` at waypoint w, and whether it is in contact there.
const Eigen::VectorXd* wrench_at(const SequencePlan& plan, const PlanWaypoint& w, const Contact& c) {
  const ContactSet& set = plan.sequence[static_cast<size_t>(w.contact_set)];
  for (size_t i = 0; i < set.size() && i < w.wrenches.size(); ++i)
    if (set[i].label == c.label && set[i].end_effector == c.end_effector) return &w.wrenches[i];
  return nullptr;
}

}  // namespace

PlanReference::PlanReference(const Model& model, SequencePlan plan, double contact_hold)
    : model_(model), plan_(std::move(plan)), contact_hold_(contact_hold) {
  if (plan_.waypoints.empty()) throw std::invalid_argument("a plan without waypoints");
  // The planner's last waypoint is the stance shared with the final set, still held by the set
  // before it: load the final set from there (a last segment at rest, its wrenches quasi-static).
  const int last = static_cast<int>(plan_.sequence.size()) - 1;
  if (last >= 0 && plan_.waypoints.back().phase != last) {
    PlanWaypoint end = plan_.waypoints.back();
    Data d(model);
    forward_kinematics(model, d, end.config);
    com_jacobian(model, d);
    ForceDistribution force;
    force.set_contacts(model, d, plan_.sequence.back());
    const ForceDistributionResult& f = force.quasi_static();
    double change = 0;
    for (size_t c = 0; c < plan_.sequence.back().size(); ++c) change = std::max(change, f.wrenches[c].head<3>().norm());
    end.time += std::max(0.5, 1.875 * change / kLoadRate);
    end.phase = end.contact_set = last;
    end.wrenches = f.wrenches;
    plan_.waypoints.push_back(end);
  }
  std::set<std::string> names;
  for (const auto& s : plan_.sequence)
    for (const auto& c : s) names.insert(c.end_effector);
  end_effectors_.assign(names.begin(), names.end());
  for (const auto& set : plan_.sequence) {
    std::vector<BalanceReference::Balancing> balancing(set.size());
    for (size_t c = 0; c < set.size(); ++c) {
      balancing[c].contact = set[c];
      balancing[c].desired = Eigen::VectorXd::Zero(set[c].dim());
    }
    balancing_by_set_.push_back(std::move(balancing));
  }
  sample_.reference.q = Eigen::VectorXd::Zero(model.nq());
  sample_.reference.interaction.reserve(2 * end_effectors_.size());
  Data data(model);
  for (const auto& w : plan_.waypoints) {
    forward_kinematics(model, data, w.config);
    std::vector<Pose> poses;
    for (const auto& ee : end_effectors_) poses.push_back(frame_pose(model, data, model.frame(ee)));
    ee_pose_.push_back(poses);
  }
}

const PlanReference::Sample& PlanReference::sample(double t) {
  const auto& wps = plan_.waypoints;
  const size_t n = wps.size();
  t = std::clamp(t, 0.0, duration());
  // segment [i, i+1] holding t
  size_t i = 0;
  if (n > 1) {
    i = static_cast<size_t>(
        std::upper_bound(wps.begin(), wps.end(), t, [](double x, const PlanWaypoint& w) { return x < w.time; }) -
        wps.begin());
    i = std::min(i == 0 ? 0 : i - 1, n - 2);
  }
  const size_t j = std::min(i + 1, n - 1);
  const PlanWaypoint& a = wps[i];
  const PlanWaypoint& b = wps[j];
  const double T = b.time - a.time;
  const double tau = T > 0 ? std::clamp((t - a.time) / T, 0.0, 1.0) : 1.0;
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const double ds = T > 0 ? 30 * tau * tau * (1 - tau) * (1 - tau) / T : 0.0;

  BalanceReference& r = sample_.reference;
  r.com = a.y.com + s * (b.y.com - a.y.com);
  r.com_velocity = ds * (b.y.com - a.y.com);
  const Vec3 theta = log_so3(a.y.base_rotation.transpose() * b.y.base_rotation);  // body axes
  r.hip_rotation = a.y.base_rotation * exp_so3(s * theta);
  r.hip_angular_velocity = a.y.base_rotation * (ds * theta);
  r.q = a.y.q + s * (b.y.q - a.y.q);

  sample_.segment = static_cast<int>(i);
  sample_.phase = b.phase;
  sample_.contact_set = std::min<int>(b.phase, static_cast<int>(plan_.sequence.size()) - 1);
  const ContactSet& set = plan_.sequence[static_cast<size_t>(sample_.contact_set)];
  if (sample_set_ != sample_.contact_set) {  // the set's contacts, built in the constructor
    if (sample_set_ >= 0) std::swap(r.balancing, balancing_by_set_[static_cast<size_t>(sample_set_)]);
    std::swap(r.balancing, balancing_by_set_[static_cast<size_t>(sample_.contact_set)]);
    sample_set_ = sample_.contact_set;
  }
  for (size_t c = 0; c < set.size(); ++c) {
    auto& bal = r.balancing[c];
    const Eigen::VectorXd* Fa = wrench_at(plan_, a, set[c]);
    const Eigen::VectorXd* Fb = wrench_at(plan_, b, set[c]);
    bal.desired.setZero();
    if (Fa) bal.desired += (1 - s) * *Fa;
    if (Fb) bal.desired += s * *Fb;
    bal.load_scale = Fa && Fb ? 1.0 : Fb ? s : Fa ? 1 - s : 0.0;
  }
  // contacts are also held in place (fully while lightly loaded), the other end effectors follow
  // the plan: the count first, so that the vector keeps its elements and their names' storage
  size_t count = 0;
  for (const auto& bal : r.balancing) count += bal.load_scale < 1.0 || contact_hold_ > 0;
  for (const auto& ee : end_effectors_)
    count += std::none_of(set.begin(), set.end(), [&](const Contact& c) { return c.end_effector == ee; });
  r.interaction.resize(count);
  size_t next = 0;
  for (const auto& bal : r.balancing)
    if (bal.load_scale < 1.0 || contact_hold_ > 0) {
      BalanceReference::Interaction& in = r.interaction[next++];
      in.end_effector = bal.contact.end_effector;
      in.pose = bal.contact.pose;
      in.velocity.setZero();
      in.orientation = bal.contact.type == Contact::Type::kUnilateral;
      in.gain_scale = std::max(1.0 - bal.load_scale, contact_hold_);
    }
  for (size_t e = 0; e < end_effectors_.size(); ++e) {
    const bool balancing =
        std::any_of(set.begin(), set.end(), [&](const Contact& c) { return c.end_effector == end_effectors_[e]; });
    if (balancing) continue;
    BalanceReference::Interaction& in = r.interaction[next++];
    in.end_effector = end_effectors_[e];
    const Pose& pa = ee_pose_[i][e];
    const Pose& pb = ee_pose_[j][e];
    in.pose.p = pa.p + s * (pb.p - pa.p);
    const Vec3 rot = log_so3(pa.R.transpose() * pb.R);
    in.pose.R = pa.R * exp_so3(s * rot);
    in.velocity.head<3>() = ds * (pb.p - pa.p);
    in.velocity.tail<3>() = pa.R * (ds * rot);
    in.orientation = true;
    in.gain_scale = 1.0;
  }
  return sample_;
}

}  // namespace mc
