// Sec. II-A, step 5: each cluster of interest grows over the connected pixels that lie within a
// tolerance of its plane, which fills the holes noise leaves and takes back the pixels at the
// surface's edges whose normals the smoothing spoilt.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "mc/perception/segmentation.hpp"

namespace mc {

std::vector<Cluster> grow_regions(const OrganizedCloud& cloud, const NormalImage& normals,
                                  const std::vector<int>& clusters, const SegmentationParams& p, const Vec3& up,
                                  Image<int32_t>& labels) {
  const int w = cloud.z.width, h = cloud.z.height;
  int32_t* lab = labels.data.data();
  const float* X = cloud.x.data.data();
  const float* Y = cloud.y.data.data();
  const float* Z = cloud.z.data.data();
  int max_label = 0;
  for (int l : clusters) max_label = std::max(max_label, l);
  // Cluster index of each label of interest (-1: any other label).
  const size_t k = clusters.size();
  std::vector<int> index(static_cast<size_t>(max_label) + 1, -1);
  for (size_t c = 0; c < k; ++c) index[clusters[c]] = static_cast<int>(c);
  auto cluster_of = [&](int32_t l) { return l > 0 && l <= max_label ? index[l] : -1; };

  // One pass: first moments (the centroid uses every member), second moments on every other
  // row and column (plenty for a least-squares plane, a quarter of the work), bounding boxes, and
  // each cluster's frontier (members with a 4-neighbour outside it), packed as u | v << 16.
  std::vector<Cluster> out(k);
  for (Cluster& cl : out) cl.u0 = w, cl.v0 = h;
  std::vector<Eigen::Matrix<double, 10, 1>> moments(k, Eigen::Matrix<double, 10, 1>::Zero());
  std::vector<std::vector<uint32_t>> open(k);
  for (int v = 0; v < h; ++v) {
    const bool second = (v & 1) == 0;
    const int32_t* row = lab + static_cast<size_t>(v) * w;
    const int32_t* above = v > 0 ? row - w : nullptr;
    const int32_t* below = v + 1 < h ? row + w : nullptr;
    for (int u = 0; u < w;) {
      // A run of one label: its sums in registers, its cluster's stats updated once.
      const int32_t l = row[u];
      int end = u + 1;
      while (end < w && row[end] == l) ++end;
      const int c = cluster_of(l);
      if (c < 0) {
        u = end;
        continue;
      }
      Cluster& cl = out[c];
      std::vector<uint32_t>& frontier = open[c];
      const size_t base = static_cast<size_t>(v) * w;
      double sx = 0, sy = 0, sz = 0, sw = 0;
      double m[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (int x = u; x < end; ++x) {
        const size_t i = base + x;
        const double wz = static_cast<double>(Z[i]) * Z[i] * Z[i];
        sx += wz * X[i], sy += wz * Y[i], sz += wz * Z[i], sw += wz;
        if (second && (x & 1) == 0) {
          const double px = X[i], py = Y[i], pz = Z[i];
          m[0] += px, m[1] += py, m[2] += pz, m[3] += px * px, m[4] += px * py, m[5] += px * pz, m[6] += py * py,
              m[7] += py * pz, m[8] += pz * pz, m[9] += 1;
        }
        const bool edge = x == u || x + 1 == end || (above && above[x] != l) || (below && below[x] != l);
        if (edge &&
            ((x == u && u > 0) || (x + 1 == end && end < w) || (above && above[x] != l) || (below && below[x] != l)))
          frontier.push_back(static_cast<uint32_t>(x) | static_cast<uint32_t>(v) << 16);
      }
      cl.count += end - u;
      cl.weight += sw;
      cl.sum += Vec3(sx, sy, sz);
      for (int q = 0; q < 10; ++q) moments[c][q] += m[q];
      cl.u0 = std::min(cl.u0, u), cl.u1 = std::max(cl.u1, end - 1);
      cl.v0 = std::min(cl.v0, v), cl.v1 = std::max(cl.v1, v);
      u = end;
    }
  }
  for (size_t c = 0; c < k; ++c) {
    Cluster& cl = out[c];
    cl.label = clusters[c];
    const Eigen::Matrix<double, 10, 1>& m = moments[c];
    const double cnt = std::max(m[9], 1.0);
    const Vec3 mean = Vec3(m[0], m[1], m[2]) / cnt;
    Mat3 cov;
    cov << m[3], m[4], m[5], m[4], m[6], m[7], m[5], m[7], m[8];
    cov = cov / cnt - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
    Vec3 normal = es.eigenvectors().col(0);
    if (normal.dot(up) < 0) normal = -normal;
    cl.plane = {normal, normal.dot(mean)};
  }

  // Breadth first from each frontier over pixels near the plane.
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
    std::vector<uint32_t>& q = open[c];
    double sx = 0, sy = 0, sz = 0, sw = 0;
    auto try_add = [&](int u, int v) {
      const size_t j = static_cast<size_t>(v) * w + u;
      const float zj = Z[j];
      if (zj <= 0) return;
      const int32_t lj = lab[j];
      if (lj == label || cluster_of(lj) >= 0) return;  // already in, or another cluster of interest
      const float dist = std::fabs(pnx * X[j] + pny * Y[j] + pnz * zj - pd);
      if (dist > std::min(ga + gb * zj * zj, gmax)) return;
      lab[j] = label;
      q.push_back(static_cast<uint32_t>(u) | static_cast<uint32_t>(v) << 16);
      ++cl.count;
      // A pixel whose normal faces elsewhere (a riser's, just below a tread's edge) is a member
      // but not part of the centroid, which should not lean towards the riser.
      if (!NV[j] || pnx * NX[j] + pny * NY[j] + pnz * NZ[j] >= cos_facing) {
        const double wz = static_cast<double>(zj) * zj * zj;
        sx += wz * X[j], sy += wz * Y[j], sz += wz * zj, sw += wz;
      }
      cl.u0 = std::min(cl.u0, u), cl.u1 = std::max(cl.u1, u), cl.v0 = std::min(cl.v0, v), cl.v1 = std::max(cl.v1, v);
    };
    for (size_t head = 0; head < q.size(); ++head) {
      const int u = static_cast<int>(q[head] & 0xffff), v = static_cast<int>(q[head] >> 16);
      if (u + 1 < w) try_add(u + 1, v);
      if (u > 0) try_add(u - 1, v);
      if (v + 1 < h) try_add(u, v + 1);
      if (v > 0) try_add(u, v - 1);
    }
    cl.sum += Vec3(sx, sy, sz);
    cl.weight += sw;
  }
  return out;
}

}  // namespace mc
