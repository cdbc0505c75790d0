// `sagat render`: draws one snapshot (a render scene file) to one PNG with three panels,
// colour | labels | depth, and prints the action region's state and the label shares.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sagat/common/error.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/rendering/media.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/scenarios/camera_file.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/render_scene_file.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct RenderArgs {
  std::string record;  // rollout record
  double time = 0;     // s, the record's frame to draw
  std::string scene;   // render scene file
  std::string camera;  // camera file; overrides the scene's camera
  std::string out;     // output PNG
};

// Renders `snapshot`, writes the panels to `out` and prints what the camera saw. Shared by
// every source of a snapshot (a scene file now; a rollout record at a time later).
void WritePanels(const rendering::Camera& camera, const rendering::RenderedFrame& frame,
                 const std::string& out) {
  rendering::MaskImage mask;
  rendering::LabelSegmenter().Segment(frame, &mask);
  rendering::ActionRegionState state = rendering::CalcActionRegionState(mask);
  state.gripper_gap_px = rendering::CalcGapToLabel(
      mask, state, frame.labels, rendering::ToLabel(rendering::PartLabel::kGripper));
  state.gripper_gap_m =
      rendering::CalcDepthGapToLabel(camera, mask, state, frame.labels, frame.depth,
                                     rendering::ToLabel(rendering::PartLabel::kGripper));
  const RgbImage panels = rendering::MakeRenderPanels(frame);
  rendering::WritePng(out, panels);

  std::printf("sagat render: wrote %s (%d x %d px: colour | labels | depth), camera %d x %d\n",
              out.c_str(), panels.width, panels.height, camera.width, camera.height);
  if (state.visible) {
    std::printf(
        "action region: visible, %.0f px (%.2f %% of the image), centroid (%.1f, %.1f) px, "
        "orientation %.1f deg, box x %d-%d y %d-%d\n",
        state.area_px, 100 * state.area_fraction, state.centroid_px.x(), state.centroid_px.y(),
        state.orientation_rad * 180 / M_PI, state.bounding_box.x,
        state.bounding_box.x + state.bounding_box.width - 1, state.bounding_box.y,
        state.bounding_box.y + state.bounding_box.height - 1);
    if (std::isfinite(state.gripper_gap_px))
      std::printf("gap to the gripper: %.1f px%s\n", state.gripper_gap_px,
                  state.gripper_gap_px >= rendering::kGapWindowPx ? " or more" : "");
    if (std::isfinite(state.gripper_gap_m))
      std::printf("3-D gap to the gripper (depth): %.1f mm%s\n", 1e3 * state.gripper_gap_m,
                  state.gripper_gap_m >= rendering::kDepthGapFarM ? " or more" : "");
  } else {
    std::printf("action region: not visible\n");
  }
  // the share of each label, in label order
  std::map<rendering::Label, size_t> counts;
  for (rendering::Label label : frame.labels.data) ++counts[label];
  std::printf("labels:");
  for (const auto& [label, count] : counts) {
    std::printf(" %s %.1f %%", rendering::LabelName(label).c_str(),
                100.0 * count / frame.labels.num_pixels());
  }
  std::printf("\n");
}

void RenderToPng(const rendering::Camera& camera, const rendering::SceneSnapshot& snapshot,
                 rendering::Renderer* renderer, const std::string& out) {
  rendering::RenderedFrame frame;
  renderer->Render(camera, snapshot, &frame);
  WritePanels(camera, frame, out);
}

// A rollout record's frame, drawn as the rollout's camera saw it.
void RenderRecord(const RenderArgs& args) {
  const scenarios::RecordedFrame f = scenarios::ReadRecordFrame(args.record, args.time);
  std::optional<rendering::Camera> camera;
  if (!args.camera.empty()) camera = scenarios::ReadCameraFile(args.camera);
  rendering::CameraView view;
  const rendering::Camera used = scenarios::DrawRecordedFrame(f, camera, &view);
  std::printf(
      "sagat render: %s at t = %.3f s (frame %d)%s\n", args.record.c_str(), f.t, f.index,
      f.particles.empty() ? "; no liquid in the record (rollout --record-particles keeps it)" : "");
  WritePanels(used, view.frame(), args.out);
}

void RunRender(const RenderArgs& args) {
  CreateOutputFolders({args.out});
  if (!args.record.empty()) return RenderRecord(args);
  if (args.scene.empty()) ThrowInputError("", "--scene", "give a render scene file or --record");
  const scenarios::RenderScene scene = scenarios::ReadRenderSceneFile(args.scene);
  const rendering::Camera camera = !args.camera.empty() ? scenarios::ReadCameraFile(args.camera)
                                   : scene.camera       ? *scene.camera
                                                        : rendering::Camera{};
  rendering::Renderer renderer;
  const rendering::SceneSnapshot snapshot = scenarios::UploadRenderScene(scene, &renderer);
  RenderToPng(camera, snapshot, &renderer, args.out);
}

}  // namespace

void AddRenderCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "render", "Draw one scene snapshot to a PNG: colour | labels | depth side by side");
  // shared with the callback, which runs after this function has returned
  auto args = std::make_shared<RenderArgs>();
  auto* scene = command->add_option("--scene", args->scene, "render scene file (YAML)");
  auto* record =
      command->add_option("--record", args->record, "a rollout record (JSON) instead of a scene")
          ->check(CLI::ExistingFile);
  scene->excludes(record);
  command
      ->add_option("--time", args->time, "with --record: the time to draw (s; the nearest frame)")
      ->check(kNonNegative);
  command->add_option("--camera", args->camera,
                      "camera file (YAML); default: the scene's camera, else the default head "
                      "camera");
  command->add_option("--out", args->out, "output PNG with the three panels")->required();
  command->callback([args] { RunRender(*args); });
}

}  // namespace sagat::tools
