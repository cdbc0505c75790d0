// `sagat dmp fit` and `sagat dmp run`: fit a DMP policy to a demonstration CSV, and roll a
// policy out into a trajectory CSV. Parsing and printing only; the work is in dmp/.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "sagat/dmp/policy_io.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct FitArgs {
  std::string demo;
  std::string out;
  int basis = dmp::FitOptions{}.num_basis;
  bool rhythmic = false;
  double period = 0;
};

struct RunArgs {
  std::string policy;
  std::string out;
  std::string start;
  std::string goal;
  std::string goal_offset;
  double duration = 0;
  double rate = 240;
  std::string integrator = "cvode";
  double amplitude = 1;
  double frequency = 1;
};

void RunFit(const FitArgs& args) {
  dmp::FitOptions options;
  options.num_basis = args.basis;
  options.period = args.period;
  const dmp::DmpKind kind = args.rhythmic ? dmp::DmpKind::kRhythmic : dmp::DmpKind::kDiscrete;
  CreateOutputFolders({args.out});
  const dmp::DmpPolicy policy = dmp::FitDmpFromCsv(args.demo, kind, options);
  const PoseTrajectory demo = ReadTrajectoryCsv(args.demo);
  const dmp::ReproductionError e = dmp::CalcReproductionError(policy, demo);
  dmp::SavePolicy(args.out, policy);
  std::printf("fitted a %s DMP with %d basis functions to %s (%d samples, %.6g s",
              DmpKindName(kind), policy.num_basis(), args.demo.c_str(), e.num_samples,
              demo.duration());
  if (args.rhythmic) std::printf(", period %.6g s", policy.demo_time_scale());
  std::printf(")\n");
  std::printf(
      "reproduction error: position RMS %.4f mm (%.4f %% of the %.1f mm path), max %.4f mm; "
      "orientation RMS %.4f deg, max %.4f deg\n",
      1e3 * e.position_rms, e.position_rms_percent, 1e3 * e.path_length, 1e3 * e.position_max,
      e.orientation_rms * kRadToDeg, e.orientation_max * kRadToDeg);
  std::printf("final pose error: position %.4f mm, orientation %.4f deg%s\n",
              1e3 * e.final_position_error, e.final_orientation_error * kRadToDeg,
              args.rhythmic ? " (after 3 periods of settling)" : "");
  std::printf("wrote %s\n", args.out.c_str());
}

void RunRun(const RunArgs& args) {
  const dmp::DmpPolicy policy = dmp::LoadPolicy(args.policy);
  CreateOutputFolders({args.out});
  const Pose X_start = args.start.empty() ? policy.start_pose() : ParsePose(args.start, "--start");
  Pose X_goal =
      args.goal.empty() ? dmp::DefaultGoal(policy, X_start) : ParsePose(args.goal, "--goal");
  if (!args.goal_offset.empty()) {
    X_goal = dmp::ApplyOffset(X_goal, ParsePose(args.goal_offset, "--goal-offset"));
  }
  dmp::GenerateOptions options;
  options.duration = args.duration;
  options.rate = args.rate;
  options.amplitude_scale = args.amplitude;
  options.frequency_scale = args.frequency;
  options.integrator = args.integrator == "rk4" ? dmp::Integrator::kRk4 : dmp::Integrator::kCvode;
  const dmp::DmpRollout rollout = dmp::GenerateRollout(policy, X_start, X_goal, options);
  if (!rollout.ok()) {
    std::fprintf(stderr, "sagat: error: the integration failed: %s (nothing written)\n",
                 rollout.message.c_str());
    SetExitCode(kExitFailure);
    return;
  }
  WriteTrajectoryCsv(args.out, rollout.trajectory);
  const bool discrete = policy.kind() == dmp::DmpKind::kDiscrete;
  std::printf("ran a %s DMP for %.6g s at %.6g Hz with %s: %zu poses, %ld steps\n",
              DmpKindName(policy.kind()), rollout.duration, args.rate,
              args.integrator == "rk4" ? "RK4" : "CVODE", rollout.trajectory.size(),
              rollout.num_steps);
  const Pose& X_end = rollout.trajectory.poses().back();
  const double position_error = (X_end.translation() - X_goal.translation()).norm();
  const double angle_error =
      AngleBetween(Eigen::Quaterniond(X_end.rotation()), Eigen::Quaterniond(X_goal.rotation()));
  std::printf("final %s: position %.4f mm, orientation %.4f deg\n",
              discrete ? "goal error" : "distance to the anchor (it oscillates about it)",
              1e3 * position_error, angle_error * kRadToDeg);
  std::printf("wrote %s\n", args.out.c_str());
}

}  // namespace

void AddDmpCommand(CLI::App* app) {
  CLI::App* dmp =
      app->add_subcommand("dmp", "Task policies: fit DMPs to a demonstration, run them");
  dmp->require_subcommand(1);

  // shared_ptr: the callbacks outlive this function and CLI11 copies them
  auto fit_args = std::make_shared<FitArgs>();
  CLI::App* fit = dmp->add_subcommand(
      "fit",
      "Fit a DMP to a demonstration CSV (t,x,y,z,qx,qy,qz,qw) and print how well it "
      "reproduces it");
  fit->add_option("--demo", fit_args->demo, "demonstration CSV")->required();
  fit->add_option("--basis", fit_args->basis, "number of basis functions per dimension")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  fit->add_flag("--rhythmic", fit_args->rhythmic,
                "fit a rhythmic (periodic) DMP instead of a discrete one");
  fit->add_option("--period", fit_args->period,
                  "rhythmic: the period in s (default: estimated from the demonstration)")
      ->check(kPositive)
      ->check(CLI::PositiveNumber);
  fit->add_option("--out", fit_args->out, "policy JSON to write")->required();
  fit->callback([fit_args] { RunFit(*fit_args); });

  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = dmp->add_subcommand(
      "run", "Roll a policy out into a trajectory CSV and print the final goal error");
  run->add_option("--policy", run_args->policy, "policy JSON from `sagat dmp fit`")->required();
  run->add_option("--start", run_args->start,
                  "start pose \"x y z qx qy qz qw\" (default: the demonstration's)");
  CLI::Option* goal = run->add_option(
      "--goal", run_args->goal,
      "goal (rhythmic: anchor) pose \"x y z qx qy qz qw\" (default: the start moved as in the "
      "demonstration)");
  CLI::Option* offset = run->add_option(
      "--goal-offset", run_args->goal_offset,
      "offset \"x y z qx qy qz qw\" applied to the default goal (position added, rotation "
      "premultiplied, in the world frame)");
  goal->excludes(offset);
  run->add_option("--duration", run_args->duration,
                  "discrete: duration τ in s; rhythmic: run length in s (default: the "
                  "demonstration's)")
      ->check(kPositive)
      ->check(CLI::NonNegativeNumber);
  run->add_option("--rate", run_args->rate, "output rate in Hz")
      ->check(kPositive)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--integrator", run_args->integrator, "cvode (error-controlled) or rk4")
      ->capture_default_str()
      ->check(CLI::IsMember({"cvode", "rk4"}));
  run->add_option("--amplitude", run_args->amplitude, "forcing amplitude scale")
      ->check(kNonNegative)
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  run->add_option("--frequency", run_args->frequency, "rhythmic: frequency scale")
      ->check(kPositive)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--out", run_args->out, "trajectory CSV to write")->required();
  run->callback([run_args] { RunRun(*run_args); });
}

}  // namespace sagat::tools
