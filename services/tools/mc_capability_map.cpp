// mc_capability_map URDF OPTIONS OUT [--threads N] [--sample N] [--key]: builds the capability map of
// Sec. III-A for the robot of URDF with the soles, constraints and grid of OPTIONS (a robot's
// capability.yaml, e.g. config/robots/toro/capability.yaml) and writes OUT, keyed by
// ROBOT_MODEL's content hash of URDF and the options. --sample N validates one line of
// candidates in N only and prints the estimated full build time. --key prints the key and the
// model hash a map of URDF and OPTIONS must have, and builds nothing.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "capability_config.hpp"
#include "mc/model/urdf_loader.hpp"
#include "model_file.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: mc_capability_map URDF OPTIONS.yaml OUT [--threads N] [--sample N]\n");
    return 2;
  }
  const std::string urdf = argv[1], options = argv[2], out = argv[3];
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), sample = 0;
  bool key_only = false;
  for (int i = 4; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--key") {
      key_only = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) return std::fprintf(stderr, "mc_capability_map: %s needs a value\n", flag.c_str()), 2;
    if (flag == "--threads")
      threads = std::atoi(argv[i + 1]);
    else if (flag == "--sample")
      sample = std::atoi(argv[i + 1]);
    else
      return std::fprintf(stderr, "mc_capability_map: unknown option %s\n", flag.c_str()), 2;
  }
  if (threads < 1 || sample < 0) return std::fprintf(stderr, "mc_capability_map: --threads >= 1, --sample >= 0\n"), 2;
  try {
    const mc::Model model = mc::load_urdf_file(urdf);
    const mc::CapabilityConfig cfg = mc::load_capability_config(options);
    const size_t all = cfg.grid.candidates().size();
    const std::string hash = mc::read_robot_model(urdf).content_hash;
    if (key_only) {
      std::printf("%s %s\n", cfg.options.key(hash, cfg.grid).c_str(), hash.c_str());
      return 0;
    }
    const mc::CapabilityMap map = mc::build_capability_map(model, sample > 0 ? "sample" : hash, cfg.options, cfg.grid,
                                                           threads, static_cast<size_t>(std::max(1, sample)));
    if (sample > 0) {
      std::printf(
          "mc_capability_map: %zu of %lld sampled candidates reachable (one line in %d), %.2f ms each on %d "
          "threads; the full grid of %zu would take %.0f s\n",
          map.reachable.size(), static_cast<long long>(map.validated), sample, 1e3 * map.build_seconds / map.validated,
          threads, all, map.build_seconds / map.validated * all);
      return 0;
    }
    map.save(out);
    std::printf("mc_capability_map: %zu of %lld candidates reachable (the paper's TORO map: 42716) -> %s\n",
                map.reachable.size(), static_cast<long long>(map.validated), out.c_str());
    std::printf("BENCH capability_map_build %.1f s\n", map.build_seconds);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc_capability_map: %s\n", e.what());
    return 1;
  }
}
