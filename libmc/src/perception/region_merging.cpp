// Sec. II-A, after step 5: clusters of interest that touch in the image and lie on one plane
// are one surface. Alg. 1 can cut a tread in two (a leg in front of it leaves two pieces joined
// by a strip the analysis image drops), and region growing, cluster by cluster, then lets the
// first piece take the band around the second: the second piece's boundary runs along the
// first, never along the tread's edges, so it looked whole, and its centroid (a part's) pulled
// the map's alignment (Sec. II-B) by centimetres.
#include <algorithm>
#include <cmath>

#include "mc/perception/segmentation.hpp"

namespace mc {

namespace {

// Do clusters a and b have 4-neighbouring pixels? Only the overlap of their bounding boxes,
// grown by one pixel, can hold such a pair.
bool touch(const Image<int32_t>& labels, const Cluster& a, const Cluster& b) {
  const int u0 = std::max(a.u0, b.u0) - 1, u1 = std::min(a.u1, b.u1) + 1;
  const int v0 = std::max(a.v0, b.v0) - 1, v1 = std::min(a.v1, b.v1) + 1;
  if (u0 > u1 || v0 > v1) return false;
  const int w = labels.width, h = labels.height;
  const int ua = std::max(u0, 0), ub = std::min(u1, w - 1), va = std::max(v0, 0), vb = std::min(v1, h - 1);
  const int32_t la = a.label, lb = b.label;
  for (int v = va; v <= vb; ++v) {
    const int32_t* row = labels.data.data() + static_cast<size_t>(v) * w;
    const int32_t* below = v + 1 < h ? row + w : nullptr;
    for (int u = ua; u <= ub; ++u) {
      const int32_t l = row[u];
      if (l != la && l != lb) continue;
      const int32_t other = l == la ? lb : la;
      if ((u + 1 < w && row[u + 1] == other) || (below && below[u] == other)) return true;
    }
  }
  return false;
}

Vec3 centroid(const Cluster& c) {
  return c.sum / c.weight;
}

// The distance within which a point lies on a plane at depth z: region growing's tolerance.
double on_plane_tolerance(const SegmentationParams& p, double z) {
  return std::min(p.grow_a + p.grow_b * z * z, p.grow_max);
}

// One plane: normals within merge_angle, and each centroid within the growing tolerance of the
// other's plane (the offset test separates a tread from the one below it).
bool coplanar(const Cluster& a, const Cluster& b, const SegmentationParams& p) {
  if (a.plane.n.dot(b.plane.n) < std::cos(p.merge_angle)) return false;
  const Vec3 ca = centroid(a), cb = centroid(b);
  return std::fabs(a.plane.n.dot(cb) - a.plane.d) <= on_plane_tolerance(p, cb.z()) &&
         std::fabs(b.plane.n.dot(ca) - b.plane.d) <= on_plane_tolerance(p, ca.z());
}

// b into a: its pixels relabelled, the statistics summed, the plane through the joint centroid
// with the members' mean normal.
void absorb(Cluster& a, Cluster& b, Image<int32_t>& labels) {
  const int w = labels.width;
  for (int v = b.v0; v <= b.v1; ++v) {
    int32_t* row = labels.data.data() + static_cast<size_t>(v) * w;
    for (int u = b.u0; u <= b.u1; ++u)
      if (row[u] == b.label) row[u] = a.label;
  }
  const Vec3 n = (a.count * a.plane.n + b.count * b.plane.n).normalized();
  a.sum += b.sum, a.weight += b.weight, a.count += b.count;
  a.plane = {n, n.dot(centroid(a))};
  a.u0 = std::min(a.u0, b.u0), a.u1 = std::max(a.u1, b.u1), a.v0 = std::min(a.v0, b.v0), a.v1 = std::max(a.v1, b.v1);
  b.count = 0, b.weight = 0, b.sum = Vec3::Zero(), b.u1 = b.u0 - 1;  // empty: extract_surfaces skips it
}

}  // namespace

int merge_coplanar_clusters(std::vector<Cluster>& clusters, const SegmentationParams& params, Image<int32_t>& labels) {
  int merged = 0;
  for (bool again = true; again;) {  // a merge can make its result touch and fit a third
    again = false;
    for (size_t i = 0; i < clusters.size(); ++i) {
      Cluster& a = clusters[i];
      if (a.count == 0 || !(a.weight > 0)) continue;
      for (size_t j = i + 1; j < clusters.size(); ++j) {
        Cluster& b = clusters[j];
        if (b.count == 0 || !(b.weight > 0) || !coplanar(a, b, params) || !touch(labels, a, b)) continue;
        absorb(a, b, labels);
        ++merged;
        again = true;
      }
    }
  }
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(), [](const Cluster& c) { return c.count == 0; }),
                 clusters.end());
  return merged;
}

}  // namespace mc
