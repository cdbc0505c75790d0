#pragma once
/// @file
/// The experiment's report: `report.md` with Table I, the rejection rates, the spatial
/// similarity d_h, the one-shot efficiency, the ROC curves and the pictures; CSV tables beside
/// it; and the raw records every number comes from (JSON Lines):
///  - `selection.jsonl`: every candidate's selection rollout (object, task, one-shot position,
///    and assessment::EvaluationToJson's fields without timing);
///  - `trials.jsonl`: every perturbed trial of every pick (arm, grasp, trial index, seed,
///    the selection seed, friction, fill, particles, pose error, target offset, status,
///    success, the failed criteria and their texts, final liquid fractions);
///  - `cells.jsonl`: per object and task, the picks, costs and counts derived from the above.
/// Wall-clock figures go to `timing.json` only, so the rest is bit-identical for the same
/// configuration whatever the thread count.

#include <cstdint>
#include <string>
#include <vector>

#include "sagat/experiments/runner.h"

namespace sagat::experiments {

/// A success rate with its Wilson score interval. Value type.
struct Rate {
  int successes = 0;
  int trials = 0;
  double rate = 0;           ///< successes / trials (0 when there are none)
  double low = 0, high = 0;  ///< the 95 % Wilson interval
};

/// The rate of `successes` in `trials` with the Wilson 95 % interval (z = 1.96).
Rate CalcWilsonRate(int successes, int trials);

/// "5/20 = 25.0 % [11.2, 46.9]": how the report writes a rate.
std::string FormatRate(const Rate& rate);

/// One cell's successes of two arms in the same paired trials. Value type.
struct PairedCell {
  int group = 0;        ///< the stratum (the task): resampled within, averaged over
  int successes_a = 0;  ///< the reference arm (e.g. stand-alone)
  int successes_b = 0;  ///< the compared arm (e.g. +sagat)
  int trials = 0;       ///< of each arm
};

/// The difference b − a of paired arms over cells. Value type.
struct PairedDifference {
  double difference = 0;      ///< mean over the groups of (Σ s_b − Σ s_a) / Σ trials
  double low = 0, high = 0;   ///< 95 % percentile interval of a paired bootstrap over cells
  int cells = 0;              ///< cells with trials
  int better = 0, worse = 0;  ///< cells where b has more / fewer successes than a
  double sign_p = 1;          ///< exact two-sided sign test over the cells that differ
  bool contains_zero() const { return low <= 0 && high >= 0; }
};

/// The paired difference of `cells` with its bootstrap interval (`resamples` draws of the
/// cells with replacement within each group, seeded by `seed`) and the exact sign test.
PairedDifference CalcPairedDifference(const std::vector<PairedCell>& cells, int resamples = 2000,
                                      uint64_t seed = 1);

/// The exact two-sided sign test: the probability, with p = ½ per cell, of a split at least as
/// uneven as `better` : `worse`.
double CalcSignTestP(int better, int worse);

/// Writes every output into `dir` (created if needed; each file atomically).
/// @return the files written, report.md first.
/// @throws InputError if a file cannot be written.
std::vector<std::string> WriteExperimentReport(const ExperimentResult& result,
                                               const std::string& dir);

/// The headline in one sentence: over the cells where a choice exists (some selection rollouts
/// succeed and some fail), the mean over tasks of +sagat (Algorithm 1) − stand-alone with its
/// paired bootstrap interval and sign test, the arg max's and the oracle's, and whether the
/// interval contains 0.
std::string FormatHeadline(const ExperimentResult& result);

/// Table I as text for the terminal: per task and the mean, the three arms.
std::string FormatTableOne(const ExperimentResult& result);

/// The cells not evaluated, a line each per object and task (the first seed's reason), with
/// the seeds it was skipped in when the configuration has several: "handover on ashtray (the
/// object has no grasp region for the task) in seeds 1, 2".
std::vector<std::string> FormatSkippedCells(const ExperimentResult& result);

/// Per task, the ROC AUC of C against the selection rollouts' ground truth: pooled over the
/// objects (with its stratified bootstrap 95 % interval, 2000 resamples, seed 1) and within each
/// object that has both classes (the minimum and the mean), as terminal lines.
std::string FormatAucSummary(const ExperimentResult& result);

}  // namespace sagat::experiments
