// bullet_sim's physics: TORO standing in the paper's stairs scene at 1 kHz with contacts,
// held by a joint PD plus libmc's quasi-static torques. Prints BENCH lines: real-time
// factor, step time p50/p99, and the time to load the model and the scene; the same standing
// with Bullet's own contact solver (contact_solver.hpp), and the ratio.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mc/force/force_distribution.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "sim_world.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// TORO standing under the PD and the quasi-static torques, run after run of 10 s simulated
// from the same state.
class Standing {
 public:
  Standing(const mc::Model& model, const mc::Scene& scene, const mc::SimConfig& config)
      : model_(model), sim_(model, scene, config), c_(sim_.state().config) {
    mc::Data d(model);
    mc::forward_kinematics(model, d, c_);
    mc::com_jacobian(model, d);
    mc::ForceDistribution fd;
    std::vector<mc::Contact> feet(2);
    feet[0].end_effector = "l_sole", feet[1].end_effector = "r_sole";
    fd.set_contacts(model, d, feet);
    tau_static_ = fd.quasi_static().tau;
    kp_.resize(model.nq()), kd_.resize(model.nq());
    for (int j = 0; j < model.nq(); ++j)
      kp_[j] = 8 * model.joints[j].effort_limit, kd_[j] = 0.1 * model.joints[j].effort_limit;
  }

  void run(int steps) {
    sim_.reset();
    const auto start = Clock::now();
    for (int i = 0; i < steps; ++i) {
      const auto a = Clock::now();
      const mc::SimState s = sim_.state();
      sim_.set_joint_torques(tau_static_ + kp_.cwiseProduct(c_.q - s.config.q) -
                             kd_.cwiseProduct(s.nu.tail(model_.nq())));
      sim_.step();
      iterations_ += sim_.solver_iterations_used();
      step_us_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
    }
    factors_.push_back(sim_.time() / std::chrono::duration<double>(Clock::now() - start).count());
    if (getenv("MC_BENCH_VERBOSE")) std::printf("run %.2f x\n", factors_.back());
  }

  double factor_median() { return sorted(factors_)[factors_.size() / 2]; }
  double factor_best() { return sorted(factors_).back(); }
  double step_percentile(int p) { return sorted(step_us_)[step_us_.size() * p / 100]; }
  double mean_iterations() const { return double(iterations_) / step_us_.size(); }
  size_t contacts() const { return sim_.contacts().size(); }

 private:
  static const std::vector<double>& sorted(std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v;
  }
  const mc::Model& model_;
  mc::SimWorld sim_;
  mc::Configuration c_;
  Eigen::VectorXd tau_static_, kp_, kd_;
  std::vector<double> step_us_, factors_;
  long iterations_ = 0;
};

}  // namespace

int main() {
  const std::string dir = MC_CONFIG_DIR;
  const auto t0 = Clock::now();
  const mc::Model model = mc::load_urdf_file(dir + "/robots/toro/toro.urdf");
  const mc::Scene scene = mc::load_scene(dir + "/scenes/stairs_paper.yaml");
  { mc::SimWorld loaded(model, scene, mc::SimConfig{}); }
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

  // Ours, and the same with Bullet building and solving the contacts itself (the same rows and
  // sweeps, contact_solver.hpp), run for run in turn: this VM's speed varies by tens of percent
  // from one run to the next. Median of nine runs, and the best.
  Standing ours(model, scene, mc::SimConfig{});
  mc::SimConfig bullet_solver;
  bullet_solver.link_space_contacts = false;
  Standing bullets(model, scene, bullet_solver);
  for (int run = 0; run < 9; ++run) {
    ours.run(10000);
    bullets.run(10000);
  }

  std::printf("BENCH sim_stairs_realtime_factor %.2f x\n", ours.factor_median());
  std::printf("BENCH sim_stairs_realtime_factor_best %.2f x\n", ours.factor_best());
  std::printf("BENCH sim_stairs_step_p50 %.2f us\n", ours.step_percentile(50));
  std::printf("BENCH sim_stairs_step_p99 %.2f us\n", ours.step_percentile(99));
  std::printf("BENCH sim_stairs_solver_iterations_mean %.1f 1\n", ours.mean_iterations());
  std::printf("BENCH sim_stairs_contacts %zu 1\n", ours.contacts());
  std::printf("BENCH sim_stairs_realtime_factor_bullet_solver %.2f x\n", bullets.factor_median());
  std::printf("BENCH sim_stairs_step_p50_bullet_solver %.2f us\n", bullets.step_percentile(50));
  std::printf("BENCH sim_stairs_link_space_contacts_speedup %.2f x\n", ours.factor_median() / bullets.factor_median());
  std::printf("BENCH sim_load_model_and_scene %.2f ms\n", load_ms);
  return 0;
}
