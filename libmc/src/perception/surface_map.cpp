#include "mc/perception/surface_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Area and area centroid of a polygon in its plane (normal n).
void polygon_area(const std::vector<Vec3>& poly, const Vec3& n, double& area, Vec3& centroid) {
  area = 0;
  centroid = Vec3::Zero();
  if (poly.size() < 3) return;
  const Vec3 o = poly[0];
  Vec3 acc = Vec3::Zero();
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    const double a = 0.5 * (poly[i] - o).cross(poly[i + 1] - o).dot(n);
    area += a;
    acc += a * (o + poly[i] + poly[i + 1]) / 3.0;
  }
  if (std::fabs(area) > 1e-12) centroid = acc / area;
  area = std::fabs(area);
}

// Is q (on the plane) inside the polygon? Crossing number in the plane's coordinates.
bool inside(const std::vector<Vec3>& poly, const Vec3& n, const Vec3& q) {
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  bool in = false;
  const double qx = q.dot(e1), qy = q.dot(e2);
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i].dot(e1), yi = poly[i].dot(e2), xj = poly[j].dot(e1), yj = poly[j].dot(e2);
    if ((yi > qy) != (yj > qy) && qx < (xj - xi) * (qy - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

double radius(const std::vector<Vec3>& points, const Vec3& c) {
  double r = 0;
  for (const Vec3& p : points) r = std::max(r, (p - c).squaredNorm());
  return std::sqrt(r);
}

}  // namespace

// Do the boundaries of a map surface and an observation overlap? Their bounding circles first,
// then a sample of each one's boundary inside the other.
bool SurfaceMap::overlap(const MapSurface& m, const Observation& o, double centroid_distance) const {
  if (m.boundary.size() < 3 || o.points.size() < 3) return false;
  if (centroid_distance > radius(m.boundary, m.centroid) + o.radius) return false;
  const size_t step = std::max<size_t>(1, o.points.size() / 64);
  for (size_t k = 0; k < o.points.size(); k += step)
    if (inside(m.boundary, m.normal, o.points[k])) return true;
  for (const Vec3& q : m.boundary)
    if (inside(o.points, o.normal, q)) return true;
  return false;
}

std::string SurfaceMapParams::check() const {
  std::ostringstream e;
  if (bins < 8 || bins > 4096)
    e << "bins " << bins << " must be in [8, 4096]";
  else if (!(gain > 0 && gain <= 1))
    e << "gain must be in (0, 1]";
  else if (!(match_distance > 0) || !(match_angle > 0) || !(match_offset > 0))
    e << "match_distance, match_angle and match_offset must be > 0";
  else if (min_matches < 1)
    e << "min_matches must be >= 1";
  else if (max_iterations < 1)
    e << "max_iterations must be >= 1";
  else if (!(max_correction > 0))
    e << "max_correction must be > 0";
  else if (!(drift_floor >= 0) || !(drift_per_metre >= 0))
    e << "drift_floor and drift_per_metre must be >= 0";
  else if (!(odometry_noise_position > 0) || !(odometry_noise_rotation > 0))
    e << "odometry_noise_position and odometry_noise_rotation must be > 0";
  else if (const std::string a = alignment.check(); !a.empty())
    e << "alignment: " << a;
  return e.str();
}

SurfaceMap::SurfaceMap(SurfaceMapParams params) : params_(params) {
  if (const std::string err = params_.check(); !err.empty()) throw std::invalid_argument("surface map: " + err);
}

void SurfaceMap::clear() {
  surfaces_.clear();
  initialised_ = false;
  next_id_ = 1;
  travelled_ = 0;
  pose_covariance_.setZero();
}

void SurfaceMap::rebase(const Pose& world_T_camera) {
  last_world_T_camera_ = world_T_camera;
  odometry_map_T_world_ = map_T_camera_ * world_T_camera.inverse();  // the estimate now counts as no drift
  travelled_ = 0;
}

// Do two surfaces lie in one plane: normals within match_angle, each centroid within match_offset
// of the other's plane?
bool SurfaceMap::same_plane(const Vec3& c1, const Vec3& n1, const Vec3& c2, const Vec3& n2) const {
  return n1.dot(n2) >= std::cos(params_.match_angle) && std::fabs(n1.dot(c2 - c1)) <= params_.match_offset &&
         std::fabs(n2.dot(c1 - c2)) <= params_.match_offset;
}

std::vector<int> SurfaceMap::match(const std::vector<Observation>& obs) const {
  // Greedy one-to-one by centroid distance among the pairs that agree in normal and plane.
  struct Pair {
    double d;
    int o, m;
  };
  std::vector<Pair> pairs;
  for (size_t o = 0; o < obs.size(); ++o) {
    for (size_t m = 0; m < surfaces_.size(); ++m) {
      const MapSurface& s = surfaces_[m];
      if (!same_plane(s.centroid, s.normal, obs[o].centroid, obs[o].normal)) continue;
      const double d = (obs[o].centroid - s.centroid).norm();
      // Near centroids, or (a surface seen in part) overlapping boundaries.
      if (d <= params_.match_distance || overlap(s, obs[o], d))
        pairs.push_back({d, static_cast<int>(o), static_cast<int>(m)});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d < b.d || (a.d == b.d && (a.o < b.o || (a.o == b.o && a.m < b.m)));
  });
  std::vector<int> out(obs.size(), -1);
  std::vector<char> taken(surfaces_.size(), 0);
  for (const Pair& p : pairs) {
    if (out[p.o] >= 0 || taken[p.m]) continue;
    out[p.o] = p.m;
    taken[p.m] = 1;
  }
  return out;
}

void SurfaceMap::rebuild_boundary(MapSurface& m, const std::vector<Vec3>& points) const {
  // Angular bins about the centroid in the surface's plane; the farthest point of each bin.
  const Vec3 e1 = m.normal.unitOrthogonal(), e2 = m.normal.cross(e1);
  const int nb = params_.bins;
  std::vector<double> best(nb, -1.0);
  std::vector<Vec3> keep(nb);
  for (const Vec3& p : points) {
    const Vec3 q = p - m.normal.dot(p - m.centroid) * m.normal;  // onto the plane
    const Vec3 d = q - m.centroid;
    const double a = std::atan2(d.dot(e2), d.dot(e1));
    int b = static_cast<int>(std::floor((a + kPi) / (2 * kPi) * nb));
    b = std::clamp(b, 0, nb - 1);
    const double r = d.squaredNorm();
    if (r > best[b]) best[b] = r, keep[b] = q;
  }
  m.boundary.clear();
  for (int b = 0; b < nb; ++b)
    if (best[b] >= 0) m.boundary.push_back(keep[b]);  // increasing angle about n: counter-clockwise from above
  Vec3 c;
  polygon_area(m.boundary, m.normal, m.area, c);
}

void SurfaceMap::fuse(MapSurface& m, const Observation& o, bool pose_observed, int64_t utime) {
  const double g = params_.gain;
  // The centroid follows whole views by the low-pass; the first whole view replaces what views
  // of parts suggested; a view of a part does not move it (its centroid is not the surface's).
  if (o.complete && !m.complete)
    m.centroid = o.centroid;
  else if (o.complete)
    m.centroid = (1 - g) * m.centroid + g * o.centroid;
  m.normal = ((1 - g) * m.normal + g * o.normal).normalized();
  if (m.complete && !pose_observed) {
    if (!o.complete) m.centroid -= m.normal.dot(m.centroid - o.centroid) * g * m.normal;  // the plane's offset only
    ++m.observations;
    m.last_seen_utime = utime;
    return;
  }
  std::vector<Vec3> points = m.boundary;
  points.insert(points.end(), o.points.begin(), o.points.end());
  rebuild_boundary(m, points);
  if (!m.complete && !o.complete) {
    // Only parts seen so far: centre the bins on the union's area centroid.
    double a;
    Vec3 c;
    polygon_area(m.boundary, m.normal, a, c);
    if (a > 0) {
      m.centroid = c - m.normal.dot(c - m.centroid) * m.normal;
      rebuild_boundary(m, points);
    }
  }
  m.complete = m.complete || o.complete;
  ++m.observations;
  m.last_seen_utime = utime;
}

MapUpdate SurfaceMap::update(const std::vector<Surface>& surfaces, const Pose& world_T_camera, int64_t utime) {
  MapUpdate up;
  up.observed = static_cast<int>(surfaces.size());
  if (!initialised_) {
    world_T_map_ = world_T_camera;
    map_T_camera_ = Pose();
    last_world_T_camera_ = world_T_camera;
    odometry_map_T_world_ = world_T_map_.inverse();
    travelled_ = 0;
    initialised_ = true;
  } else {
    // Prediction: the last estimate moved by the camera's motion between the frames' poses.
    const Vec3 before = map_T_camera_.p;
    map_T_camera_ = map_T_camera_ * (last_world_T_camera_.inverse() * world_T_camera);
    const double moved = (world_T_camera.p - last_world_T_camera_.p).norm();
    travelled_ += moved;
    last_world_T_camera_ = world_T_camera;
    // ... and its uncertainty: the error about the old camera position seen about the new one
    // (a rotation error moves a point by w x (its offset)), plus the odometry's noise.
    Eigen::Matrix<double, 6, 6> shift = Eigen::Matrix<double, 6, 6>::Identity();
    shift.topRightCorner<3, 3>() = -skew(map_T_camera_.p - before);
    const double dp = params_.drift_per_metre;
    const double qp = params_.odometry_noise_position * params_.odometry_noise_position + dp * dp * moved;
    const double qr = params_.odometry_noise_rotation * params_.odometry_noise_rotation + dp * dp * moved;
    pose_covariance_ = shift * pose_covariance_ * shift.transpose();
    pose_covariance_.topLeftCorner<3, 3>().diagonal().array() += qp;
    if (params_.tilt_from_odometry) {  // the IMU keeps roll and pitch: only yaw drifts
      const Vec3 v = world_T_map_.R.transpose() * Vec3::UnitZ();
      pose_covariance_.bottomRightCorner<3, 3>() += qr * v * v.transpose();
    } else {
      pose_covariance_.bottomRightCorner<3, 3>().diagonal().array() += qr;
    }
  }
  const Pose odometry = odometry_map_T_world_ * world_T_camera;  // map frame
  const double drift_budget = params_.drift_floor + params_.drift_per_metre * travelled_;
  // Observations in the camera frame.
  std::vector<Observation> cam_obs;
  for (const Surface& s : surfaces) {
    Observation o;
    o.centroid = s.centroid;
    o.normal = s.normal;
    o.points = s.boundary_points;
    o.complete = s.whole();
    o.area = s.area;
    o.radius = radius(o.points, o.centroid);
    cam_obs.push_back(std::move(o));
  }
  auto to_map = [&](const Pose& T) {
    std::vector<Observation> out = cam_obs;
    for (Observation& o : out) {
      o.centroid = T * o.centroid;
      o.normal = T.R * o.normal;
      for (Vec3& p : o.points) p = T * p;
    }
    return out;
  };

  // Each round matches at the current estimate and aligns the prediction's observations with
  // those matches: the correction is from the prediction, where the prior is centred.
  const Pose predicted = map_T_camera_;
  const std::vector<Observation> predicted_obs = to_map(predicted);
  std::vector<Observation> obs = predicted_obs;
  std::vector<int> matches = match(obs);
  const AlignmentPrior prior{pose_covariance_, predicted.p};
  Eigen::Matrix<double, 6, 6> posterior = pose_covariance_;  // the prediction's, unless aligned
  const std::optional<Vec3> vertical =
      params_.tilt_from_odometry ? std::optional<Vec3>(world_T_map_.R.transpose() * Vec3::UnitZ()) : std::nullopt;
  if (!surfaces_.empty()) {
    for (int it = 0; it < params_.max_iterations; ++it) {
      up.iterations = it + 1;
      std::vector<SurfaceMatch> pairs;
      for (size_t o = 0; o < obs.size(); ++o) {
        if (matches[o] < 0) continue;
        const MapSurface& m = surfaces_[matches[o]];
        const Observation& p = predicted_obs[o];
        pairs.push_back({p.centroid, p.normal, m.centroid, m.normal, p.complete && m.complete});
      }
      if (static_cast<int>(pairs.size()) < params_.min_matches) {
        up.note = std::to_string(pairs.size()) + " matches: camera pose trusted";
        break;
      }
      const Alignment a = align_to_map(pairs, params_.alignment, vertical, &prior);
      up.directions = a.directions;
      const Pose& total = a.correction;  // from the prediction
      const double angle = Eigen::AngleAxisd(total.R).angle();
      const Pose drift = (total * predicted) * odometry.inverse();  // from the odometry's pose
      const double drift_angle = Eigen::AngleAxisd(drift.R).angle();
      const bool too_large = total.p.norm() > params_.max_correction || angle > params_.max_correction;
      if (too_large || drift.p.norm() > drift_budget || drift_angle > drift_budget) {
        std::ostringstream note;
        if (too_large)
          note << "alignment of " << total.p.norm() << " m, " << angle << " rad refused: camera pose trusted";
        else
          note << "alignment refused: it would put the camera " << drift.p.norm() << " m, " << drift_angle
               << " rad from its odometry (at most " << drift_budget << " after " << travelled_
               << " m travelled): camera pose trusted";
        up.note = note.str();
        // Back to the prediction, and its matches.
        map_T_camera_ = predicted;
        posterior = pose_covariance_;
        up.correction = Pose();
        up.aligned = false;
        up.observed_directions = 0;
        obs = to_map(map_T_camera_);
        matches = match(obs);
        break;
      }
      up.observed_directions = a.observed_directions;
      map_T_camera_ = total * predicted;
      up.correction = total;
      up.aligned = true;
      posterior = a.covariance;
      obs = to_map(map_T_camera_);
      const std::vector<int> again = match(obs);
      if (again == matches) break;
      matches = again;
    }
  }

  pose_covariance_ = posterior;

  for (size_t o = 0; o < obs.size(); ++o) {
    if (matches[o] >= 0) {
      fuse(surfaces_[matches[o]], obs[o], up.observed_directions == up.directions, utime);
      ++up.matched;
      ++up.fused;
      continue;
    }
    // A second piece of a matched surface (an occluder, the robot's own leg, splits the floor in
    // the image): fused into the surface it overlaps, not added as another.
    if (const int m = overlapping(obs[o]); m >= 0) {
      fuse(surfaces_[static_cast<size_t>(m)], obs[o], up.observed_directions == up.directions, utime);
      ++up.fused;
      continue;
    }
    MapSurface m;
    m.id = next_id_++;
    m.centroid = obs[o].centroid;
    m.normal = obs[o].normal;
    m.complete = obs[o].complete;
    m.observations = 1;
    m.last_seen_utime = utime;
    rebuild_boundary(m, obs[o].points);
    surfaces_.push_back(std::move(m));
    ++up.added;
  }
  up.merged = merge_overlapping();
  return up;
}

int SurfaceMap::overlapping(const Observation& o) const {
  int best = -1;
  double best_d = 0;
  for (size_t m = 0; m < surfaces_.size(); ++m) {
    const MapSurface& s = surfaces_[m];
    if (!same_plane(s.centroid, s.normal, o.centroid, o.normal)) continue;
    const double d = (o.centroid - s.centroid).norm();
    if ((best < 0 || d < best_d) && overlap(s, o, d)) best = static_cast<int>(m), best_d = d;
  }
  return best;
}

int SurfaceMap::merge_overlapping() {
  // Map surfaces that grew into each other (pieces of one surface seen apart, then together):
  // one surface with the older id, its boundary from both.
  int merged = 0;
  for (size_t i = 0; i < surfaces_.size(); ++i) {
    for (size_t j = i + 1; j < surfaces_.size();) {
      MapSurface& a = surfaces_[i];
      const MapSurface& b = surfaces_[j];
      Observation o;
      o.centroid = b.centroid, o.normal = b.normal, o.points = b.boundary, o.complete = b.complete;
      o.radius = radius(b.boundary, b.centroid);
      if (!same_plane(a.centroid, a.normal, b.centroid, b.normal) || !overlap(a, o, (a.centroid - b.centroid).norm())) {
        ++j;
        continue;
      }
      std::vector<Vec3> points = a.boundary;
      points.insert(points.end(), b.boundary.begin(), b.boundary.end());
      if (b.complete && !a.complete) a.centroid = b.centroid;
      if (!a.complete && !b.complete) {
        double area_a, area_b;
        Vec3 ca, cb;
        polygon_area(a.boundary, a.normal, area_a, ca);
        polygon_area(b.boundary, b.normal, area_b, cb);
        if (area_a + area_b > 0) a.centroid = (area_a * ca + area_b * cb) / (area_a + area_b);
      }
      a.normal = (a.observations * a.normal + b.observations * b.normal).normalized();
      a.complete = a.complete || b.complete;
      a.observations += b.observations;
      a.last_seen_utime = std::max(a.last_seen_utime, b.last_seen_utime);
      if (b.id < a.id) a.id = b.id;
      rebuild_boundary(a, points);
      surfaces_.erase(surfaces_.begin() + static_cast<std::ptrdiff_t>(j));
      ++merged;
      j = i + 1;  // a's boundary grew: look at the others again
    }
  }
  return merged;
}

std::vector<MapSurface> SurfaceMap::world_surfaces() const {
  std::vector<MapSurface> out = surfaces_;
  for (MapSurface& m : out) {
    m.centroid = world_T_map_ * m.centroid;
    m.normal = world_T_map_.R * m.normal;
    for (Vec3& p : m.boundary) p = world_T_map_ * p;
  }
  return out;
}

}  // namespace mc
