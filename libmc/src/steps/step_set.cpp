#include "mc/steps/step_set.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

namespace mc {

StepSet::StepSet(const std::vector<StepCandidate>& left_swing, double z_resolution)
    : count_(left_swing.size()), z_resolution_(z_resolution) {
  // Group by (dx, dy, dyaw) on the grid, then split each column's sorted heights at gaps.
  auto key = [&](const StepCandidate& c) {
    return std::make_tuple(std::llround(c.dx / z_resolution * 4), std::llround(c.dy / z_resolution * 4),
                           std::llround(c.dyaw * 1e4));
  };
  std::map<std::tuple<long long, long long, long long>, std::vector<const StepCandidate*>> groups;
  for (const StepCandidate& c : left_swing) groups[key(c)].push_back(&c);
  for (auto& [k, members] : groups) {
    std::sort(members.begin(), members.end(),
              [](const StepCandidate* a, const StepCandidate* b) { return a->dz < b->dz; });
    StepColumn col{members[0]->dx, members[0]->dy, members[0]->dyaw, members[0]->dz, members[0]->dz};
    for (size_t i = 1; i < members.size(); ++i) {
      if (members[i]->dz - col.dz_max > 1.5 * z_resolution) {
        left_.push_back(col);
        col.dz_min = members[i]->dz;
      }
      col.dz_max = members[i]->dz;
    }
    left_.push_back(col);
  }
  min_dz_ = left_.empty() ? 0 : left_[0].dz_min, max_dz_ = left_.empty() ? 0 : left_[0].dz_max;
  for (StepColumn& c : left_) c.cos_dyaw = std::cos(c.dyaw), c.sin_dyaw = std::sin(c.dyaw);
  for (const StepColumn& c : left_) {
    right_.push_back({c.dx, -c.dy, -c.dyaw, c.dz_min, c.dz_max, c.cos_dyaw, -c.sin_dyaw});
    reach_ = std::max(reach_, std::hypot(c.dx, c.dy));
    min_dz_ = std::min(min_dz_, c.dz_min), max_dz_ = std::max(max_dz_, c.dz_max);
  }
}

std::string StepSet::check() const {
  std::ostringstream e;
  if (left_.empty())
    e << "no step candidates";
  else if (!(z_resolution_ > 0))
    e << "z resolution must be > 0";
  return e.str();
}

}  // namespace mc
