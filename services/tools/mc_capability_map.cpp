// mc_capability_map URDF OUT [--threads N] [--sample N]: builds the capability map of Sec. III-A
// for the robot of URDF (TORO's soles and constraints: see CapabilityOptions in
// libmc/include/mc/steps/capability_map.hpp) and writes OUT with ROBOT_MODEL's content hash of it.
// --sample N validates one line of candidates in N only and prints the estimated full build time.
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
    if (sample > 0) {  // every sample-th line of candidates along x
      const mc::CapabilityMap part =
          mc::build_capability_map(model, "sample", o, grid, threads, static_cast<size_t>(sample));
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf(
          "mc_capability_map: %zu of %lld sampled candidates reachable (one line in %d), %.2f ms each on %d "
          "threads; the full grid of %zu would take %.0f s\n",
          part.reachable.size(), static_cast<long long>(part.validated), sample, 1e3 * s / part.validated, threads,
          all.size(), s / part.validated * all.size());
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
