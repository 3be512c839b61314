// mc_capability_map URDF OUT [--threads N] [--sample N]: builds the capability map of Sec. III-A
// for the robot of URDF (TORO's soles and constraints: see CapabilityOptions in
// libmc/include/mc/steps/capability_map.hpp) and writes OUT with ROBOT_MODEL's content hash of it.
// --sample N validates N evenly spread candidates only and prints the estimated full build time.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "mc/model/urdf_loader.hpp"
#include "mc/steps/capability_map.hpp"
#include "model_file.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: mc_capability_map URDF OUT [--threads N] [--sample N]\n");
    return 2;
  }
  const std::string urdf = argv[1], out = argv[2];
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), sample = 0;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--threads")
      threads = std::atoi(argv[i + 1]);
    else if (flag == "--sample")
      sample = std::atoi(argv[i + 1]);
    else
      return std::fprintf(stderr, "mc_capability_map: unknown option %s\n", flag.c_str()), 2;
  }
  try {
    const mc::Model model = mc::load_urdf_file(urdf);
    mc::CapabilityOptions o;
    o.stance.singular_joints = {"l_knee", "r_knee"};
    o.sole_contact.friction = 0.7, o.sole_contact.torsional_friction = 0.02, o.sole_contact.min_normal_force = 10;
    o.sole_contact.rect_min = {-0.09, -0.045}, o.sole_contact.rect_max = {0.09, 0.045};
    const mc::CapabilityGrid grid;
    const auto all = grid.candidates();
    const auto t0 = std::chrono::steady_clock::now();
    if (sample > 0) {
      mc::CapabilityValidator v(model, o);
      int ok = 0;
      const size_t stride = std::max<size_t>(1, all.size() / static_cast<size_t>(sample));
      int n = 0;
      for (size_t i = 0; i < all.size() && n < sample; i += stride, ++n) ok += v.validate(all[i]).reachable;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf(
          "mc_capability_map: %d of %d sampled candidates reachable, %.1f ms each; the full grid of %zu would "
          "take %.0f s on %d threads\n",
          ok, n, 1e3 * s / n, all.size(), s / n * all.size() / threads, threads);
      return 0;
    }
    const mc::CapabilityMap map =
        mc::build_capability_map(model, mc::read_robot_model(urdf).content_hash, o, grid, threads);
    map.save(out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("mc_capability_map: %zu of %lld candidates reachable (the paper's TORO map: 42716) -> %s\n",
                map.reachable.size(), static_cast<long long>(map.validated), out.c_str());
    std::printf("BENCH capability_map_build %.1f s\n", s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc_capability_map: %s\n", e.what());
    return 1;
  }
}
