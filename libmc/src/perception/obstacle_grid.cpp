#include "mc/perception/obstacle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mc/perception/robot_primitives.hpp"

namespace mc {

std::string ObstacleGridParams::check() const {
  std::ostringstream e;
  if (!(resolution >= 0.005 && resolution <= 1))
    e << "resolution " << resolution << " m must be in [0.005, 1]";
  else if (!(size.minCoeff() > 0) || !std::isfinite(size.sum()))
    e << "size must be > 0";
  else if ((size / resolution).maxCoeff() > 1024)
    e << "size / resolution must be <= 1024 voxels per axis";
  else if (!std::isfinite(z_min))
    e << "z_min must be finite";
  else if (pixel_stride < 1 || pixel_stride > 64)
    e << "pixel_stride must be in [1, 64]";
  else if (!(max_range > 0))
    e << "max_range must be > 0";
  else if (!(self_padding >= 0) || !(support_clearance >= 0))
    e << "self_padding and support_clearance must be >= 0";
  else if (!(support_tilt > 0 && support_tilt < 1.6))
    e << "support_tilt must be in (0, pi/2)";
  else if (!(hit > 0) || !(miss < 0))
    e << "hit must be > 0 and miss < 0";
  else if (!(min < occupied && occupied < max))
    e << "need min < occupied < max";
  return e.str();
}

void add_support_planes(const std::vector<Surface>& surfaces, const Pose& world_T_camera,
                        std::vector<SupportPlane>& out) {
  for (const Surface& s : surfaces) {
    double r2 = 0;
    for (const Vec3& p : s.polygon) r2 = std::max(r2, (p - s.centroid).squaredNorm());
    out.push_back({world_T_camera * s.centroid, world_T_camera.R * s.normal, std::sqrt(r2)});
  }
}

void add_support_planes(const std::vector<MapSurface>& surfaces, std::vector<SupportPlane>& out) {
  for (const MapSurface& s : surfaces) {
    double r2 = 0;
    for (const Vec3& q : s.boundary) r2 = std::max(r2, (q - s.centroid).squaredNorm());
    out.push_back({s.centroid, s.normal, std::sqrt(r2)});
  }
}

ObstacleGrid::ObstacleGrid(ObstacleGridParams params) : params_(params) {
  if (const std::string err = params_.check(); !err.empty()) throw std::invalid_argument("obstacle grid: " + err);
}

void ObstacleGrid::clear() {
  initialised_ = false;
  logodds_.clear();
  mask_.clear();
}

// Marks the voxels from `from` to just before `to` as passed in this frame (Amanatides-Woo).
void ObstacleGrid::trace(const Vec3& from, const Vec3& to) {
  const double res = params_.resolution;
  const Vec3 a = (from - origin_) / res, b = (to - origin_) / res;
  const Vec3 d = b - a;
  int cell[3], end[3], step[3];
  double t_max[3], t_delta[3];
  for (int k = 0; k < 3; ++k) {
    cell[k] = static_cast<int>(std::floor(a[k]));
    end[k] = static_cast<int>(std::floor(b[k]));
    step[k] = d[k] > 0 ? 1 : (d[k] < 0 ? -1 : 0);
    const double next = step[k] > 0 ? cell[k] + 1 - a[k] : a[k] - cell[k];
    t_delta[k] = step[k] != 0 ? 1.0 / std::fabs(d[k]) : INFINITY;
    t_max[k] = step[k] != 0 ? next * t_delta[k] : INFINITY;
  }
  for (int guard = 0; guard < 4 * 1024; ++guard) {
    if (cell[0] == end[0] && cell[1] == end[1] && cell[2] == end[2]) return;
    if (cell[0] >= 0 && cell[1] >= 0 && cell[2] >= 0 && cell[0] < n_[0] && cell[1] < n_[1] && cell[2] < n_[2]) {
      const size_t c = index(cell[0], cell[1], cell[2]);
      if (!mask_[c]) mask_[c] = kPassed, passed_cells_.push_back(c);  // a miss once per frame
    }
    const int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[k] > 1) return;
    cell[k] += step[k];
    t_max[k] += t_delta[k];
  }
}

int ObstacleGrid::insert(const OrganizedCloud& cloud, const NormalImage& normals, const Image<int32_t>& labels,
                         const std::vector<int32_t>& support_labels, const std::vector<SupportPlane>& support,
                         const Pose& world_T_camera, const std::vector<RenderPrimitive>& robot) {
  if (labels.width != cloud.z.width || labels.height != cloud.z.height ||
      normals.valid.width != cloud.z.width >> normals.shift || normals.valid.height != cloud.z.height >> normals.shift)
    throw std::invalid_argument("obstacle grid: labels, normals and cloud differ in size");
  const double cos_tilt = std::cos(params_.support_tilt);
  const double res = params_.resolution;
  if (!initialised_) {
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(std::lround(params_.size[k] / res)));
    origin_ = Vec3(world_T_camera.p.x() - 0.5 * n_[0] * res, world_T_camera.p.y() - 0.5 * n_[1] * res, params_.z_min);
    logodds_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2], 0.0f);
    mask_.assign(logodds_.size(), 0);
    initialised_ = true;
  }
  // The self filter tests a link's bounding sphere first.
  std::vector<double> link_r2;
  for (const RenderPrimitive& link : robot) {
    const double r = (link.type == RenderPrimitive::Type::kBox        ? 0.5 * link.size.norm()
                      : link.type == RenderPrimitive::Type::kCylinder ? std::hypot(link.size.x(), 0.5 * link.size.z())
                                                                      : link.size.x()) +
                     params_.self_padding;
    link_r2.push_back(r * r);
  }
  const Vec3 eye = world_T_camera.p;
  const float hit = static_cast<float>(params_.hit), hi = static_cast<float>(params_.max);
  const double max_range2 = params_.max_range * params_.max_range;
  int hits = 0;
  const int stride = params_.pixel_stride;
  for (int v = stride / 2; v < cloud.z.height; v += stride) {
    for (int u = stride / 2; u < cloud.z.width; u += stride) {
      const float z = cloud.z(u, v);
      if (!(z > 0)) continue;
      const Vec3 pc(cloud.x(u, v), cloud.y(u, v), z);
      if (pc.squaredNorm() > max_range2) continue;
      const Vec3 pw = world_T_camera * pc;
      bool self = false;
      for (size_t r = 0; r < robot.size(); ++r)
        if ((pw - robot[r].pose.p).squaredNorm() <= link_r2[r] && contains(robot[r], pw, params_.self_padding)) {
          self = true;
          break;
        }
      if (self) continue;  // neither obstacle nor free space: the link hides what is behind it
      ray_ends_.push_back(pw);
      const int32_t label = labels(u, v);
      bool on_support = std::find(support_labels.begin(), support_labels.end(), label) != support_labels.end();
      // A pixel the segmenter left out but whose normal is that of a support surface and which
      // lies on its plane is a fragment of it; a riser's normal is horizontal.
      const size_t ni = normals.at(u, v);
      const bool flat =
          normals.valid.data[ni] &&
          std::fabs(world_T_camera.R.row(2).dot(Vec3(normals.nx.data[ni], normals.ny.data[ni], normals.nz.data[ni]))) >=
              cos_tilt;
      for (size_t s = 0; !on_support && flat && s < support.size(); ++s) {
        const SupportPlane& sp = support[s];
        const double h = sp.normal.dot(pw - sp.centroid);
        on_support =
            std::fabs(h) <= params_.support_clearance && (pw - sp.centroid).squaredNorm() <= sp.radius * sp.radius;
      }
      if (on_support) continue;
      const Vec3 g = (pw - origin_) / res;
      const int i = static_cast<int>(std::floor(g.x())), j = static_cast<int>(std::floor(g.y())),
                k = static_cast<int>(std::floor(g.z()));
      if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
      ++hits;
      const size_t cell = index(i, j, k);
      if (mask_[cell]) continue;
      mask_[cell] = kHit;
      hit_cells_.push_back(cell);
    }
  }
  // As OctoMap's scan insertion: a voxel is updated once per frame, and a voxel hit in this
  // frame is not also cleared by it (rays towards the lower part of a riser pass through the
  // voxels of its upper part).
  for (const Vec3& end : ray_ends_) trace(eye, end);
  const float miss = static_cast<float>(params_.miss), lo = static_cast<float>(params_.min);
  for (size_t cell : passed_cells_) {
    logodds_[cell] = std::max(lo, logodds_[cell] + miss);
    mask_[cell] = 0;
  }
  for (size_t cell : hit_cells_) {
    logodds_[cell] = std::min(hi, logodds_[cell] + hit);
    mask_[cell] = 0;
  }
  ray_ends_.clear();
  hit_cells_.clear();
  passed_cells_.clear();
  return hits;
}

void ObstacleGrid::occupancy(std::vector<uint8_t>& out) const {
  out.resize(logodds_.size());
  const float th = static_cast<float>(params_.occupied);
  for (size_t i = 0; i < logodds_.size(); ++i) out[i] = logodds_[i] > th;
}

int ObstacleGrid::occupied_count() const {
  const float th = static_cast<float>(params_.occupied);
  return static_cast<int>(std::count_if(logodds_.begin(), logodds_.end(), [th](float l) { return l > th; }));
}

}  // namespace mc
