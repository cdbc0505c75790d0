#pragma once
/// @file
/// One-shot ordering (paper §III-D): a grasp is compared with the library's experienced grasps
/// through its transform relative to the grasp affordance region G*, and candidates are tried
/// in the order of their likeness to the best-ranked experiences R.
///
/// G* is an oriented box in the object frame O (scenarios::OrientedBox: X_OB, half_size); its
/// frame is called R here, X_OR = X_OB. A grasp X_OG becomes
///   X_RG = X_OR⁻¹ · X_OG,
/// and two such transforms a, b (of one region, or of a new object's region against the
/// training region's R) are at distance
///   d(a, b) = ‖(p_a − p_b) ⊘ h‖ + w · θ(R_a, R_b) / π,
/// with h the half sizes of the region the candidate belongs to (so the position term is in
/// units of the region's size: 1 = one half-size away along an axis), θ the geodesic angle in
/// [0, π] and w the rotation weight (default 1: a half turn weighs as much as one half-size).
/// A parallel-jaw grasp rolled by π about its approach axis z_G touches the object in the same
/// places, so by default θ = min(θ(R_a, R_b), θ(R_a, R_b · Rz(π))) (roll_symmetric). The one-shot
/// ordering therefore does not tell a grasp from its rolled twin; the forward simulation does.
///
/// Order: by the distance to R[0] (the best-ranked experience), then to R[1], … R[top_k − 1]
/// (lexicographic), then by candidate id, then by input position. R is ranked successful
/// first, then by confidence (descending), then by id; only successful entries are used when
/// there is one, otherwise all.
///
/// Thread-safety: free functions on values; safe from any thread.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"

namespace sagat::assessment {

/// X_RG = X_OR⁻¹ · X_OG, with X_OR = region.X_OB.
Pose CalcRegionTransform(const scenarios::OrientedBox& region, const Pose& X_OG);

/// Options of the distance and the ordering. Value type.
struct OneShotOptions {
  double rotation_weight = 1.0;  ///< w ≥ 0
  bool roll_symmetric = true;    ///< a roll by π about z_G is the same grasp
  int top_k = 3;                 ///< how many entries of R order the candidates, ≥ 1

  bool IsValid(std::string* error) const;  ///< Nullable: error.
};

/// d(a, b) of the file comment.
/// @param[in] X_RG_a, X_RG_b two grasps in a region frame.
/// @param[in] half_size the region's half sizes (m), each > 0.
/// @throws InputError if a half size is not positive or the options are invalid.
double CalcTransformDistance(const Pose& X_RG_a, const Pose& X_RG_b,
                             const Eigen::Vector3d& half_size, const OneShotOptions& options = {});

/// One entry of R: an experienced grasp relative to G*, with the confidence it earned. Value
/// type.
struct ExperiencedGrasp {
  std::string id;
  Pose X_RG = Pose::Identity();
  double confidence = 0;  ///< C of its replay (leave-one-out, see learning.h)
  bool success = false;   ///< the replay's ground truth
};

/// R sorted: successful first, then by confidence descending, then by id (stable).
std::vector<ExperiencedGrasp> RankExperiences(std::vector<ExperiencedGrasp> experiences);

/// A candidate placed in the one-shot order. Value type.
struct OrderedCandidate {
  int index = 0;  ///< position in the input list
  scenarios::GraspCandidate grasp;
  Pose X_RG = Pose::Identity();   ///< the candidate relative to its region
  std::vector<double> distances;  ///< to the top-k entries of R used, best-ranked first
};

/// Orders candidates by their likeness to the ranked experiences (see the file comment).
/// @param[in] candidates grasps X_OG on the new object (already pruned, or not).
/// @param[in] region G* of the new object; its half sizes normalise the distance.
/// @param[in] ranked R as RankExperiences() returns it (the order is trusted).
/// @return all candidates, best first. With an empty R: by id, then input position.
/// @throws InputError if the region or the options are invalid.
std::vector<OrderedCandidate> OrderCandidates(
    const std::vector<scenarios::GraspCandidate>& candidates, const scenarios::OrientedBox& region,
    const std::vector<ExperiencedGrasp>& ranked, const OneShotOptions& options = {});

}  // namespace sagat::assessment
