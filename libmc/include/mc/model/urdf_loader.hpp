// URDF (through urdfdom) to a Model. Every error names the file and the link or joint.
#pragma once

#include <string>

#include "mc/model/model.hpp"

namespace mc {

// Throws ModelError: missing file, invalid XML, unknown or unsupported joint type, zero or
// negative mass, invalid inertia (not positive definite, triangle inequality), a tree with
// loops or several roots, a zero joint axis.
Model load_urdf_file(const std::string& path);
// The same from URDF text; `origin` names it in errors. Collision meshes are read from files
// (mesh_file.hpp): relative paths and package:// URIs are resolved from `urdf_dir` (the file's
// directory for load_urdf_file; model_publisher makes every mesh URI absolute before it
// publishes, so that a model received as text needs none).
Model load_urdf_string(const std::string& xml, const std::string& origin = "URDF", const std::string& urdf_dir = "");

// The URDF text with every collision mesh's URI replaced by the absolute file:// URI of the file
// it names (resolved from `urdf_dir` as above): text that any process on this machine can load
// without knowing where it came from. Unchanged when it has no collision mesh. Throws ModelError
// naming the link when a mesh is not found.
std::string with_absolute_mesh_uris(const std::string& xml, const std::string& urdf_dir,
                                    const std::string& origin = "URDF");

}  // namespace mc
