// `sagat batch`: every candidate of every job scored on all cores (or MPI ranks), one
// checksummed result line per candidate, resumable after a crash. `sagat merge` joins shards.
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sagat/assessment/batch_jobs.h"
#include "sagat/batch/mpi_pool.h"
#include "sagat/batch/pool.h"
#include "sagat/batch/progress.h"
#include "sagat/batch/results_file.h"
#include "sagat/batch/shard.h"
#include "sagat/common/error.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct BatchArgs {
  std::string jobs, out, shard;
  int threads = 0, shards = 0;
  double timeout_s = 0;
  double log_interval_s = 10;
  bool resume = false, allow_changed_inputs = false, keep_timeouts = false, quiet = false;
};

// the shard's header: the batch's size in meta, the shard's results expected (merge checks)
std::string HeaderJson(const assessment::BatchPlan& plan, const batch::Shard& shard,
                       size_t shard_results) {
  const nlohmann::json meta = {{"jobs", plan.jobs.size()}, {"candidates", plan.items.size()}};
  return batch::MakeResultsHeader(plan.input_hash, shard.index, shard.count,
                                  static_cast<long long>(shard_results), meta.dump());
}

// A held result runs again when it timed out (a wall-clock stop, which another run may not
// hit) unless asked to keep it, or when the inputs changed and its job's hash is not the job's
// now (or the job is gone).
batch::RunAgainPredicate MakeRunAgain(const assessment::BatchPlan& plan, bool keep_timeouts) {
  auto job_hashes = std::make_shared<std::map<std::string, std::string>>();
  for (const auto& job : plan.jobs) (*job_hashes)[job.spec.id] = job.input_hash;
  return [job_hashes, keep_timeouts](const std::string& line, bool inputs_changed) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (!keep_timeouts &&
        j.value("status", "") == scenarios::StatusName(scenarios::RolloutStatus::kTimedOut)) {
      return true;
    }
    if (!inputs_changed) return false;
    const auto job = job_hashes->find(j.value("job", ""));
    return job == job_hashes->end() || j.value("job_hash", "") != job->second;
  };
}

// Per job: candidates, accepted, successes and the most confident; then counts per status.
void PrintSummary(const batch::ResultsContent& content, const std::string& path, size_t expected) {
  struct JobSummary {
    size_t candidates = 0, accepted = 0, succeeded = 0;
    std::string best;
    double best_confidence = -1;
    bool best_succeeded = false;
  };
  std::map<std::string, JobSummary> jobs;
  std::map<std::string, size_t> by_status;
  size_t failed = 0, succeeded = 0;
  for (const auto& [id, line] : content.by_id) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const std::string status = j.value("status", "?");
    ++by_status[status];
    scenarios::RolloutStatus parsed = scenarios::RolloutStatus::kError;
    failed += !scenarios::ParseStatus(status, &parsed) || scenarios::IsFailure(parsed);
    const bool ok = j.contains("success") && j["success"].value("ok", false);
    succeeded += ok;
    JobSummary& job = jobs[j.value("job", "?")];
    ++job.candidates;
    job.accepted += j.value("accepted", false);
    job.succeeded += ok;
    const double confidence = j.value("confidence", 0.0);
    if (confidence > job.best_confidence) {
      job.best_confidence = confidence;
      job.best = j.value("candidate", "?");
      job.best_succeeded = ok;
    }
  }
  std::printf("  %-22s %10s %9s %8s  %s\n", "job", "candidates", "accepted", "success",
              "most confident");
  for (const auto& [name, job] : jobs) {
    std::printf("  %-22s %10zu %9zu %8zu  %s (C = %.4g, %s)\n", name.c_str(), job.candidates,
                job.accepted, job.succeeded, job.best.c_str(), job.best_confidence,
                job.best_succeeded ? "success" : "failure");
  }
  std::printf("  %zu of %zu results in %s; %zu succeed by the ground truth, %zu failed rollouts\n",
              content.by_id.size(), expected, path.c_str(), succeeded, failed);
  for (const auto& [status, n] : by_status) std::printf("    %-18s %zu\n", status.c_str(), n);
  if (failed > 0) SetExitCode(kExitFailure);
}

void RunBatch(const BatchArgs& a, const batch::MpiSession* mpi);

// a candidate's runtime error is its result (the worker records it with its seed); a broken
// invariant ends the batch
constexpr batch::WorkerErrors kWorkerErrors = batch::WorkerErrors::kRecord;

void Run(const BatchArgs& a) {
  if (!batch::LaunchedUnderMpi()) return RunBatch(a, nullptr);
  const batch::MpiSession mpi(nullptr, nullptr);
  try {
    RunBatch(a, &mpi);
  } catch (const std::exception& e) {
    // the other ranks wait for work that will never come: end them all
    std::fprintf(stderr, "sagat: error (rank %d): %s\n", mpi.rank(), e.what());
    mpi.Abort(dynamic_cast<const InputError*>(&e) ? kExitBadInput : kExitFailure);
  }
}

void RunBatch(const BatchArgs& a, const batch::MpiSession* mpi) {
  const bool is_worker_rank = mpi != nullptr && mpi->rank() != 0;
  const assessment::CatalogueDirs catalogue{ScenariosDir() + "/objects", ScenariosDir() + "/tasks"};
  const auto jobs = assessment::ReadJobs(a.jobs, catalogue);
  const assessment::BatchPlan plan = assessment::PlanBatch(a.jobs, jobs);
  assessment::BatchOptions options;
  options.timeout_s = a.timeout_s;
  const auto make_worker = assessment::MakeBatchWorkerFactory(plan, options);
  if (is_worker_rank) {
    batch::RunPool(mpi, 0, {}, make_worker, nullptr, kWorkerErrors);
    return;
  }
  const batch::Shard shard = batch::FindShard(a.shard, nullptr, a.shards);
  const std::string out = batch::ShardPath(a.out, shard);
  const auto work = assessment::SelectWork(plan, shard.index, shard.count, {});
  const batch::ResumeState resume =
      batch::PrepareResume(out, plan.input_hash, work, a.resume, a.allow_changed_inputs,
                           MakeRunAgain(plan, a.keep_timeouts));
  const std::string header = HeaderJson(plan, shard, work.size());
  CreateOutputFolders({out});
  const batch::ResultsContent& existing = resume.existing;
  const std::vector<batch::WorkItem>& todo = resume.todo;
  const size_t already = resume.already;
  std::printf("sagat batch: %zu jobs, %zu candidates", plan.jobs.size(), plan.items.size());
  if (shard.count > 1)
    std::printf("; shard %d/%d (%s): %zu", shard.index, shard.count, shard.origin.c_str(),
                work.size());
  if (already > 0 || resume.again > 0)
    std::printf("; %zu done before, %zu to run", already, todo.size());
  if (resume.again > 0)
    std::printf(" (%zu of them again: %s)", resume.again,
                resume.inputs_changed ? "timed out, or their job's inputs changed" : "timed out");
  if (existing.invalid_lines > 0)
    std::printf("; %zu torn or invalid lines skipped", existing.invalid_lines);
  std::printf("\n");
  std::fflush(stdout);

  if (todo.empty()) {
    batch::RunPool(mpi, a.threads, {}, make_worker, nullptr, kWorkerErrors);  // frees MPI workers
    if (!existing.exists) batch::ResultsAppender header_only(out, header);    // empty shard
  } else {
    batch::ResultsAppender appender(out, header);
    batch::Progress progress(work.size(), already, a.quiet ? nullptr : stderr, a.log_interval_s);
    auto on_result = [&](batch::ItemResult result) {
      appender.Append(result.json);
      progress.Add(result.failed);
    };
    if (mpi != nullptr) {
      std::printf("  %d MPI ranks: rank 0 hands out the work and writes, %d run rollouts\n",
                  mpi->size(), mpi->size() - 1);
      std::fflush(stdout);
    }
    batch::RunPool(mpi, a.threads, todo, make_worker, on_result, kWorkerErrors);
    progress.Finish();
  }
  if (resume.inputs_changed) {
    // every result of this shard's work is now of the current inputs; any other (a job no
    // longer in the jobs file) is set aside, not lost
    std::set<std::string> current;
    for (const batch::WorkItem& item : work) current.insert(item.id);
    const std::string aside = out + ".stale";
    if (const size_t n = batch::SetAsideResults(out, header, current, aside); n > 0)
      std::printf("  %zu results of jobs no longer in the jobs file moved to %s\n", n,
                  aside.c_str());
  } else {
    batch::SortResultsFile(out, header);
  }
  PrintSummary(batch::ReadResults(out), out, work.size());
}

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

void RunMerge(const MergeArgs& a) {
  CreateOutputFolders({a.out});
  const batch::MergeReport report = batch::MergeResultsFiles(a.inputs, a.out);
  std::printf("sagat merge: %zu results from %zu files into %s\n", report.results, a.inputs.size(),
              a.out.c_str());
  const batch::ResultsContent merged = batch::ReadResults(a.out);
  PrintSummary(merged, a.out,
               merged.expected >= 0 ? static_cast<size_t>(merged.expected) : report.results);
  if (!report.problems.empty()) {
    std::fprintf(stderr,
                 "sagat merge: INCOMPLETE (%zu problems; the valid results were written):\n",
                 report.problems.size());
    for (const std::string& problem : report.problems)
      std::fprintf(stderr, "  %s\n", problem.c_str());
    SetExitCode(kExitFailure);
  }
}

}  // namespace

void AddBatchCommand(CLI::App* app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app->add_subcommand(
      "batch", "Score every candidate of every job (threads or MPI ranks), resumable");
  cmd->add_option("--jobs", args->jobs, "jobs file, JSON Lines (see README)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "results file, JSON Lines with a checksum per line")
      ->required();
  cmd->add_option("--threads", args->threads, "worker threads (0: the CPUs this process may use)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "continue an existing results file, skipping finished candidates");
  cmd->add_flag("--allow-changed-inputs", args->allow_changed_inputs,
                "resume even though the inputs' hash changed: the results of jobs whose inputs "
                "changed run again, those of jobs no longer in the file are moved to OUT.stale");
  cmd->add_flag("--keep-timeouts", args->keep_timeouts,
                "on --resume, keep timed-out results instead of running them again");
  auto* shard = cmd->add_option("--shard", args->shard,
                                "run shard i of n (i/n); default: the job array's index (Slurm, "
                                "SGE, LSF, PBS, Kubernetes; see README)");
  auto* shards = cmd->add_option("--shards", args->shards,
                                 "how many shards the job array has, where its scheduler does "
                                 "not say (LSF, PBS, Kubernetes; or SAGAT_SHARDS)")
                     ->check(CLI::PositiveNumber);
  shard->excludes(shards);
  shards->excludes(shard);
  cmd->add_option("--timeout", args->timeout_s,
                  "seconds per rollout before it is stopped (0: none)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--log-interval", args->log_interval_s,
                  "seconds between progress lines when not on a terminal")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress display");
  cmd->callback([args] { Run(*args); });

  auto merge = std::make_shared<MergeArgs>();
  CLI::App* m =
      app->add_subcommand("merge", "Join the results of a batch's shards into one sorted file");
  m->add_option("inputs", merge->inputs, "shard results files")
      ->required()
      ->check(CLI::ExistingFile);
  m->add_option("--out", merge->out, "merged results file")->required();
  m->callback([merge] { RunMerge(*merge); });
}

}  // namespace sagat::tools
