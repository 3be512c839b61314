#include "map_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "mc/convert/geometry.hpp"

namespace mc::report {
namespace {

using Vec2 = Eigen::Vector2d;

bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < poly[i].x() + (p.y() - poly[i].y()) * (poly[j].x() - poly[i].x()) / (poly[j].y() - poly[i].y()))
      in = !in;
  return in;
}

double to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - a - t * ab).norm();
}

double to_polygon(const Vec2& p, const std::vector<Vec2>& poly) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) d = std::min(d, to_segment(p, poly[j], poly[i]));
  return d;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());  // linear between the two nearest ranks
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

}  // namespace

void MapReport::on_footstep_plan(const footstep_plan_t& plan) {
  step_times_.push_back(plan.planning_time);
  if (plan.status != footstep_plan_t::OK || plan.num_steps == 0) return;
  steps_ = plan, has_steps_ = true;
  for (const footstep_t& f : plan.steps)
    if (std::find(stepped_on_.begin(), stepped_on_.end(), f.surface_id) == stepped_on_.end())
      stepped_on_.push_back(f.surface_id);
}

std::vector<MapReport::Face> MapReport::faces() const {
  std::vector<Face> out;
  for (const shape_t& s : scene_.shapes) {
    if (s.type != shape_t::BOX) continue;
    const Pose X = convert::to_pose(s.pose);
    if (std::acos(std::clamp(X.R(2, 2), -1.0, 1.0)) > 0.3) continue;  // its top is not a support
    Face f;
    f.name = s.name;
    for (const auto& [x, y] : {std::pair<double, double>{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const Vec3 c = X.p + X.R * Vec3(0.5 * x * s.size[0], 0.5 * y * s.size[1], 0.5 * s.size[2]);
      f.corners.push_back(c.head<2>());
      f.z += 0.25 * c.z();
    }
    out.push_back(f);
  }
  return out;
}

std::vector<double> MapReport::edge_errors(bool stepped_on) const {
  std::vector<double> errors;
  if (!has_map()) return errors;
  const std::vector<Face> all = faces();
  for (const support_surface_t& s : map_.surfaces) {
    if (stepped_on && std::find(stepped_on_.begin(), stepped_on_.end(), s.id) == stepped_on_.end()) continue;
    const Vec2 c(s.centroid[0], s.centroid[1]);
    const Face* face = nullptr;
    for (const Face& f : all)
      if (std::fabs(f.z - s.centroid[2]) < 0.05 && inside(f.corners, c) &&
          (!face || std::fabs(f.z - s.centroid[2]) < std::fabs(face->z - s.centroid[2])))
        face = &f;
    if (!face) continue;
    // the faces standing on this one: their footprints end it
    std::vector<const Face*> above;
    auto touches = [](const Face& a, const Face& b) {
      return std::any_of(a.corners.begin(), a.corners.end(),
                         [&](const Vec2& p) { return inside(b.corners, p) || to_polygon(p, b.corners) < 1e-6; });
    };
    for (const Face& g : all)
      if (g.z > face->z + 0.02 && (touches(g, *face) || touches(*face, g))) above.push_back(&g);
    for (const auto& b : s.boundary) {
      const Vec2 v(b[0], b[1]);
      double d = to_polygon(v, face->corners);
      bool visible = inside(face->corners, v);
      for (const Face* g : above) {
        d = std::min(d, to_polygon(v, g->corners));
        visible = visible && !inside(g->corners, v);
      }
      if (!visible || d <= edge_band) errors.push_back(d);
    }
  }
  return errors;
}

std::vector<std::string> MapReport::write(const std::string& dir) const {
  if (!has_map()) {  // a run without perception: nothing to plot
    std::ofstream(dir + "/map.gp") << "# no SURFACE_MAP and SCENE in the log\n";
    return {};
  }
  {
    std::ofstream truth(dir + "/truth.csv");
    for (const Face& f : faces()) {
      for (size_t i = 0; i <= f.corners.size(); ++i)
        truth << f.corners[i % f.corners.size()].x() << "," << f.corners[i % f.corners.size()].y() << "\n";
      truth << "\n";
    }
  }
  {
    std::ofstream map(dir + "/map.csv");
    for (const support_surface_t& s : map_.surfaces) {
      for (size_t i = 0; i <= s.boundary.size() && !s.boundary.empty(); ++i) {
        const auto& b = s.boundary[i % s.boundary.size()];
        map << b[0] << "," << b[1] << "," << s.id << "\n";
      }
      map << "\n";
    }
  }
  {
    std::ofstream steps(dir + "/footsteps.csv");
    for (const footstep_t& f : steps_.steps) {
      const Pose X = convert::to_pose(f.sole_pose);
      const Vec3 ahead = 0.1 * X.R.col(0);
      steps << X.p.x() << "," << X.p.y() << "," << ahead.x() << "," << ahead.y() << "," << static_cast<int>(f.foot)
            << "\n";
    }
  }
  // the view: what was perceived and stepped on, not the whole scene (a ground 20 m wide)
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const support_surface_t& s : map_.surfaces)
    for (const auto& b : s.boundary) lo = lo.cwiseMin(Vec2(b[0], b[1])), hi = hi.cwiseMax(Vec2(b[0], b[1]));
  if (!(lo.x() <= hi.x())) lo = Vec2(-1, -1), hi = Vec2(1, 1);
  std::ofstream gp(dir + "/map.gp");
  gp << "set output \"map_top.png\"\nset title \"Top view: true support faces (SCENE), the last SURFACE_MAP, the last "
        "footstep plan\"\nset xlabel \"x [m]\"; set ylabel \"y [m]\"\nset size ratio -1\nset key below\n"
     << "set xrange [" << lo.x() - 0.3 << ":" << hi.x() + 0.3 << "]; set yrange [" << lo.y() - 0.3 << ":"
     << hi.y() + 0.3 << "]\n"
     << "plot \"truth.csv\" using 1:2 with lines dt 2 lc rgb \"black\" title \"true faces\", "
        "\"map.csv\" using 1:2:3 with lines lw 2 lc variable title \"perceived (colour: id)\"";
  if (has_steps_)
    gp << ", \"footsteps.csv\" using 1:2:3:4:($5+1) with vectors lw 2 lc variable title \"footsteps (heading)\", "
          "\"footsteps.csv\" using 1:2:($5+1) with points pt 7 lc variable notitle";
  gp << "\nset size noratio\nset key outside right\nset autoscale\n";
  return {"map_top.png"};
}

std::string MapReport::summary() const {
  std::string s;
  if (has_map()) {
    const std::vector<double> e = edge_errors();
    const std::vector<double> on = edge_errors(true);
    s += "map: " + std::to_string(map_.num_surfaces) + " surfaces, edge error p95 " +
         fmt("%.1f", 1000 * percentile(e, 0.95)) + " mm, median " + fmt("%.1f", 1000 * percentile(e, 0.5)) +
         " mm over " + std::to_string(e.size()) + " boundary points on edges; on the surfaces stepped on: p95 " +
         fmt("%.1f", 1000 * percentile(on, 0.95)) + " mm over " + std::to_string(on.size()) + " points";
  }
  if (!step_times_.empty())
    s += std::string(s.empty() ? "" : "; ") + std::to_string(step_times_.size()) + " footstep plans, median " +
         fmt("%.3f", percentile(step_times_, 0.5)) + " s, max " + fmt("%.3f", percentile(step_times_, 1.0)) + " s";
  if (!contact_times_.empty())
    s += std::string(s.empty() ? "" : "; ") + std::to_string(contact_times_.size()) + " contact plans, median " +
         fmt("%.2f", percentile(contact_times_, 0.5)) + " s, max " + fmt("%.2f", percentile(contact_times_, 1.0)) +
         " s";
  return s;
}

}  // namespace mc::report
