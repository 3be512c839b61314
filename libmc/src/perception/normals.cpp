// Sec. II-A, step 3: normals as in Holz et al. [18]: depth averaged over a box (box sums, the
// integral-image idea, as separable sums), the averaged points P = ray * z_box,
// and the normal as the cross product of the vectors between the averaged points left/right and
// above/below. The box averages inverse depth: on a plane 1/z is linear in (u, v), so its box
// mean is exactly 1/z at the box centre, at any tilt; two box sums instead of four for x, y, z.
#include <algorithm>
#include <cmath>

#include <vector>

#include "mc/perception/segmentation.hpp"

namespace mc {

namespace {

// One row of normals: the box-mean depths left, right, at, above and below each pixel, the ray
// coefficients of the columns; writes 0 where there is no normal. Restrict pointers let the
// compiler vectorise it.
void normal_row(const float* __restrict zleft, const float* __restrict zright, const float* __restrict zmid,
                const float* __restrict zup_row, const float* __restrict zdn_row, const float* __restrict aleft,
                const float* __restrict aright, const float* __restrict amid, float bu, float bd, float bc, int m,
                float* __restrict onx, float* __restrict ony, float* __restrict onz) {
  for (int k = 0; k < m; ++k) {
    const float zl = zleft[k], zr = zright[k], zup = zup_row[k], zdn = zdn_row[k], z0 = zmid[k];
    // tu = P(u + r) - P(u - r), tv = P(v + r) - P(v - r)
    const float tux = aright[k] * zr - aleft[k] * zl, tuy = bc * (zr - zl), tuz = zr - zl;
    const float tvx = amid[k] * (zdn - zup), tvy = bd * zdn - bu * zup, tvz = zdn - zup;
    const float nx = tuy * tvz - tuz * tvy, ny = tuz * tvx - tux * tvz, nz = tux * tvy - tuy * tvx;
    const float len2 = nx * nx + ny * ny + nz * nz;
    // No normal unless all five box means exist and the tangents are not parallel.
    const float zmin = std::min(std::min(z0, zl), std::min(std::min(zr, zup), zdn));
    float s = 1.0f / std::sqrt(std::max(len2, 1e-30f));
    s = zmin > 0 ? s : 0.0f;
    s = len2 > 1e-30f ? s : 0.0f;
    s = nx * amid[k] + ny * bc + nz > 0 ? -s : s;  // face the camera (n . ray < 0)
    onx[k] = nx * s;
    ony[k] = ny * s;
    onz[k] = nz * s;
  }
}

}  // namespace

void estimate_normals(const PinholeCamera& cam, const Image<float>& depth, const SegmentationParams& p,
                      NormalImage& normals) {
  const int w = depth.width, h = depth.height;
  normals.resize(w, h);
  normals.shift = 0;  // of this image
  // Box sums of 1/z and of the return mask over normal_window^2 pixels (zeros beyond the image),
  // both in one pass: per row the column sums of the window's rows, then their sums along the row.
  // Summed directly, not as running sums, so no rounding accumulates across the image.
  thread_local std::vector<float> inv_z, valid, sum_z, count, col_z, col_n;
  const size_t n = static_cast<size_t>(w) * h;
  inv_z.resize(n), valid.resize(n), sum_z.resize(n), count.resize(n);
  {
    const float* zi = depth.data.data();
    for (size_t i = 0; i < n; ++i) {
      inv_z[i] = zi[i] > 0 ? 1.0f / zi[i] : 0.0f;
      valid[i] = zi[i] > 0 ? 1.0f : 0.0f;
    }
  }
  const int half = p.normal_window / 2;
  col_z.assign(static_cast<size_t>(w) + 2 * half, 0.0f);  // padded by `half` zeros each side
  col_n.assign(static_cast<size_t>(w) + 2 * half, 0.0f);
  for (int v = 0; v < h; ++v) {
    float* __restrict cz = col_z.data() + half;
    float* __restrict cn = col_n.data() + half;
    std::fill_n(cz, w, 0.0f);
    std::fill_n(cn, w, 0.0f);
    for (int y = std::max(0, v - half); y <= std::min(h - 1, v + half); ++y) {
      const float* __restrict iz = inv_z.data() + static_cast<size_t>(y) * w;
      const float* __restrict va = valid.data() + static_cast<size_t>(y) * w;
      for (int u = 0; u < w; ++u) cz[u] += iz[u], cn[u] += va[u];
    }
    float* __restrict oz = sum_z.data() + static_cast<size_t>(v) * w;
    float* __restrict on = count.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      float a = 0, b = 0;
      for (int d = -half; d <= half; ++d) a += cz[u + d], b += cn[u + d];
      oz[u] = a, on[u] = b;
    }
  }

  // Box-mean depth where the whole box has returns (a partial box's mean belongs to another
  // pixel) and the mean is not across a depth edge (it differs from the pixel's own depth by more
  // than normal_max_depth_change * z); else 0.
  const float min_count = static_cast<float>(p.normal_window * p.normal_window) - 0.5f;
  const float change = static_cast<float>(p.normal_max_depth_change);
  float* zb = sum_z.data();
  const float* cnt = count.data();
  const float* zi = depth.data.data();
  for (size_t i = 0; i < n; ++i) {
    const float m = std::max(cnt[i], 1.0f) / std::max(zb[i], 1e-12f);  // 1 / mean(1/z)
    const bool ok = (zi[i] > 0) & (cnt[i] >= min_count) & (std::fabs(m - zi[i]) <= change * zi[i]);
    zb[i] = ok ? m : 0.0f;
  }

  thread_local std::vector<float> ax, by;  // ray = (ax[u], by[v], 1)
  ax.resize(w);
  by.resize(h);
  for (int u = 0; u < w; ++u) ax[u] = static_cast<float>((u - cam.cx) / cam.fx);
  for (int v = 0; v < h; ++v) by[v] = static_cast<float>((v - cam.cy) / cam.fy);
  const int r = p.normal_offset;
  // No normal within r of the image border: cleared here, since the images keep their pixels
  // between frames.
  auto clear = [&](size_t from, size_t pixels) {
    std::fill_n(normals.nx.data.begin() + from, pixels, 0.0f);
    std::fill_n(normals.ny.data.begin() + from, pixels, 0.0f);
    std::fill_n(normals.nz.data.begin() + from, pixels, 0.0f);
    std::fill_n(normals.valid.data.begin() + from, pixels, uint8_t{0});
  };
  const size_t band = static_cast<size_t>(std::min(r, h)) * w;
  clear(0, band);
  clear(static_cast<size_t>(h) * w - band, band);
  for (int v = r; v < h - r; ++v) {
    clear(static_cast<size_t>(v) * w, static_cast<size_t>(r));
    clear(static_cast<size_t>(v) * w + w - r, static_cast<size_t>(r));
  }
  for (int v = r; v < h - r; ++v) {
    const size_t row = static_cast<size_t>(v) * w;
    const float* zc = zb + row;
    const float* zu = zc - static_cast<size_t>(r) * w;
    const float* zd = zc + static_cast<size_t>(r) * w;
    const float bu = by[v - r], bd = by[v + r], bc = by[v];
    float* onx = normals.nx.data.data() + row;
    float* ony = normals.ny.data.data() + row;
    float* onz = normals.nz.data.data() + row;
    uint8_t* ov = normals.valid.data.data() + row;
    onx += r, ony += r, onz += r, ov += r;
    const int m = w - 2 * r;
    normal_row(zc, zc + 2 * r, zc + r, zu + r, zd + r, ax.data(), ax.data() + 2 * r, ax.data() + r, bu, bd, bc, m, onx,
               ony, onz);
    for (int k = 0; k < m; ++k) ov[k] = (onx[k] != 0.0f) | (ony[k] != 0.0f) | (onz[k] != 0.0f);
  }
}

}  // namespace mc
