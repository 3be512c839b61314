#include "mc/perception/camera.hpp"

#include <cmath>
#include <sstream>

namespace mc {

PinholeCamera PinholeCamera::from_fov(int width, int height, double horizontal_fov) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * horizontal_fov);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

PinholeCamera PinholeCamera::downsampled(int scale) const {
  PinholeCamera c = *this;
  c.width = width / scale;
  c.height = height / scale;
  c.fx = fx / scale;
  c.fy = fy / scale;
  // block i's centre is pixel coordinate scale i + (scale - 1) / 2
  c.cx = (cx + 0.5) / scale - 0.5;
  c.cy = (cy + 0.5) / scale - 0.5;
  return c;
}

std::string PinholeCamera::check() const {
  std::ostringstream err;
  if (width < 8 || height < 8 || width > 4096 || height > 4096)
    err << "image size " << width << "x" << height << " outside 8x8..4096x4096";
  else if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0 || fy <= 0)
    err << "focal lengths fx " << fx << ", fy " << fy << " must be finite and positive";
  else if (!std::isfinite(cx) || !std::isfinite(cy) || cx < -width || cx > 2.0 * width || cy < -height ||
           cy > 2.0 * height)
    err << "principal point (" << cx << ", " << cy << ") is not finite or far outside the image";
  return err.str();
}

}  // namespace mc
