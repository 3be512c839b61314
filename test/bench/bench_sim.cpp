// bullet_sim's physics: TORO standing in the paper's stairs scene at 1 kHz with contacts,
// held by a joint PD plus libmc's quasi-static torques. Prints BENCH lines: real-time
// factor, step time p50/p99, and the time to load the model and the scene.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "mc/force/force_distribution.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "sim_world.hpp"

int main() {
  using Clock = std::chrono::steady_clock;
  const std::string dir = MC_CONFIG_DIR;
  const auto t0 = Clock::now();
  const mc::Model model = mc::load_urdf_file(dir + "/robots/toro/toro.urdf");
  const mc::Scene scene = mc::load_scene(dir + "/scenes/stairs_paper.yaml");
  mc::SimWorld sim(model, scene, mc::SimConfig{});
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

  const mc::Configuration c = sim.state().config;
  mc::Data d(model);
  mc::forward_kinematics(model, d, c);
  mc::com_jacobian(model, d);
  mc::ForceDistribution fd;
  std::vector<mc::Contact> feet(2);
  feet[0].end_effector = "l_sole", feet[1].end_effector = "r_sole";
  fd.set_contacts(model, d, feet);
  const Eigen::VectorXd tau_static = fd.quasi_static().tau;
  Eigen::VectorXd kp(model.nq()), kd(model.nq());
  for (int j = 0; j < model.nq(); ++j)
    kp[j] = 8 * model.joints[j].effort_limit, kd[j] = 0.1 * model.joints[j].effort_limit;

  // Five runs of 10 s simulated from the same state: the median real-time factor (this VM's
  // wall clock varies by tens of percent between runs), the step-time percentiles of all.
  const int steps = 10000, runs = 5;
  std::vector<double> us, factors;
  us.reserve(steps * runs);
  long iterations = 0;
  for (int run = 0; run < runs; ++run) {
    sim.reset();
    const auto start = Clock::now();
    for (int i = 0; i < steps; ++i) {
      const auto a = Clock::now();
      const mc::SimState s = sim.state();
      sim.set_joint_torques(tau_static + kp.cwiseProduct(c.q - s.config.q) - kd.cwiseProduct(s.nu.tail(model.nq())));
      sim.step();
      iterations += sim.solver_iterations_used();
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
    }
    factors.push_back(sim.time() / std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(us.begin(), us.end());
  std::sort(factors.begin(), factors.end());
  std::printf("BENCH sim_stairs_realtime_factor %.2f x\n", factors[runs / 2]);
  std::printf("BENCH sim_stairs_realtime_factor_best %.2f x\n", factors.back());
  std::printf("BENCH sim_stairs_step_p50 %.2f us\n", us[us.size() / 2]);
  std::printf("BENCH sim_stairs_step_p99 %.2f us\n", us[us.size() * 99 / 100]);
  std::printf("BENCH sim_stairs_solver_iterations_mean %.1f 1\n", double(iterations) / (steps * runs));
  std::printf("BENCH sim_load_model_and_scene %.2f ms\n", load_ms);
  std::printf("BENCH sim_stairs_contacts %zu 1\n", sim.contacts().size());
  return 0;
}
