#include "mc/perception/depth_sensor_model.hpp"

#include <array>
#include <cmath>
#include <sstream>

namespace mc {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

uint64_t mix64(uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Quantiles of the standard normal distribution at (i + 0.5) / N: a Gaussian sample from 12 random bits.
const std::array<float, 4096>& normal_table() {
  static const std::array<float, 4096> table = [] {
    std::array<float, 4096> t{};
    for (size_t i = 0; i < t.size(); ++i) {
      const double p = (i + 0.5) / t.size();
      double lo = -9, hi = 9;  // Phi(x) = erfc(-x / sqrt 2) / 2 is increasing: bisect
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return table;
}

}  // namespace

std::string DepthSensorModel::check() const {
  std::ostringstream e;
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(min_range) || !finite(max_range) || min_range < 0 || max_range <= min_range)
    e << "range [" << min_range << ", " << max_range << "] m is not an interval of positive depths";
  else if (!finite(noise_a) || !finite(noise_b) || !finite(noise_c) || noise_a < 0 || noise_b < 0 || noise_c < 0)
    e << "noise coefficients must be finite and >= 0";
  else if (!finite(baseline) || !finite(disparity_focal) || !finite(disparity_subpixel) || baseline <= 0 ||
           disparity_focal <= 0 || disparity_subpixel < 0)
    e << "disparity model (baseline " << baseline << ", focal " << disparity_focal << ", subpixel "
      << disparity_subpixel << ") must be positive";
  else if (!(max_incidence > 0 && max_incidence <= kHalfPi))
    e << "max_incidence " << max_incidence << " rad must lie in (0, pi/2]";
  else if (!(edge_jump > 0) || !(edge_dropout >= 0 && edge_dropout <= 1))
    e << "edge_jump must be > 0 and edge_dropout in [0, 1]";
  else if (!finite(distortion_k0) || !finite(distortion_k1) || std::fabs(distortion_k0) > 0.2 ||
           std::fabs(distortion_k1) > 0.1)
    e << "distortion coefficients k0 " << distortion_k0 << ", k1 " << distortion_k1
      << " are not a small smooth distortion (|k0| <= 0.2, |k1| <= 0.1 / m)";
  return e.str();
}

double DepthSensorModel::distortion_factor(const PinholeCamera& cam, double u, double v, double z) const {
  if (!distortion) return 1.0;
  // rho^2 = 1 at the image corners.
  const double du = (u - cam.cx) / (0.5 * cam.width), dv = (v - cam.cy) / (0.5 * cam.height);
  return 1.0 + (distortion_k0 + distortion_k1 * z) * 0.5 * (du * du + dv * dv);
}

double DepthSensorModel::axial_sigma(double z, double incidence) const {
  const double t = std::min(incidence, kHalfPi - 1e-3);
  const double g = t / (kHalfPi - t);
  return noise_a + noise_b * (z - noise_z0) * (z - noise_z0) + noise_c / std::sqrt(std::max(z, 1e-3)) * g * g;
}

void DepthSensorModel::apply(const PinholeCamera& cam, const DepthView& truth, uint64_t frame, double depth_unit,
                             std::vector<uint16_t>& measured) const {
  const int w = truth.width, h = truth.height;
  measured.resize(static_cast<size_t>(w) * h);  // every pixel is written below
  const auto& gauss = normal_table();
  const float cos_max = static_cast<float>(std::cos(max_incidence));

  // Tables instead of per-pixel transcendental functions:
  //  - the incidence term of the noise, theta^2 / (pi/2 - theta)^2, over cos(theta) in 1024 steps;
  //  - the depth of every integer sub-pixel disparity (z = b f q / d_q);
  //  - rho^2 of the distortion for every column and row.
  constexpr int kCosSteps = 1024;
  std::array<float, kCosSteps + 1> grazing{};
  for (int k = 0; k <= kCosSteps; ++k) {
    const double t = std::acos(std::min(1.0, static_cast<double>(k) / kCosSteps));
    const double g = std::min(t, kHalfPi - 1e-3) / (kHalfPi - std::min(t, kHalfPi - 1e-3));
    grazing[k] = static_cast<float>(g * g);
  }
  const bool quantise = disparity_subpixel > 0;
  const double bfq = baseline * disparity_focal * disparity_subpixel;
  std::vector<float> depth_of_disparity;
  if (quantise) {
    const int max_d = static_cast<int>(std::ceil(bfq / std::max(0.05, 0.5 * min_range))) + 1;
    depth_of_disparity.resize(max_d + 1);
    for (int d = 1; d <= max_d; ++d) depth_of_disparity[d] = static_cast<float>(bfq / d);
    depth_of_disparity[0] = 0;
  }
  std::vector<float> du2(w), dv2(h);
  for (int u = 0; u < w; ++u) du2[u] = static_cast<float>(0.5 * std::pow((u - cam.cx) / (0.5 * cam.width), 2));
  for (int v = 0; v < h; ++v) dv2[v] = static_cast<float>(0.5 * std::pow((v - cam.cy) / (0.5 * cam.height), 2));

  const float a = static_cast<float>(noise_a), b = static_cast<float>(noise_b), z0 = static_cast<float>(noise_z0),
              c3 = static_cast<float>(noise_c), k0 = static_cast<float>(distortion_k0),
              k1 = static_cast<float>(distortion_k1), jump = static_cast<float>(1.0 - edge_jump);
  const float fbfq = static_cast<float>(bfq), lo = static_cast<float>(min_range), hi = static_cast<float>(max_range);
  const float inv_unit = static_cast<float>(1.0 / depth_unit);
  const uint64_t drop_limit = static_cast<uint64_t>(edge_dropout * static_cast<double>(1ull << 24));
  const int max_d = quantise ? static_cast<int>(depth_of_disparity.size()) - 1 : 0;
  const uint64_t frame_key = mix64(seed * 0x9e3779b97f4a7c15ull + frame);
  const float* zt = truth.depth.data();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      measured[i] = 0;  // no return, unless one is made below
      const float z = zt[i];
      if (z <= 0) continue;
      const float c = truth.cos_incidence[i];
      if (c < cos_max) continue;  // grazing: no return
      const uint64_t r = mix64(frame_key ^ (i * 0xd1b54a32d192ed69ull));
      if (noise && drop_limit > 0) {
        // A nearer 4-neighbour: this pixel is at a depth edge, in the projector's shadow or not.
        const float lim = z * jump;
        const bool edge =
            (u > 0 && zt[i - 1] > 0 && zt[i - 1] < lim) || (u + 1 < w && zt[i + 1] > 0 && zt[i + 1] < lim) ||
            (v > 0 && zt[i - w] > 0 && zt[i - w] < lim) || (v + 1 < h && zt[i + w] > 0 && zt[i + w] < lim);
        if (edge && (r >> 40) < drop_limit) continue;
      }
      float zm = distortion ? z * (1.0f + (k0 + k1 * z) * (du2[u] + dv2[v])) : z;
      if (noise) {
        const float g2 = grazing[static_cast<int>(c * kCosSteps)];
        const float sigma = a + b * (zm - z0) * (zm - z0) + c3 / std::sqrt(zm) * g2;
        zm += sigma * gauss[r & 4095];
      }
      if (quantise) {
        if (!(zm > 0)) continue;
        const int d = static_cast<int>(fbfq / zm + 0.5f);
        if (d < 1 || d > max_d) continue;
        zm = depth_of_disparity[d];
      }
      if (!(zm >= lo && zm <= hi)) continue;
      const float counts = zm * inv_unit + 0.5f;
      if (counts >= 1 && counts < 65536.0f) measured[i] = static_cast<uint16_t>(counts);
    }
  }
}

}  // namespace mc
