// Footstep planning (Sec. III). BENCH step_validations_per_ms: has_support() of Alg. 2, the
// candidate steps of a paper-sized step set (0.025 m in x, y, z, 18 headings over 150 degrees,
// 83 538 candidates in 4914 columns) placed from 200 stance soles on a field of stepping stones
// of varying height; the share that find support is printed and must be neither 0 nor 1. One
// validation is one has_support() call: a column of the step set, all its heights at once.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "mc/steps/step_set.hpp"
#include "mc/steps/support_index.hpp"

int main() {
  using Clock = std::chrono::steady_clock;
  std::vector<mc::StepCandidate> c;
  for (double dx = -0.1; dx <= 0.4 + 1e-9; dx += 0.025)
    for (double dy = 0.1; dy <= 0.4 + 1e-9; dy += 0.025)
      for (double dz = -0.2; dz <= 0.2 + 1e-9; dz += 0.025)
        for (int k = 0; k < 18; ++k) c.push_back({dx, dy, dz, (-75.0 + 150.0 * k / 17) * M_PI / 180});
  const mc::StepSet steps(c, 0.025);
  // A 6 m x 4 m field of 0.3 m stones with 0.1 m gaps, heights 0-0.12 m.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> height(0.0, 0.12);
  std::vector<mc::StepSurface> stones;
  int64_t id = 0;
  for (double x = 0; x < 6; x += 0.4)
    for (double y = -2; y < 2; y += 0.4) {
      const double z = height(rng);
      mc::StepSurface s;
      s.id = ++id;
      s.polygon = {{x, y, z}, {x + 0.3, y, z}, {x + 0.3, y + 0.3, z}, {x, y + 0.3, z}};
      s.centroid = {x + 0.15, y + 0.15, z};
      stones.push_back(s);
    }
  const mc::SupportIndex map(stones, 0.3);
  mc::Footprint foot;
  foot.length = 0.18, foot.width = 0.09, foot.margin = 0.01;
  std::uniform_real_distribution<double> ux(0.5, 5.5), uy(-1.5, 1.5), uyaw(-0.5, 0.5);
  long validations = 0, supported = 0;
  double best_rate = 0;
  for (int round = 0; round < 5; ++round) {
    long n = 0, ok = 0;
    const auto t0 = Clock::now();
    for (int s = 0; s < 200; ++s) {
      const double x0 = ux(rng), y0 = uy(rng), yaw = uyaw(rng), z0 = height(rng);
      const double cs = std::cos(yaw), sn = std::sin(yaw);
      for (const mc::StepColumn& col : steps.columns(s % 2 ? mc::Foot::kLeft : mc::Foot::kRight)) {
        mc::Placement p;
        const double x = x0 + cs * col.dx - sn * col.dy, y = y0 + sn * col.dx + cs * col.dy;
        ok += map.has_support(x, y, yaw + col.dyaw, z0 + col.dz_min - 0.0125, z0 + col.dz_max + 0.0125, foot, p);
        ++n;
      }
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    best_rate = std::max(best_rate, n / ms);
    validations += n, supported += ok;
  }
  const double share = static_cast<double>(supported) / validations;
  if (share <= 0.01 || share >= 0.99) {
    std::fprintf(stderr, "bench_steps: %.1f %% of the candidates found support: a trivial problem\n", 100 * share);
    return 1;
  }
  std::printf("step set: %zu candidates, %zu columns; %.1f %% of the placements on a stone\n", steps.candidates(),
              steps.columns(mc::Foot::kLeft).size(), 100 * share);
  std::printf("BENCH step_validations_per_ms %.0f 1/ms\n", best_rate);
  return 0;
}
