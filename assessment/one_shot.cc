#include "sagat/assessment/one_shot.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat::assessment {
namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckHalfSize(const Eigen::Vector3d& h) {
  if (!(h.allFinite() && (h.array() > 0).all())) {
    std::ostringstream s;
    s << "each half size must be positive and finite, got [" << h.transpose() << "]";
    ThrowInputError("", "half_size", s.str());
  }
}

void CheckOptions(const OneShotOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("one-shot options: " + error);
}

}  // namespace

Pose CalcRegionTransform(const scenarios::OrientedBox& region, const Pose& X_OG) {
  return region.X_OB.inverse(Eigen::Isometry) * X_OG;
}

bool OneShotOptions::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(rotation_weight >= 0 && std::isfinite(rotation_weight))) {
    s << "field 'rotation_weight': must be ≥ 0 and finite, got " << rotation_weight;
  } else if (top_k < 1) {
    s << "field 'top_k': must be at least 1, got " << top_k;
  } else {
    return true;
  }
  if (error) *error = s.str();
  return false;
}

double CalcTransformDistance(const Pose& X_RG_a, const Pose& X_RG_b,
                             const Eigen::Vector3d& half_size, const OneShotOptions& options) {
  CheckHalfSize(half_size);
  CheckOptions(options);
  // the position difference in units of the region's half sizes
  const Eigen::Vector3d dp = (X_RG_a.translation() - X_RG_b.translation()).cwiseQuotient(half_size);
  // the rotation angle, the smaller of b and b rolled by π about its approach axis
  const Eigen::Quaterniond q_a(X_RG_a.linear());
  const Eigen::Quaterniond q_b(X_RG_b.linear());
  double angle = AngleBetween(q_a, q_b);
  if (options.roll_symmetric) {
    const Eigen::Quaterniond q_b_rolled =
        q_b * Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
    angle = std::min(angle, AngleBetween(q_a, q_b_rolled));
  }
  return dp.norm() + options.rotation_weight * angle / kPi;
}

std::vector<ExperiencedGrasp> RankExperiences(std::vector<ExperiencedGrasp> experiences) {
  std::stable_sort(experiences.begin(), experiences.end(),
                   [](const ExperiencedGrasp& a, const ExperiencedGrasp& b) {
                     if (a.success != b.success) return a.success;
                     if (a.confidence != b.confidence) return a.confidence > b.confidence;
                     return a.id < b.id;
                   });
  return experiences;
}

std::vector<OrderedCandidate> OrderCandidates(
    const std::vector<scenarios::GraspCandidate>& candidates, const scenarios::OrientedBox& region,
    const std::vector<ExperiencedGrasp>& ranked, const OneShotOptions& options) {
  std::string error;
  if (!region.IsValid(&error)) throw InputError("grasp region: " + error);
  CheckOptions(options);
  // the reference entries: the top-k successful ones, or the top-k of all if none succeeded
  std::vector<const ExperiencedGrasp*> references;
  const bool any_success = std::any_of(ranked.begin(), ranked.end(),
                                       [](const ExperiencedGrasp& e) { return e.success; });
  for (const ExperiencedGrasp& e : ranked) {
    if (static_cast<int>(references.size()) == options.top_k) break;
    if (e.success || !any_success) references.push_back(&e);
  }
  // each candidate's distances to the references
  std::vector<OrderedCandidate> ordered(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    OrderedCandidate& o = ordered[i];
    o.index = static_cast<int>(i);
    o.grasp = candidates[i];
    o.X_RG = CalcRegionTransform(region, candidates[i].X_OG);
    for (const ExperiencedGrasp* r : references)
      o.distances.push_back(CalcTransformDistance(o.X_RG, r->X_RG, region.half_size, options));
  }
  // lexicographic on the distances, then id, then input position
  std::sort(ordered.begin(), ordered.end(),
            [](const OrderedCandidate& a, const OrderedCandidate& b) {
              if (a.distances != b.distances) return a.distances < b.distances;
              if (a.grasp.id != b.grasp.id) return a.grasp.id < b.grasp.id;
              return a.index < b.index;
            });
  return ordered;
}

}  // namespace sagat::assessment
