#include "sagat/rendering/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "sagat/common/error.h"

namespace sagat::rendering {

TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size) {
  SAGAT_THROW_UNLESS(size.x() > 0 && size.y() > 0 && size.z() > 0, size.transpose());
  TriangleMesh mesh;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // two counter-clockwise triangles per face, seen from outside
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

TriangleMesh MakeCylinderMesh(double radius, double height, int segments) {
  SAGAT_THROW_UNLESS(radius > 0, radius);
  SAGAT_THROW_UNLESS(height > 0, height);
  SAGAT_THROW_UNLESS(segments >= 3, segments);
  TriangleMesh mesh;
  const double h = height / 2;
  // vertices: bottom centre, top centre, then a bottom and a top ring
  mesh.vertices.emplace_back(0, 0, -h);
  mesh.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -h);
    mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 + 2 * i, t0 = b0 + 1, b1 = 2 + 2 * j, t1 = b1 + 1;
    mesh.triangles.emplace_back(0, b1, b0);
    mesh.triangles.emplace_back(1, t0, t1);
    mesh.triangles.emplace_back(b0, b1, t1);
    mesh.triangles.emplace_back(b0, t1, t0);
  }
  return mesh;
}

TriangleMesh MakeSphereMesh(double radius, int subdivisions) {
  SAGAT_THROW_UNLESS(radius > 0, radius);
  SAGAT_THROW_UNLESS(subdivisions >= 0 && subdivisions <= 6, subdivisions);
  // the icosahedron
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : mesh.vertices) v.normalize();
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // split every triangle in four, sharing edge midpoints
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      mesh.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
      const int index = static_cast<int>(mesh.vertices.size()) - 1;
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(mesh.triangles.size() * 4);
    for (const auto& tri : mesh.triangles) {
      const int ab = midpoint(tri[0], tri[1]);
      const int bc = midpoint(tri[1], tri[2]);
      const int ca = midpoint(tri[2], tri[0]);
      finer.emplace_back(tri[0], ab, ca);
      finer.emplace_back(tri[1], bc, ab);
      finer.emplace_back(tri[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    mesh.triangles = std::move(finer);
  }
  for (auto& v : mesh.vertices) v *= radius;
  return mesh;
}

TriangleMesh SimplifyByVertexClustering(const TriangleMesh& mesh, double cell_size) {
  SAGAT_THROW_UNLESS(cell_size > 0 && std::isfinite(cell_size), cell_size);
  // each vertex to its cell, cells numbered in order of first use
  std::map<std::array<long long, 3>, int> cells;
  std::vector<int> cell_of(mesh.vertices.size());
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const std::array<long long, 3> key = {static_cast<long long>(std::floor(v.x() / cell_size)),
                                          static_cast<long long>(std::floor(v.y() / cell_size)),
                                          static_cast<long long>(std::floor(v.z() / cell_size))};
    auto [it, added] = cells.emplace(key, static_cast<int>(sums.size()));
    if (added) {
      sums.push_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    cell_of[i] = it->second;
    sums[it->second] += v;
    ++counts[it->second];
  }
  TriangleMesh out;
  out.vertices.reserve(sums.size());
  for (size_t c = 0; c < sums.size(); ++c) out.vertices.push_back(sums[c] / counts[c]);
  // keep the triangles whose corners stay in three cells, each once (either winding)
  std::set<std::array<int, 3>> seen;
  for (const auto& t : mesh.triangles) {
    const int a = cell_of[t[0]], b = cell_of[t[1]], c = cell_of[t[2]];
    if (a == b || b == c || c == a) continue;
    std::array<int, 3> key = {a, b, c};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) continue;
    out.triangles.emplace_back(a, b, c);
  }
  return out;
}

}  // namespace sagat::rendering
