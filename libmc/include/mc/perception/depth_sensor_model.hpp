// What a structured-light RGB-D camera of the Asus Xtion / Kinect class does to the true depth,
// term by term, each from a published model (defaults are those papers' figures):
//  - a smooth multiplicative distortion: measured = true * (1 + (k0 + k1 z) rho^2), rho the
//    distance from the principal point with the image corners at 1. Large planes bend away from
//    the camera towards the corners; CLAMS (Teichman, Miller and Thrun 2013) measures and
//    removes distortions of this kind, growing with range, per pixel.
//  - axial noise sigma(z, theta) = a + b (z - z0)^2 + c / sqrt(z) * theta^2 / (pi/2 - theta)^2
//    (Nguyen, Izadi and Lovell 2012, eq. 2: a = 1.2 mm, b = 1.9 mm/m^2, z0 = 0.4 m, c = 0.1 mm m^0.5;
//    theta is the incidence angle);
//  - disparity quantisation: z = b f / d with d in steps of 1/8 px (Khoshelham and Elberink 2012:
//    baseline 7.5 cm, f = 580 px), the steps that grow with z^2;
//  - no return outside [min_range, max_range] (0.5-4.5 m, the Xtion's data sheet from
//    OpenNI), beyond a maximum incidence angle, and, with some probability, next to a depth
//    edge (the projector's shadow).
// Noise is a function of (seed, frame, pixel) only: the same seed renders the same frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/perception/camera.hpp"
#include "mc/perception/depth_renderer.hpp"

namespace mc {

struct DepthSensorModel {
  double min_range = 0.5, max_range = 4.5;  // [m]
  double noise_a = 0.0012, noise_b = 0.0019, noise_z0 = 0.4, noise_c = 0.0001;
  double baseline = 0.075, disparity_focal = 580, disparity_subpixel = 8;  // 0 subpixel: no quantisation
  double max_incidence = 1.40;                                             // [rad] beyond it no return (80 deg)
  double edge_jump = 0.03;                            // a 4-neighbour nearer by this fraction of z is a depth edge
  double edge_dropout = 0.5;                          // probability of losing a return at a depth edge
  double distortion_k0 = 0.0, distortion_k1 = 0.008;  // [1], [1/m]
  bool noise = true, distortion = true;
  uint64_t seed = 1;

  std::string check() const;  // "" when every term is usable
  // The multiplicative distortion at pixel (u, v) and true depth z.
  double distortion_factor(const PinholeCamera& camera, double u, double v, double z) const;
  double axial_sigma(double z, double incidence) const;

  // Measured depth in counts of `depth_unit` metres (0 = no return).
  void apply(const PinholeCamera& camera, const DepthView& truth, uint64_t frame, double depth_unit,
             std::vector<uint16_t>& measured) const;
};

}  // namespace mc
