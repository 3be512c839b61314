#include "mc/convert/perception.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>

#include "mc/convert/geometry.hpp"

namespace mc::convert {

std::vector<RenderPrimitive> to_primitives(const scene_t& m) {
  std::vector<RenderPrimitive> out;
  for (size_t i = 0; i < m.shapes.size(); ++i) {
    const shape_t& s = m.shapes[i];
    RenderPrimitive p;
    p.pose = to_pose(s.pose);
    p.id = static_cast<int>(i);
    switch (s.type) {
      case shape_t::BOX: p.type = RenderPrimitive::Type::kBox, p.size = Vec3(s.size[0], s.size[1], s.size[2]); break;
      case shape_t::CYLINDER:
        p.type = RenderPrimitive::Type::kCylinder, p.size = Vec3(s.size[0], s.size[0], s.size[2]);
        break;
      default: p.type = RenderPrimitive::Type::kSphere, p.size = Vec3::Constant(s.size[0]); break;
    }
    out.push_back(p);
  }
  return out;
}

void to_msg(const PinholeCamera& c, const std::vector<uint16_t>& depth, double depth_unit, bool zlib,
            depth_image_t& out) {
  out.width = c.width, out.height = c.height;
  out.fx = c.fx, out.fy = c.fy, out.cx = c.cx, out.cy = c.cy;
  out.depth_unit = depth_unit;
  const size_t raw = depth.size() * sizeof(uint16_t);
  if (!zlib) {
    out.encoding = depth_image_t::ENCODING_RAW_U16;
    out.data.resize(raw);
    std::memcpy(out.data.data(), depth.data(), raw);  // x86 and ARM are little-endian, as the type says
  } else {
    out.encoding = depth_image_t::ENCODING_ZLIB_U16;
    uLongf size = compressBound(raw);
    out.data.resize(size);
    // Level 1: depth images compress 3-4x at a few ms; higher levels gain little.
    if (compress2(reinterpret_cast<Bytef*>(out.data.data()), &size, reinterpret_cast<const Bytef*>(depth.data()), raw,
                  1) != Z_OK)
      throw std::runtime_error("zlib compress2 failed");
    out.data.resize(size);
  }
  out.size = static_cast<int32_t>(out.data.size());
}

std::string from_msg(const depth_image_t& m, PinholeCamera& camera, std::vector<uint16_t>& depth) {
  camera.width = m.width, camera.height = m.height;
  camera.fx = m.fx, camera.fy = m.fy, camera.cx = m.cx, camera.cy = m.cy;
  if (std::string err = camera.check(); !err.empty()) return "camera: " + err;
  if (!(m.depth_unit > 0 && m.depth_unit < 1))
    return "depth_unit " + std::to_string(m.depth_unit) + " is not in (0, 1) m";
  const size_t pixels = static_cast<size_t>(m.width) * m.height, raw = pixels * sizeof(uint16_t);
  depth.resize(pixels);
  if (m.encoding == depth_image_t::ENCODING_RAW_U16) {
    if (m.data.size() != raw)
      return std::to_string(m.data.size()) + " bytes of pixels for " + std::to_string(m.width) + "x" +
             std::to_string(m.height) + " (expected " + std::to_string(raw) + ")";
    std::memcpy(depth.data(), m.data.data(), raw);
    return "";
  }
  if (m.encoding != depth_image_t::ENCODING_ZLIB_U16) return "unknown encoding " + std::to_string(m.encoding);
  uLongf size = raw;
  const int rc = uncompress(reinterpret_cast<Bytef*>(depth.data()), &size,
                            reinterpret_cast<const Bytef*>(m.data.data()), m.data.size());
  if (rc != Z_OK)
    return std::string("zlib stream broken (") + (rc == Z_BUF_ERROR ? "more pixels than the size" : "corrupt") + ")";
  if (size != raw)
    return "zlib stream holds " + std::to_string(size) + " bytes for " + std::to_string(m.width) + "x" +
           std::to_string(m.height) + " (expected " + std::to_string(raw) + ")";
  return "";
}

surface_map_t to_msg(const std::vector<MapSurface>& surfaces, int64_t utime) {
  surface_map_t m;
  m.utime = utime;
  for (const MapSurface& s : surfaces) {
    support_surface_t o;
    o.id = s.id;
    for (int k = 0; k < 3; ++k) o.centroid[k] = s.centroid[k], o.normal[k] = s.normal[k];
    o.num_points = static_cast<int32_t>(s.boundary.size());
    o.boundary.assign(s.boundary.size(), std::vector<double>(3));
    for (size_t i = 0; i < s.boundary.size(); ++i)
      for (int k = 0; k < 3; ++k) o.boundary[i][k] = s.boundary[i][k];
    o.area = s.area;
    o.observation_count = s.observations;
    o.last_seen_utime = s.last_seen_utime;
    m.surfaces.push_back(std::move(o));
  }
  m.num_surfaces = static_cast<int32_t>(m.surfaces.size());
  return m;
}

std::vector<MapSurface> from_msg(const surface_map_t& m) {
  std::vector<MapSurface> out;
  for (const support_surface_t& o : m.surfaces) {
    MapSurface s;
    s.id = o.id;
    s.centroid = Vec3(o.centroid[0], o.centroid[1], o.centroid[2]);
    s.normal = Vec3(o.normal[0], o.normal[1], o.normal[2]);
    for (const auto& p : o.boundary) s.boundary.emplace_back(p[0], p[1], p[2]);
    s.area = o.area;
    s.observations = o.observation_count;
    s.last_seen_utime = o.last_seen_utime;
    s.complete = true;
    out.push_back(std::move(s));
  }
  return out;
}

obstacle_map_t to_msg(const ObstacleGrid& grid, int64_t utime) {
  obstacle_map_t m;
  m.utime = utime;
  m.num_shapes = 0;
  m.resolution = grid.initialised() ? grid.params().resolution : 0.0;
  for (int k = 0; k < 3; ++k) m.origin[k] = grid.origin()[k];
  m.nx = grid.nx(), m.ny = grid.ny(), m.nz = grid.nz();
  std::vector<uint8_t> cells;
  grid.occupancy(cells);
  m.occupied.assign(cells.begin(), cells.end());
  m.num_cells = static_cast<int32_t>(m.occupied.size());
  return m;
}

}  // namespace mc::convert
