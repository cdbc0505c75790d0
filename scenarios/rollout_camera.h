#pragma once
/// @file
/// The camera of a rollout: draws each recorded frame of a rollout from the robot's head camera,
/// extracts the action-region state, and on request writes PNG frames, an MP4 video and a
/// contact sheet.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/rendering/camera.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/rendering/image.h"
#include "sagat/rendering/media.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

struct SceneState;

/// What the camera of a rollout produces besides the per-frame states. Empty paths: nothing.
/// The image is cut into a grid of cells; per frame, the fraction of each cell the action
/// region covers (row-major, top row first) is an occupancy outcome's raw material.
inline constexpr int kOccupancyColumns = 16;
inline constexpr int kOccupancyRows = 12;

/// What the label image marks as the action region (rendering::PartLabel::kActionRegion):
///  - kOpening: the cap of the object's opening (its cavity's rim), for every task;
///  - kTaskPart: the task's own part, as the paper's segmenter would detect it: for handover
///    the part the receiver takes (CalcReceiverPart(): the handle, or the body below G*), for
///    the other tasks the object's action_region part (pour: the opening, drawn as the cap).
///    The part's box or cylinder, grown by kRegionMarginM, is drawn into the label image only:
///    its silhouette where nothing nearer the camera hides it (a box around a handle's bars
///    includes the gap between them).
/// Without such a part (or a cavity for the cap), nothing is marked.
enum class CameraRegion { kOpening, kTaskPart };
/// "opening" or "task_part".
const char* CameraRegionName(CameraRegion region);
/// @throws InputError for any other name (naming `what`).
CameraRegion ParseCameraRegion(const std::string& name, const std::string& what = "region");
// the names for the field archives (common/internal/json_fields.h)
inline const char* EnumName(CameraRegion region) { return CameraRegionName(region); }
inline void ParseEnum(const std::string& name, CameraRegion* region) {
  *region = ParseCameraRegion(name, "");
}

/// How far the part drawn for CameraRegion::kTaskPart stands out of the part (m).
inline constexpr double kRegionMarginM = 1e-3;

/// The part CameraRegion::kTaskPart marks for `task` (empty: the opening's cap, for a task
/// whose part is the opening or that has none).
std::optional<ObjectPart> CalcCameraRegionPart(const ObjectModel& object, const std::string& task);

struct CameraOutputs {
  std::string frames_dir;          ///< one PNG per frame (colour with the action-region outline)
  std::string video_path;          ///< MP4 of the rollout with the outline and the time
  std::string contact_sheet_path;  ///< a grid of evenly spaced frames in one PNG
  int contact_sheet_frames = 12;
  int contact_sheet_columns = 4;
  /// Colours of the liquid by fate (linear RGB, indexed by physics::ParticleFate); empty: one
  /// liquid colour. The label image is the same either way.
  std::vector<Eigen::Vector3f> liquid_fate_colors;
  /// Drawn in the top-right corner of every picture (frames, video, contact sheet): e.g. what
  /// the fate colours mean. Empty: none.
  std::vector<rendering::LegendEntry> legend;
  /// Render colour and depth at every frame even without pictures (for a caller that reads the
  /// view's frame); otherwise only the images the segmenter reads are rendered.
  bool all_images = false;
};

/// Builds the scene of a rollout for a CameraView: table, target, the object with its action
/// region (the cap of its opening, drawn into the label image only), the gripper's boxes and
/// the liquid. Meshes are uploaded once at construction (the view's previous meshes are
/// cleared). Not thread-safe: lives in the thread of its CameraView.
class RolloutCamera {
 public:
  /// @param[in] view the worker's CameraView; must outlive this object.
  /// @param[in] depth_gap also measure every frame's 3-D gap between the region and the gripper
  ///   (ActionRegionState::gripper_gap_m; the depth is rendered for it).
  /// @throws InputError if the camera is invalid or an output cannot be opened.
  RolloutCamera(rendering::CameraView* view, const rendering::Camera& camera,
                const ObjectModel& object, const TaskSpec& task, const CameraOutputs& outputs,
                CameraRegion region = CameraRegion::kOpening, bool depth_gap = false);
  ~RolloutCamera();

  /// Renders one frame and records its action-region state.
  void Observe(const SceneState& state);
  /// Closes the video and writes the contact sheet. @throws InputError if writing fails.
  void Finish();

  const std::vector<rendering::ActionRegionState>& states() const { return states_; }
  const std::vector<double>& times() const { return times_; }
  /// kOccupancyRows × kOccupancyColumns fractions in [0, 1] per frame.
  const std::vector<std::vector<float>>& occupancy() const { return occupancy_; }

 private:
  // the fraction of each grid cell the mask covers
  std::vector<float> CalcOccupancy(const rendering::MaskImage& mask);

  rendering::CameraView* view_;
  rendering::Camera camera_;
  CameraOutputs outputs_;
  rendering::SceneSnapshot snapshot_;
  std::vector<rendering::MeshInstance> object_parts_;  // in the object frame
  rendering::MeshId palm_, pad_;
  bool gripper_uploaded_ = false;
  std::unique_ptr<rendering::VideoWriter> video_;
  std::vector<RgbImage> sheet_frames_;
  std::vector<rendering::ActionRegionState> states_;
  std::vector<double> times_;
  std::vector<std::vector<float>> occupancy_;
  std::vector<int> column_start_, row_start_;  // the occupancy grid's cell boundaries
  int cell_width_ = 0, cell_height_ = 0;
  Eigen::Vector3f liquid_color_{0.25f, 0.55f, 0.95f};
  double liquid_radius_;
  bool depth_gap_;
};

}  // namespace sagat::scenarios
