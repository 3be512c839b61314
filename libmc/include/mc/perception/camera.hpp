// A pinhole depth camera: pixel (u, v) with depth z is the point ((u - cx) z / fx, (v - cy) z / fy, z)
// in the optical frame (z forward, x right, y down), as in depth_image_t.
#pragma once

#include <string>

namespace mc {

struct PinholeCamera {
  int width = 640, height = 480;
  double fx = 570.3, fy = 570.3;  // [px]
  double cx = 319.5, cy = 239.5;  // [px]

  // A camera with square pixels, the principal point in the image centre and the given
  // horizontal field of view [rad].
  static PinholeCamera from_fov(int width, int height, double horizontal_fov);
  // "" when usable, else what is wrong (sizes, non-finite or non-positive focal lengths, ...).
  std::string check() const;
  int pixels() const { return width * height; }
  // The camera of the image whose pixel (i, j) is the block of scale x scale pixels from
  // (scale i, scale j): the same rays through the block centres.
  PinholeCamera downsampled(int scale) const;
};

}  // namespace mc
