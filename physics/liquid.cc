#include "sagat/physics/liquid.h"

#include <cmath>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat::physics {

namespace {

// Calls site(p) for the spawn lattice's usable points from the floor up (body-centred layers,
// each point at least radius + gap inside the cavity and its top below max_z), until it
// returns false.
template <typename F>
void ForEachLatticeSite(const Cavity& cavity, double radius, double gap, double jitter,
                        double max_z, F&& site) {
  const double clearance = radius + gap;
  const double spacing = 2 * radius + gap + 2 * jitter;
  const Eigen::AlignedBox3d& b = cavity.bounds();
  const double top = std::min(max_z, cavity.rim_z());
  // a point is usable if the sphere around it stays inside the cavity (rim excepted)
  auto fits = [&](const Eigen::Vector3d& p) {
    if (!cavity.Contains(p)) return false;
    const double d = clearance;
    const double s = d * std::sqrt(0.5);
    const Eigen::Vector3d probes[] = {{d, 0, 0}, {-d, 0, 0}, {0, d, 0},  {0, -d, 0}, {0, 0, -d},
                                      {s, s, 0}, {s, -s, 0}, {-s, s, 0}, {-s, -s, 0}};
    for (const auto& o : probes) {
      if (!cavity.Contains(p + o)) return false;
    }
    return p.z() + clearance <= top;
  };
  for (int layer = 0;; ++layer) {
    const double z = b.min().z() + clearance + layer * spacing;
    if (z + clearance > top) return;
    // alternate layers are offset by half a spacing, like a body-centred lattice
    const double offset = (layer % 2) * 0.5 * spacing;
    for (double y = b.min().y() + offset; y <= b.max().y(); y += spacing) {
      for (double x = b.min().x() + offset; x <= b.max().x(); x += spacing) {
        const Eigen::Vector3d p(x, y, z);
        if (fits(p) && !site(p)) return;
      }
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> SpawnInCavity(const Cavity& cavity, int count, double radius,
                                           double gap, double jitter, std::mt19937_64* rng) {
  SAGAT_DEMAND(rng != nullptr);
  if (count < 0)
    ThrowInputError("", "particles", "count must be ≥ 0, got " + std::to_string(count));
  std::vector<Eigen::Vector3d> points;
  if (count == 0) return points;
  if (cavity.empty()) ThrowInputError("", "particles", "the object has no cavity to fill");
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ForEachLatticeSite(cavity, radius, gap, jitter, cavity.rim_z(), [&](const Eigen::Vector3d& p) {
    points.push_back(p + jitter * Eigen::Vector3d(unit(*rng), unit(*rng), unit(*rng)));
    return static_cast<int>(points.size()) < count;
  });
  if (static_cast<int>(points.size()) == count) return points;
  std::ostringstream s;
  s << "the cavity holds only " << points.size() << " particles of radius " << radius
    << " m below its rim, asked for " << count;
  ThrowInputError("", "particles", s.str());
}

int CountSpawnSites(const Cavity& cavity, double radius, double gap, double jitter, double max_z) {
  if (cavity.empty()) return 0;
  int count = 0;
  ForEachLatticeSite(cavity, radius, gap, jitter, max_z, [&](const Eigen::Vector3d&) {
    ++count;
    return true;
  });
  return count;
}

const char* FateName(ParticleFate fate) {
  switch (fate) {
    case ParticleFate::kInSource:
      return "in_source";
    case ParticleFate::kInTarget:
      return "in_target";
    case ParticleFate::kSpilledTable:
      return "spilled_table";
    case ParticleFate::kSpilledFloor:
      return "spilled_floor";
    case ParticleFate::kInFlight:
      return "in_flight";
  }
  return "unknown";
}

namespace {

bool InCavity(const Cavity& cavity, const Pose& X_WC, const Eigen::Vector3d& p_W,
              double rim_tolerance) {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  if (cavity.Contains(p_C)) return true;
  // just above the rim still counts (a full container's top layer)
  if (p_C.z() > cavity.rim_z() && p_C.z() < cavity.rim_z() + rim_tolerance) {
    return cavity.Contains(Eigen::Vector3d(p_C.x(), p_C.y(), cavity.rim_z() - 1e-6));
  }
  return false;
}

// Whether p_O is inside the box.
bool Inside(const BoxPiece& box, const Eigen::Vector3d& p_O) {
  const Eigen::Vector3d p_B = box.X_OB.inverse() * p_O;
  return (p_B.cwiseAbs().array() < box.half_extents.array()).all();
}

// Inside the table's slab or the target's solid, or under the table above the floor: where no
// particle's centre can be.
bool InsideStaticSolid(const Eigen::Vector3d& p, const FateRegions& regions) {
  // the slab, and under it down to the floor (or the slab's bottom when no floor is given)
  const double bottom = std::isfinite(regions.floor_z)
                            ? regions.floor_z + regions.resting_height
                            : regions.table_top_z - regions.table_thickness;
  if (regions.table_thickness > 0 && p.z() < regions.table_top_z && p.z() > bottom) {
    Eigen::AlignedBox2d inner = regions.table_xy;
    inner.min().array() += regions.particle_radius;
    inner.max().array() -= regions.particle_radius;
    if (inner.contains(p.head<2>())) return true;
  }
  if (regions.target_solid != nullptr) {
    const Eigen::Vector3d p_T = regions.X_WTarget.inverse() * p;
    for (const BoxPiece& box : *regions.target_solid) {
      if (Inside(box, p_T)) return true;
    }
  }
  return false;
}

}  // namespace

FateCounts ClassifyParticles(const std::vector<Eigen::Vector3d>& p_W, const FateRegions& regions,
                             std::vector<ParticleFate>* fates, std::vector<bool>* in_solid) {
  FateCounts counts{};
  fates->resize(p_W.size());
  if (in_solid) in_solid->assign(p_W.size(), false);
  for (size_t i = 0; i < p_W.size(); ++i) {
    const Eigen::Vector3d& p = p_W[i];
    ParticleFate fate = ParticleFate::kInFlight;
    if (regions.source && InCavity(*regions.source, regions.X_WSource, p, regions.rim_tolerance)) {
      fate = ParticleFate::kInSource;
    } else if (regions.target &&
               InCavity(*regions.target, regions.X_WTarget, p, regions.rim_tolerance)) {
      fate = ParticleFate::kInTarget;
    } else if (p.z() < regions.table_top_z - 1e-3) {
      fate = ParticleFate::kSpilledFloor;
    } else if (p.z() < regions.table_top_z + regions.resting_height &&
               regions.table_xy.contains(p.head<2>())) {
      fate = ParticleFate::kSpilledTable;
    }
    (*fates)[i] = fate;
    ++counts[static_cast<int>(fate)];
    if (in_solid) (*in_solid)[i] = InsideStaticSolid(p, regions);
  }
  return counts;
}

}  // namespace sagat::physics
