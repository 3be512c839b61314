#include "model_file.hpp"

#include "mc/model/urdf_loader.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace mc {

uint64_t fnv1a64(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

RobotModelFile read_robot_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the URDF file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": cannot read the URDF file");
  RobotModelFile m;
  m.urdf = text.str();
  if (m.urdf.empty()) throw std::runtime_error(path + ": the URDF file is empty");
  // The full URDF is parsed by the consumers (libmc); here we only need the robot's name.
  static const std::regex robot_tag(R"(<robot\b[^>]*\bname\s*=\s*["']([^"']+)["'])");
  std::smatch match;
  if (!std::regex_search(m.urdf, match, robot_tag))
    throw std::runtime_error(path + ": no <robot name=\"...\"> element: not a URDF");
  m.robot_name = match[1];
  // Never publish a model the consumers cannot load: libmc's own loader reads it first and
  // names what is wrong (a joint naming a missing link, a bad limit, no mass).
  try {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const Model loaded = load_urdf_string(m.urdf, path, dir);
    m.warnings = loaded.warnings, m.notes = loaded.notes;
    // consumers get the text without its directory: mesh URIs they can resolve anywhere here
    m.urdf = with_absolute_mesh_uris(m.urdf, dir, path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a usable robot model: " + e.what());
  }
  m.content_hash = hex64(fnv1a64(m.urdf));
  return m;
}

}  // namespace mc
