#include "sagat/common/mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/read_file.h"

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

TriangleMesh LoadObj(const std::string& path, double scale) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open mesh file");
  TriangleMesh mesh;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag)) continue;
    const std::string where = path + ":" + std::to_string(line_number);
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(s >> v.x() >> v.y() >> v.z()) || !v.allFinite()) {
        ThrowInputError(where, "v", "expected three finite coordinates in '" + line + "'");
      }
      mesh.vertices.push_back(scale * v);
    } else if (tag == "f") {
      std::vector<int> polygon;
      std::string corner;
      while (s >> corner) {
        // "i", "i/t", "i//n" or "i/t/n"; negative indices count from the end
        int index = 0;
        try {
          index = std::stoi(corner.substr(0, corner.find('/')));
        } catch (const std::exception&) {
          ThrowInputError(where, "f", "bad vertex index '" + corner + "'");
        }
        const int n = static_cast<int>(mesh.vertices.size());
        const int resolved = index > 0 ? index - 1 : n + index;
        if (index == 0 || resolved < 0 || resolved >= n) {
          ThrowInputError(where, "f",
                          "vertex index " + std::to_string(index) + " out of range (have " +
                              std::to_string(n) + " vertices)");
        }
        polygon.push_back(resolved);
      }
      if (polygon.size() < 3) ThrowInputError(where, "f", "a face needs at least 3 vertices");
      for (size_t k = 1; k + 1 < polygon.size(); ++k) {
        mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      }
    }
  }
  return mesh;
}

TriangleMesh LoadStl(const std::string& path, double scale) {
  const std::string bytes = ReadWholeFile(path, "mesh file");
  TriangleMesh mesh;
  // a binary STL has an 80-byte header, a count and 50 bytes per triangle
  bool binary = false;
  uint32_t count = 0;
  if (bytes.size() >= 84) {
    std::memcpy(&count, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50ull * count;
  }
  std::map<std::tuple<float, float, float>, int> index_of;
  auto add_vertex = [&](float x, float y, float z) {
    const auto key = std::make_tuple(x, y, z);
    const auto found = index_of.find(key);
    if (found != index_of.end()) return found->second;
    const int index = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(scale * Eigen::Vector3d(x, y, z));
    index_of.emplace(key, index);
    return index;
  };
  if (binary) {
    for (uint32_t t = 0; t < count; ++t) {
      float values[12];
      std::memcpy(values, bytes.data() + 84 + 50ull * t, sizeof(values));
      int corner[3];
      for (int k = 0; k < 3; ++k) {
        const float* p = values + 3 + 3 * k;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
          ThrowInputError(path, "facet " + std::to_string(t), "vertex is not finite");
        }
        corner[k] = add_vertex(p[0], p[1], p[2]);
      }
      mesh.triangles.emplace_back(corner[0], corner[1], corner[2]);
    }
    return mesh;
  }
  std::istringstream s(bytes);
  std::string token;
  std::vector<int> corners;
  while (s >> token) {
    if (token != "vertex") continue;
    float x, y, z;
    if (!(s >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ThrowInputError(path, "vertex", "expected three finite coordinates");
    }
    corners.push_back(add_vertex(x, y, z));
    if (corners.size() == 3) {
      mesh.triangles.emplace_back(corners[0], corners[1], corners[2]);
      corners.clear();
    }
  }
  return mesh;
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

TriangleMesh LoadMesh(const std::string& path, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) {
    std::ostringstream s;
    s << "scale must be positive and finite, got " << scale;
    ThrowInputError(path, "scale", s.str());
  }
  const std::string ext = LowerExtension(path);
  TriangleMesh mesh;
  if (ext == "obj") {
    mesh = LoadObj(path, scale);
  } else if (ext == "stl") {
    mesh = LoadStl(path, scale);
  } else {
    ThrowInputError(path, "", "unknown mesh format '." + ext + "' (expected .obj or .stl)");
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
