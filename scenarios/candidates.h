#pragma once
/// @file
/// Grasp candidates for the parallel-jaw gripper: an antipodal sampler on the object's
/// collision boxes, a quality score standing in for the paper's DeepGrasp, pruning to the
/// task's grasp affordance region G*, the stand-alone baseline, and candidate files (ours and
/// two public detector layouts).
///
/// Geometry. Everything is checked against the object's collision boxes (the union of boxes
/// the physics simulates, physics::ObjectGeometry::collision), not its visual mesh: the boxes
/// are exactly the surface the pads will touch in the rollout, and box–box tests are exact
/// and cheap. The gripper is the one of physics::GripperParams: frame E with its origin between
/// the pads, z_E the approach, y_E the closing axis; two pads of pad_size (2 × 1 × 2 cm along
/// x_E, y_E, z_E) centred at y_E = ±(w/2 + 0.5 cm) for an opening w between their faces; the
/// palm box of half extents (pad_x/2 + 0.5 cm, max_opening/2 + pad_y + 0.4 cm, 1 cm) centred
/// at z_E = −(pad_z/2 + 2.5 cm) = −3.5 cm. The object rests at the task's X_WO on the table
/// whose top is the plane z_W = 0.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/physics/world.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// Why a candidate was refused.
enum class CandidateCheck {
  kOk,
  kNoOppositeContact,    ///< the closing line leaves no second surface within the opening
  kTooWide,              ///< the contacts are further apart than the gripper opens
  kOutsideFrictionCone,  ///< a contact normal lies outside the friction cone of the closing axis
  kPadsCollide,          ///< a pad overlaps the object where it opens
  kClosingBlocked,       ///< the pads meet the object away from the intended contacts (or push it)
  kPalmCollides,         ///< the palm overlaps the object
  kTableCollision,       ///< a pad (open or closing) or the palm reaches into the table
};
inline constexpr int kNumCandidateChecks = 8;
/// "ok", "no_opposite_contact", "too_wide", "outside_friction_cone", "pads_collide",
/// "closing_blocked", "palm_collides", "table_collision".
const char* CandidateCheckName(CandidateCheck check);

/// The most candidates one sampling asks for (`--sample`, a job's `candidates.sample`).
inline constexpr int kMaxSampledCandidates = 100000;

/// Options of EvaluateGrasp() and SampleAntipodalCandidates(). Defaults inline.
struct CandidateOptions {
  int num_candidates = 100;     ///< accepted candidates wanted, ≤ kMaxSampledCandidates
  int max_surface_points = 0;   ///< surface points tried before giving up; 0: 40 × num_candidates
  int approaches_per_pair = 6;  ///< approach directions per contact pair, evenly around y_E
  double friction = -1;         ///< μ of the friction cone; < 0: the task gripper's friction
  /// The closing axis is drawn within this fraction of the friction cone's half-angle
  /// atan μ around the first contact's normal.
  double axis_spread = 0.7;
  double preshape_clearance = 0.006;  ///< opening beyond the contact distance on each side (m)
  double contact_tolerance = 1.5e-3;  ///< how far a pad may meet the object before its contact (m)
  double palm_clearance = 1e-3;       ///< smallest gap between the palm and the object (m)
  double table_clearance = 2e-3;      ///< smallest gap between the gripper and the table top (m)
  double com_scale = 0.05;            ///< L of the centre-of-mass factor (m)
  double clearance_scale = 0.01;      ///< c0 of the clearance factor (m)

  /// @return false with a message naming the first bad field. Nullable: error.
  bool IsValid(std::string* error) const;
};

/// What EvaluateGrasp() found for one gripper pose.
struct GraspEvaluation {
  CandidateCheck check = CandidateCheck::kOk;
  std::array<Eigen::Vector3d, 2> p_O_contact{Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Zero()};  ///< pad +y, pad −y (O)
  std::array<Eigen::Vector3d, 2> n_O_contact{Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Zero()};  ///< outward surface normals
  double cone_angle = 0;  ///< the larger angle between a contact normal and the closing axis (rad)
  double com_distance = 0;  ///< distance from the centre of mass to the closing line (m)
  double clearance = 0;     ///< how far the palm can advance along z_E before touching (m, capped)
  double quality = 0;       ///< the score below, in [0, 1]; 0 unless check is kOk
};

/// Checks a gripper pose X_OG with opening `width` (0: the gripper's largest) on an object
/// resting at task.X_WO, and scores it.
///
/// Closing: each pad sweeps from its open position towards the centre; its contact is where
/// it first meets a collision box (exact swept box–box test), with that surface's outward
/// normal. Refused (check ≠ kOk) if a pad overlaps the object already open (kPadsCollide),
/// meets nothing (kNoOppositeContact), the two pads meet the object at travels differing by
/// more than contact_tolerance (kClosingBlocked: the hand would push the object), a normal is
/// outside the cone of half-angle atan μ about the closing axis (kOutsideFrictionCone), the
/// palm comes closer than palm_clearance to the object (kPalmCollides), or a pad's swept
/// volume or the palm comes closer than table_clearance to the table (kTableCollision).
///
/// Quality, standing in for DeepGrasp:
///   q = q_cone · q_com · q_clear ∈ [0, 1],
///   q_cone  = 1 − θ / atan μ, θ the larger angle between a contact normal and ±y_E;
///   q_com   = 1 / (1 + (d / L)²), d the distance from the object's centre of mass to the
///             closing line, L = com_scale (the gravity torque the grasp must resist);
///   q_clear = min(1, c / c0), c how far the palm can advance along z_E before touching the
///             object or the table (robustness to a pose error), c0 = clearance_scale.
GraspEvaluation EvaluateGrasp(const ObjectModel& object, const TaskSpec& task, const Pose& X_OG,
                              double width, const CandidateOptions& options = {});

/// What a sampling run did. Records what was requested and what was used.
struct SamplingReport {
  uint64_t seed = 0;
  CandidateOptions options;
  double friction_used = 0;  ///< μ of the cone
  int surface_points = 0;    ///< points drawn on the surface
  int pairs = 0;             ///< contact pairs found by the closing-line cast
  int tested = 0;            ///< poses evaluated (pairs × approaches)
  int accepted = 0;
  std::array<int, kNumCandidateChecks> rejected{};  ///< per CandidateCheck (kOk unused)
};

/// Samples antipodal grasp candidates on the object resting at task.X_WO.
///
/// Algorithm. Surface point i (i = 0, 1, ...) draws from its own stream MakeGenerator(seed, i):
/// a face of a collision box by area and a uniform point p1 on it, kept if it lies on the
/// union's surface (just outside it no box contains it), with outward normal n1. The closing
/// axis y_E is n1 tilted by an angle uniform in [0, axis_spread · atan μ] in a random
/// direction. A ray from p1 along −y_E through the union of boxes gives the ends of its solid
/// spans: each end p2 within the largest opening makes a contact pair (the nearest end pinches
/// a wall, the farthest spans the whole object). For each pair, approaches_per_pair approach
/// directions z_E ⟂ y_E, evenly spaced from a random phase, give poses with the origin at
/// (p1 + p2)/2 and opening min(max_opening, |p2 − p1| + 2 · preshape_clearance); each is
/// checked and scored by EvaluateGrasp(). Accepted candidates keep the order they were found
/// in, are cut at num_candidates, and are named "s<i>-<span>-<approach>" (e.g. "s0042-1-3"):
/// the same seed gives the same candidates, and a larger num_candidates only appends.
/// @param[out] report Nullable: what was done.
/// @throws InputError if the options are invalid or the object has no collision boxes.
std::vector<GraspCandidate> SampleAntipodalCandidates(const ObjectModel& object,
                                                      const TaskSpec& task,
                                                      const CandidateOptions& options,
                                                      uint64_t seed,
                                                      SamplingReport* report = nullptr);

/// True if the grasp centre (the origin of E, X_OG's translation) lies in G*.
bool InGraspRegion(const OrientedBox& region, const GraspCandidate& candidate);

/// The candidates whose centre lies in G*, in their order.
std::vector<GraspCandidate> PruneToRegion(const std::vector<GraspCandidate>& candidates,
                                          const OrientedBox& region);

/// The stand-alone baseline: the candidate inside G* with the highest score (the first one
/// on ties), which is what a grasp-affordance detector alone would execute; nullopt if none
/// lies inside. @return its index in `candidates`.
std::optional<size_t> FindBaseline(const std::vector<GraspCandidate>& candidates,
                                   const OrientedBox& region);

/// A list of candidates with where they came from. Value type.
struct CandidateSet {
  std::string object;  ///< object name ("" if unknown)
  std::string task;    ///< task name ("" if unknown)
  std::string source;  ///< "sampler seed 7", "contact_graspnet file.txt", ...
  std::vector<GraspCandidate> candidates;
};

/// Candidate file layouts.
enum class CandidateFormat {
  /// Ours (JSON): {"format": "sagat.candidates/1", "object": name, "task"?: name,
  /// "source"?: text, "candidates": [{"id", "pose": [x, y, z, qx, qy, qz, qw], "width",
  /// "score", "in_region"?: bool}]}; poses are X_OG, the gripper frame E in O; width in m
  /// (0: the gripper's largest). "in_region" is written for reading convenience and ignored.
  kSagat,
  /// Contact-GraspNet style (text): one grasp per line, 18 numbers separated by spaces or
  /// commas: the 4 × 4 homogeneous pose row by row (16), then the score, then the opening
  /// width (m). '#' starts a comment. E.g. from Contact-GraspNet's predictions:
  /// np.savetxt(f, np.hstack([pred_grasps_cam[k].reshape(-1, 16), scores[k][:, None],
  /// gripper_openings[k][:, None]])). The detector's gripper frame: z approach, x closing
  /// (configurable), origin at the gripper base, tool_offset behind the grasp centre.
  kContactGraspNet,
  /// GPD style (text): one grasp per line, 14 numbers: position (3), approach (3), binormal
  /// (3, the closing direction), axis (3, = approach × binormal), width (m), score. The
  /// position is the hand's base, tool_offset behind the grasp centre.
  kGpd,
  /// Contact-GraspNet's predictions as a NumPy .npz (np.savez or np.savez_compressed):
  /// "pred_grasps_cam" (N, 4, 4) poses in the detector's frame, and when present "scores"
  /// (N,), the opening "gripper_openings" or "widths" (N,; else 0, the gripper's largest) and
  /// "contact_pts" (N, 3; checked, not used: the pose places the grasp); float64 or float32.
  /// The hand frame is that of kContactGraspNet. Contact-GraspNet's own files hold dicts by
  /// segment id, which NumPy pickles: each array is then read as a dict (ParseNpyDict, no
  /// Python code runs), concatenated in pred_grasps_cam's segment order, and the candidates are
  /// named <prefix><segment>-<i>; every array must then be a dict of the same segments.
  kContactGraspNetNpz,
  /// GraspNet-1Billion grasps (graspnetAPI GraspGroup) as a NumPy .npy of shape (N, 17): score,
  /// width (m), height, depth, rotation 3 × 3 row by row (columns: approach, closing, height),
  /// translation (the grasp point, taken as the grasp centre unless tool_offset says how far
  /// behind it lies), object id. Candidates are named <prefix><row> from row 0.
  kGraspNetNpy,
};
/// "sagat", "contact_graspnet", "gpd", "contact_graspnet_npz", "graspnet_npy".
const char* CandidateFormatName(CandidateFormat format);
/// @throws InputError naming `what` for an unknown name.
CandidateFormat ParseCandidateFormat(const std::string& name, const std::string& what = "--format");

/// How detector poses map into our convention.
///
/// A detector pose X_DH (its hand frame H in its frame D, e.g. its camera) becomes
///   X_OG = X_OD · X_DH · X_HE,
/// with X_HE = (R_HE, tool_offset · z_H): the grasp centre lies tool_offset metres ahead of
/// the detector's hand origin along its approach z_H, and R_HE maps our axes onto the
/// detector's: y_E = its closing axis, z_E = its approach, x_E = y_E × z_E. For Contact-
/// GraspNet (closing x_H): x_E = −y_H, y_E = x_H, z_E = z_H. For GPD (approach, binormal,
/// axis): y_E = binormal, z_E = approach, x_E = −axis. For GraspNet-1Billion (approach,
/// closing, height): y_E = closing, z_E = approach, x_E = −height.
struct DetectorImport {
  Pose X_OD = Pose::Identity();  ///< the detector's frame D in the object frame O
  /// Metres from the detector's hand origin to the grasp centre along the approach; NaN: the
  /// format's default (Contact-GraspNet 0.1034, the Franka hand's base-to-fingertip-centre
  /// distance it uses; GPD and GraspNet-1Billion 0, their grasp position taken as the centre).
  double tool_offset = std::numeric_limits<double>::quiet_NaN();
  char closing_axis = 'x';        ///< Contact-GraspNet style: 'x' or 'y' of H closes
  std::string id_prefix = "det";  ///< candidates are named <prefix><line number> (<row>: NumPy)
};

/// The tool offset a DetectorImport uses for a format.
double ToolOffsetFor(CandidateFormat format, const DetectorImport& import);

/// A candidate entry that could not be read, kept by a lenient ReadCandidates.
struct RejectedCandidate {
  std::string id;       ///< its id if it had one, else "candidates[i]" or "<prefix><line>"
  size_t position = 0;  ///< its place among all entries of the file (read and rejected)
  std::string message;  ///< the InputError text (file, field, value)
};

/// Reads a candidate file of any format (detector formats through `import`).
/// @param[out] rejected Nullable. When given, a malformed candidate entry (a non-finite pose,
///   a bad rotation, a negative width, ...) is listed here and the others are read; faults of
///   the file as a whole still throw. When null, the first fault throws.
/// @throws InputError naming the file, the field or line, and the value for anything
///   malformed: bad JSON, a wrong format tag, a missing field, a non-finite or wrong-count
///   number, a rotation that is not orthonormal and right-handed, a negative width; and for a
///   file without a single entry (an empty detector output).
CandidateSet ReadCandidates(const std::string& path, CandidateFormat format,
                            const DetectorImport& import = {},
                            std::vector<RejectedCandidate>* rejected = nullptr);

/// Candidates from poses in memory (e.g. NumPy arrays) rather than a file: pose i is read as
/// the same 16 numbers would be from a file of `format`, checked and converted the same way
/// (see DetectorImport): kSagat X_OG itself (the detector frame is ignored), kContactGraspNet
/// X_DH of its hand, kGpd the hand's position with the rotation's columns approach, binormal,
/// axis. Candidates are named <import.id_prefix><i> from i = 0.
/// @param[in] what names the source in errors (e.g. "poses"); fields are "poses[i]".
/// @throws InputError naming `what`, the pose and the value: a last row other than 0 0 0 1, a
///   rotation that is not orthonormal and right-handed, a non-finite number, a negative width,
///   widths or scores of another count than the poses.
CandidateSet CandidatesFromPoses(CandidateFormat format, const std::vector<Eigen::Matrix4d>& poses,
                                 const std::vector<double>& widths,
                                 const std::vector<double>& scores,
                                 const DetectorImport& import = {},
                                 const std::string& what = "poses");

/// Our JSON text of a set (pretty-printed); with a region, each candidate gets "in_region".
/// Nullable: region.
std::string CandidatesToJson(const CandidateSet& set, const OrientedBox* region = nullptr);

/// Writes CandidatesToJson atomically. @throws InputError if the file cannot be written.
void WriteCandidates(const std::string& path, const CandidateSet& set,
                     const OrientedBox* region = nullptr);

namespace internal {
/// Interval of travel s ∈ ℝ over which box A moved by s·u overlaps box B grown by `margin`
/// (exact separating-axis test, 15 axes, both boxes in one frame). Empty (lo > hi) if never.
/// On return `axis` holds B's outward normal towards A at the first contact: the separating
/// axis that is the last to close, signed. Nullable: axis.
std::pair<double, double> SweepBoxes(const Pose& X_FA, const Eigen::Vector3d& half_a,
                                     const Eigen::Vector3d& u_F, const Pose& X_FB,
                                     const Eigen::Vector3d& half_b, double margin,
                                     Eigen::Vector3d* axis);
}  // namespace internal

}  // namespace sagat::scenarios
