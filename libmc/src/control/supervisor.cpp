#include "mc/control/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <cstdio>

namespace mc {

namespace {

std::string fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

}  // namespace

const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::kIdle: return "idle";
    case ControlMode::kBalancing: return "balancing";
    case ControlMode::kFollowing: return "following";
    case ControlMode::kHold: return "hold";
    case ControlMode::kDamping: return "damping";
    case ControlMode::kFallen: return "fallen";
  }
  return "?";
}

Supervisor::Supervisor(const Model& model, SupervisorConfig config, BalanceGains gains)
    : model_(model),
      config_(std::move(config)),
      controller_(model, gains),
      data_(model),
      residual_bound_(config_.residual_bound(gains)) {
  if (config_.feet.empty()) throw std::invalid_argument("supervisor: no feet to balance on");
  for (const auto& f : config_.feet)
    if (model_.frame_index(f) < 0) throw std::invalid_argument("supervisor: no frame '" + f + "' in " + model_.name);
  tick_.events.reserve(8);
}

bool Supervisor::take_change() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

void Supervisor::set_mode(ControlMode mode, const std::string& why) {
  if (mode == mode_ && why == message_) return;
  mode_ = mode, message_ = why, changed_ = true;
}

std::string Supervisor::refusal(const SequencePlan& plan) const {
  if (mode_ == ControlMode::kFallen) return "the robot has fallen (" + message_ + ")";
  if (!has_stance_) return "not balancing yet";
  if (plan.waypoints.empty()) return "no waypoints";
  for (const auto& w : plan.waypoints)
    if (w.y.q.size() != model_.nq() || w.config.q.size() != model_.nq())
      return "waypoints with " + std::to_string(w.y.q.size()) + " joints, the model has " + std::to_string(model_.nq());
  for (const auto& set : plan.sequence)
    for (const auto& c : set)
      if (model_.frame_index(c.end_effector) < 0)
        return "contact " + c.label + " on '" + c.end_effector + "', no frame of " + model_.name;
  return "";
}

std::string Supervisor::follow(const SequencePlan& plan, int64_t id) {
  const std::string name = "plan " + std::to_string(id) + " refused: ";
  if (const std::string why = refusal(plan); !why.empty()) return name + why;
  const ComConfiguration now = to_com_configuration(model_, data_, current_);
  const double off = (plan.waypoints.front().y.com - now.com).norm();
  if (off > config_.max_plan_start_error)
    return name + "it starts " + fmt("%.3f", off) + " m from the current CoM (at most " +
           fmt("%.3f", config_.max_plan_start_error) + ")";
  take_over(plan, id, "following plan " + std::to_string(id));
  return "";
}

std::string Supervisor::resume(const SequencePlan& plan, int64_t id) {
  const std::string name = "plan " + std::to_string(id) + " not resumed: ";
  if (const std::string why = refusal(plan); !why.empty()) return name + why;
  // the waypoint closest to the robot's CoM among those whose contacts are where the robot's
  // end effectors are: the robot is somewhere along the plan, holding that waypoint's set
  const ComConfiguration now = to_com_configuration(model_, data_, current_);  // runs FK of current_
  size_t best = plan.waypoints.size();
  double best_off = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < plan.waypoints.size(); ++i) {
    const PlanWaypoint& w = plan.waypoints[i];
    const ContactSet& set = plan.sequence[std::min<size_t>(static_cast<size_t>(w.phase), plan.sequence.size() - 1)];
    bool held = true;
    for (const auto& c : set)
      held &= (frame_pose(model_, data_, model_.frame(c.end_effector)).p - c.pose.p).norm() <= kResumeContactTolerance;
    const double off = (w.y.com - now.com).norm();
    if (held && off < best_off) best = i, best_off = off;
  }
  if (best == plan.waypoints.size())
    return name + "the robot's end effectors are not on the contacts of any point of it";
  if (best_off > config_.max_plan_start_error)
    return name + "its closest point is " + fmt("%.3f", best_off) + " m from the current CoM (at most " +
           fmt("%.3f", config_.max_plan_start_error) + ")";
  SequencePlan rest = plan;
  const double t0 = plan.waypoints[best].time;
  rest.waypoints.erase(rest.waypoints.begin(), rest.waypoints.begin() + static_cast<long>(best));
  for (auto& w : rest.waypoints) w.time -= t0;
  rest.duration = std::max(0.0, plan.duration - t0);
  take_over(
      rest, id,
      "resumed plan " + std::to_string(id) + " at " + fmt("%.2f", t0) + " s of " + fmt("%.2f", plan.duration) + " s");
  return "";
}

void Supervisor::take_over(const SequencePlan& plan, int64_t id, const std::string& message) {
  follower_ = std::make_unique<PlanFollower>(model_, start_from(model_, plan, current_, config_.plan_blend_time));
  residual_since_ = -1;
  // the controller's workspace for every shape of reference the plan will give it, now rather
  // than at a tick: at each waypoint and half-way to the next (load ramps)
  PlanReference ahead = follower_->reference();  // a copy to sample: its paths are shared, not rebuilt
  const auto& waypoints = ahead.plan().waypoints;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    controller_.prepare(ahead.sample(waypoints[i].time).reference);
    if (i + 1 < waypoints.size())
      controller_.prepare(ahead.sample(0.5 * (waypoints[i].time + waypoints[i + 1].time)).reference);
  }
  plan_id_ = id;
  set_mode(ControlMode::kFollowing, message);
}

void Supervisor::take_stance(const Configuration& config) {
  const ComConfiguration y = to_com_configuration(model_, data_, config);
  stance_com_height_ = y.com.z() - lowest_sole(data_);
  stance_ = BalanceReference{};
  stance_.com = y.com, stance_.hip_rotation = y.base_rotation, stance_.q = y.q;
  for (const auto& f : config_.feet) {
    BalanceReference::Balancing b;
    b.contact.end_effector = f, b.contact.label = f;
    b.contact.friction = config_.foot_friction, b.contact.min_normal_force = config_.foot_min_normal_force;
    b.contact.rect_min = config_.foot_rect_min, b.contact.rect_max = config_.foot_rect_max;
    b.desired = Eigen::VectorXd::Zero(6);
    b.desired[2] = model_.total_mass * model_.gravity.norm() / static_cast<double>(config_.feet.size());
    stance_.balancing.push_back(b);
  }
  has_stance_ = true;
}

double Supervisor::lowest_sole(const Data& data) const {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& f : config_.feet) z = std::min(z, frame_pose(model_, data, model_.frame(f)).p.z());
  return z;
}

std::string Supervisor::fallen(const Data& data) const {
  const double tilt = std::acos(std::clamp(data.body[0].R(2, 2), -1.0, 1.0));
  if (tilt > config_.max_tilt)
    return "the base is tilted " + fmt("%.2f", tilt) + " rad (at most " + fmt("%.2f", config_.max_tilt) + ")";
  const double height = data.com.z() - lowest_sole(data);
  if (height < config_.min_com_height_ratio * stance_com_height_)
    return "the CoM is " + fmt("%.3f", height) + " m over the lowest sole (the stance had " +
           fmt("%.3f", stance_com_height_) + " m)";
  return "";
}

void Supervisor::check_tracking(const BalanceOutput& out, double time) {
  std::string why;
  if (!out.ok() && out.qp_residual > residual_bound_) {
    // the text only when it is reported: a residual lasts hundreds of 1 kHz ticks
    auto residual = [&] {
      return "force distribution (26) cannot produce the compliance wrench: residual " + fmt("%.1f", out.qp_residual) +
             " N (at most " + fmt("%.1f", residual_bound_) + ")" + (out.message.empty() ? "" : ": " + out.message);
    };
    if (residual_since_ < 0) residual_since_ = time;
    if (time - residual_since_ > config_.max_residual_pause) {
      why = residual() + " for " + fmt("%.2f", time - residual_since_) + " s (at most " +
            fmt("%.2f", config_.max_residual_pause) + ")";
    } else if (config_.plan_pause > 0 && !follower_->finished()) {
      if (!follower_->paused())
        set_mode(mode_, "plan " + std::to_string(plan_id_) + " paused at " + fmt("%.3f", follower_->time()) +
                            " s: " + residual());
      follower_->pause(true);
      pause_cause_ = kResidualCleared;
      resume_time_ = std::max(resume_time_, time + config_.plan_pause);
    }
  } else {
    residual_since_ = -1;
  }
  if (out.com_error.norm() > config_.max_com_error) why = "CoM error " + fmt("%.3f", out.com_error.norm()) + " m";
  if (out.max_interaction_error > config_.max_interaction_error)
    why = "interaction error " + fmt("%.3f", out.max_interaction_error) + " m";
  if (why.empty()) return;
  follower_->hold(true);
  set_mode(ControlMode::kHold,
           "plan " + std::to_string(plan_id_) + " held at " + fmt("%.3f", follower_->time()) + " s: " + why);
}

const ControlTick& Supervisor::tick(double time, const Configuration& config, const Eigen::VectorXd& nu) {
  current_ = config;
  tick_.events.clear();
  tick_.reference = nullptr, tick_.output = nullptr;
  tick_.phase = tick_.contact_set = -1;
  const double gap = has_time_ ? time - last_time_ : 0.0;
  has_time_ = true, last_time_ = time;
  if (gap < 0) {  // the state's clock went back (a simulator reset): start over, as a fresh supervisor
    has_stance_ = false;
    follower_.reset();
    controller_.reset();
    if (mode_ == ControlMode::kFallen) mode_ = ControlMode::kIdle;
  }
  if (mode_ == ControlMode::kFallen) {  // until a reset: joint damping only
    tick_.tau = -config_.damping * nu.tail(model_.nq());
    return tick_;
  }
  if (gap > config_.max_state_age) {
    std::string what;
    if (gap > config_.max_outage && follower_) {  // the contacts of this instant, frozen
      follower_->hold(true);
      follower_->pause(false);
      what = "; plan " + std::to_string(plan_id_) + " held";
    } else if (gap > config_.max_outage) {  // the robot may have moved: re-take the stance
      has_stance_ = false;
      what = "; the stance will be taken again";
    } else if (follower_ && !follower_->holding() && !follower_->finished() && config_.plan_pause > 0) {
      if (!follower_->paused())
        what = "; plan " + std::to_string(plan_id_) + " paused at " + fmt("%.3f", follower_->time()) + " s";
      follower_->pause(true);
      pause_cause_ = kAfterLateState;
      resume_time_ = time + config_.plan_pause;  // a later late state extends the pause
    }
    set_mode(ControlMode::kDamping, "state " + fmt("%.1f", gap * 1e3) + " ms after the previous one (at most " +
                                        fmt("%.1f", config_.max_state_age * 1e3) + "): damping" + what);
    tick_.tau = -config_.damping * nu.tail(model_.nq());
    return tick_;
  }
  if (!has_stance_) {
    take_stance(config);
    set_mode(ControlMode::kBalancing, std::string(gap < 0 ? "state time went back (a reset): " : "") + "balancing on " +
                                          std::to_string(config_.feet.size()) + " feet");
  } else if (mode_ == ControlMode::kDamping) {
    const bool held = follower_ && follower_->holding();
    const bool paused = follower_ && follower_->paused();
    set_mode(follower_ ? (held ? ControlMode::kHold : ControlMode::kFollowing) : ControlMode::kBalancing,
             "state flows again" +
                 (held     ? "; plan " + std::to_string(plan_id_) + " held at " + fmt("%.3f", follower_->time()) + " s"
                  : paused ? "; plan " + std::to_string(plan_id_) + " paused at " + fmt("%.3f", follower_->time()) +
                                 " s until " + fmt("%.3f", resume_time_) + " s of state time"
                           : std::string()));
  }
  if (follower_ && follower_->paused() && time >= resume_time_) {
    follower_->pause(false);
    set_mode(ControlMode::kFollowing, "plan " + std::to_string(plan_id_) + " resumed at " +
                                          fmt("%.3f", follower_->time()) + " s " + pause_cause_);
  }
  tick_.reference = &stance_;
  if (follower_) {
    // plan time runs with state time (1 ms per tick at 1 kHz)
    const PlanReference::Sample& s = follower_->tick(gap > 0 ? gap : 0.001, tick_.events);
    tick_.reference = &s.reference;
    tick_.phase = s.phase, tick_.contact_set = s.contact_set;
  }
  const BalanceOutput& out = controller_.compute(config, nu, *tick_.reference);
  if (const std::string why = fallen(controller_.data()); !why.empty()) {
    follower_.reset();
    set_mode(ControlMode::kFallen, "fallen: " + why + "; joint damping until a reset");
    tick_.reference = nullptr;
    tick_.tau = -config_.damping * nu.tail(model_.nq());
    return tick_;
  }
  tick_.output = &out;
  tick_.tau = out.tau;
  if (follower_ && !follower_->holding()) check_tracking(out, time);
  if (follower_ && follower_->finished() && mode_ == ControlMode::kFollowing)
    set_mode(ControlMode::kFollowing, "plan " + std::to_string(plan_id_) + " done; holding its final stance");
  return tick_;
}

}  // namespace mc
