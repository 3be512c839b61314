#include "mc/perception/self_filter.hpp"

#include <algorithm>

namespace mc {

int SelfFilter::apply(const PinholeCamera& cam, const Pose& world_T_optical, const std::vector<RenderPrimitive>& robot,
                      double depth_unit, uint16_t* depth) {
  removed_.clear();
  if (robot.empty()) return 0;
  renderer_.render(cam, world_T_optical, robot, view_);
  const int w = cam.width, h = cam.height;
  const size_t n = static_cast<size_t>(w) * h;
  mask_.assign(n, 0);
  const float unit = static_cast<float>(depth_unit);
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    const float body = view_.depth[i];
    // At or behind the inflated body: the robot itself, or hidden by it. Its pixels without a
    // return belong to the silhouette too (the mask grows from them below).
    if (body > 0 && (depth[i] == 0 || depth[i] * unit >= body)) mask_[i] = 1, any |= depth[i] != 0;
  }
  if (!any) return 0;
  // Grow the mask by `dilate` pixels: rows, then columns (a square neighbourhood).
  const int r = params_.dilate;
  grown_.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    const uint8_t* m = mask_.data() + static_cast<size_t>(v) * w;
    uint8_t* g = grown_.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u)
      if (m[u])
        for (int k = std::max(0, u - r); k <= std::min(w - 1, u + r); ++k) g[k] = 1;
  }
  int removed = 0;
  removed_.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    const int k0 = std::max(0, v - r), k1 = std::min(h - 1, v + r);
    uint16_t* d = depth + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      bool near = false;  // a grown pixel within r rows of this one, in its column
      for (int k = k0; k <= k1 && !near; ++k) near = grown_[static_cast<size_t>(k) * w + u] != 0;
      if (!near) continue;
      removed_[static_cast<size_t>(v) * w + u] = 1;
      removed += d[u] != 0;
      d[u] = 0;
    }
  }
  return removed;
}

void mark_occluded_by(const std::vector<uint8_t>& silhouette, int width, int height, int radius, double share,
                      std::vector<Surface>& surfaces) {
  if (silhouette.size() != static_cast<size_t>(width) * height) return;
  for (Surface& s : surfaces) {
    size_t along = 0;
    for (const uint32_t px : s.boundary_pixels) {
      const int u = static_cast<int>(px & 0xffff), v = static_cast<int>(px >> 16);
      bool near = false;
      for (int y = std::max(0, v - radius); y <= std::min(height - 1, v + radius) && !near; ++y)
        for (int x = std::max(0, u - radius); x <= std::min(width - 1, u + radius) && !near; ++x)
          near = silhouette[static_cast<size_t>(y) * width + x] != 0;
      along += near;
    }
    if (static_cast<double>(along) > share * static_cast<double>(s.boundary_pixels.size())) s.occluded = true;
  }
}

}  // namespace mc
