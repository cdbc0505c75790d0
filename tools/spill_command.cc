// `sagat spill`: how much a pour poured, spilled and where, when it started and stopped, from
// one grasp (report JSON, plots, a fate-coloured video), across candidates (CSV and a bar
// chart) or across a parameter (CSV and a plot).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sagat/analysis/spill.h"
#include "sagat/batch/progress.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/policy_io.h"
#include "sagat/physics/liquid.h"
#include "sagat/plot/plot.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/rendering/renderer.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/tools/assessment_support.h"
#include "sagat/tools/command.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"

namespace sagat::tools {
namespace {

struct SpillArgs {
  std::string object, grasp_file, grasp_pose, candidates, task = "pour", policy, trajectory,
                                                          frame = "world", out;
  DetectorArgs detector;  // how --candidates is read
  std::vector<std::string> sweeps;
  uint64_t seed = 1;
  int threads = 0, particles = -1;
  double fill = 0;
  bool no_video = false, quiet = false;
};

std::string Ml(double ml) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f mL", ml);
  return text;
}

std::string Seconds(double t) {
  if (t < 0) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", t);
  return text;
}

void PrintReport(const analysis::SpillReport& r) {
  const analysis::LiquidVolume& v = r.volume;
  const double fill = v.fill_ml > 0 ? v.fill_ml : 1;
  std::printf("  status        %s%s%s\n", scenarios::StatusName(r.status),
              r.message.empty() ? "" : ": ", r.message.c_str());
  if (r.frames.empty()) return;
  std::printf("  fill          %s settled to %.1f cm (%.0f %% of the cavity; %.3f mL a particle)\n",
              Ml(v.fill_ml).c_str(), 100 * v.level, 100 * v.fill_ml / v.cavity_ml,
              v.ml_per_particle);
  std::printf("  poured        %s into the target (%.1f %% of the fill)\n", Ml(r.poured_ml).c_str(),
              100 * r.poured_ml / fill);
  std::printf(
      "  spilled       %s (%.1f %%; table %s, floor %s) = %.1f %% of what left the source\n",
      Ml(r.spilled_ml).c_str(), 100 * r.spilled_ml / fill, Ml(r.spilled_table_ml).c_str(),
      Ml(r.spilled_floor_ml).c_str(), 100 * r.spilled_share);
  std::printf("  elsewhere     %s still in the source, %s in flight or on a rim at the end\n",
              Ml(v.fill_ml - r.left_source_ml).c_str(), Ml(r.in_flight_ml).c_str());
  if (r.pour_start >= 0) {
    std::printf(
        "  pour          starts %s, ends %s (%.2f s; task began at %.2f s), peak outflow %.0f "
        "mL/s at %s\n",
        Seconds(r.pour_start).c_str(), Seconds(r.pour_end).c_str(), r.pour_end - r.pour_start,
        r.task_start, r.peak_outflow_ml_s, Seconds(r.peak_outflow_time).c_str());
  } else {
    std::printf("  pour          nothing left the source\n");
  }
  std::printf("  tilt          max %.0f deg\n", r.max_tilt * 180 / M_PI);
  std::printf("  rim exits     ");
  for (int s = 0; s < analysis::kNumRimSides; ++s) {
    std::printf("%s%s %d (%d spilled)", s ? " | " : "",
                analysis::RimSideName(static_cast<analysis::RimSide>(s)), r.left_by_side[s],
                r.spilled_by_side[s]);
  }
  std::printf("\n");
}

void PrintTable(const std::vector<analysis::SpillReport>& reports, const char* first_column) {
  std::printf("  %-16s %-15s %7s %9s %8s %9s %10s %9s %7s %7s %9s\n", first_column, "status",
              "success", "particles", "fill mL", "poured mL", "spilled mL", "spilled %", "start s",
              "end s", "peak mL/s");
  int successes = 0;
  for (const analysis::SpillReport& r : reports) {
    successes += r.success;
    if (r.frames.empty()) {
      std::printf("  %-16s %-15s %7s %s\n", r.label.c_str(), scenarios::StatusName(r.status), "no",
                  r.message.c_str());
      continue;
    }
    std::printf("  %-16s %-15s %7s %9d %8.1f %9.1f %10.1f %9.1f %7.2f %7.2f %9.0f\n",
                r.label.c_str(), scenarios::StatusName(r.status), r.success ? "yes" : "no",
                r.volume.particles, r.volume.fill_ml, r.poured_ml, r.spilled_ml,
                100 * physics::Spilled(r.final_fractions), r.pour_start, r.pour_end,
                r.peak_outflow_ml_s);
  }
  std::printf("  %d of %zu succeed by the task's ground truth\n", successes, reports.size());
}

std::string SummariesJson(const std::vector<analysis::SpillReport>& reports) {
  std::string text = "[\n";
  for (size_t i = 0; i < reports.size(); ++i) {
    text +=
        analysis::SpillReportToJson(reports[i], false) + (i + 1 < reports.size() ? ",\n" : "\n");
  }
  return text + "]\n";
}

void Run(const SpillArgs& a) {
  // everything that can be refused is read before anything is written
  const auto object = LoadCatalogueObject(a.object);
  scenarios::TaskSpec task = LoadCatalogueTask(a.task);
  if (a.particles > 0 && a.fill > 0)
    ThrowInputError("", "--fill", "give --fill or --particles, not both");
  task = scenarios::WithFill(*object, task, {a.particles > 0 ? a.particles : -1, a.fill});
  const analysis::LiquidVolume volume = analysis::CalcLiquidVolume(*object, task);
  std::vector<scenarios::GraspCandidate> candidates;
  scenarios::GraspCandidate grasp;
  if (!a.candidates.empty()) {
    candidates = LoadOrSampleCandidates(*object, task, a.candidates, a.detector, 0, a.seed);
  } else if (!a.grasp_file.empty()) {
    grasp = scenarios::LoadGraspFile(a.grasp_file);
  } else {
    grasp.id = "grasp_pose";
    grasp.X_OG = ParsePose(a.grasp_pose, "--grasp-pose");
  }
  std::vector<analysis::SpillSweep> sweeps;
  for (const std::string& s : a.sweeps) sweeps.push_back(analysis::ParseSpillSweep(s));
  if (!sweeps.empty() && !candidates.empty()) {
    ThrowInputError("", "--sweep", "a sweep runs one grasp; give --grasp or --grasp-pose");
  }
  analysis::SpillMotion motion;
  std::unique_ptr<dmp::DmpPolicy> policy;
  std::string motion_source;
  if (!a.trajectory.empty()) {
    motion.trajectory = ReadTrajectoryCsv(a.trajectory);
    motion.frame = scenarios::ParseTrajectoryFrame(a.frame);
    motion_source = "trajectory " + a.trajectory + " (" + a.frame + " frame)";
  } else {
    policy = std::make_unique<dmp::DmpPolicy>(a.policy.empty() ? scenarios::FitTaskPolicy(task)
                                                               : dmp::LoadPolicy(a.policy));
    motion.policy = policy.get();
    motion_source = std::string(dmp::DmpKindName(policy->kind())) + " DMP from " +
                    (a.policy.empty() ? task.policy.demo : a.policy);
  }
  rendering::ApplyRenderProcessSettings();  // before any thread or context
  EnsureDirectory(a.out);

  std::printf("sagat spill: %s, task %s, %s, seed %llu\n", object->spec.name.c_str(),
              task.name.c_str(), motion_source.c_str(), static_cast<unsigned long long>(a.seed));
  std::printf(
      "  liquid        %d particles (%.0f %% of the %d the %.0f mL cavity holds as spawned)\n",
      volume.particles, 100 * volume.fill, volume.capacity, volume.cavity_ml);
  std::fflush(stdout);
  const std::string dir = a.out + "/";

  if (!candidates.empty()) {
    batch::Progress progress(candidates.size(), 0, a.quiet ? nullptr : stderr, 10.0, "  poured");
    const auto reports = analysis::RunSpillCandidates(*object, task, candidates, motion, a.seed, {},
                                                      a.threads, [&] { progress.Add(false); });
    progress.Finish();
    WriteFileAtomically(dir + "candidates.csv", analysis::SpillTableCsv(reports));
    WriteFileAtomically(dir + "candidates.json", SummariesJson(reports));
    plot::WritePlotPng(
        dir + "candidates.png",
        analysis::MakeSpillBarPlot(reports, "Spill per candidate: " + object->spec.name), 1000,
        560);
    std::printf("  %zu candidates\n", reports.size());
    PrintTable(reports, "candidate");
    std::printf("  wrote         %scandidates.csv, candidates.json, candidates.png\n", dir.c_str());
    return;
  }

  // the one grasp, with its plots and video
  std::unique_ptr<rendering::CameraView> view;
  analysis::SpillMedia media;
  if (!a.no_video) {
    view = std::make_unique<rendering::CameraView>();
    media.view = view.get();
    media.video_path = dir + "spill.mp4";
  }
  const analysis::SpillReport report =
      analysis::RunSpill(*object, task, grasp, motion, a.seed, {}, media);
  std::printf("  grasp         %s\n", grasp.id.c_str());
  PrintReport(report);
  WriteFileAtomically(dir + "spill.json", analysis::SpillReportToJson(report) + "\n");
  std::string written = dir + "spill.json";
  if (!report.frames.empty()) {
    analysis::WriteSpillPlots(report, *object, task, a.out);
    for (const std::string& file : analysis::SpillPlotFiles()) written += ", " + file;
    if (!a.no_video) written += ", spill.mp4";
  }
  std::fflush(stdout);
  for (const analysis::SpillSweep& sweep : sweeps) {
    batch::Progress progress(sweep.values.size(), 0, a.quiet ? nullptr : stderr, 10.0, "  poured");
    const auto reports = analysis::RunSpillSweep(*object, task, grasp, motion, sweep, a.seed, {},
                                                 a.threads, [&] { progress.Add(false); });
    progress.Finish();
    const std::string name = "sweep_" + sweep.parameter;
    WriteFileAtomically(dir + name + ".csv", analysis::SpillTableCsv(reports));
    WriteFileAtomically(dir + name + ".json", SummariesJson(reports));
    plot::WritePlotPng(dir + name + ".png", analysis::MakeSweepPlot(reports, sweep), 900, 500);
    std::printf("  sweep of %s over %zu values\n", sweep.parameter.c_str(), reports.size());
    PrintTable(reports, sweep.parameter.c_str());
    written += ", " + name + ".{csv,json,png}";
  }
  std::printf("  wrote         %s\n", written.c_str());
}

}  // namespace

void AddSpillCommand(CLI::App* app) {
  auto args = std::make_shared<SpillArgs>();
  CLI::App* cmd = app->add_subcommand(
      "spill", "Pouring-spill analysis: poured and spilled volume, where and when, with plots");
  cmd->add_option("--object", args->object, "object: catalogue name or file")->required();
  auto* grasp = cmd->add_option("--grasp", args->grasp_file, "grasp file (YAML/JSON)")
                    ->check(CLI::ExistingFile);
  auto* pose = cmd->add_option("--grasp-pose", args->grasp_pose,
                               "grasp pose X_OG as \"x y z qx qy qz qw\" (object frame)");
  auto* cands = cmd->add_option("--candidates", args->candidates,
                                "candidates file (see --format): one pour per candidate")
                    ->check(CLI::ExistingFile);
  AddDetectorOptions(cmd, &args->detector, "--candidates");
  grasp->excludes(pose)->excludes(cands);
  pose->excludes(grasp)->excludes(cands);
  cands->excludes(grasp)->excludes(pose);
  cmd->add_option("--task", args->task, "task name or task file")->capture_default_str();
  auto* policy =
      cmd->add_option("--policy", args->policy,
                      "policy file (sagat dmp fit); default: fit the task's demonstration")
          ->check(CLI::ExistingFile);
  auto* trajectory =
      cmd->add_option("--trajectory", args->trajectory,
                      "end-effector trajectory CSV t,x,y,z,qx,qy,qz,qw instead of a policy")
          ->check(CLI::ExistingFile);
  policy->excludes(trajectory);
  trajectory->excludes(policy);
  cmd->add_option("--trajectory-frame", args->frame, "world or relative (see sagat rollout)")
      ->capture_default_str();
  cmd->add_option("--sweep", args->sweeps,
                  "NAME=FROM:TO:STEP or NAME=a,b,c over fill, speed, target_dx, target_dy (m), "
                  "grip_force, friction; repeatable");
  cmd->add_option("--particles", args->particles, "liquid particles (overrides the task)")
      ->check(kPositive);
  cmd->add_option("--fill", args->fill, "fill the cavity to this fraction instead (0-1]")
      ->check(kPositive);
  cmd->add_option("--seed", args->seed,
                  "seed of the scene (the settled liquid) every pour starts from")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "threads for candidates and sweeps (0: the CPUs this process may use)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_flag("--no-video", args->no_video, "no video (physics only)");
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->callback([args] {
    if (args->grasp_file.empty() && args->grasp_pose.empty() && args->candidates.empty()) {
      throw CLI::RequiredError("--grasp, --grasp-pose or --candidates");
    }
    Run(*args);
  });
}

}  // namespace sagat::tools
