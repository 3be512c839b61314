// The balancing controller (Sec. VI) in the closed loop with the simulation. BENCH: compute
// time per 1 kHz tick (p50, p99) in double support (and with the force QP started cold every
// tick: the warm start's effect), the capture-point bound of a push impulse for this robot
// (m omega d, omega = sqrt(g / z_CoM), d from the CoM's ground projection to the soles' front
// edge), and the largest push impulse at the hip
// survived (bisection on the force of a 0.1 s push along +x, forward) in double support on flat
// ground and in the three-contact stance at the foot of the paper's stairs (both feet, the left
// hand on the rail). Survived: no fall, and 3 s later the CoM back within 1 cm of its reference
// and every sole within 1 cm of where it stood.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>

#include "closed_loop_fixture.hpp"

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

bool recovered(mc::testing::ClosedLoop& loop, double force, double duration) {
  const mc::ContactSet before = loop.current_feet();
  loop.sim.push(0, mc::Vec3(force, 0, 0), mc::Vec3::Zero(), duration);
  if (!loop.run(3000)) return false;
  const mc::ContactSet after = loop.current_feet();
  for (size_t i = 0; i < before.size(); ++i)
    if ((after[i].pose.p - before[i].pose.p).norm() > 0.01) return false;
  return (loop.com() - loop.reference.com).norm() < 0.01;
}

bool survives_double_support(double force, double duration) {
  mc::testing::ClosedLoop loop("flat");
  loop.hold_current_stance();
  return loop.run(200) && recovered(loop, force, duration);
}

// `plan` brings the left hand onto the rail; its final stance is held when the push comes.
bool survives_three_contact(const mc::SequencePlan& plan, double force, double duration) {
  mc::testing::ClosedLoop loop("stairs_paper");
  const auto r = loop.follow(plan, 1.0);
  return !r.fell && r.failure.empty() && recovered(loop, force, duration);
}

double largest_push(const std::function<bool(double)>& survives) {
  double lo = 0, hi = 2000;  // [N]
  for (int k = 0; k < 10; ++k) {
    const double mid = 0.5 * (lo + hi);
    (survives(mid) ? lo : hi) = mid;
  }
  return lo;
}

// 5000 ticks in double support with a 40 N push at 1 s: compute time of each [us].
std::vector<double> tick_times(bool warm_start) {
  mc::testing::ClosedLoop loop("flat");
  mc::ForceDistributionOptions force;
  force.warm_start = warm_start;
  mc::BalanceController controller(loop.model, {}, force);
  loop.hold_current_stance();
  std::vector<double> us;
  for (int i = 0; i < 5000; ++i) {
    if (i == 1000) loop.sim.push(0, mc::Vec3(40, 0, 0), mc::Vec3::Zero(), 0.25);
    const mc::SimState s = loop.sim.state();
    const auto t0 = std::chrono::steady_clock::now();
    const mc::BalanceOutput& out = controller.compute(s.config, s.nu, loop.reference);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    loop.sim.set_joint_torques(out.tau);
    loop.sim.step();
  }
  return us;
}

// m omega d for a forward push in double support on flat ground, from the robot's own numbers.
double capture_point_bound() {
  mc::testing::ClosedLoop loop("flat");
  mc::Data d(loop.model);
  mc::forward_kinematics(loop.model, d, loop.sim.state().config);
  mc::center_of_mass(loop.model, d);
  const mc::Contact sole = mc::testing::sole_contact("l_sole", "L1");
  double front = -1e9, ground = 1e9;
  for (const char* ee : {"l_sole", "r_sole"}) {
    const mc::Pose X = mc::frame_pose(loop.model, d, loop.model.frame(ee));
    front = std::max(front, (X * mc::Vec3(sole.rect_max.x(), 0, 0)).x());
    ground = std::min(ground, X.p.z());
  }
  const double omega = std::sqrt(9.81 / (d.com.z() - ground));
  return loop.model.total_mass * omega * (front - d.com.x());
}

}  // namespace

int main() {
  const std::vector<double> warm = tick_times(true), cold = tick_times(false);
  std::printf("BENCH control_tick_double_support_p50 %.2f us\n", percentile(warm, 0.5));
  std::printf("BENCH control_tick_double_support_p99 %.2f us\n", percentile(warm, 0.99));
  std::printf("BENCH control_tick_double_support_p50_cold_qp %.2f us\n", percentile(cold, 0.5));
  std::printf("BENCH control_tick_qp_warm_start_speedup %.2f x\n", percentile(cold, 0.5) / percentile(warm, 0.5));
  std::printf("BENCH control_push_impulse_capture_point_bound %.1f N_s\n", capture_point_bound());
  std::fflush(stdout);
  const double duration = 0.1;
  const double f2 = largest_push([&](double f) { return survives_double_support(f, duration); });
  std::printf("BENCH control_push_impulse_double_support_forward %.1f N_s\n", f2 * duration);
  std::fflush(stdout);
  mc::testing::ClosedLoop stairs("stairs_paper");
  const mc::ContactSet feet = stairs.current_feet();
  mc::ContactSet with_hand = feet;
  with_hand.push_back(mc::testing::rail_contact("H1", 0.2));
  const mc::SequencePlan plan = stairs.plan({feet, with_hand}, mc::testing::stairs_obstacles());
  if (!plan.ok) {
    std::fprintf(stderr, "bench_control: no plan for the hand onto the rail: %s\n", plan.message.c_str());
    return 1;
  }
  const double f3 = largest_push([&](double f) { return survives_three_contact(plan, f, duration); });
  std::printf("BENCH control_push_impulse_three_contact_stairs_forward %.1f N_s\n", f3 * duration);
  return 0;
}
