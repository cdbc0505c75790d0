#include "sagat/common/mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"

namespace sagat {
namespace {

std::string LowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Appends the triangles of `node` and its children, with their accumulated transforms.
void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
                TriangleMesh* mesh) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& part = *scene.mMeshes[node.mMeshes[m]];
    const int offset = static_cast<int>(mesh->vertices.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D p = transform * part.mVertices[v];
      mesh->vertices.push_back(scale * Eigen::Vector3d(p.x, p.y, p.z));
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines bound no solid
      mesh->triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                   offset + static_cast<int>(face.mIndices[1]),
                                   offset + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], transform, scale, mesh);
  }
}

}  // namespace

Eigen::AlignedBox3d TriangleMesh::CalcBounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::Transform(const Eigen::Isometry3d& X) {
  for (auto& v : vertices) v = X * v;
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

TriangleMesh LoadMesh(const std::string& path, double scale, const std::string& node) {
  if (!(scale > 0) || !std::isfinite(scale)) {
    std::ostringstream s;
    s << "scale must be positive and finite, got " << scale;
    ThrowInputError(path, "scale", s.str());
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    ThrowInputError(path, "",
                    std::filesystem::exists(path, error) ? "not a regular file" : "no such file");
  }
  const std::string ext = LowerExtension(path);
  Assimp::Importer importer;
  if (!importer.IsExtensionSupported("." + ext)) {
    ThrowInputError(path, "",
                    "unknown mesh format '." + ext + "' (read: " + std::string(kMeshFormats) + ")");
  }
  // positions only: normals, texture coordinates and colours would keep seams apart
  importer.SetPropertyInteger(
      AI_CONFIG_PP_RVC_FLAGS,
      aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
          aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS | aiComponent_MATERIALS);
  const aiScene* scene = importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_Triangulate |
                                                     aiProcess_JoinIdenticalVertices |
                                                     aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    ThrowInputError(path, "", "cannot read the mesh: " + std::string(importer.GetErrorString()));
  }
  TriangleMesh mesh;
  if (node.empty()) {
    AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, &mesh);
  } else {
    const aiNode* chosen = scene->mRootNode->FindNode(node.c_str());
    if (chosen == nullptr) {
      std::string names;
      std::vector<const aiNode*> stack = {scene->mRootNode};
      int listed = 0;
      while (!stack.empty() && listed < 40) {
        const aiNode* n = stack.back();
        stack.pop_back();
        if (n != scene->mRootNode)
          names += (listed++ > 0 ? ", " : "") + std::string(n->mName.C_Str());
        for (unsigned c = n->mNumChildren; c-- > 0;) stack.push_back(n->mChildren[c]);
      }
      ThrowInputError(path, "node", "no node '" + node + "' in the file (nodes: " + names + ")");
    }
    aiMatrix4x4 above;  // the transforms of the node's ancestors
    for (const aiNode* n = chosen->mParent; n != nullptr; n = n->mParent) {
      above = n->mTransformation * above;
    }
    AppendNode(*scene, *chosen, above, scale, &mesh);
  }
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) ThrowInputError(path, "vertices", "a vertex is not finite");
  }
  if (mesh.triangles.empty()) ThrowInputError(path, "", "mesh has no triangles");
  return mesh;
}

MassProperties CalcMassProperties(const TriangleMesh& mesh, const std::string& what) {
  // signed tetrahedra from the origin; second moments by the exact polynomial integrals
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // ∫ x xᵀ dV
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double v6 = a.dot(b.cross(c));  // 6 × signed volume
    volume += v6 / 6.0;
    first += v6 / 24.0 * (a + b + c);
    // ∫ over the tetrahedron (0, a, b, c) of x xᵀ = v6/120 (Σ vi viᵀ + (Σ vi)(Σ vi)ᵀ)
    const Eigen::Vector3d sum = a + b + c;
    second += v6 / 120.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (!(volume > 0) || !std::isfinite(volume)) {
    std::ostringstream s;
    s << "enclosed volume is " << volume
      << " m^3; the mesh must be closed, outward-facing and non-degenerate";
    ThrowInputError("", what, s.str());
  }
  MassProperties props;
  props.volume = volume;
  props.centroid = first / volume;
  const Eigen::Matrix3d second_c = second - volume * props.centroid * props.centroid.transpose();
  props.inertia = second_c.trace() * Eigen::Matrix3d::Identity() - second_c;
  return props;
}

bool IsWatertight(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[{a, b}] > 1) return false;
    }
  }
  for (const auto& [edge, count] : directed) {
    if (directed.find({edge.second, edge.first}) == directed.end()) return false;
  }
  return !mesh.triangles.empty();
}

TriangleMesh CleanMesh(const TriangleMesh& mesh, double weld_distance) {
  // weld by snapping to a grid of the weld distance
  std::map<std::tuple<long long, long long, long long>, int> cell_index;
  std::vector<int> remap(mesh.vertices.size());
  TriangleMesh out;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const auto key =
        std::make_tuple(std::llround(v.x() / weld_distance), std::llround(v.y() / weld_distance),
                        std::llround(v.z() / weld_distance));
    auto [it, inserted] = cell_index.emplace(key, static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3i r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    const double area = 0.5 * (out.vertices[r[1]] - out.vertices[r[0]])
                                  .cross(out.vertices[r[2]] - out.vertices[r[0]])
                                  .norm();
    if (area <= weld_distance * weld_distance) continue;
    out.triangles.push_back(r);
  }
  // drop unused vertices
  std::vector<int> used(out.vertices.size(), -1);
  TriangleMesh compact;
  for (auto& t : out.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (used[t[k]] < 0) {
        used[t[k]] = static_cast<int>(compact.vertices.size());
        compact.vertices.push_back(out.vertices[t[k]]);
      }
      t[k] = used[t[k]];
    }
    compact.triangles.push_back(t);
  }
  return compact;
}

void WriteObj(const std::string& path, const TriangleMesh& mesh) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (const auto& v : mesh.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : mesh.triangles) {
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace sagat
