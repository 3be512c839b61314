#include "mc/perception/depth_multipliers.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mc {

namespace {

// Grid coordinate of pixel coordinate p for cells of `cell` pixels (cell centres at integers).
inline void cell_coord(double p, int cell, int n, int& i0, double& t) {
  double g = (p + 0.5) / cell - 0.5;
  g = std::clamp(g, 0.0, static_cast<double>(n - 1));
  i0 = std::min(static_cast<int>(g), n - 2 < 0 ? 0 : n - 2);
  t = n > 1 ? g - i0 : 0.0;
}

inline void bin_coord(const std::vector<double>& bins, double z, int& b0, double& t) {
  const int n = static_cast<int>(bins.size());
  if (n == 1 || z <= bins.front()) {
    b0 = 0;
    t = 0;
    return;
  }
  if (z >= bins.back()) {
    b0 = n - 2;
    t = 1;
    return;
  }
  b0 = static_cast<int>(std::upper_bound(bins.begin(), bins.end(), z) - bins.begin()) - 1;
  t = (z - bins[b0]) / (bins[b0 + 1] - bins[b0]);
}

void check_bins(const std::vector<double>& bins) {
  if (bins.empty()) throw std::invalid_argument("depth multipliers need at least one depth bin");
  for (size_t i = 0; i < bins.size(); ++i) {
    if (!std::isfinite(bins[i]) || bins[i] <= 0 || (i > 0 && bins[i] <= bins[i - 1]))
      throw std::invalid_argument("depth multiplier bins must be positive and increasing");
  }
}

}  // namespace

DepthMultipliers::DepthMultipliers(int width, int height, int cell, std::vector<double> bin_depths)
    : width_(width), height_(height), cell_(cell), bins_(std::move(bin_depths)) {
  if (width < 1 || height < 1 || cell < 1 || cell > std::max(width, height))
    throw std::invalid_argument("depth multipliers: bad image size or cell size");
  check_bins(bins_);
  nx_ = (width + cell - 1) / cell;
  ny_ = (height + cell - 1) / cell;
  values_.assign(static_cast<size_t>(nx_) * ny_ * bins_.size(), 1.0);
  make_dense();
}

double DepthMultipliers::multiplier(double u, double v, double z) const {
  int i, j, b;
  double tu, tv, tz;
  cell_coord(u, cell_, nx_, i, tu);
  cell_coord(v, cell_, ny_, j, tv);
  bin_coord(bins_, z, b, tz);
  const int i1 = std::min(i + 1, nx_ - 1), j1 = std::min(j + 1, ny_ - 1);
  auto plane = [&](int bin) {
    return (1 - tv) * ((1 - tu) * at(i, j, bin) + tu * at(i1, j, bin)) +
           tv * ((1 - tu) * at(i, j1, bin) + tu * at(i1, j1, bin));
  };
  const int b1 = std::min(b + 1, static_cast<int>(bins_.size()) - 1);
  return (1 - tz) * plane(b) + tz * plane(b1);
}

void DepthMultipliers::make_dense() {
  const size_t n = static_cast<size_t>(width_) * height_, nb = bins_.size();
  // One plane per bin and a copy of the last, so that bin b + 1 exists for every bin b.
  dense_.assign((nb + 1) * n, 0.0f);
  for (size_t b = 0; b < nb; ++b) {
    for (int v = 0; v < height_; ++v)
      for (int u = 0; u < width_; ++u)
        dense_[b * n + static_cast<size_t>(v) * width_ + u] = static_cast<float>(multiplier(u, v, bins_[b]));
  }
  std::copy_n(dense_.begin() + static_cast<std::ptrdiff_t>((nb - 1) * n), n,
              dense_.begin() + static_cast<std::ptrdiff_t>(nb * n));
  // Measured depth in mm to its bin and the weight of the next bin: the same clamping as
  // multiplier() (below the first bin its value, beyond the last the last's).
  bin_lo_.resize(nb);
  bin_scale_.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    bin_lo_[b] = static_cast<float>(bins_[b]);
    bin_scale_[b] = b + 1 < nb ? static_cast<float>(1.0 / (bins_[b + 1] - bins_[b])) : 0.0f;
  }
}

void DepthMultipliers::apply(Image<float>& depth) const {
  if (depth.width != width_ || depth.height != height_)
    throw std::invalid_argument("depth multipliers are for " + std::to_string(width_) + "x" + std::to_string(height_) +
                                " images, not " + std::to_string(depth.width) + "x" + std::to_string(depth.height));
  apply_blocks(nullptr, 0.0f, depth.data.data());
}

void DepthMultipliers::apply(const uint16_t* counts, double unit, Image<float>& depth) const {
  depth.reshape(width_, height_);  // written whole below
  apply_blocks(counts, static_cast<float>(unit), depth.data.data());
}

void DepthMultipliers::apply_blocks(const uint16_t* counts, float unit, float* z) const {
  const int nb = static_cast<int>(bins_.size());
  const size_t n = static_cast<size_t>(width_) * height_;
  const float* lo = bin_lo_.data();
  const float* scale = bin_scale_.data();
  const float* dense = dense_.data();
  // Blocks of pixels whose depths share a bin (most of them: depth varies slowly) take the
  // vectorised loop; a block across bins takes the pixel-by-pixel one. With `counts`, each block
  // is converted to metres first, into z, where the rest of the block's work finds it in cache.
  constexpr size_t kBlock = 16;
  auto bin_of = [&](float zi) {
    int bin = 0;
    for (int k = 1; k + 1 < nb; ++k) bin += zi > lo[k];  // the bin below zi
    return bin;
  };
  auto pixel = [&](size_t i) {
    const float zi = z[i];
    const int bin = bin_of(zi);
    const float t = std::clamp((zi - lo[bin]) * scale[bin], 0.0f, 1.0f);
    const float* m = dense + static_cast<size_t>(bin) * n + i;
    z[i] = zi * (m[0] + t * (m[n] - m[0]));  // 0 stays 0
  };
  auto convert = [&](size_t i, size_t len) {
    if (!counts) return;
    const uint16_t* __restrict in = counts + i;
    float* __restrict out = z + i;
    for (size_t k = 0; k < len; ++k) out[k] = static_cast<float>(in[k]) * unit;
  };
  size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    convert(i, kBlock);
    float zmin = 1e30f, zmax = 0;  // over the returns (0, no return, stays 0 in any bin)
#pragma omp simd reduction(min : zmin) reduction(max : zmax)
    for (size_t k = 0; k < kBlock; ++k) {
      const float zk = z[i + k];
      zmin = std::min(zmin, zk > 0 ? zk : 1e30f), zmax = std::max(zmax, zk);
    }
    if (zmax == 0) continue;  // no return in the block: it stays 0
    const int bin = bin_of(zmax), low = bin_of(zmin);
    if (bin == low + 1) {  // across one bin's edge (a surface at that depth): the bin per pixel, vectorised
      const float edge = lo[bin], l0 = lo[low], s0 = scale[low], l1 = lo[bin], s1 = scale[bin];
      const float* __restrict m0 = dense + static_cast<size_t>(low) * n + i;
      const float* __restrict m1 = m0 + n;
      const float* __restrict m2 = m1 + n;
      float* __restrict out = z + i;
      for (size_t k = 0; k < kBlock; ++k) {
        const bool upper = out[k] > edge;
        const float a = upper ? m1[k] : m0[k], b = upper ? m2[k] : m1[k];
        const float t = std::clamp((out[k] - (upper ? l1 : l0)) * (upper ? s1 : s0), 0.0f, 1.0f);
        out[k] *= a + t * (b - a);
      }
      continue;
    }
    if (bin != low) {
      for (size_t k = 0; k < kBlock; ++k) pixel(i + k);
      continue;
    }
    const float l = lo[bin], s = scale[bin];
    const float* __restrict m0 = dense + static_cast<size_t>(bin) * n + i;
    const float* __restrict m1 = m0 + n;
    float* __restrict out = z + i;
    for (size_t k = 0; k < kBlock; ++k) {
      const float t = std::clamp((out[k] - l) * s, 0.0f, 1.0f);
      out[k] *= m0[k] + t * (m1[k] - m0[k]);
    }
  }
  convert(i, n - i);
  for (; i < n; ++i) pixel(i);
}

void DepthMultipliers::save(const std::string& path, const std::string& comment) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write depth multipliers to " + path);
  out << "# depth multipliers (CLAMS): true depth = M * measured. " << comment << "\n";
  out << "mc_depth_multipliers 1 " << width_ << " " << height_ << " " << cell_ << " " << bins_.size() << "\n";
  out.precision(17);
  for (double b : bins_) out << b << " ";
  out << "\n";
  out.precision(9);
  for (size_t i = 0; i < values_.size(); ++i) out << values_[i] << ((i + 1) % nx_ == 0 ? "\n" : " ");
  if (!out) throw std::runtime_error("error writing depth multipliers to " + path);
}

DepthMultipliers DepthMultipliers::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read depth multipliers " + path);
  std::string line;
  do {
    if (!std::getline(in, line)) throw std::runtime_error(path + ": no header (not a depth multiplier file)");
  } while (!line.empty() && line[0] == '#');
  std::istringstream head(line);
  std::string magic;
  int version = 0, w = 0, h = 0, cell = 0;
  size_t nb = 0;
  head >> magic >> version >> w >> h >> cell >> nb;
  if (magic != "mc_depth_multipliers" || version != 1 || !head || nb == 0 || nb > 64)
    throw std::runtime_error(path + ": not a version 1 depth multiplier file");
  std::vector<double> bins(nb);
  for (double& b : bins) in >> b;
  if (!in) throw std::runtime_error(path + ": truncated bin depths");
  DepthMultipliers m;
  try {
    m = DepthMultipliers(w, h, cell, bins);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  for (double& v : m.values_) {
    in >> v;
    if (!in) throw std::runtime_error(path + ": truncated values (" + std::to_string(m.values_.size()) + " expected)");
    if (!std::isfinite(v) || v < 0.5 || v > 2.0)
      throw std::runtime_error(path + ": multiplier " + std::to_string(v) + " outside [0.5, 2]");
  }
  m.make_dense();
  return m;
}

MultiplierLearner::MultiplierLearner(int width, int height, int cell, std::vector<double> bin_depths)
    : grid_(width, height, cell, std::move(bin_depths)) {
  const size_t n = static_cast<size_t>(grid_.nx_) * grid_.ny_ * grid_.bins_.size();
  sum_xy_.assign(n, 0.0);
  sum_xx_.assign(n, 0.0);
  weight_.assign(n, 0.0);
}

void MultiplierLearner::add(const Image<float>& measured, const Image<float>& truth, double outlier) {
  const int w = grid_.width_, h = grid_.height_;
  if (measured.width != w || measured.height != h || truth.width != w || truth.height != h)
    throw std::invalid_argument("MultiplierLearner::add: image sizes differ from the grid's");
  const int nx = grid_.nx_, ny = grid_.ny_;
  const int nb = static_cast<int>(grid_.bins_.size());
  for (int v = 0; v < h; ++v) {
    int j;
    double tv;
    cell_coord(v, grid_.cell_, ny, j, tv);
    const int j1 = std::min(j + 1, ny - 1);
    for (int u = 0; u < w; ++u) {
      const double x = measured(u, v), y = truth(u, v);
      if (x <= 0 || y <= 0 || std::fabs(y / x - 1) > outlier) continue;
      int i, b;
      double tu, tz;
      cell_coord(u, grid_.cell_, nx, i, tu);
      bin_coord(grid_.bins_, x, b, tz);
      const int i1 = std::min(i + 1, nx - 1), b1 = std::min(b + 1, nb - 1);
      const int ci[4] = {i, i1, i, i1}, cj[4] = {j, j, j1, j1};
      const double cw[4] = {(1 - tu) * (1 - tv), tu * (1 - tv), (1 - tu) * tv, tu * tv};
      for (int k = 0; k < 4; ++k) {
        for (int s = 0; s < 2; ++s) {
          const double wk = cw[k] * (s == 0 ? 1 - tz : tz);
          if (wk <= 0) continue;
          const size_t idx = (static_cast<size_t>(s == 0 ? b : b1) * ny + cj[k]) * nx + ci[k];
          sum_xy_[idx] += wk * x * y;
          sum_xx_[idx] += wk * x * x;
          weight_[idx] += wk;
        }
      }
      ++samples_;
    }
  }
}

DepthMultipliers MultiplierLearner::result(double min_weight) const {
  DepthMultipliers m = grid_;
  const int nx = grid_.nx_, ny = grid_.ny_, nb = static_cast<int>(grid_.bins_.size());
  std::vector<char> known(m.values_.size(), 0);
  for (size_t i = 0; i < m.values_.size(); ++i) {
    if (weight_[i] >= min_weight && sum_xx_[i] > 0) {
      m.values_[i] = sum_xy_[i] / sum_xx_[i];
      known[i] = 1;
    }
  }
  // Cells without data take the nearest known value of the same bin along rows, then columns.
  for (int b = 0; b < nb; ++b) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const size_t idx = (static_cast<size_t>(b) * ny + j) * nx + i;
          if (known[idx]) continue;
          int best = -1, best_d = 1 << 30;
          const int n = pass == 0 ? nx : ny;
          for (int k = 0; k < n; ++k) {
            const size_t o =
                pass == 0 ? (static_cast<size_t>(b) * ny + j) * nx + k : (static_cast<size_t>(b) * ny + k) * nx + i;
            const int d = std::abs(k - (pass == 0 ? i : j));
            if (known[o] && d < best_d) {
              best_d = d;
              best = static_cast<int>(o);
            }
          }
          if (best >= 0) {
            m.values_[idx] = m.values_[best];
            known[idx] = 2;
          }
        }
      }
    }
  }
  m.make_dense();
  return m;
}

}  // namespace mc
