#include "sagat/physics/mesh_solid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "sagat/common/error.h"
#include "sagat/common/mesh_repair.h"

namespace sagat::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;
// below this many cap triangles, the caps' winding number is summed at every sample
constexpr int kAlwaysExactCapTriangles = 64;

// The half-edges that no opposite triangle cancels: (from, to), repeated by their excess.
std::vector<std::pair<int, int>> OpenHalfEdges(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> net;  // (low, high) → uses low → high minus high → low
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      net[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
    }
  }
  std::vector<std::pair<int, int>> open;
  for (const auto& [edge, count] : net) {
    for (int i = 0; i < std::abs(count); ++i) {
      open.push_back(count > 0 ? edge : std::make_pair(edge.second, edge.first));
    }
  }
  return open;
}

int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) i = (*parent)[i] = (*parent)[(*parent)[i]];
  return i;
}

}  // namespace

MeshSolid::MeshSolid(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  SAGAT_DEMAND(mesh_ != nullptr && !mesh_->empty());
  closed_ = *mesh_;
  bounds_ = mesh_->CalcBounds();

  // one cap per connected set of open edges: a fan from the set's centre that reverses them
  const std::vector<std::pair<int, int>> open = OpenHalfEdges(*mesh_);
  std::vector<int> parent(mesh_->vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [a, b] : open) {
    const int ra = FindRoot(&parent, a), rb = FindRoot(&parent, b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::map<int, std::vector<std::pair<int, int>>> loops;
  for (const auto& half_edge : open) loops[FindRoot(&parent, half_edge.first)].push_back(half_edge);
  for (const auto& [root, edges] : loops) {
    Cap cap;
    std::vector<int> corners;
    for (const auto& [a, b] : edges) corners.push_back(a);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    for (const int v : corners) cap.centre += mesh_->vertices[v];
    cap.centre /= static_cast<double>(corners.size());
    for (const int v : corners) {
      cap.radius = std::max(cap.radius, (mesh_->vertices[v] - cap.centre).norm());
    }
    const int apex = static_cast<int>(closed_.vertices.size());
    closed_.vertices.push_back(cap.centre);
    cap.first = static_cast<int>(closed_.triangles.size());
    for (const auto& [a, b] : edges) closed_.triangles.emplace_back(apex, b, a);
    cap.count = static_cast<int>(edges.size());
    cap_triangles_ += cap.count;
    caps_.push_back(cap);
  }

  // xy bins of about a few triangles each
  const Eigen::AlignedBox3d all = closed_.CalcBounds();
  const Eigen::Vector2d extent = (all.max() - all.min()).head<2>().cwiseMax(1e-9);
  const double cells =
      std::clamp(std::sqrt(static_cast<double>(closed_.triangles.size())), 8.0, 512.0);
  bin_size_ = extent.maxCoeff() / cells;
  bin_origin_ = all.min().head<2>() - Eigen::Vector2d::Constant(bin_size_);
  bin_dims_ = ((extent / bin_size_).array().ceil().cast<int>() + 2).matrix();
  bins_.assign(static_cast<size_t>(bin_dims_.x()) * bin_dims_.y(), {});
  for (int t = 0; t < static_cast<int>(closed_.triangles.size()); ++t) {
    Eigen::AlignedBox2d box;
    for (int k = 0; k < 3; ++k) box.extend(closed_.vertices[closed_.triangles[t][k]].head<2>());
    const Eigen::Vector2i lo = ((box.min() - bin_origin_) / bin_size_).array().floor().cast<int>();
    const Eigen::Vector2i hi = ((box.max() - bin_origin_) / bin_size_).array().floor().cast<int>();
    for (int j = std::max(0, lo.y()); j <= std::min(bin_dims_.y() - 1, hi.y()); ++j) {
      for (int i = std::max(0, lo.x()); i <= std::min(bin_dims_.x() - 1, hi.x()); ++i) {
        bins_[static_cast<size_t>(j) * bin_dims_.x() + i].push_back(t);
      }
    }
  }
}

size_t MeshSolid::BinOf(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - bin_origin_.x()) / bin_size_));
  const int j = static_cast<int>(std::floor((y - bin_origin_.y()) / bin_size_));
  if (i < 0 || j < 0 || i >= bin_dims_.x() || j >= bin_dims_.y()) return bins_.size();
  return static_cast<size_t>(j) * bin_dims_.x() + i;
}

std::vector<std::pair<double, int>> MeshSolid::Crossings(double x, double y) const {
  std::vector<std::pair<double, int>> hits;
  // a line through an edge or a vertex may count a crossing twice or not at all; the closed
  // surface's crossings then fail to cancel, and a nearby line is taken instead
  const double jitter = 1e-7 * std::max(1e-3, bounds_.diagonal().norm());
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double qx = x + attempt * 0.7548 * jitter, qy = y + attempt * 0.5698 * jitter;
    hits.clear();
    const size_t bin = BinOf(qx, qy);
    if (bin == bins_.size()) return hits;
    int net = 0;
    for (const int index : bins_[bin]) {
      const auto& t = closed_.triangles[index];
      const Eigen::Vector3d& a = closed_.vertices[t[0]];
      const Eigen::Vector3d& b = closed_.vertices[t[1]];
      const Eigen::Vector3d& c = closed_.vertices[t[2]];
      const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(d) < 1e-24) continue;  // vertical: the line does not cross it
      const double u = ((b.x() - qx) * (c.y() - qy) - (c.x() - qx) * (b.y() - qy)) / d;
      const double v = ((c.x() - qx) * (a.y() - qy) - (a.x() - qx) * (c.y() - qy)) / d;
      const double w = 1 - u - v;
      if (u < 0 || v < 0 || w < 0) continue;
      const int sign = d > 0 ? 1 : -1;  // +1: the normal points up, the line leaves the solid
      hits.emplace_back(u * a.z() + v * b.z() + w * c.z(), sign);
      net += sign;
    }
    if (net == 0) break;
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

void MeshSolid::SampleColumn(double x, double y, double z_first, double dz, int count,
                             std::vector<double>* winding) const {
  winding->assign(static_cast<size_t>(std::max(0, count)), 0.0);
  const std::vector<std::pair<double, int>> hits = Crossings(x, y);
  // w of the closed surface at z: the signed crossings above it
  int above = 0;
  for (const auto& hit : hits) above += hit.second;
  size_t next = 0;
  for (int i = 0; i < count; ++i) {
    const double z = z_first + i * dz;
    while (next < hits.size() && hits[next].first <= z) above -= hits[next++].second;
    (*winding)[i] = above;
  }
  // less the caps' own winding number, where it can matter
  for (const Cap& cap : caps_) {
    const double reach = kExactCapRadii * cap.radius;
    const double dxy2 =
        (x - cap.centre.x()) * (x - cap.centre.x()) + (y - cap.centre.y()) * (y - cap.centre.y());
    const bool everywhere = cap_triangles_ <= kAlwaysExactCapTriangles;
    if (!everywhere && dxy2 > reach * reach) continue;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d p(x, y, z_first + i * dz);
      if (!everywhere && (p - cap.centre).squaredNorm() > reach * reach) continue;
      double omega = 0;
      for (int t = cap.first; t < cap.first + cap.count; ++t) {
        const auto& tri = closed_.triangles[t];
        omega += CalcSolidAngle(closed_.vertices[tri[0]], closed_.vertices[tri[1]],
                                closed_.vertices[tri[2]], p);
      }
      (*winding)[i] -= omega / (4 * kPi);
    }
  }
}

std::vector<MeshSolid::OpenLoop> MeshSolid::OpenLoops() const {
  std::vector<OpenLoop> loops;
  for (const Cap& cap : caps_) {
    // the centre lies on the cap, where the crossings are ambiguous: step off it along the
    // cap's normal (w of the mesh itself is continuous there)
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int t = cap.first; t < cap.first + cap.count; ++t) {
      const auto& tri = closed_.triangles[t];
      normal += (closed_.vertices[tri[1]] - closed_.vertices[tri[0]])
                    .cross(closed_.vertices[tri[2]] - closed_.vertices[tri[0]]);
    }
    const Eigen::Vector3d step = normal.norm() > 0
                                     ? Eigen::Vector3d(1e-3 * cap.radius * normal.normalized())
                                     : Eigen::Vector3d(1e-3 * cap.radius, 0.7e-3 * cap.radius, 0);
    loops.push_back({cap.centre, cap.radius, WindingNumber(cap.centre + step)});
  }
  return loops;
}

double MeshSolid::WindingNumber(const Eigen::Vector3d& p) const {
  std::vector<double> w;
  SampleColumn(p.x(), p.y(), p.z(), 0, 1, &w);
  return w[0];
}

}  // namespace sagat::physics
