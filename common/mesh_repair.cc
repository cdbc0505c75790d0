#include "sagat/common/mesh_repair.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <utility>
#include <vector>

namespace sagat {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Union-find over indices, for shells and boundary loops.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  size_t Find(size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(size_t a, size_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<size_t> parent_;
};

using Edge = std::pair<int, int>;  // (lower vertex, higher vertex)

// The triangles on each undirected edge, with the direction they traverse it (+1: low → high).
std::map<Edge, std::vector<std::pair<int, int>>> EdgeUses(const TriangleMesh& mesh) {
  std::map<Edge, std::vector<std::pair<int, int>>> uses;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].emplace_back(t, a < b ? 1 : -1);
    }
  }
  return uses;
}

void Flip(Eigen::Vector3i* t) { std::swap((*t)[1], (*t)[2]); }

// Makes the winding agree across every manifold edge, shell by shell, turning the minority;
// returns the shell of each triangle.
std::vector<int> OrientShells(TriangleMesh* mesh, MeshDiagnosis* d) {
  const auto uses = EdgeUses(*mesh);
  const int n = static_cast<int>(mesh->triangles.size());
  std::vector<std::vector<std::pair<int, bool>>> neighbours(n);  // (triangle, same direction)
  for (const auto& [edge, list] : uses) {
    if (list.size() > 2) ++d->nonmanifold_edges;
    if (list.size() != 2) continue;
    const bool same = list[0].second == list[1].second;
    neighbours[list[0].first].emplace_back(list[1].first, same);
    neighbours[list[1].first].emplace_back(list[0].first, same);
  }
  std::vector<int> shell(n, -1);
  std::vector<uint8_t> turn(n, 0);
  for (int seed = 0; seed < n; ++seed) {
    if (shell[seed] >= 0) continue;
    const int id = d->shells++;
    std::vector<int> members = {seed}, queue = {seed};
    shell[seed] = id;
    while (!queue.empty()) {
      const int t = queue.back();
      queue.pop_back();
      for (const auto& [u, same] : neighbours[t]) {
        if (shell[u] >= 0) continue;
        shell[u] = id;
        turn[u] = static_cast<uint8_t>(turn[t] ^ (same ? 1 : 0));
        members.push_back(u);
        queue.push_back(u);
      }
    }
    const auto turned =
        std::count_if(members.begin(), members.end(), [&](int t) { return turn[t]; });
    const bool keep_seed = 2 * turned <= static_cast<long>(members.size());
    for (const int t : members) {
      if (static_cast<bool>(turn[t]) == keep_seed) {
        Flip(&mesh->triangles[t]);
        ++d->flipped_triangles;
      }
    }
  }
  return shell;
}

// Signed volume of each shell about its own centroid (positive when it faces outward).
std::vector<double> ShellVolumes(const TriangleMesh& mesh, const std::vector<int>& shell,
                                 int shells) {
  std::vector<Eigen::Vector3d> centre(shells, Eigen::Vector3d::Zero());
  std::vector<int> count(shells, 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) centre[shell[t]] += mesh.vertices[mesh.triangles[t][k]];
    count[shell[t]] += 3;
  }
  std::vector<double> volume(shells, 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d c = centre[shell[t]] / count[shell[t]];
    const auto& tri = mesh.triangles[t];
    volume[shell[t]] += (mesh.vertices[tri[0]] - c)
                            .dot((mesh.vertices[tri[1]] - c).cross(mesh.vertices[tri[2]] - c)) /
                        6.0;
  }
  return volume;
}

// Turns outward the inward-facing shells that lie inside no other shell.
void TurnInvertedShells(TriangleMesh* mesh, const std::vector<int>& shell, MeshDiagnosis* d) {
  const std::vector<double> volume = ShellVolumes(*mesh, shell, d->shells);
  std::vector<int> first_triangle(d->shells, -1);
  for (int t = static_cast<int>(mesh->triangles.size()) - 1; t >= 0; --t)
    first_triangle[shell[t]] = t;
  constexpr int kMaxNestingTests = 256;  // beyond, every inward shell is turned
  std::vector<uint8_t> invert(d->shells, 0);
  for (int s = 0; s < d->shells; ++s) {
    if (!(volume[s] < 0)) continue;
    bool is_void = false;
    if (d->shells <= kMaxNestingTests) {
      // the winding number of the other shells at one vertex of this one
      const Eigen::Vector3d probe = mesh->vertices[mesh->triangles[first_triangle[s]][0]];
      double omega = 0;
      for (size_t t = 0; t < mesh->triangles.size(); ++t) {
        if (shell[t] == s) continue;
        const auto& tri = mesh->triangles[t];
        omega += CalcSolidAngle(mesh->vertices[tri[0]], mesh->vertices[tri[1]],
                                mesh->vertices[tri[2]], probe);
      }
      is_void = omega / (4 * kPi) > 0.5;
    }
    if (is_void) {
      ++d->void_shells;
    } else {
      invert[s] = 1;
      ++d->inverted_shells;
    }
  }
  for (size_t t = 0; t < mesh->triangles.size(); ++t) {
    if (invert[shell[t]]) Flip(&mesh->triangles[t]);
  }
}

// Open edges (directed uses that do not cancel) and the loops they form.
void CountBoundary(const TriangleMesh& mesh, MeshDiagnosis* d) {
  const auto uses = EdgeUses(mesh);
  DisjointSets loops(mesh.vertices.size());
  std::vector<uint8_t> on_boundary(mesh.vertices.size(), 0);
  for (const auto& [edge, list] : uses) {
    int net = 0;
    for (const auto& use : list) net += use.second;
    if (net == 0) continue;
    d->open_edges += std::abs(net);
    loops.Join(edge.first, edge.second);
    on_boundary[edge.first] = on_boundary[edge.second] = 1;
  }
  std::map<size_t, Eigen::AlignedBox3d> boxes;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (on_boundary[v]) boxes[loops.Find(v)].extend(mesh.vertices[v]);
  }
  d->boundary_loops = static_cast<int>(boxes.size());
  for (const auto& [root, box] : boxes) {
    d->largest_loop_size = std::max(d->largest_loop_size, box.diagonal().norm());
  }
}

}  // namespace

std::string MeshDiagnosis::Describe() const {
  std::ostringstream s;
  s.precision(3);
  if (welded_vertices > 0) s << welded_vertices << " coincident vertices welded\n";
  if (degenerate_triangles > 0) s << degenerate_triangles << " zero-area triangles dropped\n";
  if (shells > 1) s << shells << " shells\n";
  if (flipped_triangles > 0) {
    s << flipped_triangles << " inconsistently wound triangles turned to match their shell\n";
  }
  if (inverted_shells > 0) s << inverted_shells << " inward-facing shells turned outward\n";
  if (void_shells > 0) s << void_shells << " inward-facing shells kept as voids\n";
  if (nonmanifold_edges > 0) s << nonmanifold_edges << " edges shared by more than two triangles\n";
  if (open_edges > 0) {
    s << boundary_loops << " open boundary loops (" << open_edges << " edges, largest "
      << 1e3 * largest_loop_size << " mm across), closed by the winding number\n";
  }
  return s.str();
}

TriangleMesh RepairMesh(const TriangleMesh& mesh, double weld_distance, MeshDiagnosis* diagnosis) {
  MeshDiagnosis local;
  MeshDiagnosis* d = diagnosis != nullptr ? diagnosis : &local;
  *d = MeshDiagnosis();
  d->input_vertices = static_cast<int>(mesh.vertices.size());
  d->input_triangles = static_cast<int>(mesh.triangles.size());
  TriangleMesh out = CleanMesh(mesh, weld_distance);
  d->degenerate_triangles = d->input_triangles - static_cast<int>(out.triangles.size());
  // CleanMesh also drops vertices no triangle uses; count only those welded into others
  std::vector<uint8_t> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
  }
  d->welded_vertices = static_cast<int>(std::count(used.begin(), used.end(), 1)) -
                       static_cast<int>(out.vertices.size());
  d->welded_vertices = std::max(0, d->welded_vertices);
  if (out.triangles.empty()) return out;
  const std::vector<int> shell = OrientShells(&out, d);
  TurnInvertedShells(&out, shell, d);
  CountBoundary(out, d);
  return out;
}

double CalcSolidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = a - p, v = b - p, w = c - p;
  const double lu = u.norm(), lv = v.norm(), lw = w.norm();
  const double numerator = u.dot(v.cross(w));
  const double denominator = lu * lv * lw + u.dot(v) * lw + v.dot(w) * lu + w.dot(u) * lv;
  return 2 * std::atan2(numerator, denominator);
}

double CalcWindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double omega = 0;
  for (const auto& t : mesh.triangles) {
    omega += CalcSolidAngle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], p);
  }
  return omega / (4 * kPi);
}

}  // namespace sagat
