// Collision meshes named by a URDF: where the file is, and its vertices (through assimp, so
// STL, COLLADA (.dae), OBJ and the other formats assimp reads).
#pragma once

#include <string>
#include <vector>

#include "mc/model/model.hpp"

namespace mc {

// Where a URDF's <mesh filename> is on this machine. `uri` is one of
//   file:///abs/path.stl, /abs/path.stl     as written;
//   meshes/foot.stl                          relative to `urdf_dir` (the URDF file's directory);
//   package://NAME/meshes/foot.stl           NAME found in MC_PACKAGE_PATH or ROS_PACKAGE_PATH
//                                            (colon-separated directories holding NAME/), else
//                                            the nearest directory called NAME at or above
//                                            `urdf_dir`, else NAME/ in one of those.
// Throws ModelError naming the URI and the places tried when no file is there.
std::string resolve_mesh_uri(const std::string& uri, const std::string& urdf_dir);

// Every vertex of every mesh in the file, in the file's own coordinates (node transforms
// applied; a COLLADA file's up axis is not: URDF meshes are in their link's frame, as authored),
// scaled by `scale`. Throws ModelError naming the file when assimp cannot read it or it holds no
// vertex.
std::vector<Vec3> read_mesh_vertices(const std::string& path, const Vec3& scale = Vec3::Ones());

}  // namespace mc
