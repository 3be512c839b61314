#include "mc/model/convex_hull.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_map>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace mc {
namespace {

// qhull's messages go to a FILE*: collect them in memory to put them into our error.
struct MessageStream {
  char* text = nullptr;
  size_t size = 0;
  FILE* file = open_memstream(&text, &size);
  ~MessageStream() {
    if (file) std::fclose(file);
    std::free(text);
  }
  std::string str() {
    if (file) std::fflush(file);
    std::string s = text ? std::string(text, size) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }
};

}  // namespace

ConvexHull convex_hull(const std::vector<Vec3>& points) {
  if (points.size() < 4) throw DegenerateHull("a hull needs at least 4 points, got " + std::to_string(points.size()));
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw DegenerateHull("a point is not finite");
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  MessageStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file);
  // Qt: triangulated output; no joggling, so the hull's vertices are input points exactly
  char options[] = "qhull Qt";
  const int exit_code =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options, nullptr, errors.file);
  ConvexHull hull;
  if (exit_code == 0) {
    std::unordered_map<int, int> index;  // input point -> hull vertex
    auto vertex_of = [&](vertexT* v) {
      const int id = qh_pointid(qh, v->point);
      auto [it, inserted] = index.emplace(id, static_cast<int>(hull.vertices.size()));
      if (inserted) hull.vertices.push_back(points[static_cast<size_t>(id)]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay || qh_setsize(qh, facet->vertices) != 3) continue;
      std::array<int, 3> t{};
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) t[static_cast<size_t>(k++)] = vertex_of(vertex);
      const Vec3 n(facet->normal[0], facet->normal[1], facet->normal[2]);  // outward
      const Vec3& a = hull.vertices[static_cast<size_t>(t[0])];
      const Vec3 cross =
          (hull.vertices[static_cast<size_t>(t[1])] - a).cross(hull.vertices[static_cast<size_t>(t[2])] - a);
      if (cross.dot(n) < 0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (exit_code != 0) {
    std::string why = errors.str();
    const size_t line = why.find('\n');
    if (line != std::string::npos) why.resize(line);
    throw DegenerateHull("the points span no volume (qhull: " + why + ")");
  }
  hull.box_min = hull.box_max = hull.vertices.front();
  for (const Vec3& v : hull.vertices) {
    hull.box_min = hull.box_min.cwiseMin(v);
    hull.box_max = hull.box_max.cwiseMax(v);
    hull.radius = std::max(hull.radius, v.norm());
  }
  return hull;
}

}  // namespace mc
