// Synthetic observations for the continuous map's tests and benchmark: a horizontal rectangle as
// the segmenter would report it, seen from a head camera at a given pose.
#pragma once

#include <cmath>

#include "mc/perception/segmentation.hpp"

namespace mc::test {

// The rectangle [x0, x1] x [y0, y1] at height z (world), in the optical frame of a camera at
// `world_T_camera`; `whole` = false: cut by the image border.
inline Surface horizontal_rectangle(double x0, double x1, double y0, double y1, double z, const Pose& world_T_camera,
                                    bool whole = true) {
  Surface s;
  const Pose c_T_w = world_T_camera.inverse();
  s.normal = c_T_w.R * Vec3::UnitZ();
  s.centroid = c_T_w * Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / n;
    s.boundary_points.push_back(c_T_w * Vec3(x0 + t * (x1 - x0), y0, z));
    s.boundary_points.push_back(c_T_w * Vec3(x1, y0 + t * (y1 - y0), z));
    s.boundary_points.push_back(c_T_w * Vec3(x1 - t * (x1 - x0), y1, z));
    s.boundary_points.push_back(c_T_w * Vec3(x0, y1 - t * (y1 - y0), z));
  }
  s.polygon = {c_T_w * Vec3(x0, y0, z), c_T_w * Vec3(x1, y0, z), c_T_w * Vec3(x1, y1, z), c_T_w * Vec3(x0, y1, z)};
  s.area = (x1 - x0) * (y1 - y0);
  s.touches_image_border = !whole;
  return s;
}

// A head camera at (x, y, 1.6 m) looking 1 rad below the horizon along +x turned by `yaw`.
inline Pose head_camera_at(double x, double y, double yaw) {
  Pose p;
  p.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() *
        (Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitZ()) * Eigen::AngleAxisd(-M_PI / 2 - 1.0, Vec3::UnitX()))
            .toRotationMatrix();
  p.p = Vec3(x, y, 1.6);
  return p;
}

}  // namespace mc::test
