// Reading the robot description that model_publisher republishes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mc {

struct RobotModelFile {
  std::string robot_name;
  std::string urdf;
  std::string content_hash;           // hex FNV-1a 64 of `urdf`
  std::vector<std::string> warnings;  // what libmc's loader leaves out (Model::warnings)
  std::vector<std::string> notes;     // Model::notes
};

// 64-bit FNV-1a: a cheap, stable content hash (not a cryptographic one).
uint64_t fnv1a64(const std::string& bytes);
std::string hex64(uint64_t v);

// Reads a URDF file and its <robot name="...">. Throws std::runtime_error naming the file
// when it is missing, unreadable, empty, or has no named <robot> element.
RobotModelFile read_robot_model(const std::string& path);

}  // namespace mc
