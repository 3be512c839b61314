// Sec. III-A: the capability map of the robot's steps. The swing sole's workspace relative to
// the stance sole is discretised (0.025 m in x, y and z; 18 headings over 150 degrees in front of
// the foot) and each candidate validated by the multi-contact planner's own stance IK
// (hierarchical_ik.hpp) with every constraint of Sec. V-A on: a double-support stance with the
// soles at that relative pose (joint and torque limits, self-collision, quasi-static
// stability), and the same soles with the CoM over the new foot alone (the weight can move onto
// it). The map is keyed by the robot model's hash and the options, so that a changed model or
// option makes it stale.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mc/model/model.hpp"
#include "mc/stance/hierarchical_ik.hpp"
#include "mc/steps/step_set.hpp"

namespace mc {

struct CapabilityGrid {
  double resolution = 0.025;  // [m] in x, y and z
  double x_min = -0.2, x_max = 0.45;
  double y_min = 0.1, y_max = 0.45;  // left swing foot: to the left of the stance foot
  double z_min = -0.2, z_max = 0.2;
  int headings = 18;
  double heading_span = 150.0 * 3.14159265358979323846 / 180;  // [rad], centred on straight ahead
  std::vector<StepCandidate> candidates() const;
  std::string check() const;
};

struct CapabilityOptions {
  CapabilityOptions() { stance.max_restarts = 1; }
  std::string stance_sole = "r_sole", swing_sole = "l_sole";  // frames of the URDF
  // The planner's constraints (Sec. V-A). One restart: a reachable step converges in a few
  // iterations (about 2 ms for both stances on TORO); an unreachable one spends every restart
  // (0.25-1.7 s with the planner's 8), and a step the IK finds only after many restarts is not
  // one to plan with.
  StanceOptions stance;
  Contact sole_contact;  // friction, CoP rectangle and minimum normal force of a sole
  std::string key(const std::string& model_hash, const CapabilityGrid& grid) const;
};

struct CandidateVerdict {
  bool reachable = false;
  std::string reason;  // which stance failed and why, when not reachable
  // When reachable: the stance with the CoM over the stance foot (the swing sole placed) and the
  // one with it over the new foot, the warm start of a neighbouring candidate.
  ComConfiguration over_stance_foot, over_new_foot;
  int iterations = 0;  // of the stance IK, over both stances and every restart
};

// One validator per thread (it owns a stance solver and a self-collision checker).
class CapabilityValidator {
 public:
  CapabilityValidator(const Model& model, CapabilityOptions options);
  ~CapabilityValidator();
  // From a standing start between the soles (options.stance.max_restarts restarts), or, given
  // `neighbour` (a reachable candidate one grid step away), from its two stances without
  // restarts: a stance next to a valid one is reached from it in a few iterations, and one that
  // is not is at the edge of the workspace, where random restarts are not what finds it.
  CandidateVerdict validate(const StepCandidate& c, const CandidateVerdict* neighbour = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CapabilityMap {
  std::string key;         // CapabilityOptions::key of what it was built from
  std::string model_hash;  // content hash of the robot model (ROBOT_MODEL's) it was built for
  CapabilityGrid grid;
  std::vector<StepCandidate> reachable;  // left swing foot relative to the right stance foot
  int64_t validated = 0;                 // candidates tried
  double build_seconds = 0;              // how long the build took, on `threads` threads
  int threads = 0;
  void save(const std::string& path) const;
  static CapabilityMap load(const std::string& path);  // errors name the file and the line
  StepSet steps() const { return StepSet(reachable, grid.resolution); }
};

// Validates every candidate of `grid` on `threads` threads (each its own validator). Lines of
// candidates along x (one per y, z and heading) are the work items: a line starts at the
// candidate nearest dx = 0 from a standing start and sweeps outwards both ways, each candidate
// warm-started from the last reachable one on its side. The result does not depend on the
// number of threads. With `line_stride` > 1 every line_stride-th line only (`validated` counts
// them): a sample of the build's time and yield.
CapabilityMap build_capability_map(const Model& model, const std::string& model_hash, const CapabilityOptions& options,
                                   const CapabilityGrid& grid, int threads, size_t line_stride = 1);

}  // namespace mc
