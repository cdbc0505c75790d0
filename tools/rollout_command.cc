// `sagat rollout`: one grasp executing a trajectory, reported as a JSON record.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/physics/liquid.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/camera_file.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/task.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"
#include "sagat/tools/task_overrides.h"

namespace sagat::tools {
namespace {

using Fate = physics::ParticleFate;
using physics::AtFate;

struct RolloutArgs {
  std::string object, grasp_file, grasp_pose, trajectory, task, out, frame = "world";
  uint64_t seed = 1;
  TaskOverrides overrides;
  double width = 0;
  bool record_particles = false;
  bool no_camera = false;
  std::string camera, frames, video, contact_sheet;
};

void PrintSummary(const scenarios::RolloutRecord& r, const std::string& out) {
  std::printf("sagat rollout: %s, grasp %s, seed %llu\n", r.object_name.c_str(), r.grasp.id.c_str(),
              static_cast<unsigned long long>(r.seed));
  std::printf("  status        %s%s%s\n", scenarios::StatusName(r.status),
              r.message.empty() ? "" : ": ", r.message.c_str());
  if (r.frames.empty()) {  // e.g. a grasp too wide for the gripper: nothing was simulated
    std::printf("  record        %s (nothing simulated)\n", out.c_str());
    return;
  }
  const auto& f = r.final_frame();
  std::printf("  liquid (%d)   in source %d | in target %d | table %d | floor %d | in flight %d\n",
              r.num_particles, AtFate(f.fates, Fate::kInSource), AtFate(f.fates, Fate::kInTarget),
              AtFate(f.fates, Fate::kSpilledTable), AtFate(f.fates, Fate::kSpilledFloor),
              AtFate(f.fates, Fate::kInFlight));
  std::printf("  in hand       moved %.1f mm, turned %.1f deg (slip %.1f mm, %.1f deg)\n",
              1e3 * f.in_hand_offset, f.in_hand_angle * 180 / M_PI, 1e3 * f.slip_distance,
              f.slip_angle * 180 / M_PI);
  std::printf("  time          %.2f s wall for %.2f s simulated (%d steps; task %.2f ms/step)\n",
              r.timing.total, f.t, r.timing.steps,
              r.timing.task_steps ? 1e3 * r.timing.task / r.timing.task_steps : 0.0);
  if (r.has_camera) {
    int visible = 0;
    for (const auto& a : r.action_region) visible += a.visible ? 1 : 0;
    std::printf("  camera        %zu frames at %.0f Hz, action region visible in %d\n",
                r.action_region.size(), r.task.frame_rate, visible);
  }
  std::printf("  record        %s\n", out.c_str());
}

void Run(const RolloutArgs& a) {
  const std::string catalogue = ScenariosDir();
  const auto object =
      scenarios::LoadObject(scenarios::ResolveObjectFile(a.object, catalogue + "/objects"));
  scenarios::TaskSpec task = a.task.empty() ? scenarios::DefaultPourTask()
                                            : scenarios::ResolveTask(a.task, catalogue + "/tasks");
  task = scenarios::WithFill(*object, task, {a.overrides.particles, 0});
  ApplyGripOverrides(a.overrides, &task);
  scenarios::GraspCandidate grasp;
  if (!a.grasp_file.empty()) {
    grasp = scenarios::LoadGraspFile(a.grasp_file);
  } else {
    grasp.id = "grasp_pose";
    grasp.X_OG = ParsePose(a.grasp_pose, "--grasp-pose");
  }
  if (a.width > 0) grasp.width = a.width;
  const PoseTrajectory trajectory = ReadTrajectoryCsv(a.trajectory);
  const scenarios::TrajectoryFrame frame = scenarios::ParseTrajectoryFrame(a.frame);
  scenarios::RolloutOptions options;
  options.record_particles = a.record_particles;
  std::unique_ptr<rendering::CameraView> view;
  if (!a.no_camera) {
    options.camera = a.camera.empty() ? task.camera : scenarios::ReadCameraFile(a.camera);
    view = std::make_unique<rendering::CameraView>();
    options.camera_view = view.get();
    options.camera_outputs.frames_dir = a.frames;
    options.camera_outputs.video_path = a.video;
    options.camera_outputs.contact_sheet_path = a.contact_sheet;
  } else if (!a.frames.empty() || !a.video.empty() || !a.contact_sheet.empty()) {
    ThrowInputError("", "--no-camera",
                    "cannot write frames, a video or a contact sheet without the camera");
  }
  CreateOutputFolders({a.out, a.video, a.contact_sheet});
  CreateOutputFolderTrees({a.frames});
  const scenarios::RolloutRecord record =
      scenarios::RunRollout(*object, task, grasp, trajectory, frame, a.seed, options);
  scenarios::WriteRecord(a.out, record);
  PrintSummary(record, a.out);
  if (scenarios::IsFailure(record.status)) SetExitCode(kExitFailure);
}

}  // namespace

void AddRolloutCommand(CLI::App* app) {
  auto args = std::make_shared<RolloutArgs>();
  CLI::App* cmd = app->add_subcommand(
      "rollout", "Execute a trajectory from one grasp in the physics and write a JSON record");
  cmd->add_option("--object", args->object,
                  "object: a catalogue name (e.g. blue_mug) or an object file (YAML)")
      ->required();
  auto* grasp = cmd->add_option("--grasp", args->grasp_file,
                                "grasp file (YAML/JSON: position, orientation, width)")
                    ->check(CLI::ExistingFile);
  auto* pose = cmd->add_option("--grasp-pose", args->grasp_pose,
                               "grasp pose X_OG as \"x y z qx qy qz qw\" (object frame)");
  grasp->excludes(pose);
  pose->excludes(grasp);
  cmd->add_option("--trajectory", args->trajectory,
                  "end-effector trajectory CSV t,x,y,z,qx,qy,qz,qw")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--trajectory-frame", args->frame,
                  "world: poses as written, blended in from the grasp; relative: displacements "
                  "applied to the grasp pose")
      ->capture_default_str();
  cmd->add_option("--task", args->task,
                  "task: pour, shake, handover (scenarios/tasks/) or a task file (YAML); default: "
                  "the built-in pour");
  cmd->add_option("--seed", args->seed, "seed of the scene: the liquid's spawn jitter")
      ->capture_default_str();
  AddTaskOverrideOptions(cmd, &args->overrides);
  cmd->add_option("--width", args->width, "opening before closing (m, overrides the grasp)")
      ->check(kPositive);
  cmd->add_flag("--record-particles", args->record_particles,
                "store every particle position at every frame");
  cmd->add_option("--camera", args->camera, "camera file (YAML); default: the task's head camera")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", args->frames, "write every camera frame as PNG into this folder");
  cmd->add_option("--video", args->video, "write an MP4 video of the camera view");
  cmd->add_option("--contact-sheet", args->contact_sheet,
                  "write 12 evenly spaced frames as one PNG");
  cmd->add_flag("--no-camera", args->no_camera,
                "physics only: no rendering, no action-region states");
  cmd->add_option("--out", args->out, "record file (JSON)")->required();
  cmd->callback([args] {
    if (args->grasp_file.empty() && args->grasp_pose.empty()) {
      throw CLI::RequiredError("--grasp or --grasp-pose");
    }
    Run(*args);
  });
}

}  // namespace sagat::tools
