// Sec. II-A, steps 1-3 (first half): undistortion, smoothing, back-projection.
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
  cv::Mat src(h, w, CV_32F, const_cast<float*>(depth.data.data()));
  thread_local cv::Mat valid, blurred, weight;  // kept between frames: no allocation, no page faults
  cv::threshold(src, valid, 0.0, 1.0, cv::THRESH_BINARY);
  cv::GaussianBlur(src, blurred, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(valid, weight, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  // Normalised convolution: the weighted mean of the pixels that have a return.
  const float da = static_cast<float>(p.flood_depth_a), db = static_cast<float>(p.flood_depth_b);
  for (int v = 0; v < h; ++v) {
    const float* b = blurred.ptr<float>(v);
    const float* wt = weight.ptr<float>(v);
    const float* d = src.ptr<float>(v);
    float* out = smoothed.data.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float z = d[u], m = b[u] / std::max(wt[u], 1e-6f);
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

}  // namespace mc
