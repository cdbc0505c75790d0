// `sagat task run`: executes a task from one grasp with the task's DMP policy and prints the
// ground-truth verdict with its reasons.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/dmp/policy_io.h"
#include "sagat/physics/liquid.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/success.h"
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

struct TaskRunArgs {
  std::string task, object, grasp, policy, out, success_out;
  uint64_t seed = 1;
  TaskOverrides overrides;
  bool camera = false;
  std::string region = "opening";
  bool depth_gap = false;
  std::string policy_frame, arm;
};

void PrintRun(const scenarios::TaskRun& run, const dmp::DmpPolicy& policy,
              const std::string& policy_source) {
  const scenarios::RolloutRecord& r = run.record;
  std::printf("sagat task run: %s, %s, grasp %s, seed %llu\n", scenarios::TaskKindName(r.task.kind),
              r.object_name.c_str(), r.grasp.id.c_str(), static_cast<unsigned long long>(r.seed));
  std::printf("  policy        %s DMP (%d basis) from %s, %.2f s\n",
              dmp::DmpKindName(policy.kind()), policy.num_basis(), policy_source.c_str(),
              run.duration);
  if (r.status == scenarios::RolloutStatus::kIntegratorFailed) {
    std::printf("  policy failed %s\n", r.message.c_str());
  } else if (r.frames.empty()) {
    std::printf("  status        %s: %s (nothing simulated)\n", scenarios::StatusName(r.status),
                r.message.c_str());
  } else {
    const auto& f = r.final_frame();
    std::printf("  status        %s%s%s\n", scenarios::StatusName(r.status),
                r.message.empty() ? "" : ": ", r.message.c_str());
    std::printf(
        "  liquid (%d)   in source %d | in target %d | table %d | floor %d | in flight %d\n",
        r.num_particles, AtFate(f.fates, Fate::kInSource), AtFate(f.fates, Fate::kInTarget),
        AtFate(f.fates, Fate::kSpilledTable), AtFate(f.fates, Fate::kSpilledFloor),
        AtFate(f.fates, Fate::kInFlight));
    std::printf("  time          %.2f s wall for %.2f s simulated\n", r.timing.total, f.t);
  }
  std::printf("  verdict       %s\n", run.success.success ? "SUCCESS" : "FAILURE");
  for (const scenarios::CriterionResult& c : run.success.criteria) {
    std::printf("    %-4s %s\n", c.passed ? "ok" : "FAIL", c.text.c_str());
  }
}

void Run(const TaskRunArgs& a) {
  const std::string catalogue = ScenariosDir();
  scenarios::TaskSpec task = scenarios::ResolveTask(a.task, catalogue + "/tasks");
  ApplyGripOverrides(a.overrides, &task);
  const std::string object_file =
      a.object.empty() ? task.policy.object
                       : scenarios::ResolveObjectFile(a.object, catalogue + "/objects");
  if (object_file.empty())
    ThrowInputError("", "--object", "the task names no training object; give one");
  const std::string grasp_file = a.grasp.empty() ? task.policy.grasp : a.grasp;
  if (grasp_file.empty())
    ThrowInputError("", "--grasp", "the task names no demonstrated grasp; give one");
  const auto object = scenarios::LoadObject(object_file);
  task = scenarios::WithFill(*object, task, {a.overrides.particles, 0});
  const scenarios::GraspCandidate grasp = scenarios::LoadGraspFile(grasp_file);
  if (!a.policy_frame.empty()) {
    if (a.policy_frame != "object" && a.policy_frame != "hand") {
      ThrowInputError("", "--policy-frame",
                      "expected 'object' or 'hand', got '" + a.policy_frame + "'");
    }
    task.policy.frame = a.policy_frame == "object" ? scenarios::PolicyFrame::kObject
                                                   : scenarios::PolicyFrame::kHand;
  }
  if (!a.arm.empty()) task.arm_file = a.arm == "none" ? "" : a.arm;
  const dmp::DmpPolicy policy =
      a.policy.empty() ? scenarios::FitTaskPolicy(task) : dmp::LoadPolicy(a.policy);
  scenarios::RolloutOptions options;
  std::unique_ptr<rendering::CameraView> view;
  options.camera_region = scenarios::ParseCameraRegion(a.region, "--region");
  options.camera_depth_gap = a.depth_gap;
  if (a.camera) {
    options.camera = task.camera;
    view = std::make_unique<rendering::CameraView>();
    options.camera_view = view.get();
  }
  CreateOutputFolders({a.out, a.success_out});
  const scenarios::TaskRun run = scenarios::RunTask(*object, task, policy, grasp, a.seed, options);
  // a failed integration planned no motion: there is no rollout to record
  const bool has_record = run.record.status != scenarios::RolloutStatus::kIntegratorFailed;
  if (!a.out.empty() && has_record) scenarios::WriteRecord(a.out, run.record);
  if (!a.success_out.empty())
    WriteFileAtomically(a.success_out, scenarios::SuccessToJson(run.success) + "\n");
  PrintRun(run, policy, a.policy.empty() ? task.policy.demo : a.policy);
  if (!a.out.empty() && has_record) std::printf("  record        %s\n", a.out.c_str());
  if (!run.success.success) SetExitCode(kExitFailure);
}

}  // namespace

void AddTaskCommand(CLI::App* app) {
  CLI::App* task = app->add_subcommand("task", "Run a task (pour, shake, handover) and judge it");
  task->require_subcommand(1);
  auto args = std::make_shared<TaskRunArgs>();
  CLI::App* cmd = task->add_subcommand(
      "run",
      "Execute the task's DMP policy from a grasp in the physics and print the ground truth");
  cmd->add_option("--task", args->task,
                  "task: pour, shake, handover (scenarios/tasks/) or a task file (YAML)")
      ->required();
  cmd->add_option("--object", args->object,
                  "object: a catalogue name (e.g. travel_mug) or an object file (YAML); default: "
                  "the task's training object");
  cmd->add_option("--grasp", args->grasp, "grasp file (YAML/JSON); default: the demonstrated grasp")
      ->check(CLI::ExistingFile);
  cmd->add_option("--policy", args->policy,
                  "policy file (JSON, sagat dmp fit); default: fit the task's demonstration")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", args->seed, "seed of the rollout")->capture_default_str();
  AddTaskOverrideOptions(cmd, &args->overrides);
  cmd->add_option("--policy-frame", args->policy_frame,
                  "object (the demonstrated object motion through the grasp) or hand (the taught "
                  "hand path); default: the task's");
  cmd->add_option("--arm", args->arm,
                  "arm file (YAML) that must reach the hand path, or none; default: the task's");
  cmd->add_flag("--camera", args->camera,
                "render the task's camera at every frame into the record");
  cmd->add_option("--region", args->region,
                  "with --camera, what it segments as the action region: opening or task_part "
                  "(the task's part, as a library learnt with --region task_part sees it)")
      ->capture_default_str();
  cmd->add_flag("--depth-gap", args->depth_gap,
                "with --camera, also render the depth and record each frame's 3-D gap between "
                "the action region and the gripper (action_region.gripper_gap_m), as a library "
                "learnt with --clearance-measure depth sees it");
  cmd->add_option("--out", args->out, "write the rollout record (JSON)");
  cmd->add_option("--success", args->success_out, "write the verdict (JSON)");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
