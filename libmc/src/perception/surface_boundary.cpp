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

// The median of five (a sorting network's comparisons, no branches).
double median5(double a, double b, double c, double d, double e) {
  // Sort (a, b) and (c, d); drop the smaller of the two minima (it has 3 values above it).
  if (b < a) std::swap(a, b);
  if (d < c) std::swap(c, d);
  if (c < a) std::swap(a, c), std::swap(b, d);
  // Now a <= b, a <= c <= d, and a is out: the median of {b, c, d, e} is the second of them.
  if (e < b) std::swap(b, e);  // b <= e
  if (c < b) std::swap(b, c), std::swap(d, e);
  // b <= c <= d, b <= e: b is out; the median is min(c, e).
  return std::min(c, e);
}

Vec3 boundary_point(const PinholeCamera& cam, const OrganizedCloud& cloud, const NormalImage& normals, int u, int v,
                    const Plane& pl, const SegmentationParams& p, double cos_boundary) {
  const size_t i = static_cast<size_t>(v) * cloud.z.width + u;
  const double z = cloud.z.data[i];
  const Vec3 ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
  const double den = pl.n.dot(ray);
  const size_t k = normals.at(u, v);
  const bool faces_elsewhere =
      normals.valid.data[k] &&
      Vec3(normals.nx.data[k], normals.ny.data[k], normals.nz.data[k]).dot(pl.n) < cos_boundary;
  const Vec3 x(cloud.x.data[i], cloud.y.data[i], z);
  const double height = pl.n.dot(x) - pl.d;
  // A point more than boundary_a above the plane does not see it: it is on a riser rising from
  // the surface's edge (one without a normal, at the image border or a depth edge, is not known
  // to face elsewhere), and its ray meets the plane behind that riser.
  if (std::fabs(den) > 1e-6 && !faces_elsewhere && height <= p.boundary_a) {
    const double z_plane = pl.d / den;
    if (std::fabs(z - z_plane) <= p.boundary_a + p.boundary_b * z * z) return ray * z_plane;
  }
  return x - height * pl.n;
}

// Does the first return beyond contour pixel (u, v), in any of the 4 directions, lie on another
// region and nearer to the camera by more than occluded_depth (an occluding edge in front of it)?
bool next_to_nearer_surface(const OrganizedCloud& cloud, const Image<int32_t>& labels, int u, int v, int32_t label,
                            const SegmentationParams& p) {
  const int w = labels.width, h = labels.height;
  const float z0 = cloud.z.data[static_cast<size_t>(v) * w + u];
  if (!(z0 > 0)) return false;
  static const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& d : dirs) {
    for (int step = 1; step <= p.occluded_search; ++step) {
      const int x = u + d[0] * step, y = v + d[1] * step;
      if (x < 0 || y < 0 || x >= w || y >= h) break;
      const size_t i = static_cast<size_t>(y) * w + x;
      if (labels.data[i] == label) {
        if (step == 1) break;  // into the surface: nothing beyond it this way
        continue;              // back on this surface (the contour bends)
      }
      const float z = cloud.z.data[i];
      if (!(z > 0)) continue;  // no return: look further
      if (z < z0 - p.occluded_depth) return true;
      break;
    }
  }
  return false;
}

}  // namespace

void extract_surfaces(const PinholeCamera& cam, const OrganizedCloud& cloud, const NormalImage& normals,
                      const Image<int32_t>& labels, const std::vector<Cluster>& clusters, const SegmentationParams& p,
                      std::vector<Surface>& surfaces) {
  const int w = labels.width, h = labels.height;
  surfaces.clear();
  const int32_t* lab = labels.data.data();
  const double cos_boundary = std::cos(p.boundary_angle);
  const int margin = (p.normal_offset + 1) * normals.scale();  // pixels this close to the border have no normal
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
    const int u0 = cl.u0, u1 = cl.u1, label = cl.label;  // locals: the byte stores below alias nothing then
    for (int v = cl.v0; v <= cl.v1; ++v) {
      const int32_t* __restrict row = lab + static_cast<size_t>(v) * w;
      uint8_t* __restrict m = mask.ptr<uint8_t>(v - cl.v0 + 1) + 1 - u0;
      for (int u = u0; u <= u1; ++u) m[u] = row[u] == label ? 255 : 0;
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
    size_t hidden = 0;  // contour pixels next to a nearer surface
    const double hidden_enough = p.occluded_share * static_cast<double>(m);
    for (size_t k = 0; k < m; ++k) {
      const int u = outer[k].x + cl.u0 - 1, v = outer[k].y + cl.v0 - 1;
      if (u <= margin || v <= margin || u >= w - 1 - margin || v >= h - 1 - margin) s.touches_image_border = true;
      if (static_cast<double>(hidden) <= hidden_enough)  // once over the share, the answer is known
        hidden += next_to_nearer_surface(cloud, labels, u, v, label, p);
      raw[k] = boundary_point(cam, cloud, normals, u, v, pl, p, cos_boundary);
      pixels[k] = static_cast<uint32_t>(u) | static_cast<uint32_t>(v) << 16;
    }
    // A median of five along the contour, per in-plane coordinate: one pixel whose point went
    // the wrong way (noise, a riser pixel) does not make a spike of the polygon.
    std::vector<cv::Point2f> flat(m);
    s.boundary_points.resize(m);
    s.boundary_pixels = std::move(pixels);
    std::vector<double> ca(m), cb(m);  // in-plane coordinates of the raw points
    for (size_t k = 0; k < m; ++k) {
      const Vec3 d = raw[k] - s.centroid;
      ca[k] = d.dot(e1);
      cb[k] = d.dot(e2);
    }
    for (size_t k = 0; k < m; ++k) {
      double ak = ca[k], bk = cb[k];
      if (m >= 5) {
        const size_t k0 = (k + m - 2) % m, k1 = (k + m - 1) % m, k3 = (k + 1) % m, k4 = (k + 2) % m;
        ak = median5(ca[k0], ca[k1], ca[k], ca[k3], ca[k4]);
        bk = median5(cb[k0], cb[k1], cb[k], cb[k3], cb[k4]);
      }
      flat[k] = cv::Point2f(static_cast<float>(ak), static_cast<float>(bk));
      s.boundary_points[k] = s.centroid + ak * e1 + bk * e2;
    }
    s.occluded = static_cast<double>(hidden) > hidden_enough;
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
