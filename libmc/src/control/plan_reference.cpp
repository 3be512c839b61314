#include "mc/control/plan_reference.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "mc/force/centred_wrenches.hpp"
#include "mc/model/com_coordinates.hpp"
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
  if (plan_.sequence.empty()) throw std::invalid_argument("a plan without contact sets");
  // The planner's last waypoint is the stance shared with the final set, still held by the set
  // before it: load the final set from there (a last segment at rest, its wrenches quasi-static).
  const int last = static_cast<int>(plan_.sequence.size()) - 1;
  if (last >= 0 && plan_.waypoints.back().phase != last) {
    PlanWaypoint end = plan_.waypoints.back();
    Data d(model);
    forward_kinematics(model, d, end.config);
    com_jacobian(model, d);
    ForceDistribution force;
    std::vector<Eigen::VectorXd> wrenches = centred_quasi_static(force, model, d, plan_.sequence.back());
    double change = 0;
    for (const auto& F : wrenches) change = std::max(change, F.head<3>().norm());
    end.time += std::max(0.5, 1.875 * change / kLoadRate);
    end.phase = end.contact_set = last;
    end.wrenches = std::move(wrenches);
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
  // [x_c, R_b, q] through the waypoints with the plan's velocities; the free end effectors'
  // poses with velocities of the same rule (zero where the plan is at rest)
  PathLayout kinematics, poses;
  kinematics.euclidean(3).rotation().euclidean(model.nq());
  for (size_t e = 0; e < end_effectors_.size(); ++e) poses.euclidean(3).rotation();
  std::vector<Eigen::VectorXd> y, y_rate, ee, ee_rate;
  std::vector<double> times;
  Data data(model);
  Mat6X J(6, model.nv());
  for (const auto& w : plan_.waypoints) {
    const Eigen::Quaterniond q(w.y.base_rotation);
    Eigen::VectorXd p(7 + model.nq()), v = Eigen::VectorXd::Zero(6 + model.nq());
    p << w.y.com, q.w(), q.x(), q.y(), q.z(), w.y.q;
    v.head<3>() = w.com_velocity;
    v.segment<3>(3) = w.y.base_rotation.transpose() * w.hip_angular_velocity;  // body axes
    if (w.joint_velocity.size() == model.nq()) v.tail(model.nq()) = w.joint_velocity;
    y.push_back(p), y_rate.push_back(v), times.push_back(w.time);
    // the end effectors' twists of that motion: J nu, nu the hip velocity of (xdot_c, w_b, qdot);
    // zero at rest and for the end effectors holding the waypoint's contacts (they do not move)
    forward_kinematics(model, data, w.config);
    const bool moving = !v.isZero(0.0);
    Eigen::VectorXd nu;
    if (moving) {
      com_jacobian(model, data);
      Eigen::VectorXd nu_c(model.nv());
      nu_c << w.com_velocity, w.hip_angular_velocity, v.tail(model.nq());
      nu = hip_velocity(data, nu_c);
    }
    const ContactSet& holding = plan_.sequence[static_cast<size_t>(
        std::clamp<int>(w.contact_set, 0, static_cast<int>(plan_.sequence.size()) - 1))];
    Eigen::VectorXd pose(7 * end_effectors_.size()), twist = Eigen::VectorXd::Zero(6 * end_effectors_.size());
    for (size_t e = 0; e < end_effectors_.size(); ++e) {
      const int frame = model.frame(end_effectors_[e]);
      const Pose f = frame_pose(model, data, frame);
      const Eigen::Quaterniond r(f.R);
      pose.segment<7>(static_cast<Eigen::Index>(7 * e)) << f.p, r.w(), r.x(), r.y(), r.z();
      if (!moving || std::any_of(holding.begin(), holding.end(),
                                 [&](const Contact& c) { return c.end_effector == end_effectors_[e]; }))
        continue;
      frame_jacobian(model, data, frame, Reference::kWorldAligned, J);
      const Vec6 t = J * nu;
      twist.segment<6>(static_cast<Eigen::Index>(6 * e)) << t.head<3>(), f.R.transpose() * t.tail<3>();  // body
    }
    ee.push_back(pose), ee_rate.push_back(twist);
  }
  y_path_ = std::make_shared<const MinimumJerkPath>(kinematics, y, times, y_rate);
  // the twists clamped so that no pose overshoots its waypoint (a swing sole passing below its
  // placement touches down early)
  ee_path_ = std::make_shared<const MinimumJerkPath>(
      poses, ee, times, MinimumJerkPath::monotone_velocities(poses, ee, times, std::move(ee_rate)));
  y_path_->sample(0.0, y_sample_);
  ee_path_->sample(0.0, ee_sample_);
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
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);  // blends the loads and wrenches

  BalanceReference& r = sample_.reference;
  y_path_->sample(t, y_sample_);
  ee_path_->sample(t, ee_sample_);
  const Eigen::VectorXd& yp = y_sample_.point;
  r.com = yp.head<3>();
  r.com_velocity = y_sample_.velocity.head<3>();
  r.hip_rotation = Eigen::Quaterniond(yp[3], yp[4], yp[5], yp[6]).normalized().toRotationMatrix();
  r.hip_angular_velocity = y_sample_.velocity.segment<3>(3);
  r.q = yp.tail(model_.nq());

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
    const auto pose = ee_sample_.point.segment<7>(static_cast<Eigen::Index>(7 * e));
    in.pose.p = pose.head<3>();
    in.pose.R = Eigen::Quaterniond(pose[3], pose[4], pose[5], pose[6]).normalized().toRotationMatrix();
    in.velocity = ee_sample_.velocity.segment<6>(static_cast<Eigen::Index>(6 * e));
    in.orientation = true;
    in.gain_scale = 1.0;
  }
  return sample_;
}

}  // namespace mc
