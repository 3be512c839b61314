#include "mc/perception/depth_renderer.hpp"

#include <algorithm>
#include <cmath>

namespace mc {

void DepthView::resize(int w, int h) {
  width = w;
  height = h;
  const size_t n = static_cast<size_t>(w) * h;
  depth.assign(n, 0.0f);
  label.assign(n, SurfaceLabel::kNoSurface);
  cos_incidence.assign(n, 0.0f);
}

namespace {

// The view's images at the camera's size, their contents left as they are (render() writes
// every pixel): no clearing pass over 3.7 MB per frame.
void size_view(DepthView& view, int w, int h) {
  const size_t n = static_cast<size_t>(w) * h;
  view.width = w;
  view.height = h;
  view.depth.resize(n);
  view.label.resize(n);
  view.cos_incidence.resize(n);
}

}  // namespace

namespace {

// Sutherland-Hodgman against the plane z = near (keeps z >= near).
void clip_near(const std::vector<Vec3>& in, double near, std::vector<Vec3>& out) {
  out.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % n];
    const bool a_in = a.z() >= near, b_in = b.z() >= near;
    if (a_in) out.push_back(a);
    if (a_in != b_in) out.push_back(a + (b - a) * ((near - a.z()) / (b.z() - a.z())));
  }
}

}  // namespace

void DepthRenderer::add_polygon(const PinholeCamera& cam, const std::vector<Vec3>& world_vertices,
                                const Vec3& world_normal, int32_t label) {
  scratch_.clear();
  for (const Vec3& w : world_vertices) scratch_.push_back(optical_T_world_ * w);
  const Vec3 n = optical_T_world_.R * world_normal;
  const double c = n.dot(scratch_[0]);  // plane n . x = c
  if (c >= -1e-12) return;              // seen from behind or edge-on
  clip_near(scratch_, options_.near_clip, clipped_);
  if (clipped_.size() < 3) return;

  // Projected polygon, then one span per pixel row (the polygon is convex).
  polygon_.clear();
  double vmin = 1e300, vmax = -1e300;
  for (const Vec3& p : clipped_) {
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    polygon_.emplace_back(u, v, 0.0);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  const int row0 = std::max(0, static_cast<int>(std::ceil(vmin)));
  const int row1 = std::min(cam.height - 1, static_cast<int>(std::floor(vmax)));
  if (row0 > row1) return;

  const int facet = static_cast<int>(facets_.size());
  facets_.push_back({n.cast<float>(), label});
  // 1/z = (n . ray) / c with ray = ((u - cx) / fx, (v - cy) / fy, 1): linear in u and v.
  const double du = n.x() / (cam.fx * c), dv = n.y() / (cam.fy * c);
  const double k0 = n.z() / c - du * cam.cx - dv * cam.cy;
  const size_t m = polygon_.size();
  for (int row = row0; row <= row1; ++row) {
    double umin = 1e300, umax = -1e300;
    for (size_t i = 0; i < m; ++i) {
      const Vec3& a = polygon_[i];
      const Vec3& b = polygon_[(i + 1) % m];
      if ((a.y() <= row && b.y() >= row) || (b.y() <= row && a.y() >= row)) {
        if (a.y() == b.y()) {
          umin = std::min({umin, a.x(), b.x()});
          umax = std::max({umax, a.x(), b.x()});
        } else {
          const double u = a.x() + (b.x() - a.x()) * ((row - a.y()) / (b.y() - a.y()));
          umin = std::min(umin, u);
          umax = std::max(umax, u);
        }
      }
    }
    const int col0 = std::max(0, static_cast<int>(std::ceil(umin)));
    const int col1 = std::min(cam.width - 1, static_cast<int>(std::floor(umax)));
    if (col0 > col1) continue;
    float* iz = inv_z_.data() + static_cast<size_t>(row) * cam.width;
    int32_t* fp = facet_of_pixel_.data() + static_cast<size_t>(row) * cam.width;
    const double row_k = k0 + dv * row;
    for (int col = col0; col <= col1; ++col) {
      const float v = static_cast<float>(row_k + du * col);
      if (v > iz[col]) {
        iz[col] = v;
        fp[col] = facet;
      }
    }
  }
}

void DepthRenderer::render(const PinholeCamera& cam, const Pose& world_T_optical,
                           const std::vector<RenderPrimitive>& primitives, DepthView& view) {
  optical_T_world_ = world_T_optical.inverse();
  const size_t n = static_cast<size_t>(cam.pixels());
  inv_z_.assign(n, 0.0f);
  facet_of_pixel_.assign(n, -1);
  facets_.clear();
  std::vector<Vec3> poly;
  const double kPi = 3.14159265358979323846;

  for (const RenderPrimitive& prim : primitives) {
    const Mat3& R = prim.pose.R;
    const Vec3& c = prim.pose.p;
    if (prim.type == RenderPrimitive::Type::kBox) {
      const Vec3 h = 0.5 * prim.size;
      for (int axis = 0; axis < 3; ++axis) {
        for (int sign = 0; sign < 2; ++sign) {
          const double s = sign == 0 ? 1.0 : -1.0;
          const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
          // Corners ordered around the face (orientation does not matter: faces are culled by normal).
          poly.clear();
          const double su[4] = {1, -1, -1, 1}, sv[4] = {1, 1, -1, -1};
          for (int k = 0; k < 4; ++k) {
            Vec3 local = Vec3::Zero();
            local[axis] = s * h[axis];
            local[a1] = su[k] * h[a1];
            local[a2] = sv[k] * h[a2];
            poly.push_back(R * local + c);
          }
          add_polygon(cam, poly, s * R.col(axis), SurfaceLabel::make(prim.id, 2 * axis + sign));
        }
      }
    } else if (prim.type == RenderPrimitive::Type::kCylinder) {
      const double r = prim.size.x(), hl = 0.5 * prim.size.z();
      const int k = std::max(3, options_.cylinder_facets);
      std::vector<Vec3> top, bottom;
      for (int i = 0; i < k; ++i) {
        const double a = 2 * kPi * i / k;
        top.push_back(R * Vec3(r * std::cos(a), r * std::sin(a), hl) + c);
        bottom.push_back(R * Vec3(r * std::cos(a), r * std::sin(a), -hl) + c);
      }
      for (int i = 0; i < k; ++i) {
        const int j = (i + 1) % k;
        poly = {bottom[i], bottom[j], top[j], top[i]};
        const double a = 2 * kPi * (i + 0.5) / k;
        add_polygon(cam, poly, R * Vec3(std::cos(a), std::sin(a), 0), SurfaceLabel::make(prim.id, 0));
      }
      add_polygon(cam, top, R.col(2), SurfaceLabel::make(prim.id, 1));
      add_polygon(cam, bottom, -R.col(2), SurfaceLabel::make(prim.id, 2));
    } else {
      const double r = prim.size.x();
      const int seg = std::max(4, options_.sphere_segments), rings = std::max(2, seg / 2);
      auto point = [&](int ring, int s) {
        const double th = kPi * ring / rings, ph = 2 * kPi * s / seg;
        return Vec3(R * Vec3(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)) + c);
      };
      for (int ring = 0; ring < rings; ++ring) {
        for (int s = 0; s < seg; ++s) {
          // A quad between two rings; at a pole two of its corners coincide and it is a triangle.
          poly.clear();
          poly.push_back(point(ring, s));
          poly.push_back(point(ring + 1, s));
          if (ring + 1 < rings) poly.push_back(point(ring + 1, s + 1));
          if (ring > 0) poly.push_back(point(ring, s + 1));
          const double th = kPi * (ring + 0.5) / rings, ph = 2 * kPi * (s + 0.5) / seg;
          const Vec3 normal = R * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
          add_polygon(cam, poly, normal, SurfaceLabel::make(prim.id, 0));
        }
      }
    }
  }

  size_view(view, cam.width, cam.height);
  const float ifx = static_cast<float>(1.0 / cam.fx), ify = static_cast<float>(1.0 / cam.fy);
  for (int v = 0; v < cam.height; ++v) {
    const float ry = (v - static_cast<float>(cam.cy)) * ify;
    for (int u = 0; u < cam.width; ++u) {
      const size_t i = static_cast<size_t>(v) * cam.width + u;
      const int f = facet_of_pixel_[i];
      if (f < 0) {
        view.depth[i] = 0.0f;
        view.label[i] = SurfaceLabel::kNoSurface;
        view.cos_incidence[i] = 0.0f;
        continue;
      }
      const float rx = (u - static_cast<float>(cam.cx)) * ifx;
      const Facet& fa = facets_[f];
      view.depth[i] = 1.0f / inv_z_[i];
      view.label[i] = fa.label;
      view.cos_incidence[i] =
          std::fabs(fa.normal.x() * rx + fa.normal.y() * ry + fa.normal.z()) / std::sqrt(rx * rx + ry * ry + 1.0f);
    }
  }
}

}  // namespace mc
