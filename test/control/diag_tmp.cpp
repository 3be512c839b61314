#include <gtest/gtest.h>
#include <deque>
#include <random>
#include "closed_loop_fixture.hpp"
#include "mc/model/com_coordinates.hpp"
namespace mc {
TEST(Diag, Seed) {
  const int seed = std::atoi(std::getenv("SEED"));
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  std::uniform_real_distribution<double> vary(0.9, 1.1);
  const double friction = vary(rng), height = vary(rng);
  Scene scene = load_scene(std::string(MC_CONFIG_DIR) + "/scenes/stairs_paper.yaml");
  for (auto& s : scene.shapes) {
    s.friction *= friction;
    if (s.name.rfind("step_", 0) == 0) s.size.z() *= height, s.pose.p.z() *= height;
  }
  testing::ClosedLoop loop(scene);
  const ContactSet feet = loop.current_feet();
  std::vector<Contact> steps, hands;
  for (int i = 1; i <= 3; ++i)
    for (const bool left : {true, false}) {
      Contact c = testing::sole_contact(left ? "l_sole" : "r_sole", (left ? "L" : "R") + std::to_string(i + 1));
      c.pose.p = Vec3(0.36 + 0.22 * (i - 1), left ? 0.095 : -0.095, 0.05 * i * height);
      c.friction = 0.875 * 0.8 * friction;
      steps.push_back(c);
    }
  for (double x : {0.20, 0.64, 1.08}) hands.push_back(testing::rail_contact("H" + std::to_string(hands.size() + 1), x));
  CollisionChecker checker(loop.model, loop.obstacles(), Configuration::neutral(loop.model));
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  o.stance.seed = o.path.seed = static_cast<uint64_t>(seed);
  Data d(loop.model);
  const SequencePlan plan = plan_sequence(loop.model, &checker, build_contact_sequence(feet, steps, hands),
                                          to_com_configuration(loop.model, d, loop.sim.state().config), o);
  ASSERT_TRUE(plan.ok);
  PlanFollower follower(loop.model, plan);
  ForceDistributionOptions fo;
  if (std::getenv("NOTL")) fo.torque_limits = false;
  if (std::getenv("TW")) fo.tangential_weight = std::atof(std::getenv("TW"));
  if (std::getenv("MW")) fo.torque_weight = std::atof(std::getenv("MW"));
  BalanceGains gains;
  if (std::getenv("JS")) gains.joint_stiffness = std::atof(std::getenv("JS"));
  BalanceController ctrl(loop.model, gains, fo);
  std::vector<GraspEvent> events;
  std::deque<std::string> ring;
  std::map<std::string, Vec3> anchor;
  const double thresh = std::getenv("THRESH") ? std::atof(std::getenv("THRESH")) : 0.006;
  for (int i = 0; i < int(plan.duration / 0.001); ++i) {
    const auto& s = follower.tick(0.001, events);
    for (const auto& e : events) e.grasp ? loop.sim.grasp(e.end_effector, "handrail") : loop.sim.release(e.end_effector);
    const SimState st = loop.sim.state();
    const BalanceOutput& out = ctrl.compute(st.config, st.nu, s.reference);
    forward_kinematics(loop.model, d, st.config);
    std::map<std::string, Vec3> still;
    std::string slid;
    for (const auto& b : s.reference.balancing) {
      if (b.load_scale < 1.0) continue;
      const Vec3 p = frame_pose(loop.model, d, loop.model.frame(b.contact.end_effector)).p;
      auto it = anchor.find(b.contact.label);
      still[b.contact.label] = it == anchor.end() ? p : it->second;
      if ((p - still[b.contact.label]).norm() > thresh) slid = b.contact.label;
    }
    anchor = still;
    if (i % 10 == 0) {
      char buf[2048];
      int n = std::snprintf(buf, sizeof buf, "t %.2f ph %d |", follower.time(), s.phase);
      for (size_t k = 0; k < s.reference.balancing.size(); ++k) {
        const auto& b = s.reference.balancing[k];
        const auto& w = out.wrenches[k];
        const Pose X = frame_pose(loop.model, d, loop.model.frame(b.contact.end_effector));
        const auto& q = b.desired;
        if (b.contact.type == Contact::Type::kUnilateral)
          n += std::snprintf(buf + n, sizeof buf - n, " %s(%.2f) ft/fz %.2f fz %.0f (%.0f) cop %.3f %.3f (%.3f %.3f) mz %.1f p %.4f %.4f|", b.contact.label.c_str(), b.load_scale,
                         std::hypot(w[0], w[1]) / std::max(1.0, w[2]), w[2], q[2], -w[4] / std::max(1.0, w[2]), w[3] / std::max(1.0, w[2]), -q[4] / std::max(1.0, q[2]), q[3] / std::max(1.0, q[2]), w[5], X.p.x(), X.p.y());
        else
          n += std::snprintf(buf + n, sizeof buf - n, " %s(%.2f) f %.0f %.0f %.0f (%.0f %.0f %.0f) m %.1f %.1f %.1f (%.1f %.1f %.1f) p %.3f %.3f %.3f (%.3f %.3f %.3f)|", b.contact.label.c_str(), b.load_scale, w[0], w[1], w[2], q[0], q[1], q[2], w[3], w[4], w[5], q[3], q[4], q[5], X.p.x(), X.p.y(), X.p.z(), b.contact.pose.p.x(), b.contact.pose.p.y(), b.contact.pose.p.z());
      }
      {  // residual of the plan's wrenches in the controller's balance (hip coordinates)
        com_jacobian(loop.model, d);
        Vec6 sum = Vec6::Zero();
        Eigen::VectorXd tau_plan = Eigen::VectorXd::Zero(loop.model.nq()), tau_out = tau_plan;
        size_t bi = 0;
        for (const auto& b : s.reference.balancing) {
          Mat6X J(6, loop.model.nv());
          frame_jacobian(loop.model, d, loop.model.frame(b.contact.end_effector), Reference::kLocal, J);
          to_com_jacobian(d, J);
          const int dim = b.contact.dim();
          sum += J.topRows(dim).leftCols<6>().transpose() * b.desired.head(dim);
          tau_plan -= J.topRows(dim).rightCols(loop.model.nq()).transpose() * b.desired.head(dim);
          tau_out -= J.topRows(dim).rightCols(loop.model.nq()).transpose() * out.wrenches[bi++];
        }
        Vec6 g = Vec6::Zero();
        g.head<3>() = -loop.model.total_mass * loop.model.gravity;
        const Vec6 e = sum - g;
        const int js = loop.model.joint("l_shoulder_roll");
        n += std::snprintf(buf + n, sizeof buf - n, " TAUPLAN_SH %.1f contact part %.1f offset %.1f", tau_plan[js], tau_out[js], out.tau[js] - tau_out[js]);
        n += std::snprintf(buf + n, sizeof buf - n, " PLANRES %.1f %.1f %.1f %.1f %.1f %.1f |", e[0], e[1], e[2], e[3], e[4], e[5]);
      }
      for (int j = 0; j < loop.model.nq(); ++j) {
        const double lim = loop.model.joints[j].effort_limit;
        if (lim > 0 && std::abs(out.tau[j]) > 0.85 * lim)
          n += std::snprintf(buf + n, sizeof buf - n, " LIM %s %.1f/%.0f", loop.model.joints[j].name.c_str(), out.tau[j], lim);
      }
      std::snprintf(buf + n, sizeof buf - n, " interr %.4f comerr %.4f res %.2f hip %.3f %.3f %.3f Fc %.0f %.0f %.0f %.1f %.1f %.1f", out.max_interaction_error, out.com_error.norm(), out.qp_residual, out.hip_error[0], out.hip_error[1], out.hip_error[2], out.F_c[0], out.F_c[1], out.F_c[2], out.F_c[3], out.F_c[4], out.F_c[5]);
      ring.push_back(buf);
      if (ring.size() > 80) ring.pop_front();
    }
    if (std::getenv("RES") && out.qp_residual > std::atof(std::getenv("RES"))) slid = "residual";
    if (!slid.empty()) {
      std::printf("first slide of %s beyond %g at t %.3f\n", slid.c_str(), thresh, follower.time());
      for (auto& l : ring) std::printf("%s\n", l.c_str());
      return;
    }
    loop.sim.set_joint_torques(out.tau);
    loop.sim.step();
  }
}
}
