#include "sagat/experiments/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <random>

#include <nlohmann/json.hpp>

#include "sagat/assessment/library.h"
#include "sagat/assessment/one_shot.h"
#include "sagat/batch/pool.h"
#include "sagat/batch/progress.h"
#include "sagat/batch/results_file.h"
#include "sagat/common/checksum.h"
#include "sagat/common/error.h"
#include "sagat/common/read_file.h"
#include "sagat/common/rng.h"
#include "sagat/common/version.h"
#include "sagat/physics/liquid.h"
#include "sagat/rendering/media.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/policy_rollout.h"

namespace sagat::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// the random stream `what` of a cell: its scene seed, object and task
uint64_t CellStream(uint64_t seed, const std::string& object, const std::string& task,
                    const std::string& what) {
  return DeriveSeed(seed, Fnv1a64(what + "/" + object + "/" + task));
}

// a uniform unit vector
Eigen::Vector3d UnitVector(std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0, 1);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

// the configuration's task, with the object's particles
scenarios::TaskSpec CellTask(const scenarios::TaskSpec& task, int particles) {
  scenarios::TaskSpec t = task;
  t.particles = particles;
  return t;
}

// the pick with its trials' perturbations applied
scenarios::GraspCandidate PerturbGrasp(const scenarios::GraspCandidate& grasp,
                                       const TrialParams& p) {
  scenarios::GraspCandidate g = grasp;
  Pose delta = Pose::Identity();
  delta.translation() = p.position_offset;
  const double angle = p.rotation_offset.norm();
  if (angle > 0)
    delta.linear() = Eigen::AngleAxisd(angle, p.rotation_offset / angle).toRotationMatrix();
  g.X_OG = grasp.X_OG * delta;
  return g;
}

scenarios::TaskSpec PerturbTask(const scenarios::TaskSpec& task, const TrialParams& p) {
  scenarios::TaskSpec t = task;
  t.gripper.friction = p.friction;
  t.particles = p.particles;
  if (p.moves_target) t.X_WT.translation().head<2>() += p.target_offset;
  return t;
}

TrialResult JudgeTrial(const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
                       const dmp::DmpPolicy& policy, const scenarios::GraspCandidate& pick,
                       const TrialParams& params) {
  TrialResult r;
  r.params = params;
  try {
    const scenarios::TaskRun run = scenarios::RunTask(object, PerturbTask(task, params), policy,
                                                      PerturbGrasp(pick, params), params.seed);
    r.status = run.record.status;
    r.success = run.success.success;
    for (const auto& c : run.success.criteria) {
      if (!c.passed) r.failed.push_back(c.name);
    }
    r.reasons = run.success.reasons;
    if (!run.record.frames.empty() && run.record.num_particles > 0) {
      const auto& fates = run.record.final_frame().fates;
      const double n = run.record.num_particles;
      r.in_source = physics::AtFate(fates, physics::ParticleFate::kInSource) / n;
      r.in_target = physics::AtFate(fates, physics::ParticleFate::kInTarget) / n;
      r.spilled = physics::Spilled(fates) / n;
    }
  } catch (const InputError& e) {
    r.status = scenarios::RolloutStatus::kInvalidInput;
    r.failed = {scenarios::StatusName(r.status)};
    r.reasons = {e.what()};
  }
  return r;
}

double CalcSpatialDistance(const scenarios::ObjectModel& object, const std::string& task,
                           const Pose& X_OG) {
  const scenarios::ObjectPart& part = object.spec.ActionRegionPart(task);
  return (X_OG.translation() - part.X_OP.translation()).norm();
}

// the arm's fields from its candidate's selection rollout
ArmResult MakeArm(const std::string& name, const CellResult& cell, int candidate,
                  const scenarios::ObjectModel& object) {
  ArmResult arm;
  arm.arm = name;
  arm.candidate = candidate;
  const assessment::CandidateEvaluation& e = cell.candidates[static_cast<size_t>(candidate)];
  arm.grasp_id = e.grasp.id;
  arm.confidence = e.confidence.confidence;
  arm.accepted = e.accepted;
  arm.selection_success = e.run.success.success;
  arm.d_h = CalcSpatialDistance(object, cell.task, e.grasp.X_OG);
  return arm;
}

// one trial of one pick, run on the pool
struct TrialItem {
  size_t cell = 0;
  int arm = 0;  // CellResult::arm
  int k = 0;
};

// What every stage reads: the library and the configuration's objects and tasks.
struct ExperimentInputs {
  assessment::Library library;
  std::vector<std::shared_ptr<const scenarios::ObjectModel>> objects;
  std::vector<scenarios::TaskSpec> tasks;
  std::vector<dmp::DmpPolicy> hand_policies;  // per task: its demonstration in the hand frame
  std::string input_hash;                     // CalcExperimentInputHash, when there is a journal
  batch::ResultsContent resumed;              // the journal's trials (--resume)
};

// The journal of an earlier run, checked before any work: its trials with `resume`, else the
// file is started afresh.
void OpenJournal(const ExperimentConfig& config, const RunOptions& options, ExperimentInputs* in) {
  if (options.journal.empty()) return;
  in->input_hash = CalcExperimentInputHash(config);
  if (!options.resume) {
    std::filesystem::remove(options.journal);
    return;
  }
  in->resumed = batch::ReadResults(options.journal);
  if (in->resumed.exists && in->resumed.input_hash != in->input_hash) {
    ThrowInputError(options.journal, "input_hash",
                    "the journal was written for other inputs (" + in->resumed.input_hash +
                        ", now " + in->input_hash +
                        "): the configuration, library, objects or tasks changed; run without "
                        "--resume to start afresh");
  }
}

// Per task, d_h of the library's successful replays on the training object.
std::vector<DemoSpatial> CalcDemoSpatial(const ExperimentConfig& config,
                                         const ExperimentInputs& in) {
  std::vector<DemoSpatial> all;
  for (const scenarios::TaskSpec& task : in.tasks) {
    const assessment::TaskAffordance& entry = in.library.task(task.name);
    const std::string file =
        fs::exists(entry.training_object.file)
            ? entry.training_object.file
            : scenarios::ResolveObjectFile(entry.training_object.name, config.objects_dir);
    const auto training = scenarios::LoadObject(file);
    DemoSpatial demo;
    demo.task = task.name;
    for (const assessment::StoredOutcome& a : entry.successes) {
      for (const assessment::ExperiencedGrasp& g : entry.ranked_grasps) {
        if (g.id != a.grasp_id) continue;
        demo.d_h.push_back(
            CalcSpatialDistance(*training, task.name, entry.training_region.X_OB * g.X_RG));
        break;
      }
    }
    if (!demo.d_h.empty())
      demo.mean = std::accumulate(demo.d_h.begin(), demo.d_h.end(), 0.0) / demo.d_h.size();
    all.push_back(demo);
  }

  return all;
}

// 1. Per object and task, the first candidates_in_region sampled candidates in G*; a cell
// without a grasp region or without any candidate in G* is skipped (and said so).
void SampleCells(const ExperimentConfig& config, const ExperimentInputs& in,
                 ExperimentResult* out) {
  ExperimentResult& result = *out;
  for (size_t r = 0; r < config.seeds.size(); ++r) {
    for (size_t o = 0; o < in.objects.size(); ++o) {
      for (size_t t = 0; t < in.tasks.size(); ++t) {
        const scenarios::TaskSpec& task = in.tasks[t];
        CellResult cell;
        cell.seed = config.seeds[r];
        cell.seed_index = r;
        cell.object_index = o;
        cell.task_index = t;
        cell.object = in.objects[o]->spec.name;
        cell.object_file = config.object_files[o];
        cell.task = task.name;
        // the one fill rule (scenarios/fill.h), times the configuration's scale
        const scenarios::FillChoice fill = scenarios::ChooseFill(*in.objects[o], task);
        cell.capacity = fill.capacity;
        cell.particles =
            std::clamp(static_cast<int>(std::lround(fill.particles * config.particle_scale)),
                       std::min(4, fill.particles), cell.capacity);
        if (in.objects[o]->spec.grasp_region.count(task.name) ==
            0) {  // the object does not afford it
          result.skipped.push_back(
              {cell.object, cell.task, "the object has no grasp region for the task", cell.seed});
          continue;
        }
        const scenarios::OrientedBox& box = in.objects[o]->spec.GraspRegion(task.name);
        std::vector<scenarios::GraspCandidate> in_region;
        for (int n = std::min(config.max_sample, 4 * config.candidates_in_region);;
             n = std::min(config.max_sample, 2 * n)) {
          scenarios::CandidateOptions sampler;
          sampler.num_candidates = n;
          const auto sampled =
              scenarios::SampleAntipodalCandidates(*in.objects[o], task, sampler, cell.seed);
          cell.sampled = static_cast<int>(sampled.size());
          in_region = scenarios::PruneToRegion(sampled, box);
          cell.in_region_found = static_cast<int>(in_region.size());
          if (static_cast<int>(in_region.size()) >= config.candidates_in_region ||
              n >= config.max_sample || static_cast<int>(sampled.size()) < n) {
            break;
          }
        }
        if (in_region.empty()) {  // nothing to choose from: not evaluated, and said so
          result.skipped.push_back({cell.object, cell.task,
                                    "no candidate in G* among the " + std::to_string(cell.sampled) +
                                        " the sampler found",
                                    cell.seed});
          continue;
        }
        if (static_cast<int>(in_region.size()) > config.candidates_in_region)
          in_region.resize(config.candidates_in_region);
        for (const auto& g : in_region) {
          assessment::CandidateEvaluation e;
          e.grasp = g;
          cell.candidates.push_back(e);
        }
        result.cells.push_back(std::move(cell));
      }
    }
  }
}

// 2. Selection in one cell: every candidate scored once; Algorithm 1 replayed on the stored
// outcomes; the random-order costs; the three picks; the within-cell AUC.
void SelectPicks(const ExperimentConfig& config, const ExperimentInputs& in,
                 const RunOptions& options, batch::Progress* progress, CellResult* selected) {
  CellResult& cell = *selected;
  const size_t o = cell.object_index;
  const scenarios::TaskSpec task = CellTask(in.tasks[cell.task_index], cell.particles);
  const assessment::TaskAffordance& entry = in.library.task(task.name);
  cell.delta = entry.threshold.delta;
  std::vector<scenarios::GraspCandidate> grasps;
  for (const auto& e : cell.candidates) grasps.push_back(e.grasp);
  cell.candidates =
      assessment::ScoreCandidates(*in.objects[o], task, *entry.policy, &entry, grasps, cell.seed,
                                  options.threads, [&](size_t) { progress->Add(false); });
  const int n = static_cast<int>(cell.candidates.size());
  cell.exhaustive_rollouts = n;
  std::map<std::string, int> index_of;
  for (int i = 0; i < n; ++i) {
    const auto& e = cell.candidates[static_cast<size_t>(i)];
    index_of[e.grasp.id] = i;
    if (!e.accepted) ++cell.rejected;
    if (e.run.success.success) ++cell.selection_successes;
  }

  // Algorithm 1 replayed on the stored rollouts
  const scenarios::OrientedBox& region = in.objects[o]->spec.GraspRegion(task.name);
  std::vector<scenarios::GraspCandidate> ordered;
  for (const auto& oc : assessment::OrderCandidates(grasps, region, entry.ranked_grasps)) {
    ordered.push_back(oc.grasp);
    cell.one_shot_order.push_back(index_of.at(oc.grasp.id));
  }
  const assessment::TransferResult one_shot = assessment::RunOneShotTransfer(
      ordered,
      [&](const scenarios::GraspCandidate& g) {
        return cell.candidates[static_cast<size_t>(index_of.at(g.id))].outcome;
      },
      entry, cell.delta);
  cell.one_shot_found = one_shot.found;
  cell.one_shot_rollouts = one_shot.num_rollouts;

  // random orders: rollouts until the first accepted candidate
  std::mt19937_64 rng =
      MakeGenerator(CellStream(cell.seed, cell.object, cell.task, "random_order"));
  std::vector<int> permutation(static_cast<size_t>(n));
  for (int p = 0; p < config.random_orders; ++p) {
    std::iota(permutation.begin(), permutation.end(), 0);
    for (int i = n - 1; i > 0;
         --i) {  // Fisher–Yates with our own draws (std::shuffle is unspecified)
      std::swap(permutation[static_cast<size_t>(i)],
                permutation[static_cast<size_t>(rng() % static_cast<uint64_t>(i + 1))]);
    }
    int spent = n;
    for (int i = 0; i < n; ++i) {
      if (cell.candidates[static_cast<size_t>(permutation[static_cast<size_t>(i)])].accepted) {
        spent = i + 1;
        break;
      }
    }
    cell.random_order_rollouts.push_back(spent);
  }

  // the picks
  const auto baseline = scenarios::FindBaseline(grasps, in.objects[o]->spec.GraspRegion(task.name));
  SAGAT_DEMAND(baseline.has_value());
  cell.stand_alone = MakeArm("stand_alone", cell, static_cast<int>(*baseline), *in.objects[o]);
  cell.stand_alone_hand = cell.stand_alone;
  cell.stand_alone_hand.arm = "stand_alone_hand";
  int chosen = -1;
  if (one_shot.found) {
    chosen = index_of.at(one_shot.choice().grasp.id);
    cell.one_shot_first_success = cell.candidates[static_cast<size_t>(chosen)].run.success.success;
  } else {
    for (const int i :
         cell.one_shot_order) {  // fallback: the highest confidence, earlier in order on ties
      if (chosen < 0 || cell.candidates[static_cast<size_t>(i)].confidence.confidence >
                            cell.candidates[static_cast<size_t>(chosen)].confidence.confidence) {
        chosen = i;
      }
    }
  }
  cell.sagat = MakeArm("sagat", cell, chosen, *in.objects[o]);
  cell.sagat.fallback = !one_shot.found;
  cell.same_pick = cell.sagat.candidate == cell.stand_alone.candidate;

  // the arg-max variant over every candidate, in the one-shot order (ties: earlier)
  std::vector<assessment::CandidateAssessment> in_order;
  for (size_t i = 0; i < cell.one_shot_order.size(); ++i) {
    const auto& e = cell.candidates[static_cast<size_t>(cell.one_shot_order[i])];
    in_order.push_back({static_cast<int>(i), e.grasp, e.confidence, false});
  }
  const assessment::TransferResult argmax = assessment::SelectArgMax(in_order, cell.delta);
  const int best = argmax.found ? index_of.at(argmax.choice().grasp.id) : chosen;
  cell.sagat_argmax = MakeArm("sagat_argmax", cell, best, *in.objects[o]);
  cell.sagat_argmax.fallback = !cell.sagat_argmax.accepted;

  // the oracle: the best detector score among the candidates whose selection rollout
  // succeeded (none: no pick); a uniformly random G* candidate succeeds with their fraction
  std::vector<scenarios::GraspCandidate> succeeded;
  std::vector<int> succeeded_index;
  for (int i = 0; i < n; ++i) {
    const auto& e = cell.candidates[static_cast<size_t>(i)];
    if (e.run.success.success) {
      succeeded.push_back(e.grasp);
      succeeded_index.push_back(i);
    }
  }
  cell.random_in_region = n > 0 ? double(cell.selection_successes) / n : 0;
  cell.oracle = ArmResult();
  cell.oracle.arm = "oracle";
  if (!succeeded.empty()) {
    const auto top = scenarios::FindBaseline(succeeded, in.objects[o]->spec.GraspRegion(task.name));
    SAGAT_DEMAND(top.has_value());
    cell.oracle = MakeArm("oracle", cell, succeeded_index[*top], *in.objects[o]);
  }

  // the within-object ROC AUC of the selection rollouts
  std::vector<double> scores;
  std::vector<bool> labels;
  for (const auto& e : cell.candidates) {
    scores.push_back(e.confidence.confidence);
    labels.push_back(e.run.success.success);
  }
  const int positives = static_cast<int>(std::count(labels.begin(), labels.end(), true));
  if (positives > 0 && positives < n) cell.auc = assessment::CalcRocAuc(scores, labels);
}

// 3. The perturbed trials of every pick; a candidate picked by several arms runs once, and
// the later arms take its trials (a trial depends only on the pick and k).
// Trial k of a cell's pick: the cell's draw, its seed never the selection rollout's.
TrialParams DrawPickTrialParams(const ExperimentConfig& config, const CellResult& cell,
                                const scenarios::TaskSpec& task,
                                const assessment::CandidateEvaluation& pick, int k) {
  TrialParams params = DrawTrialParams(config, cell.seed, cell.object, cell.task, k, cell.particles,
                                       cell.capacity, task.has_target);
  while (params.seed == pick.seed) params.seed = DeriveSeed(params.seed, 1);
  return params;
}

// A trial's journal id: the cell, the pick and the policy (trials are shared by the arms of one
// pick and policy).
std::string TrialId(const CellResult& cell, const std::string& grasp_id, bool hand_frame, int k) {
  return cell.object + "/" + cell.task + "/" + std::to_string(cell.seed) + "/" + grasp_id +
         (hand_frame ? "@hand" : "") + "/" + std::to_string(k);
}

// A trial's outcome as a journal line (its parameters are drawn again on reading).
std::string TrialToJournal(const std::string& id, const TrialResult& t) {
  const nlohmann::json j = {{"id", id},
                            {"status", scenarios::StatusName(t.status)},
                            {"success", t.success},
                            {"failed", t.failed},
                            {"reasons", t.reasons},
                            {"in_target", t.in_target},
                            {"in_source", t.in_source},
                            {"spilled", t.spilled}};
  return j.dump();
}

// The trial of a journal line, with the parameters it was run with.
TrialResult TrialFromJournal(const std::string& line, const TrialParams& params,
                             const std::string& journal) {
  try {
    const nlohmann::json j = nlohmann::json::parse(line);
    TrialResult t;
    t.params = params;
    if (!scenarios::ParseStatus(j.at("status").get<std::string>(), &t.status)) {
      ThrowInputError(journal, "status",
                      "unknown status '" + j.at("status").get<std::string>() + "'");
    }
    t.success = j.at("success").get<bool>();
    t.failed = j.at("failed").get<std::vector<std::string>>();
    t.reasons = j.at("reasons").get<std::vector<std::string>>();
    t.in_target = j.at("in_target").get<double>();
    t.in_source = j.at("in_source").get<double>();
    t.spilled = j.at("spilled").get<double>();
    return t;
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(journal, "trial", std::string("unreadable line: ") + e.what());
  }
}

void RunTrials(const ExperimentConfig& config, const ExperimentInputs& in,
               const RunOptions& options, batch::Progress* progress, ExperimentResult* out) {
  ExperimentResult& result = *out;
  // the earlier arm with the same candidate and policy, or −1
  auto shared_with = [](const CellResult& cell, int arm) {
    for (int b = 0; b < arm; ++b) {
      if (cell.arm(b).candidate == cell.arm(arm).candidate &&
          (b == kHandFrameArm) == (arm == kHandFrameArm)) {
        return b;
      }
    }
    return -1;
  };
  // the journal: trials finished by an earlier run of the same inputs (OpenJournal)
  const batch::ResultsContent& done = in.resumed;
  std::unique_ptr<batch::ResultsAppender> journal;
  if (!options.journal.empty()) {
    const nlohmann::json header = {{"format", batch::kResultsFormat},
                                   {"input_hash", in.input_hash},
                                   {"meta", {{"experiment", config.name}}}};
    journal = std::make_unique<batch::ResultsAppender>(options.journal, header.dump());
  }
  std::vector<TrialItem> items;
  std::vector<batch::WorkItem> work;
  for (size_t c = 0; c < result.cells.size(); ++c) {
    CellResult& cell = result.cells[c];
    const scenarios::TaskSpec& task = in.tasks[cell.task_index];
    for (int arm = 0; arm < kNumArms; ++arm) {
      if (cell.arm(arm).candidate < 0) continue;  // no pick (an oracle without a success)
      cell.arm(arm).trials.resize(static_cast<size_t>(config.trials));
      if (shared_with(cell, arm) >= 0) continue;
      const assessment::CandidateEvaluation& pick =
          cell.candidates[static_cast<size_t>(cell.arm(arm).candidate)];
      for (int k = 0; k < config.trials; ++k) {
        const std::string id = TrialId(cell, pick.grasp.id, arm == kHandFrameArm, k);
        const auto found = done.by_id.find(id);
        if (found != done.by_id.end()) {
          cell.arm(arm).trials[static_cast<size_t>(k)] = TrialFromJournal(
              found->second, DrawPickTrialParams(config, cell, task, pick, k), options.journal);
          ++result.timing.resumed_trials;
          progress->Add(false);
          continue;
        }
        work.push_back({items.size(), id});
        items.push_back({c, arm, k});
      }
    }
  }
  struct TrialWorker : batch::Worker {
    TrialWorker(const ExperimentConfig& cf, const ExperimentInputs& in, std::vector<CellResult>* c,
                const std::vector<TrialItem>& i)
        : config(cf),
          library(in.library),
          objects(in.objects),
          tasks(in.tasks),
          hand_policies(in.hand_policies),
          cells(c),
          items(i) {}
    batch::ItemResult Evaluate(const batch::WorkItem& w) override {
      const TrialItem& item = items[w.index];
      CellResult& cell = (*cells)[item.cell];
      const scenarios::ObjectModel& object = *objects[cell.object_index];
      scenarios::TaskSpec task = CellTask(tasks[cell.task_index], cell.particles);
      ArmResult& arm = cell.arm(item.arm);
      const assessment::CandidateEvaluation& pick =
          cell.candidates[static_cast<size_t>(arm.candidate)];
      const TrialParams params = DrawPickTrialParams(config, cell, task, pick, item.k);
      TrialResult& trial = arm.trials[static_cast<size_t>(item.k)];
      const bool hand_frame = item.arm == kHandFrameArm;
      if (hand_frame) task.policy.frame = scenarios::PolicyFrame::kHand;
      const dmp::DmpPolicy& policy =
          hand_frame ? hand_policies[cell.task_index] : *library.task(task.name).policy;
      trial = JudgeTrial(object, task, policy, pick.grasp, params);
      return {w.id, TrialToJournal(w.id, trial), false};
    }
    const ExperimentConfig& config;
    const assessment::Library& library;
    const std::vector<std::shared_ptr<const scenarios::ObjectModel>>& objects;
    const std::vector<scenarios::TaskSpec>& tasks;
    const std::vector<dmp::DmpPolicy>& hand_policies;
    std::vector<CellResult>* cells;
    const std::vector<TrialItem>& items;
  };
  batch::RunThreadPool(
      work, [&] { return std::make_unique<TrialWorker>(config, in, &result.cells, items); },
      options.threads,
      [&](batch::ItemResult r) {
        if (journal) journal->Append(r.json);
        progress->Add(false);
      },
      batch::WorkerErrors::kPropagate);
  if (journal) {  // sorted by id: the same file however the run was cut
    journal.reset();
    batch::SortResultsFile(options.journal);
  }
  result.timing.rollouts += static_cast<int>(work.size());
  for (CellResult& cell : result.cells) {
    for (int arm = 0; arm < kNumArms; ++arm) {
      const int b = cell.arm(arm).candidate < 0 ? -1 : shared_with(cell, arm);
      if (cell.arm(arm).candidate < 0) {  // no pick: its share of the progress is done
        for (int k = 0; k < config.trials; ++k) progress->Add(false);
      }
      if (b < 0) continue;
      cell.arm(arm).trials = cell.arm(b).trials;
      for (int k = 0; k < config.trials; ++k) progress->Add(false);
    }
    bool any = cell.selection_successes > 0;
    for (int arm = 0; arm < kNumArms; ++arm) {
      if (arm != kHandFrameArm) any = any || cell.arm(arm).successes() > 0;
    }
    cell.infeasible = !any;
  }
}

// 4. Each pick's selection rollout again (same seed, same rollout) with a contact sheet.
// The caption of a pick's contact sheet: what was chosen, its confidence against δ and what
// the ground truth said of its selection rollout.
std::vector<std::string> SheetCaption(const CellResult& cell, const ArmResult& arm,
                                      bool several_seeds) {
  const assessment::CandidateEvaluation& pick = cell.candidates[static_cast<size_t>(arm.candidate)];
  std::vector<std::string> lines = {
      arm.arm + ": " + cell.object + ", " + cell.task +
      (several_seeds ? ", seed " + std::to_string(cell.seed) : std::string()) + ", grasp " +
      arm.grasp_id};
  for (const std::string& line : assessment::DescribeEvaluation(pick, cell.delta))
    lines.push_back(line);
  if (!arm.trials.empty()) {
    lines.back() += "; perturbed trials: " + std::to_string(arm.successes()) + "/" +
                    std::to_string(arm.trials.size()) + " succeed";
  }
  return lines;
}

// Contact sheets of the two picks of every cell where they differ, each captioned with the
// candidate, C, δ and the ground truth (a cell with one pick shared by both arms draws none).
void DrawPictures(const ExperimentInputs& in, const RunOptions& options, batch::Progress* progress,
                  ExperimentResult* out) {
  ExperimentResult& result = *out;
  fs::create_directories(options.pictures_dir);
  const bool several_seeds = result.config.seeds.size() > 1;
  std::vector<batch::WorkItem> sheets;
  for (size_t c = 0; c < result.cells.size(); ++c) {
    const CellResult& cell = result.cells[c];
    const bool both =
        !cell.same_pick && cell.stand_alone.candidate >= 0 && cell.sagat.candidate >= 0;
    for (int arm = 0; arm < 2; ++arm) {
      if (both) {
        sheets.push_back({2 * c + static_cast<size_t>(arm), std::to_string(2 * c + arm)});
      } else {
        progress->Add(false);  // nothing to draw: its share of the progress is done
      }
    }
  }
  struct SheetWorker : batch::Worker {
    SheetWorker(const assessment::Library& l,
                const std::vector<std::shared_ptr<const scenarios::ObjectModel>>& o,
                const std::vector<scenarios::TaskSpec>& t, std::vector<CellResult>* c,
                std::string d, bool s)
        : library(l), objects(o), tasks(t), cells(c), dir(std::move(d)), several_seeds(s) {}
    batch::ItemResult Evaluate(const batch::WorkItem& w) override {
      CellResult& cell = (*cells)[w.index / 2];
      ArmResult& arm = w.index % 2 == 0 ? cell.stand_alone : cell.sagat;
      arm.contact_sheet = cell.object + "_" + cell.task +
                          (several_seeds ? "_seed" + std::to_string(cell.seed) : "") + "_" +
                          arm.arm + ".png";
      const scenarios::TaskSpec task = CellTask(tasks[cell.task_index], cell.particles);
      const assessment::TaskAffordance& entry = library.task(task.name);
      const assessment::CandidateScorer scorer(*objects[cell.object_index], task, *entry.policy,
                                               &entry, &view);
      scenarios::CameraOutputs outputs;
      outputs.contact_sheet_path = dir + "/" + arm.contact_sheet;
      const auto& pick = cell.candidates[static_cast<size_t>(arm.candidate)];
      scorer.Evaluate(pick.grasp, pick.seed, outputs);
      // a pick without task frames (e.g. unreachable) draws no sheet
      if (!fs::exists(outputs.contact_sheet_path)) {
        arm.contact_sheet.clear();
      } else {
        rendering::WritePng(outputs.contact_sheet_path,
                            rendering::AddCaption(rendering::ReadImage(outputs.contact_sheet_path),
                                                  SheetCaption(cell, arm, several_seeds)));
      }
      return {w.id, "{}", false};
    }
    rendering::CameraView view;
    const assessment::Library& library;
    const std::vector<std::shared_ptr<const scenarios::ObjectModel>>& objects;
    const std::vector<scenarios::TaskSpec>& tasks;
    std::vector<CellResult>* cells;
    std::string dir;
    bool several_seeds;
  };
  batch::RunThreadPool(
      sheets,
      [&] {
        return std::make_unique<SheetWorker>(in.library, in.objects, in.tasks, &result.cells,
                                             options.pictures_dir, several_seeds);
      },
      options.threads, [&](batch::ItemResult) { progress->Add(false); },
      batch::WorkerErrors::kPropagate);
  result.timing.rollouts += static_cast<int>(sheets.size());
}

}  // namespace

int ArmResult::successes() const {
  return static_cast<int>(
      std::count_if(trials.begin(), trials.end(), [](const TrialResult& t) { return t.success; }));
}

TrialParams DrawTrialParams(const ExperimentConfig& config, uint64_t seed,
                            const std::string& object, const std::string& task, int k,
                            int nominal_particles, int capacity, bool has_target) {
  const PerturbationRanges& r = config.perturbations;
  std::mt19937_64 rng =
      MakeGenerator(CellStream(seed, object, task, "trial"), static_cast<uint64_t>(k));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](const Range& range) { return range.lo + (range.hi - range.lo) * unit(rng); };
  TrialParams p;
  p.index = k;
  p.seed = rng();
  p.friction = uniform(r.friction);
  p.fill = uniform(r.fill);
  p.particles = std::clamp(static_cast<int>(std::lround(p.fill * nominal_particles)), 1,
                           std::max(1, capacity));
  // uniform in the ball and in the disc: radius ∝ u^(1/3) and u^(1/2)
  p.position_offset = r.position_noise * std::cbrt(unit(rng)) * UnitVector(&rng);
  p.rotation_offset = r.rotation_noise * unit(rng) * UnitVector(&rng);
  const double radius = r.target_offset * std::sqrt(unit(rng));
  const double phase = 2 * M_PI * unit(rng);
  p.moves_target = has_target;
  if (has_target) p.target_offset = radius * Eigen::Vector2d(std::cos(phase), std::sin(phase));
  return p;
}

std::string CalcExperimentInputHash(const ExperimentConfig& config) {
  std::string bytes = std::string("sagat ") + kVersion + "\n";
  const auto add = [&](const std::string& file, const std::string& what) {
    if (!file.empty()) bytes += file + "\n" + ReadWholeFile(file, what) + "\n";
  };
  add(config.file, "experiment configuration");
  if (config.quick) bytes += "--quick\n";  // the file's configuration, cut down (MakeQuick)
  bytes += DescribeSeeds(config) + "\n";   // the file's or the command line's
  add(config.library, "library");
  for (const std::string& file : config.object_files) add(file, "object");
  for (const std::string& name : config.tasks) {
    const scenarios::TaskSpec task = scenarios::ResolveTask(name, config.tasks_dir);
    add(task.file, "task");
    add(task.arm_file, "arm");
  }
  return Fnv1a64Hex(bytes);
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const RunOptions& options) {
  const auto start = Clock::now();
  std::string error;
  if (!config.IsValid(&error)) ThrowInputError(config.file, "", error);
  ExperimentResult result;
  result.config = config;
  result.timing.threads = batch::ResolveThreads(options.threads);
  ExperimentInputs in;
  in.library = assessment::LoadLibrary(config.library);
  for (const std::string& file : config.object_files)
    in.objects.push_back(scenarios::LoadObject(file));
  for (const std::string& name : config.tasks) {
    in.tasks.push_back(scenarios::ResolveTask(name, config.tasks_dir));
    scenarios::TaskSpec hand = in.tasks.back();
    hand.policy.frame = scenarios::PolicyFrame::kHand;
    in.hand_policies.push_back(scenarios::FitTaskPolicy(hand));
  }
  OpenJournal(config, options, &in);
  result.demo_spatial = CalcDemoSpatial(config, in);

  SampleCells(config, in, &result);
  result.timing.sampling = Since(start);

  // one progress display over every rollout
  size_t total = 0;
  for (const CellResult& cell : result.cells) {
    total += cell.candidates.size() + kNumArms * static_cast<size_t>(config.trials) +
             (config.pictures && !options.pictures_dir.empty() ? 2 : 0);
  }
  batch::Progress progress(total, 0, options.progress, 10.0, "sagat experiment");

  const auto selection_start = Clock::now();
  for (CellResult& cell : result.cells) {
    SelectPicks(config, in, options, &progress, &cell);
    result.timing.rollouts += static_cast<int>(cell.candidates.size());
  }
  result.timing.selection = Since(selection_start);

  const auto trials_start = Clock::now();
  RunTrials(config, in, options, &progress, &result);
  result.timing.trials = Since(trials_start);

  const auto pictures_start = Clock::now();
  if (config.pictures && !options.pictures_dir.empty())
    DrawPictures(in, options, &progress, &result);
  result.timing.pictures = Since(pictures_start);
  progress.Finish();
  result.timing.total = Since(start);
  return result;
}

}  // namespace sagat::experiments
