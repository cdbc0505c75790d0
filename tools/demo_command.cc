// `sagat demo`: writes a synthetic kinaesthetic demonstration of a task as a trajectory CSV.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/scenarios/demonstration.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/task.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct DemoArgs {
  std::string task_name = "pour", task_file, grasp_file, out;
  double rate = 100;
  uint64_t seed = 1;
};

void Run(const DemoArgs& a) {
  const scenarios::TaskSpec task =
      a.task_file.empty() ? scenarios::DefaultPourTask() : scenarios::LoadTaskSpec(a.task_file);
  const scenarios::GraspCandidate grasp = scenarios::LoadGraspFile(a.grasp_file);
  CreateOutputFolders({a.out});
  const Pose X_WE0 = task.X_WO * grasp.X_OG;
  const scenarios::TaskKind kind = scenarios::ParseTaskKind(a.task_name, "--task");
  if (!a.task_file.empty() && task.kind != kind) {
    ThrowInputError(a.task_file, "task",
                    std::string("is '") + scenarios::TaskKindName(task.kind) +
                        "', not the requested '" + a.task_name + "'");
  }
  if (kind != scenarios::TaskKind::kPour && a.task_file.empty()) {
    ThrowInputError("", "--task-file",
                    "the " + a.task_name + " needs its task file (e.g. scenarios/tasks/" +
                        a.task_name + ".yaml)");
  }
  std::vector<scenarios::Waypoint> waypoints;
  switch (kind) {
    case scenarios::TaskKind::kPour:
      waypoints = scenarios::PourWaypoints(X_WE0);
      break;
    case scenarios::TaskKind::kShake:
      // the shake the task's success criterion expects (its amplitude and axis)
      waypoints = scenarios::ShakeWaypoints(
          X_WE0, scenarios::CalcTaskGoal(task, X_WE0).translation().z() - X_WE0.translation().z(),
          task.shake.demo_amplitude, 0.5, 5, task.shake.axis);
      break;
    case scenarios::TaskKind::kHandover:
      waypoints = scenarios::HandoverWaypoints(X_WE0, scenarios::CalcTaskGoal(task, X_WE0));
      break;
  }
  const PoseTrajectory demo = scenarios::MakeDemonstration(waypoints, a.rate, {}, a.seed);
  WriteTrajectoryCsv(a.out, demo);
  std::printf(
      "sagat demo: %s from grasp %s, %zu samples over %.2f s at %.0f Hz (synthetic) -> %s\n",
      a.task_name.c_str(), grasp.id.c_str(), demo.size(), demo.duration(), a.rate, a.out.c_str());
}

}  // namespace

void AddDemoCommand(CLI::App* app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd =
      app->add_subcommand("demo", "Write a synthetic kinaesthetic demonstration (trajectory CSV)");
  cmd->add_option("--task", args->task_name, "task: pour, shake or handover")
      ->capture_default_str();
  cmd->add_option("--task-file", args->task_file,
                  "task set-up file (YAML); default: the built-in pour")
      ->check(CLI::ExistingFile);
  cmd->add_option("--grasp", args->grasp_file, "the grasp the demonstrator used (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--rate", args->rate, "samples per second")
      ->check(kPositive)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed of the tremor")->capture_default_str();
  cmd->add_option("--out", args->out, "trajectory CSV")->required();
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
