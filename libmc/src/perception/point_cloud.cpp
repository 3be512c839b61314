// Sec. II-A, steps 1-3 (first half): undistortion, smoothing, back-projection, and the analysis
// image of the normals and the flood fill.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mc/perception/segmentation.hpp"

namespace mc {

// Both are written whole by back_project() and estimate_normals() (whose border pixels stay
// 0 from the first frame of this size): the pixels are not cleared between frames.
void OrganizedCloud::resize(int w, int h) {
  x.reshape(w, h);
  y.reshape(w, h);
  z.reshape(w, h);
}

void NormalImage::resize(int w, int h) {
  nx.reshape(w, h);
  ny.reshape(w, h);
  nz.reshape(w, h);
  valid.reshape(w, h);
}

void undistort_depth(const DepthMultipliers& multipliers, Image<float>& depth) {
  multipliers.apply(depth);
}

void smooth_depth(const Image<float>& depth, const SegmentationParams& p, Image<float>& smoothed) {
  const int w = depth.width, h = depth.height;
  smoothed.reshape(w, h);  // written whole below
  // The 3x3 Gaussian of OpenCV's GaussianBlur(3x3, sigma 0): [1 2 1] / 4 along each axis, the
  // border replicated, applied to depth and to the return mask in one pass; the normalised
  // convolution is their ratio, the weighted mean of the pixels that have a return.
  thread_local std::vector<float> col_z, col_w;  // the vertical pass of one row, padded by one
  col_z.resize(static_cast<size_t>(w) + 2);
  col_w.resize(static_cast<size_t>(w) + 2);
  const float da = static_cast<float>(p.flood_depth_a), db = static_cast<float>(p.flood_depth_b);
  for (int v = 0; v < h; ++v) {
    const float* __restrict up = depth.data.data() + static_cast<size_t>(std::max(v - 1, 0)) * w;
    const float* __restrict d = depth.data.data() + static_cast<size_t>(v) * w;
    const float* __restrict dn = depth.data.data() + static_cast<size_t>(std::min(v + 1, h - 1)) * w;
    float* __restrict cz = col_z.data() + 1;
    float* __restrict cw = col_w.data() + 1;
    for (int u = 0; u < w; ++u) {
      const float a = up[u], b = d[u], c = dn[u];
      cz[u] = a + 2 * b + c;
      cw[u] = static_cast<float>(a > 0) + 2 * static_cast<float>(b > 0) + static_cast<float>(c > 0);
    }
    cz[-1] = cz[0], cz[w] = cz[w - 1], cw[-1] = cw[0], cw[w] = cw[w - 1];
    float* __restrict out = smoothed.data.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float sum = cz[u - 1] + 2 * cz[u] + cz[u + 1], weight = cw[u - 1] + 2 * cw[u] + cw[u + 1];
      const float z = d[u], m = sum / std::max(weight, 1e-6f);
      // A pixel on a depth edge keeps its own depth (see segmentation.hpp).
      out[u] = z > 0 ? (std::fabs(m - z) <= da + db * z * z ? m : z) : 0.0f;
    }
  }
}

void back_project(const PinholeCamera& cam, const Image<float>& depth, OrganizedCloud& cloud) {
  const int w = depth.width, h = depth.height;
  cloud.resize(w, h);
  const float ifx = static_cast<float>(1.0 / cam.fx), ify = static_cast<float>(1.0 / cam.fy);
  const float cx = static_cast<float>(cam.cx), cy = static_cast<float>(cam.cy);
  for (int v = 0; v < h; ++v) {
    const size_t row = static_cast<size_t>(v) * w;
    const float ry = (v - cy) * ify;
    for (int u = 0; u < w; ++u) {
      const float z = depth.data[row + u];
      cloud.x.data[row + u] = (u - cx) * ifx * z;
      cloud.y.data[row + u] = ry * z;
      cloud.z.data[row + u] = z;
    }
  }
}

void downsample_depth(const Image<float>& depth, int scale, const SegmentationParams& p, Image<float>& out) {
  const int w = depth.width / scale, h = depth.height / scale, W = depth.width;
  out.reshape(w, h);  // written whole below
  const float da = static_cast<float>(p.flood_depth_a), db = static_cast<float>(p.flood_depth_b);
  const float inv = 1.0f / static_cast<float>(scale * scale);
  for (int j = 0; j < h; ++j) {
    float* o = out.data.data() + static_cast<size_t>(j) * w;
    const float* top = depth.data.data() + static_cast<size_t>(j) * scale * W;
    if (scale == 2) {  // the default, unrolled
      const float* a = top;
      const float* b = top + W;
      for (int i = 0; i < w; ++i) {
        const float z0 = a[2 * i], z1 = a[2 * i + 1], z2 = b[2 * i], z3 = b[2 * i + 1];
        const float lo = std::min(std::min(z0, z1), std::min(z2, z3)),
                    hi = std::max(std::max(z0, z1), std::max(z2, z3));
        const float m = (z0 + z1 + z2 + z3) * inv;
        o[i] = lo > 0 && hi - lo <= da + db * m * m ? m : 0.0f;
      }
      continue;
    }
    for (int i = 0; i < w; ++i) {
      float lo = 1e30f, hi = 0, sum = 0;
      for (int y = 0; y < scale; ++y)
        for (int x = 0; x < scale; ++x) {
          const float z = top[static_cast<size_t>(y) * W + scale * i + x];
          lo = std::min(lo, z), hi = std::max(hi, z), sum += z;
        }
      const float m = sum * inv;
      o[i] = lo > 0 && hi - lo <= da + db * m * m ? m : 0.0f;
    }
  }
}

}  // namespace mc
