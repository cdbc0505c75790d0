#include "sagat/scenarios/rollout_camera.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/enum_names.h"
#include "sagat/rendering/media.h"
#include "sagat/rendering/shapes.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/success.h"

namespace sagat::scenarios {
namespace {

using rendering::PartLabel;
using rendering::ToLabel;

// Meshes above this many triangles are simplified for drawing (3 mm vertex clustering keeps
// the mask within IoU 0.99 at the default camera; see rendering/shapes.h).
constexpr size_t kSimplifyAbove = 10000;

constexpr std::pair<const char*, CameraRegion> kRegionNames[] = {
    {"opening", CameraRegion::kOpening}, {"task_part", CameraRegion::kTaskPart}};

}  // namespace

const char* CameraRegionName(CameraRegion region) {
  return ::sagat::internal::NameOf(region, kRegionNames);
}

CameraRegion ParseCameraRegion(const std::string& name, const std::string& what) {
  return ::sagat::internal::ValueOf(name, what, "camera region", kRegionNames);
}

std::optional<ObjectPart> CalcCameraRegionPart(const ObjectModel& object, const std::string& task) {
  if (task == "handover") return CalcReceiverPart(object);
  const auto it = object.spec.action_region.find(task);
  if (it == object.spec.action_region.end() || it->second == "opening") return std::nullopt;
  return object.spec.ActionRegionPart(task);
}

RolloutCamera::RolloutCamera(rendering::CameraView* view, const rendering::Camera& camera,
                             const ObjectModel& object, const TaskSpec& task,
                             const CameraOutputs& outputs, CameraRegion region, bool depth_gap)
    : view_(view),
      camera_(camera),
      outputs_(outputs),
      liquid_radius_(task.liquid.radius),
      depth_gap_(depth_gap) {
  SAGAT_DEMAND(view != nullptr);
  camera_.Validate("camera");
  rendering::Renderer& renderer = view_->renderer();
  renderer.ClearMeshes();
  // static scene: the table and the target
  rendering::MeshInstance table;
  table.mesh = renderer.AddMesh(rendering::MakeBoxMesh(Eigen::Vector3d(
      2 * task.table.half_size.x(), 2 * task.table.half_size.y(), task.table.thickness)));
  table.X_WM.translation() << task.table.center, -0.5 * task.table.thickness;
  table.label = ToLabel(PartLabel::kTable);
  table.color = Eigen::Vector3f(0.55f, 0.42f, 0.3f);
  snapshot_.meshes.push_back(table);
  if (task.has_target) {
    const physics::ObjectGeometry target = physics::BuildCup(task.target_shape, "target");
    for (const TriangleMesh& part : target.visual) {
      rendering::MeshInstance instance;
      instance.mesh = renderer.AddMesh(part);
      instance.X_WM = task.X_WT;
      instance.label = ToLabel(PartLabel::kTarget);
      instance.color = task.target_color.cast<float>();
      snapshot_.meshes.push_back(instance);
    }
  }
  // the object and the cap of its opening, posed every frame
  for (const TriangleMesh& part : object.geometry.visual) {
    rendering::MeshInstance instance;
    instance.mesh = renderer.AddMesh(part.triangles.size() > kSimplifyAbove
                                         ? rendering::SimplifyByVertexClustering(part, 3e-3)
                                         : part);
    instance.label = ToLabel(PartLabel::kObject);
    instance.color = object.spec.color.cast<float>();
    object_parts_.push_back(instance);
  }
  const std::optional<ObjectPart> part =
      region == CameraRegion::kTaskPart ? CalcCameraRegionPart(object, task.name) : std::nullopt;
  const physics::Cavity& cavity = object.geometry.cavity;
  if (part) {
    // the part's own shape, a little larger: its silhouette where nothing nearer hides it
    const Eigen::Vector3d size =
        2 * part->half_size + Eigen::Vector3d::Constant(2 * kRegionMarginM);
    rendering::MeshInstance marker;
    marker.mesh = renderer.AddMesh(part->kind == ObjectPart::Kind::kCylinder
                                       ? rendering::MakeCylinderMesh(0.5 * size.x(), size.z())
                                       : rendering::MakeBoxMesh(size));
    marker.X_WM = part->X_OP;
    marker.label = ToLabel(PartLabel::kActionRegion);
    marker.in_color = false;
    object_parts_.push_back(marker);
  } else if (!cavity.empty()) {
    const Eigen::AlignedBox3d& b = cavity.bounds();
    const double radius = 0.25 * (b.sizes().x() + b.sizes().y());
    rendering::MeshInstance cap;
    cap.mesh = renderer.AddMesh(rendering::MakeCylinderMesh(radius, 1e-3));
    cap.X_WM.translation() << b.center().x(), b.center().y(), cavity.rim_z() - 1e-3;
    cap.label = ToLabel(PartLabel::kActionRegion);
    cap.in_color = false;
    object_parts_.push_back(cap);
  }
  if (!outputs_.frames_dir.empty()) EnsureDirectory(outputs_.frames_dir);
  if (!outputs_.video_path.empty()) {
    video_ = std::make_unique<rendering::VideoWriter>(outputs_.video_path, camera_.width,
                                                      camera_.height, task.frame_rate);
  }
}

RolloutCamera::~RolloutCamera() = default;

std::vector<float> RolloutCamera::CalcOccupancy(const rendering::MaskImage& mask) {
  constexpr int kCells = kOccupancyRows * kOccupancyColumns;
  // each cell is a block of whole rows and columns: [row_start_[r], row_start_[r + 1]) ×
  // [column_start_[c], column_start_[c + 1]); pixel (u, v) is in row v·R/H and column u·C/W
  if (cell_width_ != mask.width || cell_height_ != mask.height) {
    auto starts = [](int cells, int size) {
      std::vector<int> start(cells + 1, size);
      for (int i = size - 1; i >= 0; --i) start[i * cells / size] = i;
      for (int k = cells - 1; k >= 0; --k) start[k] = std::min(start[k], start[k + 1]);  // empty
      return start;
    };
    column_start_ = starts(kOccupancyColumns, mask.width);
    row_start_ = starts(kOccupancyRows, mask.height);
    cell_width_ = mask.width;
    cell_height_ = mask.height;
  }
  std::array<int, kCells> covered{};
  for (int r = 0; r < kOccupancyRows; ++r) {
    for (int v = row_start_[r]; v < row_start_[r + 1]; ++v) {
      const std::uint8_t* line = mask.data.data() + static_cast<size_t>(v) * mask.width;
      for (int c = 0; c < kOccupancyColumns; ++c) {
        int count = 0;
        for (int u = column_start_[c]; u < column_start_[c + 1]; ++u) count += line[u] != 0;
        covered[r * kOccupancyColumns + c] += count;
      }
    }
  }
  std::vector<float> cells(kCells, 0.0f);
  for (int r = 0; r < kOccupancyRows; ++r) {
    for (int c = 0; c < kOccupancyColumns; ++c) {
      const int pixels =
          (row_start_[r + 1] - row_start_[r]) * (column_start_[c + 1] - column_start_[c]);
      const int k = r * kOccupancyColumns + c;
      if (pixels) cells[k] = static_cast<float>(covered[k]) / static_cast<float>(pixels);
    }
  }
  return cells;
}

void RolloutCamera::Observe(const SceneState& state) {
  rendering::Renderer& renderer = view_->renderer();
  rendering::SceneSnapshot snapshot = snapshot_;
  for (rendering::MeshInstance part : object_parts_) {
    part.X_WM = state.frame->X_WO * part.X_WM;
    snapshot.meshes.push_back(part);
  }
  if (state.has_gripper) {
    const physics::GripperGeometry& g = state.gripper;
    if (!gripper_uploaded_) {
      palm_ = renderer.AddMesh(rendering::MakeBoxMesh(2 * g.palm_half_extents));
      pad_ = renderer.AddMesh(rendering::MakeBoxMesh(2 * g.pad_half_extents));
      gripper_uploaded_ = true;
    }
    rendering::MeshInstance palm;
    palm.mesh = palm_;
    palm.X_WM = g.X_W_palm;
    palm.label = ToLabel(PartLabel::kGripper);
    palm.color = Eigen::Vector3f(0.3f, 0.3f, 0.32f);
    snapshot.meshes.push_back(palm);
    for (const Pose& X_W_pad : g.X_W_pad) {
      rendering::MeshInstance pad = palm;
      pad.mesh = pad_;
      pad.X_WM = X_W_pad;
      snapshot.meshes.push_back(pad);
    }
  }
  if (outputs_.liquid_fate_colors.empty() || state.fates == nullptr) {
    rendering::ParticleSet liquid;
    liquid.positions_W = *state.particles;
    liquid.radius = liquid_radius_;
    liquid.color = liquid_color_;
    snapshot.particles.push_back(std::move(liquid));
  } else {
    // one set per fate, each in its colour
    std::vector<rendering::ParticleSet> by_fate(outputs_.liquid_fate_colors.size());
    for (size_t k = 0; k < by_fate.size(); ++k) {
      by_fate[k].radius = liquid_radius_;
      by_fate[k].color = outputs_.liquid_fate_colors[k];
    }
    for (size_t i = 0; i < state.particles->size(); ++i) {
      const size_t fate = static_cast<size_t>((*state.fates)[i]);
      by_fate[std::min(fate, by_fate.size() - 1)].positions_W.push_back((*state.particles)[i]);
    }
    for (auto& set : by_fate) {
      if (!set.positions_W.empty()) snapshot.particles.push_back(std::move(set));
    }
  }
  const bool wants_pictures =
      !outputs_.frames_dir.empty() || video_ || !outputs_.contact_sheet_path.empty();
  const rendering::ActionRegionState& region =
      view_->Observe(camera_, snapshot, wants_pictures || outputs_.all_images, depth_gap_);
  states_.push_back(region);
  times_.push_back(state.frame->t);
  occupancy_.push_back(CalcOccupancy(view_->mask()));
  if (!wants_pictures) return;
  const RgbImage overlay = rendering::DrawLegend(
      rendering::DrawOverlay(view_->frame().rgb, &view_->mask(), state.frame->t), outputs_.legend);
  if (!outputs_.frames_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%04zu.png", states_.size() - 1);
    rendering::WritePng(outputs_.frames_dir + name, overlay);
  }
  if (video_) video_->AddFrame(overlay);
  if (!outputs_.contact_sheet_path.empty()) sheet_frames_.push_back(overlay);
}

void RolloutCamera::Finish() {
  if (video_) video_->Close();
  if (!outputs_.contact_sheet_path.empty() && !sheet_frames_.empty()) {
    // evenly spaced frames, first and last included
    const int wanted =
        std::max(1, std::min<int>(outputs_.contact_sheet_frames, sheet_frames_.size()));
    std::vector<RgbImage> picked;
    for (int i = 0; i < wanted; ++i) {
      const size_t index = wanted == 1 ? 0 : i * (sheet_frames_.size() - 1) / (wanted - 1);
      picked.push_back(sheet_frames_[index]);
    }
    rendering::WritePng(outputs_.contact_sheet_path,
                        rendering::MakeContactSheet(picked, outputs_.contact_sheet_columns));
  }
}

}  // namespace sagat::scenarios
