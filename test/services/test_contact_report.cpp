// The demo report's contacts (services/tools/contact_report.hpp): a sensor wrench made from a known
// sole wrench comes back as that wrench's normal and tangential force, cone use and centre of
// pressure; the planned wrench is the plan's at the controller's plan time; a loaded sole that
// moves has slid by as much; the phases become bands.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "contact_report.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"

namespace mc::report {
namespace {

struct Fixture {
  Model model = load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  Data data{model};
  Configuration config = Configuration::neutral(model);

  Fixture() {
    config.q[model.joint_index("l_knee")] = 0.6;  // the sensor and the sole not in line with the base
    config.base_orientation = Eigen::AngleAxisd(0.2, Vec3::UnitZ());
    forward_kinematics(model, data, config);
  }
  Pose pose(const char* frame) const { return frame_pose(model, data, model.frame(frame)); }

  // the state whose l_ankle_ft reads the wrench (f, about the sole point p) in l_sole's frame
  robot_state_t state_with(const Vec3& f_sole, const Vec3& p_sole) const {
    const Pose X_e = pose("l_sole"), X_s = pose("l_ankle_ft");
    const Vec3 f_w = X_e.R * f_sole;
    const Vec3 m_e_w = X_e.R * p_sole.cross(f_sole);        // about the sole's origin
    const Vec3 m_s_w = m_e_w + (X_e.p - X_s.p).cross(f_w);  // about the sensor's
    const Vec3 f_s = X_s.R.transpose() * f_w, m_s = X_s.R.transpose() * m_s_w;
    robot_state_t s{};
    s.num_ft_sensors = 1;
    s.ft_sensor_name = {"l_ankle_ft"};
    wrench_t w{};
    for (int k = 0; k < 3; ++k) w.force[k] = f_s[k], w.torque[k] = m_s[k];
    s.ft_wrench = {w};
    return s;
  }

  whole_body_plan_t plan() const {
    whole_body_plan_t p{};
    p.request_id = 7;
    p.status = whole_body_plan_t::OK;
    contact_t c{};
    c.end_effector = "l_sole", c.label = "L1", c.type = contact_t::UNILATERAL, c.friction = 0.7;
    c.frame = convert::to_msg(pose("l_sole"));
    c.rect_min[0] = -0.1, c.rect_min[1] = -0.05, c.rect_max[0] = 0.1, c.rect_max[1] = 0.05;
    contact_set_t set{};
    set.num_contacts = 1, set.contacts = {c};
    p.sequence.num_sets = 1, p.sequence.sets = {set};
    for (double t : {0.0, 2.0}) {
      whole_body_waypoint_t w{};
      w.time = t, w.contact_set = 0, w.num_wrenches = 1;
      wrench_t f{};
      f.force[2] = t == 0 ? 400 : 600;
      // 10 % of it tangential, the centre of pressure at (10, 20) mm
      f.force[0] = 0.1 * f.force[2], f.torque[1] = -0.01 * f.force[2], f.torque[0] = 0.02 * f.force[2];
      w.wrenches = {f};
      p.waypoints.push_back(w);
    }
    p.num_waypoints = 2;
    return p;
  }

  static controller_status_t following(double plan_time, bool loaded) {
    controller_status_t s{};
    s.mode = controller_status_t::FOLLOWING, s.plan_request_id = 7, s.plan_time = plan_time, s.contact_set = 0;
    s.num_contacts = 1, s.contact_end_effector = {"l_sole"};
    s.contact_role = {controller_status_t::ROLE_BALANCING}, s.contact_load_scale = {loaded ? 1.0 : 0.5};
    return s;
  }
};

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST(ContactReport, TheSensorWrenchComesBackInTheSoleAsForcesConeUseAndCentreOfPressure) {
  Fixture fx;
  ContactReport r(fx.model);
  r.on_plan(fx.plan());
  r.on_status(1.0, Fixture::following(0.5, true));
  // 50 N tangential on 500 N normal at the sole point (20, -10) mm
  r.on_state(1.0, fx.state_with(Vec3(30, 40, 500), Vec3(0.02, -0.01, 0)), fx.data);
  const std::string dir = ::testing::TempDir() + "/contact_report";
  std::filesystem::create_directories(dir);
  const std::vector<std::string> pngs = r.write(dir);
  EXPECT_EQ(pngs.size(), 6u);
  const auto rows = read_csv(dir + "/contacts.csv");
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[0].size(), 11u);
  EXPECT_EQ(rows[0][1], "l_sole_fn");
  const auto& v = rows[1];
  // the report prints 6 significant digits
  EXPECT_NEAR(std::stod(v[1]), 500, 1e-3);
  EXPECT_NEAR(std::stod(v[2]), 50, 1e-4);
  EXPECT_NEAR(std::stod(v[3]), 50 / (0.7 * 500), 1e-6);
  EXPECT_NEAR(std::stod(v[4]), 0.02, 1e-7);
  EXPECT_NEAR(std::stod(v[5]), -0.01, 1e-7);
  EXPECT_NEAR(std::stod(v[6]), 450, 1e-3) << "the plan's wrench a quarter of the way from 400 to 600 N";
  EXPECT_NEAR(std::stod(v[7]), 45, 1e-4);
  EXPECT_NEAR(std::stod(v[8]), 0.01, 1e-7) << "the plan's centre of pressure";
  EXPECT_NEAR(std::stod(v[9]), 0.02, 1e-7);
  EXPECT_EQ(std::stod(v[10]), 0.0) << "just loaded: no slide yet";
}

TEST(ContactReport, ALoadedSoleThatMovesHasSlidAndABandPerPhase) {
  Fixture fx;
  ContactReport r(fx.model);
  r.on_plan(fx.plan());
  const robot_state_t s = fx.state_with(Vec3(0, 0, 700), Vec3::Zero());
  r.on_status(1.0, Fixture::following(0.0, true));
  r.on_state(1.0, s, fx.data);
  // the whole robot 4 mm along y: the loaded sole slid by 4 mm
  fx.config.base_position.y() += 0.004;
  forward_kinematics(fx.model, fx.data, fx.config);
  r.on_status(2.0, Fixture::following(1.0, true));
  r.on_state(2.0, s, fx.data);
  EXPECT_NEAR(r.max_slide(), 0.004, 1e-12);
  // unloaded, it may move: a new anchor when it is loaded again
  r.on_status(3.0, Fixture::following(1.5, false));
  fx.config.base_position.y() += 0.05;
  forward_kinematics(fx.model, fx.data, fx.config);
  r.on_state(3.0, s, fx.data);
  r.on_status(4.0, Fixture::following(1.9, true));
  r.on_state(4.0, s, fx.data);
  EXPECT_NEAR(r.max_slide(), 0.004, 1e-12);
  EXPECT_NE(r.summary().find("l_sole: slid at most 4.0 mm"), std::string::npos) << r.summary();
  const std::string dir = ::testing::TempDir() + "/contact_report_phases";
  std::filesystem::create_directories(dir);
  r.write(dir);
  std::ifstream gp(dir + "/phases.gp");
  std::string all((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("rect from 1, graph 0 to 4, graph 1"), std::string::npos) << all;
  EXPECT_NE(r.phase_legend().find(">L1</span>"), std::string::npos) << r.phase_legend();
}

}  // namespace
}  // namespace mc::report
