#include "sagat/physics/rest_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include <LinearMath/btConvexHullComputer.h>

#include "sagat/common/error.h"

namespace sagat::physics {
namespace {

// hull faces whose normals differ by less than this are one rest (scan noise, tessellation)
const double kSameFaceCos = std::cos(0.5 * 3.14159265358979323846 / 180);
// pixels per side of the height maps that measure the open concavity
constexpr int kHeightMapPixels = 160;
// a best open volume under this fraction of the hull's is no container
constexpr double kContainerFraction = 0.02;
// rests that keep this fraction of the best open volume are as good: the steadiest is taken
constexpr double kSameOpenVolume = 0.97;

struct Plane {
  Eigen::Vector3d normal;  // outward, unit
  double offset = 0;       // normal · p ≤ offset inside
  double area = 0;
};

std::vector<Plane> HullPlanes(const TriangleMesh& mesh, double* hull_volume) {
  btConvexHullComputer hull;
  hull.compute(mesh.vertices.front().data(), static_cast<int>(sizeof(Eigen::Vector3d)),
               static_cast<int>(mesh.vertices.size()), 0, 0);
  std::vector<Plane> planes;
  *hull_volume = 0;
  for (int f = 0; f < hull.faces.size(); ++f) {
    std::vector<Eigen::Vector3d> polygon;
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      const btVector3& v = hull.vertices[e->getSourceVertex()];
      polygon.emplace_back(v.x(), v.y(), v.z());
      e = e->getNextEdgeOfFace();
    } while (e != first && polygon.size() < 100000);
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < polygon.size(); ++i) {
      newell += polygon[i].cross(polygon[(i + 1) % polygon.size()]);
    }
    const double twice_area = newell.norm();
    if (!(twice_area > 0)) continue;
    Plane p;
    p.normal = newell / twice_area;
    p.area = 0.5 * twice_area;
    p.offset = p.normal.dot(polygon.front());
    *hull_volume += p.area * p.offset / 3.0;
    planes.push_back(p);
  }
  return planes;
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The volume of liquid poured from above that the mesh would keep, turned by R: the height map
// of its top surface, flooded from the map's border and from the pixels it does not cover
// (liquid falls through there) by a priority flood; each pixel keeps liquid up to the lowest
// rim on its way out.
double OpenVolume(const TriangleMesh& mesh, const Eigen::Matrix3d& R) {
  std::vector<Eigen::Vector3d> v(mesh.vertices.size());
  Eigen::AlignedBox3d box;
  for (size_t i = 0; i < v.size(); ++i) box.extend(v[i] = R * mesh.vertices[i]);
  const Eigen::Vector2d lo = box.min().head<2>();
  const double pixel = (box.max() - box.min()).head<2>().maxCoeff() / kHeightMapPixels;
  if (!(pixel > 0)) return 0;
  const int nx = static_cast<int>(std::ceil((box.max().x() - lo.x()) / pixel)) + 1;
  const int ny = static_cast<int>(std::ceil((box.max().y() - lo.y()) / pixel)) + 1;
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  std::vector<double> top(static_cast<size_t>(nx) * ny, kNone);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(d) < 1e-24) continue;
    const int i0 = static_cast<int>((std::min({a.x(), b.x(), c.x()}) - lo.x()) / pixel);
    const int i1 = static_cast<int>((std::max({a.x(), b.x(), c.x()}) - lo.x()) / pixel);
    const int j0 = static_cast<int>((std::min({a.y(), b.y(), c.y()}) - lo.y()) / pixel);
    const int j1 = static_cast<int>((std::max({a.y(), b.y(), c.y()}) - lo.y()) / pixel);
    for (int j = std::max(0, j0); j <= std::min(ny - 1, j1); ++j) {
      for (int i = std::max(0, i0); i <= std::min(nx - 1, i1); ++i) {
        const double x = lo.x() + (i + 0.5) * pixel, y = lo.y() + (j + 0.5) * pixel;
        const double u = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / d;
        const double w = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / d;
        if (u < 0 || w < 0 || u + w > 1) continue;
        double& h = top[static_cast<size_t>(j) * nx + i];
        h = std::max(h, u * a.z() + w * b.z() + (1 - u - w) * c.z());
      }
    }
  }
  // priority flood: the level at which liquid leaves each pixel
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::vector<double> level(top.size(), kNone);
  std::vector<uint8_t> done(top.size(), 0);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const size_t at = static_cast<size_t>(j) * nx + i;
      if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1 || top[at] == kNone) {
        level[at] = top[at];
        done[at] = 1;
        queue.emplace(level[at], at);
      }
    }
  }
  while (!queue.empty()) {
    const auto [l, at] = queue.top();
    queue.pop();
    const int i = static_cast<int>(at % nx), j = static_cast<int>(at / nx);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int ii = i + di[k], jj = j + dj[k];
      if (ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
      const size_t next = static_cast<size_t>(jj) * nx + ii;
      if (done[next]) continue;
      done[next] = 1;
      level[next] = std::max(l, top[next]);
      queue.emplace(level[next], next);
    }
  }
  double volume = 0;
  for (size_t at = 0; at < top.size(); ++at) {
    if (top[at] != kNone) volume += (level[at] - top[at]) * pixel * pixel;
  }
  return volume;
}

}  // namespace

RestPose FindRestPose(const TriangleMesh& mesh, const Eigen::Vector3d& com_M,
                      const std::string& what) {
  if (mesh.vertices.size() < 4) ThrowInputError(what, "mesh.place", "too few vertices to rest");
  double hull_volume = 0;
  const std::vector<Plane> planes = HullPlanes(mesh, &hull_volume);
  const double size = mesh.CalcBounds().diagonal().norm();
  if (!(hull_volume > 1e-6 * size * size * size)) {
    ThrowInputError(what, "mesh.place", "the mesh is flat: it has no base to rest on");
  }
  const double tolerance = std::max(1e-4, 2e-3 * size);  // contact within this of the plane
  // the largest face of each direction
  std::vector<size_t> order(planes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return planes[a].area > planes[b].area; });
  std::vector<Eigen::Vector3d> directions;
  for (const size_t i : order) {
    const bool seen = std::any_of(directions.begin(), directions.end(), [&](const auto& n) {
      return n.dot(planes[i].normal) > kSameFaceCos;
    });
    if (!seen) directions.push_back(planes[i].normal);
  }
  struct Candidate {
    RestPose rest;
    double com_height = 0;
  };
  std::vector<Candidate> stable;
  for (const Eigen::Vector3d& n : directions) {
    const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(n, -Eigen::Vector3d::UnitZ())
                                  .normalized()
                                  .toRotationMatrix();
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& v : mesh.vertices) lowest = std::min(lowest, (R * v).z());
    std::vector<Eigen::Vector2d> contact;
    for (const auto& v : mesh.vertices) {
      const Eigen::Vector3d p = R * v;
      if (p.z() <= lowest + tolerance) contact.push_back(p.head<2>());
    }
    const std::vector<Eigen::Vector2d> polygon = ConvexHull2d(contact);
    if (polygon.size() < 3) continue;
    double area = 0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
      const double cross = a.x() * b.y() - b.x() * a.y();
      area += 0.5 * cross;
      centroid += cross * (a + b) / 6.0;
    }
    if (!(area > 0)) continue;
    centroid /= area;
    const Eigen::Vector3d com = R * com_M;
    double margin = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d e = (polygon[(i + 1) % polygon.size()] - a).normalized();
      const Eigen::Vector2d q = com.head<2>() - a;
      margin = std::min(margin, e.x() * q.y() - e.y() * q.x());  // left of the edge: inside
    }
    if (!(margin > 0)) continue;
    Candidate c;
    c.rest.down_M = n;
    c.rest.support_area = area;
    c.rest.stability_margin = margin;
    c.rest.X_OM.linear() = R;
    c.rest.X_OM.translation() = Eigen::Vector3d(-centroid.x(), -centroid.y(), -lowest);
    c.rest.open_volume = OpenVolume(mesh, R);
    c.com_height = com.z() - lowest;
    stable.push_back(c);
  }
  if (stable.empty()) {
    ThrowInputError(what, "mesh.place",
                    "no face of the mesh's convex hull holds its centre of mass: it cannot rest");
  }
  const auto best_open = std::max_element(
      stable.begin(), stable.end(),
      [](const auto& a, const auto& b) { return a.rest.open_volume < b.rest.open_volume; });
  const Candidate* chosen = &*best_open;
  for (const Candidate& c : stable) {
    if (c.rest.open_volume >= kSameOpenVolume * best_open->rest.open_volume &&
        c.rest.stability_margin > chosen->rest.stability_margin) {
      chosen = &c;
    }
  }
  if (best_open->rest.open_volume < kContainerFraction * hull_volume) {
    chosen = &*std::min_element(stable.begin(), stable.end(), [](const auto& a, const auto& b) {
      return a.com_height < b.com_height;
    });
  }
  RestPose rest = chosen->rest;
  rest.stable_faces = static_cast<int>(stable.size());
  return rest;
}

}  // namespace sagat::physics
