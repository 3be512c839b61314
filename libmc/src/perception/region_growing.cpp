// Sec. II-A, step 5: each cluster of interest grows over the connected pixels that lie within a
// tolerance of its plane, which fills the holes noise leaves and takes back the pixels at the
// surface's edges whose normals the smoothing spoilt. First one pass measures each cluster (its
// plane, moments, bounding box and frontier), on the full label image or on the runs of the
// analysis image it was upsampled from; then a breadth-first search grows it from its frontier.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "mc/perception/segmentation.hpp"

namespace mc {

namespace {

// Cluster index of each label of interest (-1: any other label).
class ClusterIndex {
 public:
  explicit ClusterIndex(const std::vector<int>& clusters) {
    for (int l : clusters) max_label_ = std::max(max_label_, l);
    index_.assign(static_cast<size_t>(max_label_) + 1, -1);
    for (size_t c = 0; c < clusters.size(); ++c) index_[clusters[c]] = static_cast<int>(c);
  }
  int of(int32_t l) const { return l > 0 && l <= max_label_ ? index_[l] : -1; }

 private:
  std::vector<int> index_;
  int max_label_ = 0;
};

// Each cluster's statistics, span by span of member pixels: first moments (the centroid uses
// every member), second moments on every other row and column (plenty for a least-squares
// plane, a quarter of the work) about a reference point of the cluster (its first pixel seen; in
// float per span and double across spans, no cancellation between the squares and the mean),
// bounding boxes, and each cluster's frontier (members with a 4-neighbour outside it), packed
// as u | v << 16.
class ClusterMeasure {
 public:
  ClusterMeasure(const OrganizedCloud& cloud, size_t k)
      : cloud_(cloud), out_(k), moments_(k, Eigen::Matrix<double, 10, 1>::Zero()), ref_(k), frontier_(k) {
    for (Cluster& cl : out_) cl.u0 = cloud.z.width, cl.v0 = cloud.z.height;
  }
  // Pixels [u0, u1) of row v, all members of cluster c.
  void add_span(int c, int v, int u0, int u1) {
    const size_t base = static_cast<size_t>(v) * cloud_.z.width;
    const float* __restrict x_row = cloud_.x.data.data() + base;
    const float* __restrict y_row = cloud_.y.data.data() + base;
    const float* __restrict z_row = cloud_.z.data.data() + base;
    Cluster& cl = out_[c];
    if (cl.count == 0) ref_[c] = Eigen::Vector3f(x_row[u0], y_row[u0], z_row[u0]);
    float sx = 0, sy = 0, sz = 0, sw = 0;
#pragma omp simd reduction(+ : sx, sy, sz, sw)
    for (int x = u0; x < u1; ++x) {
      const float z = z_row[x], wz = z * z * z;
      sx += wz * x_row[x], sy += wz * y_row[x], sz += wz * z, sw += wz;
    }
    if ((v & 1) == 0) {
      const float rx = ref_[c].x(), ry = ref_[c].y(), rz = ref_[c].z();
      float m0 = 0, m1 = 0, m2 = 0, m3 = 0, m4 = 0, m5 = 0, m6 = 0, m7 = 0, m8 = 0, m9 = 0;
#pragma omp simd reduction(+ : m0, m1, m2, m3, m4, m5, m6, m7, m8, m9)
      for (int x = (u0 + 1) & ~1; x < u1; x += 2) {
        const float px = x_row[x] - rx, py = y_row[x] - ry, pz = z_row[x] - rz;
        m0 += px, m1 += py, m2 += pz, m3 += px * px, m4 += px * py, m5 += px * pz, m6 += py * py, m7 += py * pz,
            m8 += pz * pz, m9 += 1;
      }
      Eigen::Matrix<double, 10, 1>& M = moments_[c];
      M[0] += m0, M[1] += m1, M[2] += m2, M[3] += m3, M[4] += m4, M[5] += m5, M[6] += m6, M[7] += m7, M[8] += m8,
          M[9] += m9;
    }
    cl.count += u1 - u0;
    cl.weight += sw;
    cl.sum += Vec3(sx, sy, sz);
    cl.u0 = std::min(cl.u0, u0), cl.u1 = std::max(cl.u1, u1 - 1);
    cl.v0 = std::min(cl.v0, v), cl.v1 = std::max(cl.v1, v);
  }
  void add_frontier(int c, int u, int v) {
    frontier_[c].push_back(static_cast<uint32_t>(u) | static_cast<uint32_t>(v) << 16);
  }
  // The least-squares planes, normals against `up`.
  std::vector<Cluster> finish(const std::vector<int>& clusters, const Vec3& up) {
    for (size_t c = 0; c < out_.size(); ++c) {
      Cluster& cl = out_[c];
      cl.label = clusters[c];
      const Eigen::Matrix<double, 10, 1>& m = moments_[c];
      const double cnt = std::max(m[9], 1.0);
      const Vec3 rel = Vec3(m[0], m[1], m[2]) / cnt;  // the mean about the reference point
      Mat3 cov;
      cov << m[3], m[4], m[5], m[4], m[6], m[7], m[5], m[7], m[8];
      cov = cov / cnt - rel * rel.transpose();
      Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
      Vec3 normal = es.eigenvectors().col(0);
      if (normal.dot(up) < 0) normal = -normal;
      const Vec3 mean = ref_[c].cast<double>() + rel;
      cl.plane = {normal, normal.dot(mean)};
    }
    return std::move(out_);
  }
  std::vector<std::vector<uint32_t>>& frontiers() {
    return frontier_;
  }

 private:
  const OrganizedCloud& cloud_;
  std::vector<Cluster> out_;
  std::vector<Eigen::Matrix<double, 10, 1>> moments_;
  std::vector<Eigen::Vector3f> ref_;
  std::vector<std::vector<uint32_t>> frontier_;
};

// The first set byte of `m` from `from` on, 8 bytes at a time (the bytes are 0 or 1; a set byte
// must follow).
int next_set(const uint8_t* m, int from) {
  for (int i = from;; i += 8) {
    uint64_t word;
    std::memcpy(&word, m + i, 8);
    if (word) return i + (__builtin_ctzll(word) >> 3);
  }
}

// The runs of the full label image.
void measure_pixels(const Image<int32_t>& labels, const ClusterIndex& index, ClusterMeasure& measure) {
  const int w = labels.width, h = labels.height;
  const int32_t* lab = labels.data.data();
  // Per row, vectorised: where a run of one label starts, and which pixels have a pixel of
  // another label above or below; `starts` padded with 8 set bytes (the end sentinel of its
  // scan), `vertical` with 8 clear ones.
  thread_local std::vector<uint8_t> starts, vertical;
  starts.assign(static_cast<size_t>(w) + 8, 1);
  vertical.assign(static_cast<size_t>(w) + 8, 0);
  for (int v = 0; v < h; ++v) {
    const int32_t* __restrict row = lab + static_cast<size_t>(v) * w;
    const int32_t* above = v > 0 ? row - w : row;  // a border row has no neighbour there
    const int32_t* below = v + 1 < h ? row + w : row;
    uint8_t* __restrict st = starts.data();
    uint8_t* __restrict vt = vertical.data();
    st[0] = 1;
    for (int u = 1; u < w; ++u) st[u] = row[u] != row[u - 1];
    for (int u = 0; u < w; ++u) vt[u] = static_cast<uint8_t>((above[u] != row[u]) | (below[u] != row[u]));
    for (int u = 0; u < w;) {
      const int end = next_set(st, u + 1);  // the run [u, end) of one label
      const int c = index.of(row[u]);
      if (c >= 0) {
        measure.add_span(c, v, u, end);
        if (u > 0) measure.add_frontier(c, u, v);
        if (end < w) measure.add_frontier(c, end - 1, v);  // a pixel twice does no harm
        for (int x = u; x < end; x += 8) {
          uint64_t word;
          std::memcpy(&word, vt + x, 8);
          for (; word; word &= word - 1) {
            const int at = x + (__builtin_ctzll(word) >> 3);
            if (at < end) measure.add_frontier(c, at, v);
          }
        }
      }
      u = end;
    }
  }
}

// The runs of the analysis image whose upsampling the full label image is: each of its pixels
// is a block of scale x scale full pixels of one label (upsample_labels keeps a block's label on
// all of them, and a labelled block has returns everywhere), so a run of blocks is `scale` full
// spans and the frontier is the blocks' sides facing another label: measure_pixels' pixels
// for a quarter of the label reads at scale 2.
void measure_blocks(const Image<int32_t>& coarse, int scale, int w, int h, const ClusterIndex& index,
                    ClusterMeasure& measure) {
  const int cw = coarse.width, ch = coarse.height;
  const int32_t* lab = coarse.data.data();
  for (int j = 0; j < ch; ++j) {
    const int32_t* row = lab + static_cast<size_t>(j) * cw;
    const int32_t* above = j > 0 ? row - cw : nullptr;
    const int32_t* below = j + 1 < ch ? row + cw : nullptr;
    // beyond the last block row (or column) of an image not divisible by scale: unlabelled pixels
    const bool open_below = !below && scale * ch < h;
    const int v0 = scale * j, v1 = v0 + scale;  // the block rows [v0, v1)
    for (int i = 0; i < cw;) {
      const int32_t l = row[i];
      int end = i + 1;
      while (end < cw && row[end] == l) ++end;
      const int c = index.of(l);
      if (c >= 0) {
        const int u0 = scale * i, u1 = scale * end;
        for (int v = v0; v < v1; ++v) measure.add_span(c, v, u0, u1);
        if (u0 > 0)
          for (int v = v0; v < v1; ++v) measure.add_frontier(c, u0, v);
        if (u1 < w)
          for (int v = v0; v < v1; ++v) measure.add_frontier(c, u1 - 1, v);
        for (int b = i; b < end; ++b) {
          if (above && above[b] != l)
            for (int u = scale * b; u < scale * b + scale; ++u) measure.add_frontier(c, u, v0);
          if ((below && below[b] != l) || open_below)
            for (int u = scale * b; u < scale * b + scale; ++u) measure.add_frontier(c, u, v1 - 1);
        }
      }
      i = end;
    }
  }
}

// Each cluster grows from its frontier over the connected pixels near its plane.
void grow(const OrganizedCloud& cloud, const NormalImage& normals, const SegmentationParams& p,
          const ClusterIndex& index, std::vector<Cluster>& out, std::vector<std::vector<uint32_t>>& open,
          Image<int32_t>& labels) {
  const int w = cloud.z.width, h = cloud.z.height;
  int32_t* lab = labels.data.data();
  const float* X = cloud.x.data.data();
  const float* Y = cloud.y.data.data();
  const float* Z = cloud.z.data.data();
  auto cluster_of = [&](int32_t l) { return index.of(l); };
  const size_t k = out.size();
  struct Span {
    int a, b, v;  // pixels [a, b] of row v
  };
  thread_local std::vector<Span> spans;
  const float* NX = normals.nx.data.data();
  const float* NY = normals.ny.data.data();
  const float* NZ = normals.nz.data.data();
  const uint8_t* NV = normals.valid.data.data();
  const float cos_facing = static_cast<float>(std::cos(p.boundary_angle));
  const float ga = static_cast<float>(p.grow_a), gb = static_cast<float>(p.grow_b),
              gmax = static_cast<float>(p.grow_max);
  for (size_t c = 0; c < k; ++c) {
    Cluster& cl = out[c];
    const int32_t label = cl.label;
    const float pnx = static_cast<float>(cl.plane.n.x()), pny = static_cast<float>(cl.plane.n.y()),
                pnz = static_cast<float>(cl.plane.n.z()), pd = static_cast<float>(cl.plane.d);
    double sx = 0, sy = 0, sz = 0, sw = 0;
    // Takes pixel (u, v) into the cluster when it is free (unlabelled or of a cluster not of
    // interest), has a return and lies near the plane.
    auto accept = [&](int u, int v) {
      const size_t j = static_cast<size_t>(v) * w + u;
      const int32_t lj = lab[j];
      if (lj == label || (lj != 0 && cluster_of(lj) >= 0)) return false;  // in, or another cluster of interest
      const float zj = Z[j];
      if (zj <= 0) return false;
      const float dist = std::fabs(pnx * X[j] + pny * Y[j] + pnz * zj - pd);
      if (dist > std::min(ga + gb * zj * zj, gmax)) return false;
      lab[j] = label;
      ++cl.count;
      // A pixel whose normal faces elsewhere (a riser's, just below a tread's edge) is a member
      // but not part of the centroid, which should not lean towards the riser.
      const size_t jn = normals.at(u, v);
      if (!NV[jn] || pnx * NX[jn] + pny * NY[jn] + pnz * NZ[jn] >= cos_facing) {
        const double wz = static_cast<double>(zj) * zj * zj;
        sx += wz * X[j], sy += wz * Y[j], sz += wz * zj, sw += wz;
      }
      cl.u0 = std::min(cl.u0, u), cl.u1 = std::max(cl.u1, u), cl.v0 = std::min(cl.v0, v), cl.v1 = std::max(cl.v1, v);
      return true;
    };
    // A scanline fill (the set of a breadth-first search over 4-neighbours, a row at a time):
    // each span of taken pixels grows along its row, then takes the runs of pixels above and
    // below it as new spans.
    spans.clear();
    auto scan_row = [&](int a, int b, int v) {
      for (int x = a; x <= b; ++x) {
        if (!accept(x, v)) continue;
        const int first = x;
        while (x + 1 <= b && accept(x + 1, v)) ++x;
        spans.push_back({first, x, v});
      }
    };
    for (const uint32_t f : open[c]) {  // the frontier's neighbours start the spans
      const int u = static_cast<int>(f & 0xffff), v = static_cast<int>(f >> 16);
      if (u + 1 < w && accept(u + 1, v)) spans.push_back({u + 1, u + 1, v});
      if (u > 0 && accept(u - 1, v)) spans.push_back({u - 1, u - 1, v});
      if (v + 1 < h && accept(u, v + 1)) spans.push_back({u, u, v + 1});
      if (v > 0 && accept(u, v - 1)) spans.push_back({u, u, v - 1});
    }
    while (!spans.empty()) {
      Span sp = spans.back();
      spans.pop_back();
      while (sp.a > 0 && accept(sp.a - 1, sp.v)) --sp.a;
      while (sp.b + 1 < w && accept(sp.b + 1, sp.v)) ++sp.b;
      if (sp.v > 0) scan_row(sp.a, sp.b, sp.v - 1);
      if (sp.v + 1 < h) scan_row(sp.a, sp.b, sp.v + 1);
    }
    cl.sum += Vec3(sx, sy, sz);
    cl.weight += sw;
  }
}

}  // namespace

std::vector<Cluster> grow_regions(const OrganizedCloud& cloud, const NormalImage& normals,
                                  const std::vector<int>& clusters, const SegmentationParams& p, const Vec3& up,
                                  Image<int32_t>& labels) {
  const ClusterIndex index(clusters);
  ClusterMeasure measure(cloud, clusters.size());
  measure_pixels(labels, index, measure);
  std::vector<Cluster> out = measure.finish(clusters, up);
  grow(cloud, normals, p, index, out, measure.frontiers(), labels);
  return out;
}

std::vector<Cluster> grow_regions(const OrganizedCloud& cloud, const NormalImage& normals,
                                  const std::vector<int>& clusters, const SegmentationParams& p, const Vec3& up,
                                  const Image<int32_t>& coarse, int scale, Image<int32_t>& labels) {
  const ClusterIndex index(clusters);
  ClusterMeasure measure(cloud, clusters.size());
  measure_blocks(coarse, scale, labels.width, labels.height, index, measure);
  std::vector<Cluster> out = measure.finish(clusters, up);
  grow(cloud, normals, p, index, out, measure.frontiers(), labels);
  return out;
}

}  // namespace mc
