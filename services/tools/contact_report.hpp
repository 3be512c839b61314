// The contacts of a recorded run, as the demo report shows them: for each end effector of the
// plans, the measured wrench (its force/torque sensor, moved to the end effector's frame) split
// into normal and tangential force, the friction cone's use |f_t| / (mu f_n) (eq. 7), the centre
// of pressure in the sole against the sole's rectangle (eq. 9), the planned wrench at the same
// plan time, and the slide of a fully loaded contact from where it was loaded. Also the contact
// phases the controller went through (bands on the time plots) and the footholds of the plans
// (the steps in the sagittal plot).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "mc/controller_status_t.hpp"
#include "mc/model/data.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace mc::report {

class ContactReport {
 public:
  explicit ContactReport(const Model& model) : model_(model) {}

  void on_plan(const whole_body_plan_t& plan);
  // t [s] from the run's start, as for the states
  void on_status(double t, const controller_status_t& status);
  // One state; `data` holds its forward kinematics.
  void on_state(double t, const robot_state_t& state, const Data& data);

  // Into `dir`: contacts.csv, steps.csv, phases.gp (a band per contact phase), contacts.gp (the
  // plots). Returns the PNG files contacts.gp writes.
  std::vector<std::string> write(const std::string& dir) const;
  // HTML: each phase colour and the contacts it stands for
  std::string phase_legend() const;
  // "l_sole: slid at most 1.2 mm, cone use at most 0.41; ..."
  std::string summary() const;
  double max_slide() const;  // [m] over every contact

 private:
  struct EndEffector {
    std::string name;
    int frame = -1;
    bool unilateral = true;
    double friction = 0;  // of the last plan's contact
    std::array<double, 2> rect_min{}, rect_max{};
    bool loaded = false;  // balancing at full load (the controller's last status)
    bool anchored = false;
    Vec3 anchor = Vec3::Zero();
    double max_slide = 0, max_cone_use = 0;
  };
  struct Phase {
    double start = 0, end = 0;
    std::string members;  // the contact set's labels, "L1 R1 H1"
  };
  enum Column {
    kNormal,
    kTangential,
    kConeUse,
    kCopX,
    kCopY,
    kPlannedNormal,
    kPlannedTangential,
    kPlannedCopX,
    kPlannedCopY,
    kSlide,
    kColumns
  };
  struct Sample {
    double t = 0;
    std::vector<std::array<double, kColumns>> values;  // per end effector, NaN where none
  };

  size_t end_effector(const std::string& name);
  // the plan's wrench of `ee` at the controller's plan time (contact frame); false without one
  bool planned_wrench(const std::string& ee, Eigen::Matrix<double, 6, 1>& f) const;
  int sensor_for(const EndEffector& e, const robot_state_t& state) const;
  std::vector<std::string> colours() const;

  const Model& model_;
  std::vector<EndEffector> ees_;
  std::map<int64_t, whole_body_plan_t> plans_;
  int64_t plan_id_ = -1;
  double plan_time_ = 0;
  std::vector<Phase> phases_;
  std::vector<std::array<double, 3>> steps_;  // x_min, x_max, z of each sole placement of the plans
  std::vector<Sample> samples_;
};

}  // namespace mc::report
