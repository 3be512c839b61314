// Sec. II-A, step 3: normals as in Holz et al. [18]: depth averaged over a box (box sums, the
// integral-image idea, by OpenCV's running-sum box filter), the averaged points P = ray * z_box,
// and the normal as the cross product of the vectors between the averaged points left/right and
// above/below. The box averages inverse depth: on a plane 1/z is linear in (u, v), so its box
// mean is exactly 1/z at the box centre, at any tilt; two box sums instead of four for x, y, z.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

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
  const cv::Mat z(h, w, CV_32F, const_cast<float*>(depth.data.data()));
  thread_local cv::Mat valid, inv_z, sum_z, count;  // kept between frames: no allocation, no page faults
  cv::threshold(z, valid, 0.0, 1.0, cv::THRESH_BINARY);
  inv_z.create(h, w, CV_32F);
  {
    const float* zi = depth.data.data();
    float* iz = inv_z.ptr<float>();
    for (size_t i = 0; i < depth.size(); ++i) iz[i] = zi[i] > 0 ? 1.0f / zi[i] : 0.0f;
  }
  const cv::Size box(p.normal_window, p.normal_window);
  cv::boxFilter(inv_z, sum_z, CV_32F, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(valid, count, CV_32F, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);

  // Box-mean depth where the whole box has returns (a partial box's mean belongs to another
  // pixel) and the mean is not across a depth edge (it differs from the pixel's own depth by more
  // than normal_max_depth_change * z); else 0.
  const float min_count = static_cast<float>(p.normal_window * p.normal_window) - 0.5f;
  const float change = static_cast<float>(p.normal_max_depth_change);
  float* zb = sum_z.ptr<float>();
  const float* cnt = count.ptr<float>();
  const float* zi = depth.data.data();
  const size_t n = static_cast<size_t>(w) * h;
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
