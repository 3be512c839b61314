// Mesh files written by tests, in the formats a vendor's URDF uses (binary and ASCII STL, OBJ,
// COLLADA): a box of known extents, so that hulls and distances have exact answers.
#pragma once

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <filesystem>
#include <utility>

#include "mc/model/urdf_loader.hpp"

namespace mc::testing {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise from outside
};

// The box [-h, h] about `centre` as 12 outward triangles.
inline TriangleMesh box_mesh(const Eigen::Vector3d& half, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(centre + Eigen::Vector3d((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                                  (i & 4) ? half.z() : -half.z()));
  // faces -x, +x, -y, +y, -z, +z, two triangles each, counter-clockwise seen from outside
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  return m;
}

inline void write_binary_stl(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path, std::ios::binary);
  const std::string header(80, ' ');
  out.write(header.data(), 80);
  const uint32_t n = static_cast<uint32_t>(m.triangles.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]].cast<float>(), b = m.vertices[t[1]].cast<float>(),
                          c = m.vertices[t[2]].cast<float>();
    const Eigen::Vector3f normal = (b - a).cross(c - a).normalized();
    for (const Eigen::Vector3f* v : {&normal, &a, &b, &c}) out.write(reinterpret_cast<const char*>(v->data()), 12);
    const uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

inline void write_ascii_stl(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out << "solid part\n";
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n =
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
    out << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (int k : t)
      out << "   vertex " << m.vertices[k].x() << " " << m.vertices[k].y() << " " << m.vertices[k].z() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid part\n";
}

inline void write_obj(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  for (const auto& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

// COLLADA with the mesh under a node translated by `offset`, up axis Z and units `metres` per
// unit: a reader must apply the node's transform and the unit, and keep the axes as written.
inline void write_dae(const std::string& path, const TriangleMesh& m, const Eigen::Vector3d& offset, double metres) {
  std::ofstream out(path);
  out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter=")"
      << metres << R"("/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="part" name="part"><mesh>
    <source id="part-positions"><float_array id="part-positions-array" count=")"
      << 3 * m.vertices.size() << "\">";
  for (const auto& v : m.vertices) out << v.x() / metres << " " << v.y() / metres << " " << v.z() / metres << " ";
  out << R"(</float_array>
      <technique_common><accessor source="#part-positions-array" count=")"
      << m.vertices.size() << R"(" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="part-vertices"><input semantic="POSITION" source="#part-positions"/></vertices>
    <triangles count=")"
      << m.triangles.size() << R"("><input semantic="VERTEX" source="#part-vertices" offset="0"/><p>)";
  for (const auto& t : m.triangles) out << t[0] << " " << t[1] << " " << t[2] << " ";
  out << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="part_node">
    <translate>)"
      << offset.x() / metres << " " << offset.y() / metres << " " << offset.z() / metres << R"(</translate>
    <instance_geometry url="#part"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

// A one-body robot, a 5 kg block of half extents `half` (its inertia that of the solid box),
// twice: its collision geometry a box mesh (an STL written to a temporary directory, removed
// again) and the same box as a <box>, both placed by `origin` (URDF <origin> attributes).
inline std::pair<Model, Model> mesh_and_box_blocks(const Eigen::Vector3d& half, const std::string& origin = "") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mc_block_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_binary_stl((dir / "block.stl").string(), box_mesh(half));
  const Eigen::Vector3d d = 2 * half;
  const double m = 5;
  auto robot = [&](const std::string& geometry) {
    std::ostringstream xml;
    xml << "<robot name=\"block\"><link name=\"base\"><inertial><mass value=\"" << m << "\"/><inertia ixx=\""
        << m / 12 * (d.y() * d.y() + d.z() * d.z()) << "\" iyy=\"" << m / 12 * (d.x() * d.x() + d.z() * d.z())
        << "\" izz=\"" << m / 12 * (d.x() * d.x() + d.y() * d.y())
        << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin " << origin << "/><geometry>" << geometry
        << "</geometry></collision></link></robot>";
    return load_urdf_string(xml.str(), "block.urdf", dir.string());
  };
  std::ostringstream box;
  box << "<box size=\"" << d.x() << " " << d.y() << " " << d.z() << "\"/>";
  std::pair<Model, Model> out{robot("<mesh filename=\"block.stl\"/>"), robot(box.str())};
  fs::remove_all(dir);
  return out;
}

}  // namespace mc::testing
