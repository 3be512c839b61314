#include "contact_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "mc/convert/geometry.hpp"
#include "mc/model/kinematics.hpp"

namespace mc::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// below this normal force a centre of pressure or a cone use is noise (the foot's own weight is
// about 15 N; a sole lifting off passes through every ratio)
constexpr double kCopMinForce = 30;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

// the waypoint interval [i, i + 1] holding plan time t
size_t interval(const whole_body_plan_t& p, double t) {
  size_t lo = 0, hi = p.waypoints.size();
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (p.waypoints[mid].time <= t ? lo : hi) = mid;
  }
  return lo;
}

// the wrench of `ee` at waypoint w (zero when the active set does not hold it)
Eigen::Matrix<double, 6, 1> waypoint_wrench(const whole_body_plan_t& p, const whole_body_waypoint_t& w,
                                            const std::string& ee) {
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  if (w.contact_set < 0 || w.contact_set >= p.sequence.num_sets) return f;
  const contact_set_t& set = p.sequence.sets[static_cast<size_t>(w.contact_set)];
  for (size_t c = 0; c < set.contacts.size() && c < w.wrenches.size(); ++c)
    if (set.contacts[c].end_effector == ee) {
      for (int k = 0; k < 3; ++k) f[k] = w.wrenches[c].force[k], f[3 + k] = w.wrenches[c].torque[k];
      return f;
    }
  return f;
}

}  // namespace

size_t ContactReport::end_effector(const std::string& name) {
  for (size_t i = 0; i < ees_.size(); ++i)
    if (ees_[i].name == name) return i;
  EndEffector e;
  e.name = name;
  e.frame = model_.frame_index(name);
  ees_.push_back(e);
  return ees_.size() - 1;
}

void ContactReport::on_plan(const whole_body_plan_t& plan) {
  if (plan.status != whole_body_plan_t::OK || plan.waypoints.empty()) return;
  plans_[plan.request_id] = plan;
  for (const contact_set_t& set : plan.sequence.sets)
    for (const contact_t& c : set.contacts) {
      EndEffector& e = ees_[end_effector(c.end_effector)];
      e.unilateral = c.type == contact_t::UNILATERAL;
      e.friction = c.friction;
      e.rect_min = {c.rect_min[0], c.rect_min[1]}, e.rect_max = {c.rect_max[0], c.rect_max[1]};
      if (!e.unilateral) continue;
      // the sole's rectangle seen from the side: its extent along x at its height
      const Pose X = convert::to_pose(c.frame);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (double x : {c.rect_min[0], c.rect_max[0]})
        for (double y : {c.rect_min[1], c.rect_max[1]}) {
          const double wx = (X.R * Vec3(x, y, 0) + X.p).x();
          lo = std::min(lo, wx), hi = std::max(hi, wx);
        }
      const bool seen = std::any_of(steps_.begin(), steps_.end(), [&](const std::array<double, 3>& s) {
        return std::fabs(s[0] - lo) < 0.01 && std::fabs(s[1] - hi) < 0.01 && std::fabs(s[2] - X.p.z()) < 0.01;
      });
      if (!seen) steps_.push_back({lo, hi, X.p.z()});
    }
}

void ContactReport::on_status(double t, const controller_status_t& s) {
  const bool following = s.mode == controller_status_t::FOLLOWING || s.mode == controller_status_t::HOLD;
  const auto plan = plans_.find(s.plan_request_id);
  plan_id_ = following && plan != plans_.end() ? s.plan_request_id : -1;
  plan_time_ = s.plan_time;
  for (EndEffector& e : ees_) e.loaded = false;
  for (size_t c = 0; c < s.contact_end_effector.size(); ++c)
    if (s.contact_role[c] == controller_status_t::ROLE_BALANCING && s.contact_load_scale[c] >= 1.0)
      ees_[end_effector(s.contact_end_effector[c])].loaded = true;
  // the contact phase: the set the plan holds the robot with, by its labels
  std::string members = "no plan";
  if (plan_id_ >= 0 && s.contact_set >= 0 && s.contact_set < plan->second.sequence.num_sets) {
    members.clear();
    for (const contact_t& c : plan->second.sequence.sets[static_cast<size_t>(s.contact_set)].contacts)
      members += (members.empty() ? "" : " ") + c.label;
  }
  if (!phases_.empty() && phases_.back().members == members)
    phases_.back().end = t;
  else
    phases_.push_back({t, t, members});
}

int ContactReport::sensor_for(const EndEffector& e, const robot_state_t& state) const {
  // the sensor on the end effector's body, else on the nearest body towards the base
  if (e.frame < 0) return -1;
  for (int b = model_.frames[static_cast<size_t>(e.frame)].body; b >= 0;
       b = model_.bodies[static_cast<size_t>(b)].parent)
    for (int i = 0; i < state.num_ft_sensors; ++i) {
      const int f = model_.frame_index(state.ft_sensor_name[static_cast<size_t>(i)]);
      if (f >= 0 && model_.frames[static_cast<size_t>(f)].body == b) return i;
    }
  return -1;
}

bool ContactReport::planned_wrench(const std::string& ee, Eigen::Matrix<double, 6, 1>& f) const {
  if (plan_id_ < 0) return false;
  const whole_body_plan_t& p = plans_.at(plan_id_);
  // past its last waypoint the controller loads the final set itself (plan_reference.hpp)
  if (plan_time_ > p.waypoints.back().time) return false;
  const size_t i = interval(p, plan_time_);
  const auto& a = p.waypoints[i];
  f = waypoint_wrench(p, a, ee);
  if (i + 1 < p.waypoints.size() && p.waypoints[i + 1].time > a.time) {
    const auto& b = p.waypoints[i + 1];
    const double s = std::clamp((plan_time_ - a.time) / (b.time - a.time), 0.0, 1.0);
    f = (1 - s) * f + s * waypoint_wrench(p, b, ee);
  }
  return true;
}

void ContactReport::on_state(double t, const robot_state_t& state, const Data& data) {
  Sample sample;
  sample.t = t;
  sample.values.assign(ees_.size(), {});
  for (size_t i = 0; i < ees_.size(); ++i) {
    EndEffector& e = ees_[i];
    auto& v = sample.values[i];
    v.fill(kNaN);
    if (e.frame < 0) continue;
    const Pose X_e = frame_pose(model_, data, e.frame);
    if (e.loaded) {  // a fully loaded contact: how far it moved since it was loaded
      if (!e.anchored) e.anchor = X_e.p, e.anchored = true;
      v[kSlide] = (X_e.p - e.anchor).norm();
      e.max_slide = std::max(e.max_slide, v[kSlide]);
    } else {
      e.anchored = false;
    }
    Eigen::Matrix<double, 6, 1> planned;
    if (planned_wrench(e.name, planned)) {
      v[kPlannedNormal] = e.unilateral ? planned[2] : planned.head<3>().norm();
      if (e.unilateral) v[kPlannedTangential] = planned.head<2>().norm();
      if (e.unilateral && planned[2] > kCopMinForce)
        v[kPlannedCopX] = -planned[4] / planned[2], v[kPlannedCopY] = planned[3] / planned[2];
    }
    const int s = sensor_for(e, state);
    if (s < 0) continue;
    // the sensor's wrench (environment on robot, sensor frame, about its origin) in the end
    // effector's frame about its origin
    const Pose X_s = frame_pose(model_, data, model_.frame(state.ft_sensor_name[static_cast<size_t>(s)]));
    const wrench_t& w = state.ft_wrench[static_cast<size_t>(s)];
    const Vec3 f_w = X_s.R * Vec3(w.force[0], w.force[1], w.force[2]);
    const Vec3 m_w = X_s.R * Vec3(w.torque[0], w.torque[1], w.torque[2]) + (X_s.p - X_e.p).cross(f_w);
    const Vec3 f = X_e.R.transpose() * f_w, m = X_e.R.transpose() * m_w;
    if (!e.unilateral) {
      v[kNormal] = f.norm();
      continue;
    }
    v[kNormal] = f.z(), v[kTangential] = f.head<2>().norm();
    if (f.z() > kCopMinForce && e.friction > 0) {  // a sole barely touching has no meaningful ratio
      v[kConeUse] = v[kTangential] / (e.friction * f.z());
      if (e.loaded) e.max_cone_use = std::max(e.max_cone_use, v[kConeUse]);
    }
    if (f.z() > kCopMinForce) v[kCopX] = -m.y() / f.z(), v[kCopY] = m.x() / f.z();
  }
  samples_.push_back(std::move(sample));
}

std::vector<std::string> ContactReport::colours() const {
  // one light colour per distinct contact set, in the order they first appear
  static const char* kPalette[] = {"#cfe2f3", "#fce5cd", "#d9ead3", "#ead1dc", "#fff2cc", "#d0e0e3", "#e6b8af"};
  std::vector<std::string> members, out;
  for (const Phase& p : phases_) {
    if (p.members == "no plan") continue;
    if (std::find(members.begin(), members.end(), p.members) == members.end()) members.push_back(p.members);
  }
  for (size_t i = 0; i < members.size(); ++i) out.push_back(members[i] + "\t" + kPalette[i % 7]);
  return out;
}

std::string ContactReport::phase_legend() const {
  std::string html = "Contact phases (bands on the time plots, white: no plan):";
  for (const std::string& c : colours()) {
    const size_t tab = c.find('\t');
    html += " <span style=\"background:" + c.substr(tab + 1) + ";padding:0 4px\">" + c.substr(0, tab) + "</span>";
  }
  return html;
}

std::vector<std::string> ContactReport::write(const std::string& dir) const {
  {
    std::ofstream csv(dir + "/contacts.csv");
    csv << "t";
    static const char* kNames[] = {"fn",         "ft",         "cone_use",      "cop_x",         "cop_y",
                                   "fn_planned", "ft_planned", "cop_x_planned", "cop_y_planned", "slide"};
    for (const EndEffector& e : ees_)
      for (const char* n : kNames) csv << "," << e.name << "_" << n;
    csv << "\n";
    for (const Sample& s : samples_) {
      csv << s.t;
      for (size_t i = 0; i < ees_.size(); ++i)
        for (int c = 0; c < kColumns; ++c) {
          const double v = i < s.values.size() ? s.values[i][static_cast<size_t>(c)] : kNaN;
          csv << ",";
          if (std::isfinite(v))
            csv << v;
          else
            csv << "NaN";
        }
      csv << "\n";
    }
  }
  {
    std::ofstream steps(dir + "/steps.csv");
    steps << "x_min,x_max,z\n";
    for (const auto& s : steps_) steps << s[0] << "," << s[1] << "," << s[2] << "\n";
  }
  {
    std::ofstream gp(dir + "/phases.gp");
    const std::vector<std::string> c = colours();
    int n = 1;
    for (const Phase& p : phases_) {
      const auto it =
          std::find_if(c.begin(), c.end(), [&](const std::string& s) { return s.rfind(p.members + "\t", 0) == 0; });
      if (it == c.end() || p.end <= p.start) continue;
      gp << "set object " << n++ << " rect from " << p.start << ", graph 0 to " << p.end << ", graph 1 behind fc rgb \""
         << it->substr(it->find('\t') + 1) << "\" fs solid 1.0 noborder\n";
    }
  }
  // the plots: columns of end effector i start at 2 + 7 i
  auto col = [](size_t i, int c) { return std::to_string(2 + static_cast<int>(kColumns * i) + c); };
  std::ostringstream gp;
  std::vector<std::string> pngs;
  auto plot = [&](const std::string& png, const std::string& title, const std::string& ylabel,
                  const std::vector<std::string>& lines) {
    if (lines.empty()) return;
    pngs.push_back(png);
    gp << "set output \"" << png << "\"\nset title \"" << title << "\"\nset xlabel \"t [s]\"\nset ylabel \"" << ylabel
       << "\"\nplot ";
    for (size_t k = 0; k < lines.size(); ++k) gp << (k ? ", \\\n     " : "") << lines[k];
    gp << "\n";
  };
  std::vector<std::string> forces, cone, cop, planned, planned_cop, slides;
  std::string rectangles;  // of the soles, for the CoP plot's title
  for (size_t i = 0; i < ees_.size(); ++i) {
    const EndEffector& e = ees_[i];
    const std::string lc = " lc " + std::to_string(i + 1);
    const std::string data = "\"contacts.csv\" using 1:";
    forces.push_back(data + col(i, kNormal) + " with lines" + lc + " title \"" + e.name +
                     (e.unilateral ? " normal\"" : " |f|\""));
    planned.push_back(data + col(i, kNormal) + " with lines" + lc + " title \"" + e.name + " measured\"");
    planned.push_back(data + col(i, kPlannedNormal) + " with lines dt 2" + lc + " title \"" + e.name + " planned\"");
    slides.push_back("\"contacts.csv\" using 1:(1000*$" + col(i, kSlide) + ") with lines" + lc + " title \"" + e.name +
                     "\"");
    if (!e.unilateral) continue;
    forces.push_back(data + col(i, kTangential) + " with lines dt 2" + lc + " title \"" + e.name + " tangential\"");
    planned.push_back(data + col(i, kTangential) + " with lines lw 0.5" + lc + " title \"" + e.name +
                      " tangential measured\"");
    planned.push_back(data + col(i, kPlannedTangential) + " with lines lw 0.5 dt 3" + lc + " title \"" + e.name +
                      " tangential planned\"");
    for (const auto& [measured, plan, axis] :
         {std::tuple<int, int, const char*>{kCopX, kPlannedCopX, "x"}, {kCopY, kPlannedCopY, "y"}}) {
      const std::string w = axis[0] == 'x' ? " lw 2" : " lw 1";
      planned_cop.push_back("\"contacts.csv\" using 1:(1000*$" + col(i, measured) + ") with lines" + w + lc +
                            " title \"" + e.name + " " + axis + " measured\"");
      planned_cop.push_back("\"contacts.csv\" using 1:(1000*$" + col(i, plan) + ") with lines dt 2" + w + lc +
                            " title \"" + e.name + " " + axis + " planned\"");
    }
    cone.push_back(data + col(i, kConeUse) + " with lines" + lc + " title \"" + e.name + " (mu " +
                   fmt("%.2f", e.friction) + ")\"");
    cop.push_back("\"contacts.csv\" using 1:(1000*$" + col(i, kCopX) + ") with lines" + lc + " title \"" + e.name +
                  " x\"");
    cop.push_back("\"contacts.csv\" using 1:(1000*$" + col(i, kCopY) + ") with lines dt 2" + lc + " title \"" + e.name +
                  " y\"");
    rectangles += (rectangles.empty() ? "" : ", ") + e.name + " x " + fmt("%.0f", 1000 * e.rect_min[0]) + ".." +
                  fmt("%.0f", 1000 * e.rect_max[0]) + " y " + fmt("%.0f", 1000 * e.rect_min[1]) + ".." +
                  fmt("%.0f", 1000 * e.rect_max[1]);
  }
  plot("contact_forces.png", "Contact forces in each end effector's frame (force/torque sensors)", "[N]", forces);
  if (!cone.empty()) cone.push_back("1 with lines lc rgb \"black\" dt 3 title \"cone edge\"");
  plot("friction_use.png", "Friction cone use |f_t| / (mu f_n) of each sole (7), where f_n > 30 N", "", cone);
  plot("cop.png", "Centre of pressure in each sole (9) where f_n > 30 N\\nrectangles [mm]: " + rectangles, "[mm]", cop);
  plot("wrench_plan.png", "Normal (hands: |f|) and tangential force, planned (the plan's waypoints) against measured",
       "[N]", planned);
  plot("cop_plan.png", "Centre of pressure in each sole, planned against measured (the controller's compliance)",
       "[mm]", planned_cop);
  plot("slides.png", "Slide of each fully loaded contact from where it was loaded", "[mm]", slides);
  std::ofstream(dir + "/contacts.gp") << gp.str();
  return pngs;
}

std::string ContactReport::summary() const {
  std::string s;
  for (const EndEffector& e : ees_) {
    s += (s.empty() ? "" : "; ") + e.name + ": slid at most " + fmt("%.1f", 1000 * e.max_slide) + " mm";
    if (e.unilateral) s += ", cone use at most " + fmt("%.2f", e.max_cone_use);
  }
  return s;
}

double ContactReport::max_slide() const {
  double m = 0;
  for (const EndEffector& e : ees_) m = std::max(m, e.max_slide);
  return m;
}

}  // namespace mc::report
