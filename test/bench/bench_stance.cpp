// Stance IK (Sec. V-B) over 200 random reachable stances on the paper's stairs: feet on the
// ground or a step (the second foot on the same or the next surface), randomly shifted and
// turned, half of them with the left hand on the rail; every constraint of Sec. V-A on,
// collisions included. BENCH: median and p95 time, success rate; and the same stances with the
// force distribution's QP started cold at every evaluation (the warm start's effect).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/stance/hierarchical_ik.hpp"
#include "scene.hpp"

namespace {

struct Figures {
  double median = 0, p95 = 0, success = 0;
};

Figures run(bool warm_start) {
  using Clock = std::chrono::steady_clock;
  const mc::Model m = mc::load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  mc::Data d(m);
  mc::Configuration c = mc::Configuration::neutral(m);
  for (const char* side : {"l_", "r_"}) {
    c.q[m.joint(std::string(side) + "hip_pitch")] = -0.15;
    c.q[m.joint(std::string(side) + "knee")] = 0.3;
    c.q[m.joint(std::string(side) + "ankle_pitch")] = -0.15;
  }
  mc::forward_kinematics(m, d, c);
  c.base_position.z() = -mc::frame_pose(m, d, m.frame("l_sole")).p.z();

  // surfaces of config/scenes/stairs_paper.yaml: where a foot stands (x) and their top (z)
  const double surface_x[] = {0.03, 0.36, 0.58, 0.80}, surface_z[] = {0.0, 0.05, 0.10, 0.15};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  mc::StanceOptions o;
  o.singular_joints = {"l_knee", "r_knee"};
  o.force.warm_start = warm_start;
  mc::StanceSolver solver(m, o);
  std::vector<mc::Obstacle> obstacles;
  for (const auto& sh : mc::load_scene(std::string(MC_CONFIG_DIR) + "/scenes/stairs_paper.yaml").shapes) {
    mc::Obstacle ob;
    ob.name = sh.name, ob.pose = sh.pose, ob.size = sh.size;
    ob.type = sh.type == mc::SceneShape::Type::kBox ? mc::Obstacle::Type::kBox : mc::Obstacle::Type::kCylinder;
    obstacles.push_back(ob);
  }
  mc::CollisionChecker checker(m, obstacles, mc::Configuration::neutral(m));
  solver.set_collision_checker(&checker);  // self and environment collisions included
  std::vector<double> ms;
  int ok = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const int a = static_cast<int>(rng() % 3), b = a + static_cast<int>(rng() % 2);
    const bool left_ahead = rng() % 2;
    auto make = [&](const char* ee, int s, double y) {
      mc::Contact k;
      k.end_effector = ee;
      // a tread is only 0.02 m deeper than the foot: on a step the foot may move +-4 mm along
      // it and turn +-0.02 rad, or it would hit the next riser (unreachable, not a stance)
      const double dx = s == 0 ? 0.03 : 0.004, yaw = s == 0 ? 0.1 : 0.02;
      k.pose.p = mc::Vec3(surface_x[s] + dx * u(rng), y + 0.02 * u(rng), surface_z[s]);
      k.pose.R = Eigen::AngleAxisd(yaw * u(rng), mc::Vec3::UnitZ()).toRotationMatrix();
      k.friction = 0.7, k.torsional_friction = 0.02, k.min_normal_force = 10;
      return k;
    };
    std::vector<mc::Contact> contacts = {make("l_sole", left_ahead ? b : a, 0.095),
                                         make("r_sole", left_ahead ? a : b, -0.095)};
    if (i % 2) {
      mc::Contact h;
      h.end_effector = "l_grasp", h.type = mc::Contact::Type::kBilateral;
      h.pose.p = mc::Vec3(0.5 * (contacts[0].pose.p.x() + contacts[1].pose.p.x()) + 0.1 * u(rng), 0.75, 1.2);
      contacts.push_back(h);
    }
    const mc::ComConfiguration y0 = mc::to_com_configuration(m, d, c);
    const auto t0 = Clock::now();
    const mc::StanceResult r = solver.solve(contacts, y0);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    ok += r.ok();
    if (!r.ok() && std::getenv("MC_BENCH_VERBOSE"))
      std::fprintf(stderr, "%d: %s (restarts %d)\n", i, r.message.c_str(), r.restarts);
  }
  std::sort(ms.begin(), ms.end());
  return {ms[n / 2], ms[n * 95 / 100], 100.0 * ok / n};
}

}  // namespace

int main() {
  const Figures warm = run(true), cold = run(false);
  std::printf("BENCH stance_ik_stairs_median %.3f ms\n", warm.median);
  std::printf("BENCH stance_ik_stairs_p95 %.3f ms\n", warm.p95);
  std::printf("BENCH stance_ik_stairs_success %.1f %%\n", warm.success);
  std::printf("BENCH stance_ik_stairs_median_cold_qp %.3f ms\n", cold.median);
  std::printf("BENCH stance_ik_stairs_success_cold_qp %.1f %%\n", cold.success);
  std::printf("BENCH stance_ik_qp_warm_start_speedup %.2f x\n", cold.median / warm.median);
  return 0;
}
