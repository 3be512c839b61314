#include "perception_truth.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mc::test {

Vec3 face_normal(const RenderPrimitive& p, int face) {
  if (p.type == RenderPrimitive::Type::kBox) return (face % 2 == 0 ? 1.0 : -1.0) * p.pose.R.col(face / 2);
  if (p.type == RenderPrimitive::Type::kCylinder && face > 0) return (face == 1 ? 1.0 : -1.0) * p.pose.R.col(2);
  return Vec3::Zero();
}

TruthRegions support_regions(const std::vector<RenderPrimitive>& prims, const DepthView& view,
                             const Image<uint8_t>& returns, double max_tilt, int min_pixels, int max_id) {
  std::map<int, const RenderPrimitive*> by_id;
  for (const auto& p : prims) by_id[p.id] = &p;
  auto is_support = [&](int32_t label) {
    if (label < 0) return false;
    const int id = SurfaceLabel::id(label);
    return id < max_id && by_id.count(id) &&
           face_normal(*by_id[id], SurfaceLabel::face(label)).z() >= std::cos(max_tilt);
  };
  const int w = view.width, h = view.height;
  TruthRegions t;
  t.labels.resize(w, h, 0);
  Image<int32_t> comp;
  comp.resize(w, h, 0);
  std::vector<int> stack;
  int next = 0;
  std::vector<int32_t> comp_face;
  std::vector<int> comp_size;
  for (int s = 0; s < w * h; ++s) {
    const int32_t face = view.label[s];
    if (comp.data[s] || !returns.data[s] || !is_support(face)) continue;
    const int c = ++next;
    int size = 0;
    comp.data[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++size;
      const int u = i % w, v = i / w;
      const int nb[4] = {u > 0 ? i - 1 : -1, u + 1 < w ? i + 1 : -1, v > 0 ? i - w : -1, v + 1 < h ? i + w : -1};
      for (int j : nb)
        if (j >= 0 && !comp.data[j] && returns.data[j] && view.label[j] == face) comp.data[j] = c, stack.push_back(j);
    }
    comp_face.push_back(face);
    comp_size.push_back(size);
  }
  std::vector<int32_t> region_of(next + 1, 0);
  for (int c = 1; c <= next; ++c) {
    if (comp_size[c - 1] < min_pixels) continue;
    t.ids.push_back(static_cast<int32_t>(t.ids.size()) + 1);
    t.faces.push_back(comp_face[c - 1]);
    region_of[c] = t.ids.back();
  }
  for (int i = 0; i < w * h; ++i) t.labels.data[i] = region_of[comp.data[i]];
  return t;
}

namespace {

using Vec2 = Eigen::Vector2d;

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// Corners of a box face, in order around it.
std::vector<Vec3> box_face(const RenderPrimitive& p, int face) {
  const int axis = face / 2, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const double s = face % 2 == 0 ? 1.0 : -1.0;
  const Vec3 h = 0.5 * p.size;
  std::vector<Vec3> out;
  const double su[4] = {1, -1, -1, 1}, sv[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) {
    Vec3 l = Vec3::Zero();
    l[axis] = s * h[axis];
    l[a1] = su[k] * h[a1];
    l[a2] = sv[k] * h[a2];
    out.push_back(p.pose * l);
  }
  return out;
}

// Where a box meets the plane n . x = d: its edges' crossings, ordered by angle (a convex polygon).
std::vector<Vec3> box_slice(const RenderPrimitive& p, const Vec3& n, double d, double tol) {
  const Vec3 h = 0.5 * p.size;
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back(p.pose * Vec3((k & 1 ? 1 : -1) * h.x(), (k & 2 ? 1 : -1) * h.y(), (k & 4 ? 1 : -1) * h.z()));
  std::vector<Vec3> pts;
  for (int a = 0; a < 8; ++a) {
    for (int b = a + 1; b < 8; ++b) {
      const int diff = a ^ b;
      if (diff != 1 && diff != 2 && diff != 4) continue;  // not an edge
      const double da = n.dot(corners[a]) - d, db = n.dot(corners[b]) - d;
      if (std::fabs(da) <= tol) pts.push_back(corners[a] - da * n);
      if (std::fabs(db) <= tol) pts.push_back(corners[b] - db * n);
      if ((da < -tol && db > tol) || (da > tol && db < -tol))
        pts.push_back(corners[a] + (corners[b] - corners[a]) * (da / (da - db)));
    }
  }
  if (pts.size() < 3) return {};
  Vec3 c = Vec3::Zero();
  for (const Vec3& q : pts) c += q;
  c /= pts.size();
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  std::sort(pts.begin(), pts.end(), [&](const Vec3& a, const Vec3& b) {
    return std::atan2((a - c).dot(e2), (a - c).dot(e1)) < std::atan2((b - c).dot(e2), (b - c).dot(e1));
  });
  return pts;
}

}  // namespace

std::vector<double> edge_errors(const PinholeCamera& cam, const Pose& world_T_optical, const Surface& surface,
                                int32_t label, const std::vector<RenderPrimitive>& prims, const DepthView& view,
                                const Image<uint8_t>& returns) {
  const RenderPrimitive* face_prim = nullptr;
  for (const auto& p : prims)
    if (p.id == SurfaceLabel::id(label)) face_prim = &p;
  if (!face_prim || face_prim->type != RenderPrimitive::Type::kBox) return {};
  const int face = SurfaceLabel::face(label);
  const Vec3 n = face_normal(*face_prim, face);
  const std::vector<Vec3> outline = box_face(*face_prim, face);
  const double d = n.dot(outline[0]);
  // The face's edges and those of every other box's slice by the face's plane within the face.
  std::vector<std::vector<Vec3>> polygons{outline};
  for (const auto& p : prims) {
    if (&p == face_prim || p.type != RenderPrimitive::Type::kBox) continue;
    std::vector<Vec3> slice = box_slice(p, n, d, 0.005);
    if (!slice.empty()) polygons.push_back(std::move(slice));
  }
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  auto flat = [&](const Vec3& x) { return Vec2(x.dot(e1), x.dot(e2)); };

  std::vector<double> out;
  const int w = view.width, h = view.height, r = 2;
  for (size_t bi = 0; bi < surface.boundary_points.size(); ++bi) {
    const Vec3& q = surface.boundary_points[bi];
    const int u = static_cast<int>(std::lround(cam.fx * q.x() / q.z() + cam.cx));
    const int v = static_cast<int>(std::lround(cam.fy * q.y() / q.z() + cam.cy));
    const int border = 5;  // the image border (no normals within the normal offset of it)
    if (u < border || v < border || u >= w - border || v >= h - border) continue;
    const float z0 = view.depth[static_cast<size_t>(v) * w + u];
    bool keep = z0 > 0;
    for (int dv = -r; dv <= r && keep; ++dv) {
      for (int du = -r; du <= r && keep; ++du) {
        const size_t j = static_cast<size_t>(v + dv) * w + u + du;
        if (!returns.data[j] || view.label[j] < 0)
          keep = false;  // no return: the edge is not seen
        else if (SurfaceLabel::id(view.label[j]) != face_prim->id && view.depth[j] < z0 - 0.02f)
          keep = false;  // a nearer occluder
      }
    }
    if (!keep) continue;
    const Vec2 p = flat(world_T_optical * q);
    double best = 1e9;
    for (const auto& poly : polygons)
      for (size_t k = 0; k < poly.size(); ++k)
        best = std::min(best, segment_distance(p, flat(poly[k]), flat(poly[(k + 1) % poly.size()])));
    out.push_back(best);
  }
  return out;
}

}  // namespace mc::test
