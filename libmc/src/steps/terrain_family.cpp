#include "mc/steps/terrain_family.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace mc {

namespace {

constexpr double kPi = 3.14159265358979323846;

Pose sole_at(double x, double y, double z) {
  Pose p;
  p.p = Vec3(x, y, z);
  return p;
}

std::string format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

// Builds a course along +x from the start soles at x = 0 on the ground (z = ground).
struct Course {
  TerrainCase t;
  std::mt19937_64 rng;
  int64_t next_id = 1;
  Course(const std::string& family, uint64_t seed) : rng(seed) {
    t.family = family;
    t.seed = seed;
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  void rect(double x0, double x1, double y0, double y1, double z, double pitch = 0) {
    t.surfaces.push_back(terrain_rect(next_id++, x0, x1, y0, y1, z, pitch));
  }
  void note(const std::string& s) { t.description += (t.description.empty() ? "" : "; ") + s; }

  // Each section starts at x with the walker at height z and returns the x where it ends.
  double stairs(double x, double& z, const TerrainRanges& r, bool allow_down) {
    const int n = uniform_int(r.stairs_min, r.stairs_max);
    const double rise = uniform(r.rise_min, r.rise_max), tread = uniform(r.tread_min, r.tread_max);
    const double sign = allow_down && uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    for (int k = 0; k < n; ++k) rect(x + k * tread, x + (k + 1) * tread, -0.5, 0.5, z + sign * rise * (k + 1));
    note(format(
        sign > 0 ? "%.0f steps up of %.3f m rise and %.3f m tread" : "%.0f steps down of %.3f m rise and %.3f m tread",
        n, rise, tread));
    if (r.rails) {
      // The noses' line: up, through each tread's near edge; down, through its far edge.
      auto nose_z = [&](double at) {
        return sign > 0 ? z + rise * (1 + (at - x) / tread) : z - rise * (at - x) / tread;
      };
      const int sides = uniform_int(0, 3);  // bit 0: left, bit 1: right
      for (int side = 0; side < 2; ++side) {
        if (!(sides & (1 << side))) continue;
        TerrainRail rail;
        rail.side = side == 0 ? "left" : "right";
        const double y = (side == 0 ? 1 : -1) * (0.5 + r.rail_offset);
        const double x0 = x - r.rail_overhang, x1 = x + n * tread + r.rail_overhang;
        rail.a = Vec3(x0, y, nose_z(x0) + r.rail_height);
        rail.b = Vec3(x1, y, nose_z(x1) + r.rail_height);
        rail.radius = r.rail_radius;
        t.rails.push_back(rail);
      }
      note(sides == 0   ? "no rail"
           : sides == 1 ? "a rail on the left"
           : sides == 2 ? "a rail on the right"
                        : "rails on both sides");
    }
    z += sign * rise * (n + 1);  // the landing after the last step is one rise further
    return x + n * tread;
  }
  double stones(double x, double z, const TerrainRanges& r) {
    const int rows = uniform_int(3, 6);
    double at = x, total_gap = 0;
    for (int k = 0; k < rows; ++k) {
      const double gap = uniform(r.gap_min, r.gap_max), side = uniform(r.stone_min, r.stone_max);
      at += gap;
      total_gap += gap;
      const double shift = r.stone_lateral > 0 ? uniform(-r.stone_lateral, r.stone_lateral) : 0.0;
      for (int lane = 0; lane < 2; ++lane) {
        const double y0 = (lane ? -0.02 - side : 0.02) + shift, h = uniform(-r.stone_height, r.stone_height);
        rect(at, at + side, y0, y0 + side, z + h);
      }
      at += side;
    }
    const double gap = uniform(r.gap_min, r.gap_max);
    note(format("%.0f rows of stones, mean gap %.3f m", rows, (total_gap + gap) / (rows + 1)));
    return at + gap;
  }
  double ramp(double x, double& z, const TerrainRanges& r, bool allow_down) {
    const double pitch = uniform(r.ramp_pitch_min, r.ramp_pitch_max),
                 length = uniform(r.ramp_length_min, r.ramp_length_max);
    const double sign = allow_down && uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    const double run = length * std::cos(pitch);
    rect(x, x + run, -0.6, 0.6, z, sign * pitch);
    note(format(sign > 0 ? "a ramp up of %.3f rad, %.2f m long" : "a ramp down of %.3f rad, %.2f m long", pitch,
                length));
    z += sign * run * std::tan(pitch);
    return x + run;
  }
  // Blocks on the ground [x, x + length] x [-1.5, 1.5] at height z (the ground itself added).
  double debris(double x, double z, double length, int blocks, const TerrainRanges& r) {
    rect(x, x + length, -1.5, 1.5, z);
    for (int k = 0; k < blocks; ++k) {
      const double x0 = uniform(x + 0.3, x + length - 0.6), y0 = uniform(-0.9, 0.9);
      const double lx = uniform(r.block_min, r.block_max), ly = uniform(r.block_min, r.block_max);
      const double h = uniform(r.block_height_min, r.block_height_max);
      if (r.block_max_yaw > 0)
        t.surfaces.push_back(terrain_turned_rect(next_id++, x0 + 0.5 * lx, y0 + 0.5 * ly, lx, ly,
                                                 uniform(-r.block_max_yaw, r.block_max_yaw), z + h));
      else
        rect(x0, x0 + lx, y0, y0 + ly, z + h);
    }
    note(format("%.0f blocks over %.1f m", blocks, length));
    return x + length;
  }
  void finish(double landing_x0, double z, double goal_x, const TerrainRanges& r) {
    rect(landing_x0, goal_x + 0.8, -1.0, 1.0, z);
    t.start_left = sole_at(0, 0.1, 0);  // on the ground at z = 0
    t.start_right = sole_at(0, -0.1, 0);
    t.goal = sole_at(goal_x, 0, z);
    if (!r.random_placement) return;
    const double yaw = uniform(-kPi, kPi);
    const Vec3 offset(uniform(-2, 2), uniform(-2, 2), 0);
    const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    auto move = [&](const Vec3& p) { return Vec3(R * p + offset); };
    for (StepSurface& s : t.surfaces) {
      for (Vec3& p : s.polygon) p = move(p);
      s.centroid = move(s.centroid);
      s.normal = R * s.normal;
    }
    for (TerrainRail& rail : t.rails) rail.a = move(rail.a), rail.b = move(rail.b);
    for (Pose* p : {&t.start_left, &t.start_right, &t.goal}) {
      p->p = move(p->p);
      p->R = R * p->R;
    }
    note(format("placed at heading %.3f rad, offset (%.2f, %.2f)", yaw, offset.x(), offset.y()));
  }
};

}  // namespace

StepSurface terrain_rect(int64_t id, double x0, double x1, double y0, double y1, double z, double pitch) {
  StepSurface s;
  s.id = id;
  auto at = [&](double x, double y) { return Vec3(x, y, z + (x - x0) * std::tan(pitch)); };
  s.polygon = {at(x0, y0), at(x1, y0), at(x1, y1), at(x0, y1)};
  s.centroid = at(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  s.normal = Vec3(-std::sin(pitch), 0, std::cos(pitch));
  return s;
}

StepSurface terrain_turned_rect(int64_t id, double cx, double cy, double lx, double ly, double yaw, double z) {
  StepSurface s;
  s.id = id;
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x()), c(cx, cy);
  for (const auto& [a, b] : {std::pair(-1, -1), std::pair(1, -1), std::pair(1, 1), std::pair(-1, 1)}) {
    const Eigen::Vector2d p = c + 0.5 * a * lx * u + 0.5 * b * ly * v;
    s.polygon.emplace_back(p.x(), p.y(), z);
  }
  s.centroid = Vec3(cx, cy, z);
  return s;
}

TerrainRanges planner_terrain_ranges() {
  TerrainRanges r;
  r.rise_min = 0.05, r.rise_max = 0.18;
  r.tread_min = 0.22, r.tread_max = 0.35;
  r.stairs_min = 3, r.stairs_max = 6;
  r.rails = true;
  r.ramp_pitch_min = 0.0, r.ramp_pitch_max = 15 * kPi / 180;
  r.gap_min = 0.05, r.gap_max = 0.4;
  r.stone_lateral = 0.1;
  r.block_height_min = 0.02, r.block_height_max = 0.08;
  r.block_max_yaw = kPi;
  return r;
}

const std::vector<std::string>& terrain_families() {
  static const std::vector<std::string> f = {"stairs", "stones", "debris", "ramp", "mixed"};
  return f;
}

TerrainCase make_terrain(const std::string& family, uint64_t seed, const TerrainRanges& r) {
  Course c(family, seed);
  double z = 0, x = 0.3;
  if (family == "stairs") {  // up or down from the ground
    c.rect(-0.5, x, -1, 1, 0);
    x = c.stairs(x, z, r, true);
    c.finish(x, z, x + 0.4, r);
  } else if (family == "stones") {
    c.rect(-0.5, x, -1, 1, 0);
    x = c.stones(x, 0, r);
    c.finish(x, 0, x + 0.4, r);
  } else if (family == "debris") {
    c.rect(-0.5, x, -1.5, 1.5, 0);
    x = c.debris(x, 0, 3.0, r.blocks, r);
    c.finish(x, 0, x + 0.4, r);
  } else if (family == "ramp") {
    c.rect(-0.5, x, -1, 1, 0);
    x = c.ramp(x, z, r, true);
    c.finish(x, z, x + 0.5, r);
  } else if (family == "mixed") {
    // Stairs up, a landing, stones, a ramp down, a field of debris: 20 steps and more.
    c.rect(-0.5, x, -1, 1, 0);
    x = c.stairs(x, z, r, false);
    c.rect(x, x + 0.8, -1, 1, z);
    x = c.stones(x + 0.8, z, r);
    c.rect(x, x + 0.6, -1, 1, z);
    x = c.ramp(x + 0.6, z, r, true);
    x = c.debris(x, z, 2.5, 6, r);
    c.finish(x, z, x + 0.4, r);
  } else {
    throw std::invalid_argument("unknown terrain family '" + family + "' (stairs, stones, debris, ramp, mixed)");
  }
  return c.t;
}

}  // namespace mc
