// Sec. II, step 1: undistortion by per-pixel depth multipliers, as in CLAMS (Teichman, Miller
// and Thrun 2013): true depth = M(u, v, z) * measured depth z. M is stored on a grid of cells of
// `cell` pixels and depth bins, and interpolated bilinearly in the image and linearly in depth,
// so it is defined at every pixel and depth. MultiplierLearner fits M from frames whose true
// depth is known where they see known flat surfaces (CLAMS uses a SLAM map; in simulation the
// camera pose and the scene's planes are enough).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/perception/image.hpp"

namespace mc {

class DepthMultipliers {
 public:
  DepthMultipliers() = default;
  // All multipliers 1 on a grid for a width x height image.
  DepthMultipliers(int width, int height, int cell, std::vector<double> bin_depths);

  bool empty() const { return values_.empty(); }
  int width() const { return width_; }
  int height() const { return height_; }
  int cell() const { return cell_; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  const std::vector<double>& bin_depths() const { return bins_; }  // [m] increasing, >= 1
  double& at(int cx, int cy, int bin) { return values_[(static_cast<size_t>(bin) * ny_ + cy) * nx_ + cx]; }
  double at(int cx, int cy, int bin) const { return values_[(static_cast<size_t>(bin) * ny_ + cy) * nx_ + cx]; }

  // M at pixel (u, v) for a measured depth z.
  double multiplier(double u, double v, double z) const;
  // z <- M z at every pixel with z > 0.
  void apply(Image<float>& depth) const;
  // The same on a frame of counts of `unit` metres (0 = no return), converted to metres in the
  // same pass; `depth` becomes width() x height().
  void apply(const uint16_t* counts, double unit, Image<float>& depth) const;

  // Plain text: a header line, the bin depths, then the values. Errors name the file.
  void save(const std::string& path, const std::string& comment) const;
  static DepthMultipliers load(const std::string& path);

 private:
  void apply_blocks(const uint16_t* counts, float unit, float* z) const;  // counts null: z in place
  int width_ = 0, height_ = 0, cell_ = 8, nx_ = 0, ny_ = 0;
  std::vector<double> bins_;
  std::vector<double> values_;
  std::vector<float> dense_;               // M at every pixel, bin after bin (for apply)
  std::vector<float> bin_lo_, bin_scale_;  // each bin's depth and 1 / its width (for apply)
  void make_dense();
  friend class MultiplierLearner;
};

// Least squares per (cell, bin) of true = M * measured, bilinear/linear weights as in
// DepthMultipliers::multiplier, so a fitted grid reproduces a smooth multiplier field.
class MultiplierLearner {
 public:
  MultiplierLearner(int width, int height, int cell, std::vector<double> bin_depths);
  // Adds the pixels where both are > 0 and agree within `outlier` (a fraction): the rest do
  // not see the known surfaces (the robot, unknown objects).
  void add(const Image<float>& measured, const Image<float>& truth, double outlier = 0.1);
  // Cells with fewer than `min_weight` samples keep multiplier 1 (or their neighbours' when
  // interpolated). Returns the grid.
  DepthMultipliers result(double min_weight = 20) const;
  int64_t samples() const { return samples_; }

 private:
  DepthMultipliers grid_;
  std::vector<double> sum_xy_, sum_xx_, weight_;
  int64_t samples_ = 0;
};

}  // namespace mc
