// The balancing controller (Sec. VI) in the closed loop with the simulation. BENCH: compute
// time per 1 kHz tick (p50, p99) in double support, and the largest push impulse at the hip
// survived in double support (bisection on the force of a 0.1 s push, from the front).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "closed_loop_fixture.hpp"

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

bool survives(double force, double duration) {
  mc::testing::ClosedLoop loop("flat");
  loop.hold_current_stance();
  if (!loop.run(200)) return false;
  loop.sim.push(0, mc::Vec3(force, 0, 0), mc::Vec3::Zero(), duration);
  return loop.run(3000);
}

}  // namespace

int main() {
  mc::testing::ClosedLoop loop("flat");
  loop.hold_current_stance();
  std::vector<double> us;
  for (int i = 0; i < 5000; ++i) {
    if (i == 1000) loop.sim.push(0, mc::Vec3(40, 0, 0), mc::Vec3::Zero(), 0.25);
    const mc::SimState s = loop.sim.state();
    const auto t0 = std::chrono::steady_clock::now();
    const mc::BalanceOutput& out = loop.controller.compute(s.config, s.nu, loop.reference);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    loop.sim.set_joint_torques(out.tau);
    loop.sim.step();
  }
  std::printf("BENCH control_tick_double_support_p50 %.2f us\n", percentile(us, 0.5));
  std::printf("BENCH control_tick_double_support_p99 %.2f us\n", percentile(us, 0.99));
  std::fflush(stdout);
  const double duration = 0.1;
  double lo = 0, hi = 2000;  // [N]
  for (int k = 0; k < 10; ++k) {
    const double mid = 0.5 * (lo + hi);
    (survives(mid, duration) ? lo : hi) = mid;
  }
  std::printf("BENCH control_push_impulse_double_support_front %.1f N s\n", lo * duration);
  return 0;
}
