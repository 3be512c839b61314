// Scoring a segmentation against ground truth with Hoover et al.'s metric (Hoover, Jean-Baptiste,
// Jiang et al., "An experimental comparison of range image segmentation algorithms", PAMI 1996):
// at a tolerance T, a ground-truth region G and a machine region M are a correct detection when
// each overlaps the other by at least T of its pixels; G is over-segmented into M_1..M_k (k >= 2)
// when each M_i lies in G by at least T and together they cover T of G; M is an
// under-segmentation of G_1..G_k symmetrically; a ground-truth region in none of these is
// missed, a machine region in none is noise.
#pragma once

#include <cstdint>
#include <vector>

#include "mc/perception/image.hpp"

namespace mc {

struct HooverScore {
  int ground_truth = 0;  // regions scored
  int machine = 0;
  int correct = 0, over = 0, under = 0, missed = 0, noise = 0;
  std::vector<int> correct_pairs;  // per ground-truth region: the machine label of its correct detection or -1
};

// `truth` and `machine` label images (same size); `truth_regions` and `machine_regions` list
// the labels scored (others count only as overlap with nothing). Pixels where `mask` is 0 are
// ignored (no return, say); an empty mask keeps every pixel.
HooverScore hoover_score(const Image<int32_t>& truth, const std::vector<int32_t>& truth_regions,
                         const Image<int32_t>& machine, const std::vector<int32_t>& machine_regions,
                         const Image<uint8_t>& mask, double tolerance = 0.8);

}  // namespace mc
