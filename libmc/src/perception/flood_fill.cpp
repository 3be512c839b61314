// Sec. II-A, step 4: Alg. 1, the flood fill on depth and normal differences with an open list,
// then the clusters of interest.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mc/perception/segmentation.hpp"

namespace mc {

namespace {

struct Thresholds {
  float cos_angle, depth_a, depth_b;
};

// Alg. 1's condition between pixels a[k] and b[k] for k < m: 1 when both have normals, their
// depths differ by at most a + b z^2 and their normals by at most the angular threshold.
void adjacency_row(const Thresholds& t, const float* __restrict za, const float* __restrict zb,
                   const float* __restrict nxa, const float* __restrict nxb, const float* __restrict nya,
                   const float* __restrict nyb, const float* __restrict nza, const float* __restrict nzb,
                   const uint8_t* __restrict va, const uint8_t* __restrict vb, int m, uint8_t* __restrict out) {
  for (int k = 0; k < m; ++k) {
    const float z = za[k];
    const bool depth_ok = std::fabs(z - zb[k]) <= t.depth_a + t.depth_b * z * z;               // depth threshold
    const bool angle_ok = nxa[k] * nxb[k] + nya[k] * nyb[k] + nza[k] * nzb[k] >= t.cos_angle;  // angular threshold
    out[k] = static_cast<uint8_t>(va[k] & vb[k] & static_cast<uint8_t>(depth_ok) & static_cast<uint8_t>(angle_ok));
  }
}

}  // namespace

int flood_fill_labels(const Image<float>& depth, const NormalImage& normals, const SegmentationParams& p,
                      Image<int32_t>& labels, std::vector<int>& counts, std::vector<Vec3>& mean_normals) {
  const int w = depth.width, h = depth.height;
  if (normals.valid.width != w || normals.valid.height != h)
    throw std::invalid_argument("flood fill: the depth and normal images differ in size");
  const size_t n = static_cast<size_t>(w) * h;
  labels.resize(w, h, 0);
  const float* z = depth.data.data();
  const float* nx = normals.nx.data.data();
  const float* ny = normals.ny.data.data();
  const float* nz = normals.nz.data.data();
  const uint8_t* valid = normals.valid.data.data();
  const float cos_angle = static_cast<float>(std::cos(p.flood_angle));
  const float da = static_cast<float>(p.flood_depth_a), db = static_cast<float>(p.flood_depth_b);

  // Alg. 1's adjacency condition between every pixel and its right (bit 0) and lower (bit 1)
  // neighbour, row by row in a vectorised pass; the fill then reads only these bits. The last
  // column has no right link and the last row no lower link.
  thread_local std::vector<uint8_t> link, down;
  link.assign(n, 0);
  down.resize(w);
  const Thresholds t{cos_angle, da, db};
  for (int v = 0; v < h; ++v) {
    const size_t row = static_cast<size_t>(v) * w;
    adjacency_row(t, z + row, z + row + 1, nx + row, nx + row + 1, ny + row, ny + row + 1, nz + row, nz + row + 1,
                  valid + row, valid + row + 1, w - 1, link.data() + row);
    if (v + 1 < h) {
      adjacency_row(t, z + row, z + row + w, nx + row, nx + row + w, ny + row, ny + row + w, nz + row, nz + row + w,
                    valid + row, valid + row + w, w, down.data());
      for (int u = 0; u < w; ++u) link[row + u] |= static_cast<uint8_t>(down[u] << 1);
    }
  }

  // The fill, span by span (a scanline fill): a seed from the open list grows into the longest
  // run of linked, unlabelled pixels of its row; of the pixels above and below the run that are
  // linked to it, each horizontally linked segment puts one seed on the open list. The
  // components are exactly those of Alg. 1's adjacency (the region-angle test aside).
  counts.assign(1, 0);
  mean_normals.assign(1, Vec3::Zero());
  thread_local std::vector<int32_t> open;  // the open list
  open.clear();
  int32_t* lab = labels.data.data();
  const int32_t W = w;
  int next = 0;
  const float cos_region = static_cast<float>(std::cos(p.flood_region_angle));
  for (size_t seed = 0; seed < n; ++seed) {
    if (!valid[seed] || lab[seed] != 0) continue;
    const int32_t label = ++next;
    double sx = 0, sy = 0, sz = 0;
    float mx = nx[seed], my = ny[seed], mz = nz[seed];  // the region's mean normal so far
    int count = 0;
    open.push_back(static_cast<int32_t>(seed));
    // The modification of Alg. 1: a pixel also stays within flood_region_angle of the region's
    // mean normal so far, so that a smooth crease (a ramp meeting the floor) stops the fill
    // although neighbouring normals differ little.
    auto fits = [&](int32_t i) { return nx[i] * mx + ny[i] * my + nz[i] * mz >= cos_region; };
    // Seeds in the row of `first`..`last` + `dir` W: one per segment of pixels linked to the run
    // vertically (bit 1 of the upper pixel), unlabelled, fitting, and linked to each other.
    auto seed_row = [&](int32_t first, int32_t last, int32_t dir) {
      bool in_segment = false;
      for (int32_t i = first; i <= last; ++i) {
        const int32_t q = i + dir;
        const uint8_t vertical = dir > 0 ? link[i] & 2 : link[q] & 2;
        const bool candidate = vertical && lab[q] == 0 && fits(q);
        if (candidate && !(in_segment && (link[q - 1] & 1))) open.push_back(q);
        in_segment = candidate;
      }
    };
    while (!open.empty()) {
      const int32_t s = open.back();
      open.pop_back();
      if (lab[s] != 0) continue;  // a run from another seed took it
      const int32_t row = s / W * W;
      int32_t a = s, b = s;  // the run [a, b]
      lab[s] = label;
      while (a > row && (link[a - 1] & 1) && lab[a - 1] == 0 && fits(a - 1)) lab[--a] = label;
      while (b + 1 < row + W && (link[b] & 1) && lab[b + 1] == 0 && fits(b + 1)) lab[++b] = label;
      float rx = 0, ry = 0, rz = 0;
      for (int32_t i = a; i <= b; ++i) rx += nx[i], ry += ny[i], rz += nz[i];
      sx += rx, sy += ry, sz += rz;
      count += b - a + 1;
      const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
      if (len > 0)
        mx = static_cast<float>(sx / len), my = static_cast<float>(sy / len), mz = static_cast<float>(sz / len);
      if (row + W < static_cast<int32_t>(n)) seed_row(a, b, W);
      if (row >= W) seed_row(a, b, -W);
    }
    counts.push_back(count);
    const Vec3 sum(sx, sy, sz);
    mean_normals.push_back(sum.norm() > 0 ? Vec3(sum.normalized()) : Vec3::Zero());
  }
  return next;
}

std::vector<int> clusters_of_interest(const std::vector<int>& counts, const std::vector<Vec3>& mean_normals, int pixels,
                                      const Vec3& up, const SegmentationParams& p) {
  std::vector<int> out;
  const double min_count = p.min_cluster_fraction * pixels, cos_tilt = std::cos(p.max_tilt);
  for (size_t l = 1; l < counts.size(); ++l) {
    if (counts[l] >= min_count && mean_normals[l].dot(up) >= cos_tilt) out.push_back(static_cast<int>(l));
  }
  return out;
}

void upsample_labels(const Image<int32_t>& coarse, int scale, const Image<float>& depth, Image<int32_t>& labels) {
  const int w = depth.width, h = depth.height, cw = coarse.width;
  labels.reshape(w, h);  // written whole below
  for (int v = 0; v < h; ++v) {
    const int j = v / scale;
    const int32_t* __restrict c = j < coarse.height ? coarse.data.data() + static_cast<size_t>(j) * cw : nullptr;
    const float* __restrict z = depth.data.data() + static_cast<size_t>(v) * w;
    int32_t* __restrict out = labels.data.data() + static_cast<size_t>(v) * w;
    if (scale == 2 && c) {  // the default, unrolled
      const int n = std::min(w / 2, cw);
      for (int i = 0; i < n; ++i) {
        const int32_t l = c[i];
        out[2 * i] = z[2 * i] > 0 ? l : 0;
        out[2 * i + 1] = z[2 * i + 1] > 0 ? l : 0;
      }
      for (int u = 2 * n; u < w; ++u) out[u] = 0;
      continue;
    }
    for (int u = 0; u < w; ++u) out[u] = c && u / scale < cw && z[u] > 0 ? c[u / scale] : 0;
  }
}

}  // namespace mc
