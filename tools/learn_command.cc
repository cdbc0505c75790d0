// `sagat learn`: a task-affordance library from one demonstration on one object.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/assessment/learning.h"
#include "sagat/assessment/library.h"
#include "sagat/assessment/threshold_plot.h"
#include "sagat/common/checksum.h"
#include "sagat/common/read_file.h"
#include "sagat/common/version.h"
#include "sagat/dmp/fit.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/tools/assessment_support.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct LearnArgs {
  std::string task = "pour", object = "blue_mug", demo, out, plot;
  int replicates = 9, threads = 0, min_per_class = 10, max_replays = 240;
  int samples_per_period = 4, max_outcomes = 24;
  uint64_t seed = 1;
  std::string outcome = "task_features";
  std::string divergence = "discrete";
  std::string position_unit = "image";
  std::string reference = "task_start";
  std::string orientation = "angle";
  bool clearance = false;
  std::string clearance_measure = "image";
  double clearance_range = 0.03;
  bool hand_rate = false;
  double hand_rate_lag = 0.5;
  std::string feature_weights = "equal";
  std::string region = "opening";
  std::vector<double> friction_levels;  ///< pad μ per level (empty: the task's)
  bool quiet = false;
};

// The default picture path: the library's path without ".json", then "_<task>.png".
std::string DefaultPlotPath(const std::string& out, const std::string& task) {
  std::string stem = out;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0)
    stem.resize(stem.size() - 5);
  return stem + "_" + task + ".png";
}

// The demonstrator's grasp and `count` deviations of it: alternately ±6 mm, ±12 mm … along x_E
// and ±5°, ±10° … about the closing axis y_E (likely successes, and near misses).
std::vector<scenarios::GraspCandidate> DemoAndDeviations(const scenarios::GraspCandidate& demo,
                                                         int count) {
  std::vector<scenarios::GraspCandidate> grasps{demo};
  for (int k = 0; k < count; ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    const double step = 1 + k / 2;
    scenarios::GraspCandidate g = demo;
    g.id = demo.id + "_dev" + std::to_string(k + 1);
    Pose X_GD = Pose::Identity();
    X_GD.translation() = Eigen::Vector3d(sign * 0.006 * step, 0, 0);
    X_GD.linear() = Eigen::AngleAxisd(sign * 5 * step * M_PI / 180, Eigen::Vector3d::UnitY())
                        .toRotationMatrix();
    g.X_OG = demo.X_OG * X_GD;
    grasps.push_back(g);
  }
  return grasps;
}

// Sampled candidates spread over the object, never repeating an id; the sampler is asked
// with seed, seed + 1, … as each draw runs out.
class SampledGrasps {
 public:
  SampledGrasps(const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
                uint64_t seed, int per_draw)
      : object_(object), task_(task), seed_(seed), per_draw_(per_draw) {}
  // The next `n` unused candidates (fewer when the sampler finds none after 8 draws).
  std::vector<scenarios::GraspCandidate> Next(size_t n, std::set<std::string>* used) {
    std::vector<scenarios::GraspCandidate> out;
    int empty_draws = 0;
    while (out.size() < n && empty_draws < 8) {
      if (next_ >= pool_.size()) {
        scenarios::CandidateOptions options;
        options.num_candidates = per_draw_;
        pool_ = scenarios::SampleAntipodalCandidates(object_, task_, options, seed_ + draws_);
        // spread the draw: every other candidate first, then the rest
        std::vector<scenarios::GraspCandidate> spread;
        for (size_t k = 0; k < pool_.size(); k += 2) spread.push_back(pool_[k]);
        for (size_t k = 1; k < pool_.size(); k += 2) spread.push_back(pool_[k]);
        pool_ = spread;
        for (auto& g : pool_)
          if (draws_ > 0) g.id += "-d" + std::to_string(draws_);
        next_ = 0;
        ++draws_;
      }
      bool added = false;
      for (; next_ < pool_.size() && out.size() < n; ++next_) {
        if (used->insert(pool_[next_].id).second) {
          out.push_back(pool_[next_]);
          added = true;
        }
      }
      empty_draws = added ? 0 : empty_draws + 1;
    }
    return out;
  }
  int draws() const { return draws_; }

 private:
  const scenarios::ObjectModel& object_;
  const scenarios::TaskSpec& task_;
  uint64_t seed_;
  int per_draw_;
  std::vector<scenarios::GraspCandidate> pool_;
  size_t next_ = 0;
  int draws_ = 0;
};

// The task at friction level `level` of `levels` (the task's own friction without levels).
scenarios::TaskSpec AtFriction(const scenarios::TaskSpec& task, const std::vector<double>& levels,
                               size_t level) {
  scenarios::TaskSpec at = task;
  if (level < levels.size()) at.gripper.friction = levels[level];
  return at;
}

// The replay reached the task (it has task or hold frames to make an outcome of).
bool HasTaskFrames(const assessment::CandidateEvaluation& e) {
  return std::any_of(
      e.run.record.frames.begin(), e.run.record.frames.end(), [](const scenarios::RolloutFrame& f) {
        return f.phase == scenarios::Phase::kTask || f.phase == scenarios::Phase::kHold;
      });
}

// "0.3": a friction level as ids and notes spell it.
std::string FormatNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", x);
  return text;
}

void Run(const LearnArgs& a) {
  const auto object = LoadCatalogueObject(a.object);
  scenarios::TaskSpec task = scenarios::WithFill(*object, LoadCatalogueTask(a.task));
  if (!a.demo.empty()) task.policy.demo = a.demo;
  if (a.replicates < 3)
    ThrowInputError("", "--replicates", "need at least 3, got " + std::to_string(a.replicates));
  if (a.min_per_class < 1)
    ThrowInputError("", "--min-per-class",
                    "need at least 1, got " + std::to_string(a.min_per_class));
  for (const double mu : a.friction_levels) {
    if (!(mu > 0) || !(mu <= 10))
      ThrowInputError("", "--friction-levels",
                      "a pad friction must be in (0, 10], got " + FormatNumber(mu));
  }
  if (a.max_replays < 2 * a.min_per_class)
    ThrowInputError("", "--max-replays",
                    "must be at least twice --min-per-class, got " + std::to_string(a.max_replays));
  // the outcome's and the confidence's names, before any replay runs
  assessment::OutcomeParams params;
  params.kind = assessment::ParseOutcomeKind(a.outcome, "--outcome");
  params.position_unit = assessment::ParsePositionUnit(a.position_unit, "--position-unit");
  params.reference = assessment::ParseFeatureReference(a.reference, "--reference");
  params.orientation_measure = assessment::ParseOrientationMeasure(a.orientation, "--orientation");
  params.clearance = a.clearance;
  params.clearance_measure =
      assessment::ParseClearanceMeasure(a.clearance_measure, "--clearance-measure");
  params.clearance_range = a.clearance_range;
  params.hand_rate = a.hand_rate;
  params.hand_rate_lag = a.hand_rate_lag;
  params.region = scenarios::ParseCameraRegion(a.region, "--region");
  if (a.feature_weights == "spread" && params.kind != assessment::OutcomeKind::kTaskFeatures)
    ThrowInputError("", "--feature-weights", "spread weights need --outcome task_features");
  const assessment::DivergenceKind divergence =
      assessment::ParseDivergenceKind(a.divergence, "--divergence");
  CreateOutputFolders({a.out, a.plot});
  // π from the demonstration
  const dmp::DmpPolicy policy = scenarios::FitTaskPolicy(task);
  // the first replays: the demonstrator's grasp, a third of them deviations of it, the rest
  // sampled candidates spread over the object
  std::vector<scenarios::GraspCandidate> grasps;
  if (!task.policy.grasp.empty())
    grasps = DemoAndDeviations(scenarios::LoadGraspFile(task.policy.grasp),
                               std::max(2, (a.replicates - 1) / 3));
  std::set<std::string> used;
  for (const auto& g : grasps) used.insert(g.id);
  SampledGrasps sampler(*object, task, a.seed, 8 * a.replicates);
  const size_t first_samples =
      static_cast<size_t>(std::max(0, a.replicates - static_cast<int>(grasps.size())));
  for (const auto& g : sampler.Next(first_samples, &used)) grasps.push_back(g);
  const auto region = object->spec.grasp_region.find(task.name);
  std::printf("sagat learn: %s on %s, a %s DMP fitted to %s; replaying until each class has %d\n",
              task.name.c_str(), object->spec.name.c_str(), dmp::DmpKindName(policy.kind()),
              task.policy.demo.c_str(), a.min_per_class);
  std::fflush(stdout);
  // the entry being learnt, with no outcomes yet (every replay scores C = 0): its outcome
  // parameters tell the replays' camera what to segment
  assessment::TaskAffordance learning;
  learning.task = task.name;
  learning.outcome_params = params;
  learning.camera = task.camera;
  // run the replays with the camera (no library yet); while a class has fewer than
  // min_per_class members, replay further sampled candidates (more seeds as needed)
  std::vector<assessment::CandidateEvaluation> evaluations;
  int successes = 0, failures = 0;
  // failures count when they have an outcome to score (not an unreachable candidate's)
  const auto count = [&] {
    successes = failures = 0;
    for (const auto& e : evaluations) {
      if (e.run.success.success) {
        ++successes;
      } else if (HasTaskFrames(e)) {
        ++failures;
      }
    }
    return successes >= a.min_per_class && failures >= a.min_per_class;
  };
  const scenarios::TaskSpec first_task = AtFriction(task, a.friction_levels, 0);
  for (;;) {
    const std::vector<scenarios::GraspCandidate> batch(grasps.begin() + evaluations.size(),
                                                       grasps.end());
    const auto more =
        ScoreAll(*object, first_task, policy, &learning, batch, a.seed, a.threads, a.quiet);
    evaluations.insert(evaluations.end(), more.begin(), more.end());
    if (count()) break;
    if (static_cast<int>(evaluations.size()) >= a.max_replays) break;
    const size_t want =
        std::min<size_t>(12, static_cast<size_t>(a.max_replays) - evaluations.size());
    const auto next = sampler.Next(want, &used);
    if (next.empty()) break;
    if (!a.quiet)
      std::printf(
          "  %zu replays: %d successes, %d failures with an outcome; replaying %zu more sampled "
          "candidates\n",
          evaluations.size(), successes, failures, next.size());
    std::fflush(stdout);
    grasps.insert(grasps.end(), next.begin(), next.end());
  }
  // further friction levels while a class is short: the reachable grasps replayed again at
  // that pad friction (up to max_replays per level), so that grasps that hold only by friction
  // slip where the camera can see it
  std::string friction_note;
  const size_t nominal = evaluations.size();
  for (size_t level = 1; level < a.friction_levels.size() && !count(); ++level) {
    const scenarios::TaskSpec level_task = AtFriction(task, a.friction_levels, level);
    std::vector<scenarios::GraspCandidate> again;
    for (size_t i = 0; i < nominal; ++i) {
      if (!HasTaskFrames(evaluations[i])) continue;
      scenarios::GraspCandidate g = evaluations[i].grasp;
      g.id += "@mu" + FormatNumber(a.friction_levels[level]);
      again.push_back(g);
    }
    int run = 0;
    for (size_t start = 0; start < again.size() && run < a.max_replays && !count(); start += 12) {
      const size_t n =
          std::min<size_t>({12, again.size() - start, static_cast<size_t>(a.max_replays - run)});
      if (!a.quiet)
        std::printf(
            "  %zu replays: %d successes, %d failures with an outcome; replaying %zu at pad "
            "friction %s\n",
            evaluations.size(), successes, failures, n,
            FormatNumber(a.friction_levels[level]).c_str());
      std::fflush(stdout);
      const std::vector<scenarios::GraspCandidate> batch(again.begin() + start,
                                                         again.begin() + start + n);
      const auto more =
          ScoreAll(*object, level_task, policy, &learning, batch, a.seed, a.threads, a.quiet);
      evaluations.insert(evaluations.end(), more.begin(), more.end());
      run += static_cast<int>(n);
    }
    // e.g. "60 replays at pad friction 0.8; 39 of their reachable grasps again at 0.3 (ids
    // @mu0.3); 12 again at 0.2 (ids @mu0.2)"
    const std::string mu = FormatNumber(a.friction_levels[level]);
    if (friction_note.empty()) {
      friction_note = std::to_string(nominal) + " replays at pad friction " +
                      FormatNumber(first_task.gripper.friction) + "; " + std::to_string(run) +
                      " of their reachable grasps again at ";
    } else {
      friction_note += "; " + std::to_string(run) + " again at ";
    }
    friction_note += mu + " (ids @mu" + mu + ")";
  }
  count();
  // the time resolution: samples_per_period per period of the demonstrated motion, seen in the
  // demonstrated grasp's replay
  double period = 0;
  // (not from a demonstrated grasp that could not run at all)
  if (params.kind == assessment::OutcomeKind::kTaskFeatures && !evaluations.empty() &&
      evaluations.front().status() != scenarios::RolloutStatus::kInvalidInput &&
      evaluations.front().status() != scenarios::RolloutStatus::kInvalidCandidate) {
    const scenarios::RolloutRecord& demo_record = evaluations.front().run.record;
    period = assessment::CalcMotionPeriod(demo_record);
    params.time_bins = assessment::ChooseTimeBins(
        period, demo_record.trajectory_duration + demo_record.task.hold_time, a.samples_per_period);
  }
  std::vector<assessment::LabelledReplay> replays;
  for (const auto& e : evaluations) {
    assessment::LabelledReplay r;
    r.grasp = e.grasp;
    r.seed = e.seed;
    const bool has_frames = e.run.record.has_camera && !e.run.record.frames.empty();
    r.outcome = has_frames ? assessment::CalcOutcome(e.run.record, params) : assessment::Outcome{};
    r.success = e.run.success.success;
    r.status = e.status();
    replays.push_back(r);
  }
  // the features weighted by how little the successes spread in them, then the outcomes again
  if (a.feature_weights == "spread") {
    params.feature_weights = assessment::CalcSpreadWeights(params, replays);
    for (size_t i = 0; i < replays.size(); ++i) {
      if (!replays[i].outcome.empty())
        replays[i].outcome = assessment::CalcOutcome(evaluations[i].run.record, params);
    }
    std::string line;
    for (size_t f = 0; f < params.feature_weights.size(); ++f) {
      char item[64];
      std::snprintf(item, sizeof(item), "%s%s %.3g", f ? ", " : "",
                    assessment::TaskFeatureName(params, static_cast<int>(f)).c_str(),
                    params.feature_weights[f]);
      line += item;
    }
    std::printf("  feature weights from the successes' spread: %s\n",
                line.empty() ? "equal (the successes do not spread)" : line.c_str());
  }
  assessment::LearningInputs inputs(task.name, policy);
  inputs.outcome_params = params;
  inputs.confidence_options.divergence = divergence;
  inputs.normalise_confidence = true;
  inputs.min_per_class = a.min_per_class;
  inputs.max_outcomes = a.max_outcomes;
  inputs.camera = task.camera;
  if (region != object->spec.grasp_region.end()) inputs.training_region = region->second;
  inputs.training_object = {object->spec.name, object->spec.file};
  inputs.provenance.demo_file = task.policy.demo;
  inputs.provenance.demo_checksum =
      Fnv1a64Hex(ReadWholeFile(task.policy.demo, "demonstration file"));
  inputs.provenance.generator = std::string("sagat ") + kVersion + " learn";
  inputs.provenance.notes = friction_note;
  // the table first, so that a refusal still shows what the replays were
  std::printf("  %-22s %-8s %-16s %12s  %s\n", "grasp", "success", "status", "D (nearest)",
              "why not");
  const std::vector<assessment::Confidence> loo =
      assessment::CalcLeaveOneOutConfidences(replays, inputs.confidence_options);
  for (size_t i = 0; i < replays.size(); ++i) {
    const auto& reasons = evaluations[i].run.success.reasons;
    const double d = loo[i].best >= 0 ? loo[i].kl[static_cast<size_t>(loo[i].best)]
                                      : std::numeric_limits<double>::infinity();
    std::printf("  %-22s %-8s %-16s %12.4g  %s\n", replays[i].grasp.id.c_str(),
                replays[i].success ? "yes" : "no", scenarios::StatusName(replays[i].status), d,
                reasons.empty() ? "" : reasons.front().c_str());
  }
  const assessment::TaskAffordance entry = assessment::BuildTaskAffordance(inputs, replays);
  // a library may hold several tasks: keep the others of an existing file
  assessment::Library library;
  if (std::filesystem::exists(a.out)) library = assessment::LoadLibrary(a.out);
  library.tasks[task.name] = entry;
  assessment::SaveLibrary(a.out, library);
  std::vector<double> confidences;
  std::vector<bool> labels;
  for (const auto& r : entry.replays) {
    confidences.push_back(r.confidence);
    labels.push_back(r.success);
  }
  const std::string plot = a.plot.empty() ? DefaultPlotPath(a.out, task.name) : a.plot;
  assessment::WriteThresholdPlot(plot, task.name, confidences, labels, entry.threshold);
  const auto& t = entry.threshold;
  std::printf(
      "  %zu replays (%d successes, %d failures, %d with an outcome); %s outcome, %d time bins "
      "(motion period %.3g s)\n",
      replays.size(), t.num_success, t.num_failure, failures,
      assessment::OutcomeKindName(params.kind), params.time_bins, period);
  std::printf(
      "  delta fitted on %d replays (class-balanced logistic regression of success on log C)\n",
      t.num_fitted);
  std::printf(
      "  A: %zu successful outcomes; D_ref = %.4g; delta = %.4g (slope %.3g > 0); ROC AUC %.3f "
      "[%.3f, %.3f] on the replays\n",
      entry.successes.size(), entry.confidence_options.reference_divergence, t.delta, t.slope,
      t.auc, t.auc_low, t.auc_high);
  if (!entry.provenance.notes.empty()) std::printf("  note: %s\n", entry.provenance.notes.c_str());
  std::printf("  plot %s\n", plot.c_str());
  std::printf("  library %s (tasks:", a.out.c_str());
  for (const auto& [name, _] : library.tasks) std::printf(" %s", name.c_str());
  std::printf(")\n");
}

}  // namespace

void AddLearnCommand(CLI::App* app) {
  auto args = std::make_shared<LearnArgs>();
  CLI::App* cmd =
      app->add_subcommand("learn", "Learn a task-affordance library entry from one demonstration");
  cmd->add_option("--task", args->task, "task name (pour, shake, handover) or task file")
      ->capture_default_str();
  cmd->add_option("--object", args->object, "training object: catalogue name or file")
      ->capture_default_str();
  cmd->add_option("--demo", args->demo, "demonstration CSV (default: the task's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--replicates", args->replicates,
                  "replays of the first batch (the demonstrated grasp, deviations of it, sampled "
                  "candidates)")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--min-per-class", args->min_per_class,
                  "replay until there are this many successes and failures")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--max-replays", args->max_replays,
                  "stop replaying here (δ then refuses if a class is short)")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--samples-per-period", args->samples_per_period,
                  "time bins per period of the demonstrated motion (task_features)")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--max-outcomes", args->max_outcomes,
                  "the most successful outcomes A keeps, evenly spaced (0: all)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--position-unit", args->position_unit,
                  "task features' position unit: image (px / fx), region (px / sqrt(area)) or "
                  "metric (m: px back-projected at the gripper's depth)")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "task features' reference state: task_start (the first task frame) or rest "
                  "(the object before the grasp, so what the closing grasp did is seen)")
      ->capture_default_str();
  cmd->add_option("--orientation", args->orientation,
                  "task features' rotation x6: angle, or elongation_weighted (the angle times the "
                  "region's elongation, so a near-round region's noisy axis counts little)")
      ->capture_default_str();
  cmd->add_option("--region", args->region,
                  "what the camera segments as the action region: opening (the cap of the "
                  "object's opening) or task_part (the task's part: for handover the part the "
                  "receiver takes)")
      ->capture_default_str();
  cmd->add_flag("--clearance", args->clearance,
                "task features' x8: the image gap between the action region and the gripper "
                "(what the handover's clearance criterion judges)");
  cmd->add_option("--clearance-measure", args->clearance_measure,
                  "with --clearance: image (the image gap, a lower bound of the 3-D gap) or "
                  "depth (the 3-D gap between the region's and the gripper's points as a depth "
                  "camera sees them; the depth is rendered for it)")
      ->check(CLI::IsMember({"image", "depth"}))
      ->capture_default_str();
  cmd->add_option("--clearance-range", args->clearance_range,
                  "with --clearance: the gap (m, in the position unit) past which every gap is "
                  "one state")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_flag("--hand-rate", args->hand_rate,
                "task features' x9, x10: the in-hand motion over the last --hand-rate-lag seconds "
                "(what the handover's still window judges)");
  cmd->add_option("--hand-rate-lag", args->hand_rate_lag,
                  "with --hand-rate: the lag (s) over which the in-hand motion is taken")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--feature-weights", args->feature_weights,
                  "task features' weights: equal, or spread (each feature weighs 1 / (s_f + "
                  "mean s), s_f the training successes' spread in it)")
      ->check(CLI::IsMember({"equal", "spread"}))
      ->capture_default_str();
  cmd->add_option("--plot", args->plot,
                  "PNG of confidence against success with delta (default: the library's path with "
                  "_<task>.png)");
  cmd->add_option("--outcome", args->outcome,
                  "outcome representation: task_features, state_histogram or occupancy")
      ->capture_default_str();
  cmd->add_option("--divergence", args->divergence,
                  "D: discrete (KL over the bins) or knn (k-NN estimate on per-frame states)")
      ->capture_default_str();
  cmd->add_option(
         "--friction-levels", args->friction_levels,
         "pad friction per level, e.g. 0.8,0.3: the replays run at the first; while a class is "
         "short, the reachable grasps are replayed at the next (up to --max-replays each)")
      ->delimiter(',');
  AddSeedAndThreadsOptions(cmd, &args->seed, &args->threads);
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--out", args->out, "library file (JSON); other tasks already in it are kept")
      ->required();
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
