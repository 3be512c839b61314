#include "mc/model/mesh_file.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace mc {
namespace {

namespace fs = std::filesystem;

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::vector<std::string> split_path_list(const char* list) {
  std::vector<std::string> out;
  if (!list) return out;
  std::stringstream in(list);
  std::string dir;
  while (std::getline(in, dir, ':'))
    if (!dir.empty()) out.push_back(dir);
  return out;
}

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Vec3& scale,
             std::vector<Vec3>& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, scale, out);
}

}  // namespace

std::string resolve_mesh_uri(const std::string& uri, const std::string& urdf_dir) {
  const std::string file_scheme = "file://", package_scheme = "package://";
  if (uri.rfind(file_scheme, 0) == 0) {
    const std::string path = uri.substr(file_scheme.size());
    if (!is_file(path)) throw ModelError("mesh '" + uri + "': no file " + path);
    return path;
  }
  if (uri.rfind(package_scheme, 0) != 0) {
    const fs::path p = fs::path(uri).is_absolute() || urdf_dir.empty() ? fs::path(uri) : fs::path(urdf_dir) / uri;
    if (!is_file(p))
      throw ModelError("mesh '" + uri + "': no file " + p.string() +
                       (urdf_dir.empty() && fs::path(uri).is_relative()
                            ? " (a relative path in URDF text that came without its directory)"
                            : ""));
    return p.string();
  }
  const std::string rest = uri.substr(package_scheme.size());
  const size_t slash = rest.find('/');
  if (slash == std::string::npos || slash == 0) throw ModelError("mesh '" + uri + "': no package://NAME/path");
  const std::string name = rest.substr(0, slash), inside = rest.substr(slash + 1);
  std::vector<fs::path> tried;
  auto found = [&](const fs::path& package_dir) {
    tried.push_back(package_dir / inside);
    return is_file(tried.back());
  };
  for (const char* var : {"MC_PACKAGE_PATH", "ROS_PACKAGE_PATH"})
    for (const std::string& dir : split_path_list(std::getenv(var)))
      if (found(fs::path(dir) / name)) return tried.back().string();
  if (!urdf_dir.empty()) {
    std::error_code ec;
    fs::path dir = fs::weakly_canonical(fs::path(urdf_dir), ec);
    for (; !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == name && found(dir)) return tried.back().string();
      if (found(dir / name)) return tried.back().string();
      if (dir == dir.parent_path()) break;
    }
  }
  std::string places;
  for (const auto& t : tried) places += (places.empty() ? "" : ", ") + t.string();
  throw ModelError("mesh '" + uri + "': package '" + name + "' not found (set MC_PACKAGE_PATH to the directory " +
                   "holding " + name + "/" + (places.empty() ? "" : "; tried " + places) + ")");
}

std::vector<Vec3> read_mesh_vertices(const std::string& path, const Vec3& scale) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Only positions are needed: no normals, no materials, no cameras or lights.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_MATERIALS | aiComponent_CAMERAS |
                                                          aiComponent_LIGHTS | aiComponent_ANIMATIONS);
  const aiScene* scene = importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw ModelError("mesh " + path + ": cannot be read (assimp: " + importer.GetErrorString() + ")");
  std::vector<Vec3> vertices;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, vertices);
  if (vertices.empty()) throw ModelError("mesh " + path + ": holds no vertex");
  return vertices;
}

}  // namespace mc
