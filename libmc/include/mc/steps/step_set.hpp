// The steps a foot can take relative to the other, stance foot (Sec. III-A): candidates of the
// capability map, discretised in x, y, z and yaw. A candidate is the swing sole's pose in the
// stance sole's frame (x forward, y left, z up, yaw about z) for a LEFT swing foot; the right
// foot's are their mirror images (y and yaw negated). The search (footstep_search.hpp) reads
// them grouped by their horizontal part, each with the range of heights it reaches.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mc {

enum class Foot : int8_t { kLeft = 0, kRight = 1 };
inline Foot other(Foot f) {
  return f == Foot::kLeft ? Foot::kRight : Foot::kLeft;
}

struct StepCandidate {
  double dx = 0, dy = 0, dz = 0;  // [m] swing sole in the stance sole's frame (left swing foot)
  double dyaw = 0;                // [rad]
};

// Candidates that share (dx, dy, dyaw): the heights they reach, as [dz_min, dz_max] on the
// z grid (the capability map's columns are contiguous in z; a gap splits a column in two).
struct StepColumn {
  double dx = 0, dy = 0, dyaw = 0;
  double dz_min = 0, dz_max = 0;
  double cos_dyaw = 1, sin_dyaw = 0;  // of dyaw, for the search's per-column headings
};

class StepSet {
 public:
  StepSet() = default;
  // `z_resolution`: the grid's z step; candidates of one column closer than 1.5 steps in z are
  // one range.
  StepSet(const std::vector<StepCandidate>& left_swing, double z_resolution);

  size_t candidates() const { return count_; }
  double z_resolution() const { return z_resolution_; }
  // The columns of `swing` (the right foot's mirrored), in a fixed order.
  const std::vector<StepColumn>& columns(Foot swing) const { return swing == Foot::kLeft ? left_ : right_; }
  // The largest horizontal reach of a step [m] (for the search's heuristic bound).
  double reach() const { return reach_; }
  double min_dz() const { return min_dz_; }  // [m] the lowest and highest step
  double max_dz() const { return max_dz_; }
  std::string check() const;  // "" when usable

 private:
  std::vector<StepColumn> left_, right_;
  size_t count_ = 0;
  double z_resolution_ = 0.025, reach_ = 0, min_dz_ = 0, max_dz_ = 0;
};

}  // namespace mc
