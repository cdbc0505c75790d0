#include "sagat/scenarios/candidates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/npy.h"
#include "sagat/common/read_file.h"
#include "sagat/common/rng.h"

namespace sagat::scenarios {

const char* CandidateCheckName(CandidateCheck check) {
  switch (check) {
    case CandidateCheck::kOk:
      return "ok";
    case CandidateCheck::kNoOppositeContact:
      return "no_opposite_contact";
    case CandidateCheck::kTooWide:
      return "too_wide";
    case CandidateCheck::kOutsideFrictionCone:
      return "outside_friction_cone";
    case CandidateCheck::kPadsCollide:
      return "pads_collide";
    case CandidateCheck::kClosingBlocked:
      return "closing_blocked";
    case CandidateCheck::kPalmCollides:
      return "palm_collides";
    case CandidateCheck::kTableCollision:
      return "table_collision";
  }
  return "?";
}

bool CandidateOptions::IsValid(std::string* error) const {
  std::ostringstream s;
  if (num_candidates < 0)
    s << "num_candidates must be ≥ 0, got " << num_candidates;
  else if (max_surface_points < 0)
    s << "max_surface_points must be ≥ 0, got " << max_surface_points;
  else if (approaches_per_pair < 1 || approaches_per_pair > 64)
    s << "approaches_per_pair must be in [1, 64], got " << approaches_per_pair;
  else if (!(axis_spread >= 0 && axis_spread <= 1))
    s << "axis_spread must be in [0, 1], got " << axis_spread;
  else if (!(preshape_clearance > 0 && preshape_clearance < 0.05))
    s << "preshape_clearance must be in (0, 0.05) m, got " << preshape_clearance;
  else if (!(contact_tolerance > 0))
    s << "contact_tolerance must be positive, got " << contact_tolerance;
  else if (!(palm_clearance >= 0))
    s << "palm_clearance must be ≥ 0, got " << palm_clearance;
  else if (!(table_clearance >= 0))
    s << "table_clearance must be ≥ 0, got " << table_clearance;
  else if (!(com_scale > 0) || !(clearance_scale > 0))
    s << "com_scale and clearance_scale must be positive";
  else if (!(friction < 0 || std::isfinite(friction)))
    s << "friction must be finite, got " << friction;
  if (error) *error = s.str();
  return s.str().empty();
}

namespace internal {

std::pair<double, double> SweepBoxes(const Pose& X_FA, const Eigen::Vector3d& half_a,
                                     const Eigen::Vector3d& u_F, const Pose& X_FB,
                                     const Eigen::Vector3d& half_b, double margin,
                                     Eigen::Vector3d* axis) {
  const Eigen::Matrix3d A = X_FA.rotation(), B = X_FB.rotation();
  const Eigen::Vector3d d0 = X_FB.translation() - X_FA.translation();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::UnitZ();
  double best_side = 1;
  // the 15 separating axes of two boxes: 3 + 3 face normals and 9 edge cross products
  auto test = [&](const Eigen::Vector3d& L) {
    const double r =
        half_a.x() * std::abs(A.col(0).dot(L)) + half_a.y() * std::abs(A.col(1).dot(L)) +
        half_a.z() * std::abs(A.col(2).dot(L)) + half_b.x() * std::abs(B.col(0).dot(L)) +
        half_b.y() * std::abs(B.col(1).dot(L)) + half_b.z() * std::abs(B.col(2).dot(L)) + margin;
    const double D0 = d0.dot(L);
    const double k = u_F.dot(L);
    // overlap on L while |D0 − s k| < r
    if (std::abs(k) < 1e-12) {
      if (std::abs(D0) >= r) {
        lo = std::numeric_limits<double>::infinity();
        hi = -lo;
      }
      return;
    }
    double s1 = (D0 - r) / k, s2 = (D0 + r) / k;
    if (s1 > s2) std::swap(s1, s2);
    if (s1 > lo) {
      lo = s1;
      best = L;
      // at s1, D = D0 − s1 k = ±r: B lies on the +L side of A when D > 0
      best_side = (D0 - s1 * k) > 0 ? 1.0 : -1.0;
    }
    hi = std::min(hi, s2);
  };
  for (int i = 0; i < 3; ++i) test(A.col(i));
  for (int j = 0; j < 3; ++j) test(B.col(j));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d L = A.col(i).cross(B.col(j));
      const double n = L.norm();
      if (n > 1e-6) test(L / n);
    }
  }
  // B's outward normal towards A at the first contact
  if (axis != nullptr) *axis = -best_side * best;
  return {lo, hi};
}

}  // namespace internal

namespace {

using internal::SweepBoxes;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  Pose X;  // in O
  Eigen::Vector3d half;
};

// The gripper's boxes in E for an opening w.
struct GripperBoxes {
  Eigen::Vector3d pad_half;
  Eigen::Vector3d palm_half;
  Eigen::Vector3d p_E_palm;
};

GripperBoxes MakeGripperBoxes(const physics::GripperParams& g) {
  GripperBoxes b;
  b.pad_half = 0.5 * g.pad_size;
  // as physics::World::AddGripper builds them
  b.palm_half =
      Eigen::Vector3d(b.pad_half.x() + 0.005, 0.5 * g.max_opening + g.pad_size.y() + 0.004, 0.01);
  b.p_E_palm = Eigen::Vector3d(0, 0, -(b.pad_half.z() + 0.015 + 0.01));
  return b;
}

Box TableBoxInObject(const TaskSpec& task) {
  Pose X_WT = Pose::Identity();
  X_WT.translation() << task.table.center, -0.5 * task.table.thickness;
  return {task.X_WO.inverse() * X_WT,
          Eigen::Vector3d(task.table.half_size.x(), task.table.half_size.y(),
                          0.5 * task.table.thickness)};
}

double FrictionOf(const TaskSpec& task, const CandidateOptions& options) {
  return options.friction >= 0 ? options.friction : task.gripper.friction;
}

// Whether a static box overlaps `other` grown by margin.
bool Overlaps(const Pose& X_A, const Eigen::Vector3d& half_a, const Box& other, double margin) {
  const auto [lo, hi] =
      SweepBoxes(X_A, half_a, Eigen::Vector3d::Zero(), other.X, other.half, margin, nullptr);
  return lo < hi;
}

// Entry and exit of a ray through a box (slab method), t along the ray.
bool RayBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Box& b, double* t0,
            double* t1) {
  const Eigen::Vector3d q = b.X.inverse() * p;
  const Eigen::Vector3d v = b.X.linear().transpose() * d;
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v[k]) < 1e-12) {
      if (std::abs(q[k]) > b.half[k]) return false;
      continue;
    }
    double a = (-b.half[k] - q[k]) / v[k], c = (b.half[k] - q[k]) / v[k];
    if (a > c) std::swap(a, c);
    lo = std::max(lo, a);
    hi = std::min(hi, c);
  }
  *t0 = lo;
  *t1 = hi;
  return lo < hi;
}

// Where a ray from p along d first enters the union of boxes (t ≥ 0) and the outward normal of
// the face it enters through; false if it enters none within t_max.
bool FirstEntry(const std::vector<Box>& boxes, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                double t_max, double* t_hit, Eigen::Vector3d* normal) {
  double best = kInf;
  for (const Box& b : boxes) {
    const Eigen::Vector3d q = b.X.inverse() * p;
    const Eigen::Vector3d v = b.X.linear().transpose() * d;
    double lo = -kInf, hi = kInf;
    int axis = -1;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(v[k]) < 1e-12) {
        miss = std::abs(q[k]) > b.half[k];
        continue;
      }
      double e0 = (-b.half[k] - q[k]) / v[k], e1 = (b.half[k] - q[k]) / v[k];
      if (e0 > e1) std::swap(e0, e1);
      if (e0 > lo) {
        lo = e0;
        axis = k;
      }
      hi = std::min(hi, e1);
    }
    if (miss || !(lo < hi) || lo < 0 || lo > t_max || axis < 0 || lo >= best) continue;
    best = lo;
    // the entered face faces against the ray
    *normal = b.X.linear().col(axis) * (v[axis] > 0 ? -1.0 : 1.0);
  }
  *t_hit = best;
  return std::isfinite(best);
}

GraspEvaluation Evaluate(const std::vector<Box>& object_boxes, const Box& table,
                         const ObjectModel& object, const TaskSpec& task, const Pose& X_OG,
                         double width, const CandidateOptions& options) {
  GraspEvaluation e;
  const physics::GripperParams& gripper = task.gripper;
  const double w = CalcOpening(width, gripper);
  if (!FitsGripper(width, gripper)) {
    e.check = CandidateCheck::kTooWide;
    return e;
  }
  const GripperBoxes g = MakeGripperBoxes(gripper);
  const Eigen::Vector3d y = X_OG.linear().col(1), z = X_OG.linear().col(2);
  // close each pad from its open position towards the centre
  double travel[2];
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    Pose X_OPad = X_OG;
    X_OPad.translation() += sign * (0.5 * w + g.pad_half.y()) * y;
    const Eigen::Vector3d u = -sign * y;
    const double s_max = 0.5 * w;
    double first = kInf;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const Box& b : object_boxes) {
      Eigen::Vector3d n;
      const auto [lo, hi] = SweepBoxes(X_OPad, g.pad_half, u, b.X, b.half, 0.0, &n);
      if (!(lo < hi) || hi <= 0 || lo >= s_max) continue;
      if (lo <= 0) {
        e.check = CandidateCheck::kPadsCollide;
        return e;
      }
      if (lo < first) {
        first = lo;
        normal = n;
      }
    }
    if (!std::isfinite(first)) {
      e.check = CandidateCheck::kNoOppositeContact;
      return e;
    }
    travel[side] = first;
    e.p_O_contact[side] = X_OG.translation() + sign * (0.5 * w - first) * y;
    e.n_O_contact[side] = normal;
    // the table must stay clear of the pad's swept volume
    const auto [tlo, thi] =
        SweepBoxes(X_OPad, g.pad_half, u, table.X, table.half, options.table_clearance, nullptr);
    if (tlo < thi && thi > 0 && tlo < first) {
      e.check = CandidateCheck::kTableCollision;
      return e;
    }
  }
  // the palm
  Pose X_OPalm = X_OG;
  X_OPalm.translation() += X_OG.linear() * g.p_E_palm;
  if (Overlaps(X_OPalm, g.palm_half, table, options.table_clearance)) {
    e.check = CandidateCheck::kTableCollision;
    return e;
  }
  for (const Box& b : object_boxes) {
    if (Overlaps(X_OPalm, g.palm_half, b, options.palm_clearance)) {
      e.check = CandidateCheck::kPalmCollides;
      return e;
    }
  }
  // both pads must meet the object together (else the hand pushes it while closing)
  if (std::abs(travel[0] - travel[1]) > options.contact_tolerance) {
    e.check = CandidateCheck::kClosingBlocked;
    return e;
  }
  // friction cones about the closing axis, at the pads' contacts and where the closing line
  // from each pad's centre meets the surface (the classical antipodal test)
  const double mu = FrictionOf(task, options);
  const double cone = std::atan(mu);
  const double angle_plus = std::acos(std::clamp(e.n_O_contact[0].dot(y), -1.0, 1.0));
  const double angle_minus = std::acos(std::clamp(e.n_O_contact[1].dot(-y), -1.0, 1.0));
  e.cone_angle = std::max(angle_plus, angle_minus);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    double t_hit;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (!FirstEntry(object_boxes, X_OG.translation() + sign * 0.5 * w * y, -sign * y, 0.5 * w,
                    &t_hit, &n)) {
      e.check = CandidateCheck::kNoOppositeContact;
      return e;
    }
    e.cone_angle = std::max(e.cone_angle, std::acos(std::clamp(n.dot(sign * y), -1.0, 1.0)));
  }
  // centre of mass to the closing line
  const Eigen::Vector3d r = object.mass.com_O - X_OG.translation();
  e.com_distance = (r - r.dot(y) * y).norm();
  // how far the palm could still advance along the approach
  const double cap = 2 * options.clearance_scale;
  double clearance = cap;
  for (const Box& b : object_boxes) {
    const auto [lo, hi] = SweepBoxes(X_OPalm, g.palm_half, z, b.X, b.half, 0.0, nullptr);
    if (lo < hi && hi > 0) clearance = std::min(clearance, std::max(lo, 0.0));
  }
  {
    const auto [lo, hi] = SweepBoxes(X_OPalm, g.palm_half, z, table.X, table.half, 0.0, nullptr);
    if (lo < hi && hi > 0) clearance = std::min(clearance, std::max(lo, 0.0));
  }
  e.clearance = clearance;
  if (!(e.cone_angle <= cone)) {
    e.check = CandidateCheck::kOutsideFrictionCone;
    return e;
  }
  // the score
  const double q_cone = cone > 0 ? 1 - e.cone_angle / cone : 0.0;
  const double q_com = 1 / (1 + std::pow(e.com_distance / options.com_scale, 2));
  const double q_clear = std::min(1.0, e.clearance / options.clearance_scale);
  e.quality = std::clamp(q_cone * q_com * q_clear, 0.0, 1.0);
  return e;
}

std::vector<Box> ObjectBoxes(const ObjectModel& object) {
  std::vector<Box> boxes;
  for (const physics::BoxPiece& b : object.geometry.collision)
    boxes.push_back({b.X_OB, b.half_extents});
  return boxes;
}

// Two unit vectors completing n to a right-handed orthonormal basis.
void Complete(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *t1 = n.cross(a).normalized();
  *t2 = n.cross(*t1);
}

}  // namespace

GraspEvaluation EvaluateGrasp(const ObjectModel& object, const TaskSpec& task, const Pose& X_OG,
                              double width, const CandidateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError("", "candidate options", error);
  return Evaluate(ObjectBoxes(object), TableBoxInObject(task), object, task, X_OG, width, options);
}

namespace {

// The faces of every box, with the cumulative areas that sample a point by area.
struct SurfaceFaces {
  struct Face {
    int box;
    Eigen::Vector3d center, normal, t1, t2;  // t1, t2: half-extent vectors in the face
  };
  std::vector<Face> faces;
  std::vector<double> cumulative;
  double total = 0;
};

SurfaceFaces CollectFaces(const std::vector<Box>& boxes) {
  SurfaceFaces out;
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Eigen::Matrix3d R = boxes[b].X.linear();
    const Eigen::Vector3d& h = boxes[b].half;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      for (const double sign : {1.0, -1.0}) {
        SurfaceFaces::Face f;
        f.box = static_cast<int>(b);
        f.normal = sign * R.col(k);
        f.center = boxes[b].X.translation() + sign * h[k] * R.col(k);
        f.t1 = h[i] * R.col(i);
        f.t2 = h[j] * R.col(j);
        out.total += 4 * h[i] * h[j];
        out.faces.push_back(f);
        out.cumulative.push_back(out.total);
      }
    }
  }
  return out;
}

// Where the solid ends along the closing line from p1 inwards (along −y): the exit distance of
// each run of overlapping boxes, nearest first.
std::vector<double> SolidExits(const std::vector<Box>& boxes, const Eigen::Vector3d& p1,
                               const Eigen::Vector3d& y) {
  std::vector<std::pair<double, double>> spans;
  for (const Box& box : boxes) {
    double t0, t1;
    if (RayBox(p1 + 1e-6 * y, -y, box, &t0, &t1) && t1 > 0)
      spans.emplace_back(std::max(t0, 0.0), t1);
  }
  std::sort(spans.begin(), spans.end());
  std::vector<double> exits;
  for (const auto& [s0, s1] : spans) {
    if (!exits.empty() && s0 <= exits.back() + 1e-7) {
      exits.back() = std::max(exits.back(), s1);
    } else {
      exits.push_back(s1);
    }
  }
  return exits;
}

}  // namespace

std::vector<GraspCandidate> SampleAntipodalCandidates(const ObjectModel& object,
                                                      const TaskSpec& task,
                                                      const CandidateOptions& options,
                                                      uint64_t seed, SamplingReport* report) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError("", "candidate options", error);
  if (options.num_candidates < 1 || options.num_candidates > kMaxSampledCandidates) {
    ThrowInputError("", "sample",
                    "asks for " + std::to_string(options.num_candidates) +
                        " candidates; give 1 to " + std::to_string(kMaxSampledCandidates));
  }
  const std::vector<Box> boxes = ObjectBoxes(object);
  if (boxes.empty())
    ThrowInputError(object.spec.file, "", "the object has no collision boxes to sample on");
  const Box table = TableBoxInObject(task);
  SamplingReport r;
  r.seed = seed;
  r.options = options;
  r.friction_used = FrictionOf(task, options);
  const double cone = std::atan(r.friction_used);
  const double max_opening = task.gripper.max_opening;
  const SurfaceFaces surface = CollectFaces(boxes);
  const auto& faces = surface.faces;
  const auto& cumulative = surface.cumulative;
  const double total = surface.total;
  auto inside_any = [&](const Eigen::Vector3d& p) {
    for (const physics::BoxPiece& b : object.geometry.collision) {
      if (b.Contains(p)) return true;
    }
    return false;
  };
  std::vector<GraspCandidate> accepted;
  const int wanted = options.num_candidates;
  const int max_points =
      options.max_surface_points > 0 ? options.max_surface_points : 40 * std::max(wanted, 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < max_points && static_cast<int>(accepted.size()) < wanted; ++i) {
    std::mt19937_64 rng = MakeGenerator(seed, static_cast<uint64_t>(i));
    // a point on a face, by area
    const double pick = unit(rng) * total;
    const size_t f_index = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        faces.size() - 1);
    const SurfaceFaces::Face& face = faces[f_index];
    const double a = 2 * unit(rng) - 1, b = 2 * unit(rng) - 1;
    const Eigen::Vector3d p1 = face.center + a * face.t1 + b * face.t2;
    const Eigen::Vector3d n1 = face.normal;
    // the closing axis: the normal tilted inside a fraction of the friction cone
    const double tilt = options.axis_spread * cone * unit(rng);
    const double azimuth = 2 * M_PI * unit(rng);
    const double phase = 2 * M_PI * unit(rng);
    if (inside_any(p1 + 2e-4 * n1)) continue;  // a face buried in the union
    ++r.surface_points;
    Eigen::Vector3d t1, t2;
    Complete(n1, &t1, &t2);
    const Eigen::Vector3d y =
        (std::cos(tilt) * n1 + std::sin(tilt) * (std::cos(azimuth) * t1 + std::sin(azimuth) * t2))
            .normalized();
    const std::vector<double> exits = SolidExits(boxes, p1, y);
    if (exits.empty()) {
      ++r.tested;
      ++r.rejected[static_cast<int>(CandidateCheck::kNoOppositeContact)];
      continue;
    }
    for (size_t k = 0; k < exits.size(); ++k) {
      const double distance = exits[k] + 1e-6;
      if (distance + 2e-3 > max_opening) {
        ++r.tested;
        ++r.rejected[static_cast<int>(CandidateCheck::kTooWide)];
        break;  // the later spans end further still
      }
      ++r.pairs;
      const Eigen::Vector3d center = p1 - 0.5 * distance * y;
      const double width = std::min(max_opening, distance + 2 * options.preshape_clearance);
      Eigen::Vector3d e1, e2;
      Complete(y, &e1, &e2);
      for (int j = 0; j < options.approaches_per_pair; ++j) {
        const double angle = phase + 2 * M_PI * j / options.approaches_per_pair;
        const Eigen::Vector3d z = std::cos(angle) * e1 + std::sin(angle) * e2;
        Pose X_OG = Pose::Identity();
        X_OG.linear().col(0) = y.cross(z);
        X_OG.linear().col(1) = y;
        X_OG.linear().col(2) = z;
        X_OG.translation() = center;
        ++r.tested;
        const GraspEvaluation e = Evaluate(boxes, table, object, task, X_OG, width, options);
        if (e.check != CandidateCheck::kOk) {
          ++r.rejected[static_cast<int>(e.check)];
          continue;
        }
        GraspCandidate c;
        char id[48];
        std::snprintf(id, sizeof(id), "s%04d-%zu-%d", i, k, j);
        c.id = id;
        c.X_OG = X_OG;
        c.width = width;
        c.score = e.quality;
        accepted.push_back(c);
      }
    }
  }
  if (static_cast<int>(accepted.size()) > wanted) accepted.resize(wanted);
  r.accepted = static_cast<int>(accepted.size());
  if (report != nullptr) *report = r;
  return accepted;
}

bool InGraspRegion(const OrientedBox& region, const GraspCandidate& candidate) {
  return region.Contains(candidate.X_OG.translation());
}

std::vector<GraspCandidate> PruneToRegion(const std::vector<GraspCandidate>& candidates,
                                          const OrientedBox& region) {
  std::vector<GraspCandidate> kept;
  for (const GraspCandidate& c : candidates) {
    if (InGraspRegion(region, c)) kept.push_back(c);
  }
  return kept;
}

std::optional<size_t> FindBaseline(const std::vector<GraspCandidate>& candidates,
                                   const OrientedBox& region) {
  std::optional<size_t> best;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (!InGraspRegion(region, candidates[i])) continue;
    if (!best || candidates[i].score > candidates[*best].score) best = i;
  }
  return best;
}

// ---- files

const char* CandidateFormatName(CandidateFormat format) {
  switch (format) {
    case CandidateFormat::kSagat:
      return "sagat";
    case CandidateFormat::kContactGraspNet:
      return "contact_graspnet";
    case CandidateFormat::kGpd:
      return "gpd";
    case CandidateFormat::kContactGraspNetNpz:
      return "contact_graspnet_npz";
    case CandidateFormat::kGraspNetNpy:
      return "graspnet_npy";
  }
  return "?";
}

CandidateFormat ParseCandidateFormat(const std::string& name, const std::string& what) {
  if (name == "sagat") return CandidateFormat::kSagat;
  if (name == "contact_graspnet") return CandidateFormat::kContactGraspNet;
  if (name == "gpd") return CandidateFormat::kGpd;
  if (name == "contact_graspnet_npz") return CandidateFormat::kContactGraspNetNpz;
  if (name == "graspnet_npy") return CandidateFormat::kGraspNetNpy;
  ThrowInputError(
      "", what,
      "unknown candidate format '" + name +
          "' (known: sagat, contact_graspnet, contact_graspnet_npz, gpd, graspnet_npy)");
}

double ToolOffsetFor(CandidateFormat format, const DetectorImport& import) {
  if (!std::isnan(import.tool_offset)) return import.tool_offset;
  const bool contact_graspnet =
      format == CandidateFormat::kContactGraspNet || format == CandidateFormat::kContactGraspNetNpz;
  return contact_graspnet ? 0.1034 : 0.0;
}

namespace {

constexpr const char* kFormatTag = "sagat.candidates/1";

std::string Num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// Reads one entry; with a collector, the entry's InputError rejects it instead of the file.
template <typename ReadFn>
void ReadEntry(std::vector<RejectedCandidate>* rejected, const std::string& id, size_t position,
               ReadFn&& read) {
  if (rejected == nullptr) {
    read();
    return;
  }
  try {
    read();
  } catch (const InputError& e) {
    rejected->push_back({id, position, e.what()});
  }
}

CandidateSet ReadSagatJson(const std::string& path, std::vector<RejectedCandidate>* rejected) {
  const nlohmann::json j = ::sagat::internal::ParseJson(ReadWholeFile(path, "file"), path);
  if (!j.is_object()) ThrowInputError(path, "", "expected a JSON object at the top level");
  for (const auto& [key, value] : j.items()) {
    if (key != "format" && key != "object" && key != "task" && key != "source" &&
        key != "candidates") {
      ThrowInputError(path, key, "unknown field (known: format, object, task, source, candidates)");
    }
  }
  if (!j.contains("format") || !j["format"].is_string())
    ThrowInputError(path, "format", "missing; expected \"" + std::string(kFormatTag) + "\"");
  if (j["format"].get<std::string>() != kFormatTag) {
    ThrowInputError(path, "format",
                    "expected \"" + std::string(kFormatTag) + "\", got \"" +
                        j["format"].get<std::string>() + "\"");
  }
  CandidateSet set;
  auto text = [&](const char* key) -> std::string {
    if (!j.contains(key)) return "";
    if (!j[key].is_string()) ThrowInputError(path, key, "expected a string, got " + j[key].dump());
    return j[key].get<std::string>();
  };
  set.object = text("object");
  set.task = text("task");
  set.source = text("source");
  if (!j.contains("candidates") || !j["candidates"].is_array())
    ThrowInputError(path, "candidates", "missing or not a list");
  const auto& list = j["candidates"];
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string field = "candidates[" + std::to_string(i) + "]";
    const auto& c = list[i];
    const bool named = c.is_object() && c.contains("id") && c["id"].is_string();
    ReadEntry(rejected, named ? c["id"].get<std::string>() : field, i, [&] {
      if (!c.is_object()) ThrowInputError(path, field, "expected an object, got " + c.dump());
      for (const auto& [key, value] : c.items()) {
        if (key != "id" && key != "pose" && key != "width" && key != "score" &&
            key != "in_region") {
          ThrowInputError(path, field + "." + key,
                          "unknown field (known: id, pose, width, score, in_region)");
        }
      }
      GraspCandidate g;
      if (!c.contains("id") || !c["id"].is_string())
        ThrowInputError(path, field + ".id", "missing or not a string");
      g.id = c["id"].get<std::string>();
      if (!c.contains("pose") || !c["pose"].is_array() || c["pose"].size() != 7) {
        ThrowInputError(path, field + ".pose",
                        "expected [x, y, z, qx, qy, qz, qw], got " +
                            (c.contains("pose") ? c["pose"].dump() : std::string("nothing")));
      }
      Vector7d v;
      for (int k = 0; k < 7; ++k) {
        if (!c["pose"][k].is_number())
          ThrowInputError(
              path, field + ".pose",
              "element " + std::to_string(k) + " is not a number: " + c["pose"][k].dump());
        v[k] = c["pose"][k].get<double>();
      }
      try {
        g.X_OG = PoseFromXyzQxyzw(v, "");
      } catch (const InputError& e) {
        ThrowInputError(path, field + ".pose", e.what());
      }
      auto number = [&](const char* key, double fallback) {
        if (!c.contains(key)) return fallback;
        if (!c[key].is_number())
          ThrowInputError(path, field + "." + key, "expected a number, got " + c[key].dump());
        const double value = c[key].get<double>();
        if (!std::isfinite(value))
          ThrowInputError(path, field + "." + key, "expected a finite number");
        return value;
      };
      g.width = number("width", 0.0);
      if (g.width < 0) ThrowInputError(path, field + ".width", "must be ≥ 0, got " + Num(g.width));
      g.score = number("score", 0.0);
      set.candidates.push_back(g);
    });
  }
  return set;
}

// Numbers of each non-empty line (after '#' comments), with their line numbers.
// One non-empty line of a detector file: its numbers, or why it could not be read.
struct NumberLine {
  int line = 0;
  std::vector<double> values;
  std::string error;  ///< "" if the line holds `count` finite numbers
};

// The numbers of each non-empty line (after '#' comments), bad lines with their error.
std::vector<NumberLine> ReadNumberLines(const std::string& path, size_t count) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open file");
  std::vector<NumberLine> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream tokens(line);
    NumberLine row;
    row.line = number;
    std::string token;
    size_t read = 0;
    while (tokens >> token) {
      ++read;
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (row.error.empty() && (end == token.c_str() || *end != '\0' || !std::isfinite(v))) {
        row.error = "value " + std::to_string(read) + " '" + token + "' is not a finite number";
      }
      row.values.push_back(v);
    }
    if (read == 0) continue;
    if (row.error.empty() && read != count) {
      row.error = "expected " + std::to_string(count) + " numbers, got " + std::to_string(read);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// Calls read(line, values, field) for each line of a detector file with `count` numbers; a
// bad line (or read's InputError) rejects that candidate when collecting, else throws.
template <typename ReadFn>
void ForEachDetectorLine(const std::string& path, size_t count, const DetectorImport& import,
                         std::vector<RejectedCandidate>* rejected, ReadFn&& read) {
  const std::vector<NumberLine> rows = ReadNumberLines(path, count);
  for (size_t position = 0; position < rows.size(); ++position) {
    const NumberLine& row = rows[position];
    const std::string field = "line " + std::to_string(row.line);
    ReadEntry(rejected, import.id_prefix + std::to_string(row.line), position, [&] {
      if (!row.error.empty()) ThrowInputError(path, field, row.error);
      read(row.line, row.values, field);
    });
  }
}

// A rotation read from a file: orthonormal and right-handed within 1e-3.
void CheckRotation(const Eigen::Matrix3d& R, const std::string& path, const std::string& field) {
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-3 || R.determinant() < 0) {
    std::ostringstream s;
    s << "rotation is not orthonormal and right-handed (|RᵀR − I| = " << off
      << ", det = " << R.determinant() << ")";
    ThrowInputError(path, field, s.str());
  }
}

Eigen::Matrix3d Orthonormalised(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return q.normalized().toRotationMatrix();
}

// A 4 × 4 pose's last row is 0 0 0 1 and its rotation orthonormal and right-handed.
void CheckHomogeneous(const Eigen::Matrix4d& T, const std::string& path, const std::string& field) {
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
    ThrowInputError(path, field, "the pose's last row must be 0 0 0 1");
  }
  CheckRotation(T.topLeftCorner<3, 3>(), path, field);
}

GraspCandidate FromDetector(const Eigen::Matrix3d& R_DH, const Eigen::Vector3d& p_DH,
                            const Eigen::Matrix3d& R_HE, const Eigen::Vector3d& approach_H,
                            double tool_offset, const DetectorImport& import) {
  Pose X_DH = Pose::Identity();
  X_DH.linear() = Orthonormalised(R_DH);
  X_DH.translation() = p_DH;
  Pose X_HE = Pose::Identity();
  X_HE.linear() = R_HE;
  X_HE.translation() = tool_offset * approach_H;
  GraspCandidate g;
  g.X_OG = import.X_OD * X_DH * X_HE;
  return g;
}

void CheckWidthScore(const std::string& path, int line, double width, double score) {
  if (width < 0)
    ThrowInputError(path, "line " + std::to_string(line), "width must be ≥ 0, got " + Num(width));
  (void)score;
}

// Our axes in Contact-GraspNet's hand frame H (closing x_H, or y_H when configured so).
Eigen::Matrix3d ContactGraspNetAxes(const std::string& path, const DetectorImport& import) {
  if (import.closing_axis != 'x' && import.closing_axis != 'y') {
    ThrowInputError(path, "closing axis",
                    std::string("must be 'x' or 'y', got '") + import.closing_axis + "'");
  }
  Eigen::Matrix3d R_HE;
  if (import.closing_axis == 'x') {
    R_HE.col(0) = -Eigen::Vector3d::UnitY();
    R_HE.col(1) = Eigen::Vector3d::UnitX();
  } else {
    R_HE.col(0) = Eigen::Vector3d::UnitX();
    R_HE.col(1) = Eigen::Vector3d::UnitY();
  }
  R_HE.col(2) = Eigen::Vector3d::UnitZ();
  return R_HE;
}

// One Contact-GraspNet grasp: its 4 × 4 pose X_DH, checked, with score and width.
GraspCandidate FromContactGraspNet(const Eigen::Matrix4d& T, double score, double width,
                                   const Eigen::Matrix3d& R_HE, double offset,
                                   const DetectorImport& import, const std::string& path,
                                   const std::string& field) {
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
    ThrowInputError(path, field, "the pose's last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  CheckRotation(R, path, field);
  if (width < 0) ThrowInputError(path, field, "width must be ≥ 0, got " + Num(width));
  GraspCandidate g =
      FromDetector(R, T.topRightCorner<3, 1>(), R_HE, Eigen::Vector3d::UnitZ(), offset, import);
  g.score = score;
  g.width = width;
  return g;
}

CandidateSet ReadContactGraspNet(const std::string& path, const DetectorImport& import,
                                 std::vector<RejectedCandidate>* rejected) {
  const Eigen::Matrix3d R_HE = ContactGraspNetAxes(path, import);
  CandidateSet set;
  set.source = std::string("contact_graspnet ") + path;
  const double offset = ToolOffsetFor(CandidateFormat::kContactGraspNet, import);
  ForEachDetectorLine(path, 18, import, rejected,
                      [&](int line, const std::vector<double>& v, const std::string& field) {
                        Eigen::Matrix4d T;
                        for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = v[k];
                        GraspCandidate g =
                            FromContactGraspNet(T, v[16], v[17], R_HE, offset, import, path, field);
                        g.id = import.id_prefix + std::to_string(line);
                        set.candidates.push_back(g);
                      });
  return set;
}

// Our axes in a hand frame H whose columns are the approach, the closing axis and their cross
// product (GPD, GraspNet-1Billion): y_E = y_H, z_E = x_H, x_E = −z_H.
Eigen::Matrix3d ApproachFirstAxes() {
  Eigen::Matrix3d R_HE;
  R_HE.col(0) = -Eigen::Vector3d::UnitZ();
  R_HE.col(1) = Eigen::Vector3d::UnitY();
  R_HE.col(2) = Eigen::Vector3d::UnitX();
  return R_HE;
}

// The grasp of such a hand at p_DH, named, with its opening and score.
GraspCandidate ApproachFirstGrasp(const Eigen::Matrix3d& R_DH, const Eigen::Vector3d& p_DH,
                                  double width, double score, const std::string& id,
                                  double tool_offset, const DetectorImport& import) {
  GraspCandidate g =
      FromDetector(R_DH, p_DH, ApproachFirstAxes(), Eigen::Vector3d::UnitX(), tool_offset, import);
  g.id = id;
  g.width = width;
  g.score = score;
  return g;
}

// Refuses an array whose shape is not (rows, inner...); rows < 0 takes any first dimension.
void CheckShape(const NumpyArray& array, const std::string& path, const std::string& key, long rows,
                const std::vector<size_t>& inner, const std::string& expected) {
  bool ok = array.shape.size() == inner.size() + 1 &&
            (rows < 0 || array.shape[0] == static_cast<size_t>(rows));
  for (size_t d = 0; ok && d < inner.size(); ++d) ok = array.shape[d + 1] == inner[d];
  if (!ok) {
    ThrowInputError(path, key + ".shape", "expected " + expected + ", got " + array.ShapeText());
  }
}

// The arrays of a Contact-GraspNet .npz: plain (N, ...) arrays, or — as Contact-GraspNet saves
// them — dicts by segment id that NumPy pickled, each key's dict concatenated in the order of
// pred_grasps_cam's segments.
class ContactGraspNetArrays {
 public:
  explicit ContactGraspNetArrays(const NpzFile& npz) : npz_(npz) {
    per_segment_ = npz.Has("pred_grasps_cam") && npz.Header("pred_grasps_cam").descr == "|O";
    if (!per_segment_) return;
    for (const NamedArray& segment : npz.GetDict("pred_grasps_cam")) {
      const size_t rows = segment.array.shape.empty() ? 0 : segment.array.shape[0];
      segments_.push_back({segment.name, rows});
    }
  }

  bool per_segment() const { return per_segment_; }
  size_t num_segments() const { return segments_.size(); }

  // Array `key`, the segments' arrays one after the other when per segment.
  NumpyArray Get(const std::string& key) const {
    if (!per_segment_) return npz_.Get(key);
    if (npz_.Header(key).descr != "|O") {
      ThrowInputError(npz_.path(), key,
                      "an array while pred_grasps_cam is a dict by segment; give every array as "
                      "a dict by segment, or every one as a plain array");
    }
    const std::vector<NamedArray> dict = npz_.GetDict(key);
    if (dict.size() != segments_.size()) {
      ThrowInputError(npz_.path(), key,
                      std::to_string(dict.size()) + " segments, but pred_grasps_cam has " +
                          std::to_string(segments_.size()));
    }
    NumpyArray all;
    for (const auto& [segment_name, rows] : segments_) {
      const std::string& name = segment_name;  // a lambda cannot capture a binding (C++17)
      const auto found = std::find_if(dict.begin(), dict.end(),
                                      [&](const NamedArray& a) { return a.name == name; });
      if (found == dict.end()) {
        ThrowInputError(npz_.path(), key, "no segment '" + name + "' (pred_grasps_cam has it)");
      }
      const NumpyArray& a = found->array;
      // the first segment sets the columns; the others must have them too
      if (all.shape.empty() && !a.shape.empty()) {
        all.shape = a.shape;
        all.shape[0] = 0;
      }
      const bool same_columns =
          !a.shape.empty() && a.shape.size() == all.shape.size() &&
          std::equal(a.shape.begin() + 1, a.shape.end(), all.shape.begin() + 1);
      if (!same_columns || a.shape[0] != rows) {
        ThrowInputError(npz_.path(), key + "[" + name + "].shape",
                        "expected " + std::to_string(rows) + " rows like pred_grasps_cam[" + name +
                            "] (and the other segments' columns), got " + a.ShapeText());
      }
      all.shape[0] += rows;
      all.values.insert(all.values.end(), a.values.begin(), a.values.end());
    }
    return all;
  }

  // The candidate id of a row: <prefix><row>, or <prefix><segment>-<i> per segment.
  std::string Id(size_t row, const std::string& prefix) const {
    if (!per_segment_) return prefix + std::to_string(row);
    for (const auto& [name, rows] : segments_) {
      if (row < rows) return prefix + name + "-" + std::to_string(row);
      row -= rows;
    }
    SAGAT_DEMAND(false);
    return "";
  }

 private:
  const NpzFile& npz_;
  bool per_segment_ = false;
  std::vector<std::pair<std::string, size_t>> segments_;  // name, rows
};

// The value at `index` of an array, finite, or the row's error.
double FiniteAt(const NumpyArray& array, size_t index, const std::string& path,
                const std::string& field) {
  const double v = array.values[index];
  if (!std::isfinite(v)) ThrowInputError(path, field, "not a finite number: " + Num(v));
  return v;
}

// Reads each of `rows` array rows through read(row, field); a row's InputError rejects that
// candidate (named id(row)) when collecting, else throws.
template <typename IdFn, typename ReadFn>
void ForEachArrayRow(size_t rows, IdFn&& id, std::vector<RejectedCandidate>* rejected,
                     ReadFn&& read) {
  for (size_t row = 0; row < rows; ++row) {
    ReadEntry(rejected, id(row), row, [&] { read(row, "row " + std::to_string(row)); });
  }
}

CandidateSet ReadContactGraspNetNpz(const std::string& path, const DetectorImport& import,
                                    std::vector<RejectedCandidate>* rejected) {
  const Eigen::Matrix3d R_HE = ContactGraspNetAxes(path, import);
  const NpzFile npz(path);
  const ContactGraspNetArrays arrays(npz);
  CandidateSet set;
  set.source = std::string("contact_graspnet_npz ") + path;
  if (arrays.per_segment()) {
    set.source += " (" + std::to_string(arrays.num_segments()) + " segments)";
    if (arrays.num_segments() == 0) return set;
  }
  const NumpyArray poses = arrays.Get("pred_grasps_cam");
  CheckShape(poses, path, "pred_grasps_cam", -1, {4, 4}, "(N, 4, 4)");
  const long n = static_cast<long>(poses.shape[0]);
  const std::string n_text = std::to_string(n);
  // per-grasp arrays: scores, the opening under either name Contact-GraspNet uses, contacts
  auto array_of = [&](const std::string& key, const std::vector<size_t>& inner,
                      const std::string& expected) {
    if (!npz.Has(key)) return NumpyArray{};
    NumpyArray array = arrays.Get(key);
    CheckShape(array, path, key, n, inner, expected + " like pred_grasps_cam");
    return array;
  };
  auto vector_of = [&](const std::string& key) { return array_of(key, {}, "(" + n_text + ",)"); };
  if (npz.Has("gripper_openings") && npz.Has("widths")) {
    ThrowInputError(path, "widths", "give either 'gripper_openings' or 'widths', not both");
  }
  const NumpyArray scores = vector_of("scores");
  const NumpyArray widths = vector_of(npz.Has("widths") ? "widths" : "gripper_openings");
  // contact points are checked for consistency; the pose alone places the grasp
  array_of("contact_pts", {3}, "(" + n_text + ", 3)");
  const double offset = ToolOffsetFor(CandidateFormat::kContactGraspNetNpz, import);
  auto id = [&](size_t row) { return arrays.Id(row, import.id_prefix); };
  ForEachArrayRow(poses.shape[0], id, rejected, [&](size_t row, const std::string& field) {
    Eigen::Matrix4d T;
    for (int k = 0; k < 16; ++k)
      T(k / 4, k % 4) = FiniteAt(poses, 16 * row + k, path, "pred_grasps_cam " + field);
    const double score =
        scores.values.empty() ? 0.0 : FiniteAt(scores, row, path, "scores " + field);
    const double width =
        widths.values.empty() ? 0.0 : FiniteAt(widths, row, path, "widths " + field);
    GraspCandidate g = FromContactGraspNet(T, score, width, R_HE, offset, import, path,
                                           "pred_grasps_cam " + field);
    g.id = id(row);
    set.candidates.push_back(g);
  });
  return set;
}

CandidateSet ReadGraspNetNpy(const std::string& path, const DetectorImport& import,
                             std::vector<RejectedCandidate>* rejected) {
  const NumpyArray grasps = ReadNpy(path);
  if (grasps.shape.size() != 2 || grasps.shape[1] != 17) {
    ThrowInputError(path, "shape",
                    "expected (N, 17) GraspNet-1Billion grasps (score, width, height, depth, "
                    "rotation 9, translation 3, object id), got " +
                        grasps.ShapeText());
  }
  CandidateSet set;
  set.source = std::string("graspnet_npy ") + path;
  const double offset = ToolOffsetFor(CandidateFormat::kGraspNetNpy, import);
  // H = [approach, closing, height]
  auto id = [&](size_t row) { return import.id_prefix + std::to_string(row); };
  ForEachArrayRow(grasps.shape[0], id, rejected, [&](size_t row, const std::string& field) {
    double v[17];
    for (int k = 0; k < 17; ++k) v[k] = FiniteAt(grasps, 17 * row + k, path, field);
    Eigen::Matrix3d R;
    for (int k = 0; k < 9; ++k) R(k / 3, k % 3) = v[4 + k];
    CheckRotation(R, path, field + " (rotation)");
    if (v[1] < 0) ThrowInputError(path, field, "width must be ≥ 0, got " + Num(v[1]));
    set.candidates.push_back(ApproachFirstGrasp(R, Eigen::Vector3d(v[13], v[14], v[15]), v[1], v[0],
                                                id(row), offset, import));
  });
  return set;
}

CandidateSet ReadGpd(const std::string& path, const DetectorImport& import,
                     std::vector<RejectedCandidate>* rejected) {
  CandidateSet set;
  set.source = std::string("gpd ") + path;
  const double offset = ToolOffsetFor(CandidateFormat::kGpd, import);
  // H = [approach, binormal, axis]
  ForEachDetectorLine(path, 14, import, rejected,
                      [&](int line, const std::vector<double>& v, const std::string& field) {
                        Eigen::Matrix3d R;
                        R.col(0) = Eigen::Vector3d(v[3], v[4], v[5]);
                        R.col(1) = Eigen::Vector3d(v[6], v[7], v[8]);
                        R.col(2) = Eigen::Vector3d(v[9], v[10], v[11]);
                        CheckRotation(R, path, field + " (approach, binormal, axis)");
                        CheckWidthScore(path, line, v[12], v[13]);
                        set.candidates.push_back(ApproachFirstGrasp(
                            R, Eigen::Vector3d(v[0], v[1], v[2]), v[12], v[13],
                            import.id_prefix + std::to_string(line), offset, import));
                      });
  return set;
}

}  // namespace

CandidateSet ReadCandidates(const std::string& path, CandidateFormat format,
                            const DetectorImport& import,
                            std::vector<RejectedCandidate>* rejected) {
  if (!std::isnan(import.tool_offset) && !std::isfinite(import.tool_offset)) {
    ThrowInputError(path, "tool offset", "must be finite");
  }
  const size_t rejected_before = rejected ? rejected->size() : 0;
  CandidateSet set;
  switch (format) {
    case CandidateFormat::kSagat:
      set = ReadSagatJson(path, rejected);
      break;
    case CandidateFormat::kContactGraspNet:
      set = ReadContactGraspNet(path, import, rejected);
      break;
    case CandidateFormat::kGpd:
      set = ReadGpd(path, import, rejected);
      break;
    case CandidateFormat::kContactGraspNetNpz:
      set = ReadContactGraspNetNpz(path, import, rejected);
      break;
    case CandidateFormat::kGraspNetNpy:
      set = ReadGraspNetNpy(path, import, rejected);
      break;
  }
  // an empty detector output is not a result of 0 candidates: nothing was given to judge
  if (set.candidates.empty() && (rejected ? rejected->size() : 0) == rejected_before) {
    ThrowInputError(path, "candidates",
                    std::string("the file holds no grasp candidate (") +
                        CandidateFormatName(format) + " format)");
  }
  return set;
}

CandidateSet CandidatesFromPoses(CandidateFormat format, const std::vector<Eigen::Matrix4d>& poses,
                                 const std::vector<double>& widths,
                                 const std::vector<double>& scores, const DetectorImport& import,
                                 const std::string& what) {
  const auto check_size = [&](size_t size, const char* field) {
    if (size != poses.size()) {
      ThrowInputError(
          what, field,
          std::to_string(size) + " values for " + std::to_string(poses.size()) + " poses");
    }
  };
  check_size(widths.size(), "widths");
  check_size(scores.size(), "scores");
  if (!std::isnan(import.tool_offset) && !std::isfinite(import.tool_offset)) {
    ThrowInputError(what, "tool offset", "must be finite");
  }
  if (format != CandidateFormat::kSagat && format != CandidateFormat::kContactGraspNet &&
      format != CandidateFormat::kGpd) {
    ThrowInputError(what, "convention",
                    std::string("poses take the sagat, contact_graspnet or gpd convention, not ") +
                        CandidateFormatName(format));
  }
  CandidateSet set;
  set.source = std::string(CandidateFormatName(format)) + " " + what;
  const double offset = ToolOffsetFor(format, import);
  const Eigen::Matrix3d R_HE = format == CandidateFormat::kContactGraspNet
                                   ? ContactGraspNetAxes(what, import)
                                   : ApproachFirstAxes();
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string field = "poses[" + std::to_string(i) + "]";
    const Eigen::Matrix4d& T = poses[i];
    if (!T.allFinite()) ThrowInputError(what, field, "not every number is finite");
    if (!std::isfinite(widths[i]) || !std::isfinite(scores[i]))
      ThrowInputError(what, field, "its width or score is not finite");
    if (widths[i] < 0) ThrowInputError(what, field, "width must be ≥ 0, got " + Num(widths[i]));
    GraspCandidate g;
    if (format == CandidateFormat::kSagat) {  // X_OG itself
      CheckHomogeneous(T, what, field);
      g.X_OG.linear() = Orthonormalised(T.topLeftCorner<3, 3>());
      g.X_OG.translation() = T.topRightCorner<3, 1>();
    } else if (format == CandidateFormat::kContactGraspNet) {
      g = FromContactGraspNet(T, scores[i], widths[i], R_HE, offset, import, what, field);
    } else {
      // GPD: the rotation's columns are the approach, the binormal and the axis
      CheckHomogeneous(T, what, field + " (approach, binormal, axis)");
      g = FromDetector(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>(), R_HE,
                       Eigen::Vector3d::UnitX(), offset, import);
    }
    g.width = widths[i];
    g.score = scores[i];
    g.id = import.id_prefix + std::to_string(i);
    set.candidates.push_back(g);
  }
  return set;
}

std::string CandidatesToJson(const CandidateSet& set, const OrientedBox* region) {
  nlohmann::ordered_json j;
  j["format"] = kFormatTag;
  j["object"] = set.object;
  if (!set.task.empty()) j["task"] = set.task;
  if (!set.source.empty()) j["source"] = set.source;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const GraspCandidate& c : set.candidates) {
    nlohmann::ordered_json item;
    item["id"] = c.id;
    const Vector7d v = PoseToXyzQxyzw(c.X_OG);
    item["pose"] = std::vector<double>(v.data(), v.data() + 7);
    item["width"] = c.width;
    item["score"] = c.score;
    if (region != nullptr) item["in_region"] = InGraspRegion(*region, c);
    list.push_back(item);
  }
  j["candidates"] = list;
  return j.dump(1) + "\n";
}

void WriteCandidates(const std::string& path, const CandidateSet& set, const OrientedBox* region) {
  WriteFileAtomically(path, CandidatesToJson(set, region));
}

}  // namespace sagat::scenarios
