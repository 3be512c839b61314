#include "mc/perception/segmentation_metrics.hpp"

#include <map>
#include <stdexcept>

namespace mc {

HooverScore hoover_score(const Image<int32_t>& truth, const std::vector<int32_t>& truth_regions,
                         const Image<int32_t>& machine, const std::vector<int32_t>& machine_regions,
                         const Image<uint8_t>& mask, double T) {
  if (truth.width != machine.width || truth.height != machine.height)
    throw std::invalid_argument("hoover_score: label images differ in size");
  if (!mask.data.empty() && mask.size() != truth.size()) throw std::invalid_argument("hoover_score: mask size");
  std::map<int32_t, int> gi, mi;
  for (size_t k = 0; k < truth_regions.size(); ++k) gi[truth_regions[k]] = static_cast<int>(k);
  for (size_t k = 0; k < machine_regions.size(); ++k) mi[machine_regions[k]] = static_cast<int>(k);
  const size_t ng = truth_regions.size(), nm = machine_regions.size();
  std::vector<double> gsize(ng, 0), msize(nm, 0);
  std::vector<std::vector<double>> overlap(ng, std::vector<double>(nm, 0));
  for (size_t i = 0; i < truth.size(); ++i) {
    if (!mask.data.empty() && !mask.data[i]) continue;
    const auto g = gi.find(truth.data[i]);
    const auto m = mi.find(machine.data[i]);
    const int a = g == gi.end() ? -1 : g->second, b = m == mi.end() ? -1 : m->second;
    if (a >= 0) ++gsize[a];
    if (b >= 0) ++msize[b];
    if (a >= 0 && b >= 0) ++overlap[a][b];
  }
  HooverScore s;
  s.ground_truth = static_cast<int>(ng);
  s.machine = static_cast<int>(nm);
  s.correct_pairs.assign(ng, -1);
  std::vector<char> g_used(ng, 0), m_used(nm, 0);
  // Correct detections.
  for (size_t a = 0; a < ng; ++a) {
    for (size_t b = 0; b < nm; ++b) {
      if (gsize[a] > 0 && msize[b] > 0 && overlap[a][b] >= T * gsize[a] && overlap[a][b] >= T * msize[b]) {
        ++s.correct;
        g_used[a] = m_used[b] = 1;
        s.correct_pairs[a] = machine_regions[b];
      }
    }
  }
  // Over-segmentations: machine regions mostly inside one ground-truth region, covering it.
  for (size_t a = 0; a < ng; ++a) {
    if (g_used[a] || gsize[a] == 0) continue;
    double covered = 0;
    std::vector<size_t> parts;
    for (size_t b = 0; b < nm; ++b)
      if (!m_used[b] && msize[b] > 0 && overlap[a][b] >= T * msize[b]) covered += overlap[a][b], parts.push_back(b);
    if (parts.size() >= 2 && covered >= T * gsize[a]) {
      ++s.over;
      g_used[a] = 1;
      for (size_t b : parts) m_used[b] = 1;
    }
  }
  // Under-segmentations: one machine region covering several ground-truth regions.
  for (size_t b = 0; b < nm; ++b) {
    if (m_used[b] || msize[b] == 0) continue;
    double covered = 0;
    std::vector<size_t> parts;
    for (size_t a = 0; a < ng; ++a)
      if (!g_used[a] && gsize[a] > 0 && overlap[a][b] >= T * gsize[a]) covered += overlap[a][b], parts.push_back(a);
    if (parts.size() >= 2 && covered >= T * msize[b]) {
      ++s.under;
      m_used[b] = 1;
      for (size_t a : parts) g_used[a] = 1;
    }
  }
  for (size_t a = 0; a < ng; ++a) s.missed += !g_used[a];
  for (size_t b = 0; b < nm; ++b) s.noise += !m_used[b];
  return s;
}

}  // namespace mc
