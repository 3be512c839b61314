// Sec. II-A, step 6: a cluster's boundary pixels as 3D points, its boundary polygon (the outer
// contour traced by OpenCV, simplified by Douglas-Peucker in the plane, so an L-shaped landing
// keeps its inner corner), its centroid from all member points, normal and area. Boundary points
// of pixels that see the plane (their depth agrees with the plane's along their ray, their normal
// if any with the plane's) are where the ray meets the plane: depth noise moves a point along its ray, the plane does
// not. Other boundary pixels (a riser pixel that region growing took in just below a tread's edge, a pixel at a crease)
// are projected onto the plane along its normal: the riser pixel lands on the edge, where its ray would meet the plane
// well in front of it. The boundary pixels are those of the outer contour (a member with a neighbour outside); holes
// inside a surface do not bound where a foot can go.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mc/perception/segmentation.hpp"

namespace mc {

namespace {

Vec3 boundary_point(const PinholeCamera& cam, const OrganizedCloud& cloud, const NormalImage& normals, int u, int v,
                    const Plane& pl, const SegmentationParams& p) {
  const size_t i = static_cast<size_t>(v) * cloud.z.width + u;
  const double z = cloud.z.data[i];
  const Vec3 ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
  const double den = pl.n.dot(ray);
  const bool faces_elsewhere =
      normals.valid.data[i] &&
      Vec3(normals.nx.data[i], normals.ny.data[i], normals.nz.data[i]).dot(pl.n) < std::cos(p.boundary_angle);
  if (std::fabs(den) > 1e-6 && !faces_elsewhere) {
    const double z_plane = pl.d / den;
    if (std::fabs(z - z_plane) <= p.boundary_a + p.boundary_b * z * z) return ray * z_plane;
  }
  const Vec3 x(cloud.x.data[i], cloud.y.data[i], z);
  return x - (pl.n.dot(x) - pl.d) * pl.n;
}

}  // namespace

void extract_surfaces(const PinholeCamera& cam, const OrganizedCloud& cloud, const NormalImage& normals,
                      const Image<int32_t>& labels, const std::vector<Cluster>& clusters, const SegmentationParams& p,
                      std::vector<Surface>& surfaces) {
  const int w = labels.width, h = labels.height;
  surfaces.clear();
  const int32_t* lab = labels.data.data();
  const int margin = p.normal_offset + 1;  // pixels this close to the border have no normal
  for (const Cluster& cl : clusters) {
    if (cl.count == 0 || cl.u1 < cl.u0) continue;
    Surface s;
    const Plane& pl = cl.plane;
    s.label = cl.label;
    s.members = cl.count;
    s.normal = pl.n;
    if (!(cl.weight > 0)) continue;
    const Vec3 mean = cl.sum / cl.weight;
    s.centroid = mean - (pl.n.dot(mean) - pl.d) * pl.n;

    // Outer contour of the cluster's mask (one pixel of padding so that it closes inside the ROI).
    const int rw = cl.u1 - cl.u0 + 3, rh = cl.v1 - cl.v0 + 3;
    cv::Mat mask = cv::Mat::zeros(rh, rw, CV_8U);
    for (int v = cl.v0; v <= cl.v1; ++v) {
      const int32_t* row = lab + static_cast<size_t>(v) * w;
      uint8_t* m = mask.ptr<uint8_t>(v - cl.v0 + 1) + 1 - cl.u0;
      for (int u = cl.u0; u <= cl.u1; ++u) m[u] = row[u] == cl.label ? 255 : 0;
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) continue;
    const auto& outer = *std::max_element(contours.begin(), contours.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });

    // In-plane coordinates (e1, e2, n right-handed): counter-clockwise in (e1, e2) is
    // counter-clockwise seen from above.
    const Vec3 e1 = pl.n.unitOrthogonal();
    const Vec3 e2 = pl.n.cross(e1);
    const size_t m = outer.size();
    std::vector<Vec3> raw(m);
    std::vector<uint32_t> pixels(m);
    for (size_t k = 0; k < m; ++k) {
      const int u = outer[k].x + cl.u0 - 1, v = outer[k].y + cl.v0 - 1;
      if (u <= margin || v <= margin || u >= w - 1 - margin || v >= h - 1 - margin) s.touches_image_border = true;
      raw[k] = boundary_point(cam, cloud, normals, u, v, pl, p);
      pixels[k] = static_cast<uint32_t>(u) | static_cast<uint32_t>(v) << 16;
    }
    // A median of five along the contour, per in-plane coordinate: one pixel whose point went
    // the wrong way (noise, a riser pixel) does not make a spike of the polygon.
    std::vector<cv::Point2f> flat(m);
    s.boundary_points.resize(m);
    s.boundary_pixels = std::move(pixels);
    for (size_t k = 0; k < m; ++k) {
      double a[5], b[5];
      const int taps = m >= 5 ? 5 : 1;
      for (int t = 0; t < taps; ++t) {
        const Vec3 d = raw[(k + m + t - taps / 2) % m] - s.centroid;
        a[t] = d.dot(e1);
        b[t] = d.dot(e2);
      }
      std::nth_element(a, a + taps / 2, a + taps);
      std::nth_element(b, b + taps / 2, b + taps);
      flat[k] = cv::Point2f(static_cast<float>(a[taps / 2]), static_cast<float>(b[taps / 2]));
      s.boundary_points[k] = s.centroid + a[taps / 2] * e1 + b[taps / 2] * e2;
    }
    std::vector<cv::Point2f> simple;
    cv::approxPolyDP(flat, simple, p.polygon_tolerance, true);
    if (simple.size() < 3) continue;  // collapsed: no surface
    double area2 = 0;
    for (size_t i = 0; i < simple.size(); ++i) {
      const cv::Point2f& a = simple[i];
      const cv::Point2f& b = simple[(i + 1) % simple.size()];
      area2 += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
    }
    if (area2 < 0) std::reverse(simple.begin(), simple.end());
    s.area = 0.5 * std::fabs(area2);
    for (const cv::Point2f& q : simple) s.polygon.push_back(s.centroid + q.x * e1 + q.y * e2);
    surfaces.push_back(std::move(s));
  }
}

}  // namespace mc
