#include "sagat/experiments/report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sagat/assessment/threshold.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/common/rng.h"
#include "sagat/common/statistics.h"
#include "sagat/experiments/plots.h"

namespace sagat::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

std::string Percent(double fraction) { return Format("%.1f %%", 100 * fraction); }

// arm 0 stand-alone, 1 +sagat (Algorithm 1), 2 +sagat arg max, 3 oracle, 4 stand-alone with
// the hand-frame policy
const ArmResult& Arm(const CellResult& cell, int arm) { return cell.arm(arm); }
const char* kArmNames[kNumArms] = {"stand-alone", "+sagat", "+sagat arg max", "oracle",
                                   "stand-alone, hand-frame policy"};

// the cells' task names in the configuration's order
std::vector<std::string> TaskNames(const ExperimentResult& r) {
  std::vector<std::string> names;
  for (const CellResult& c : r.cells) {
    if (std::find(names.begin(), names.end(), c.task) == names.end()) names.push_back(c.task);
  }
  return names;
}

// Table I's rates leave out the infeasible cells (no grasp we tried can do the task there)
Rate TaskRate(const ExperimentResult& r, const std::string& task, int arm) {
  int s = 0, n = 0;
  for (const CellResult& c : r.cells) {
    if (c.task != task || c.infeasible) continue;
    s += Arm(c, arm).successes();
    n += static_cast<int>(Arm(c, arm).trials.size());
  }
  return CalcWilsonRate(s, n);
}

Rate AllRate(const ExperimentResult& r, int arm) {
  int s = 0, n = 0;
  for (const CellResult& c : r.cells) {
    if (c.infeasible) continue;
    s += Arm(c, arm).successes();
    n += static_cast<int>(Arm(c, arm).trials.size());
  }
  return CalcWilsonRate(s, n);
}

double MeanOverTasks(const ExperimentResult& r, int arm) {
  const auto tasks = TaskNames(r);
  double sum = 0;
  int counted = 0;
  for (const auto& t : tasks) {
    const Rate rate = TaskRate(r, t, arm);
    if (rate.trials == 0) continue;  // every cell of the task infeasible
    sum += rate.rate;
    ++counted;
  }
  return counted ? sum / counted : 0;
}

// The paired cells of arm b against arm a over the feasible cells that pass `keep`, grouped by
// task (index in `tasks`; a single task when `task` is given).
std::vector<PairedCell> PairedCells(const ExperimentResult& r,
                                    const std::vector<std::string>& tasks, int a, int b,
                                    const std::function<bool(const CellResult&)>& keep,
                                    const std::string& task = "") {
  std::vector<PairedCell> cells;
  for (const CellResult& c : r.cells) {
    if (c.infeasible || !keep(c) || (!task.empty() && c.task != task)) continue;
    if (Arm(c, a).trials.empty() || Arm(c, b).trials.empty()) continue;
    const int group =
        static_cast<int>(std::find(tasks.begin(), tasks.end(), c.task) - tasks.begin());
    cells.push_back({group, Arm(c, a).successes(), Arm(c, b).successes(),
                     static_cast<int>(Arm(c, a).trials.size())});
  }
  return cells;
}

std::string FormatDifference(const PairedDifference& d) {
  return Format("%+.1f points [%+.1f, %+.1f]", 100 * d.difference, 100 * d.low, 100 * d.high);
}

// "the stand-alone pick with the hand-frame policy: pour 12.5 %, …; mean 30.1 % (−46.8 points)"
std::string DescribeHandFrameArm(const ExperimentResult& r) {
  std::string out = "the stand-alone pick with the hand-frame policy (the taught hand path):";
  const std::vector<std::string> tasks = TaskNames(r);
  for (size_t i = 0; i < tasks.size(); ++i) {
    out += (i ? ", " : " ") + tasks[i] + " " + Percent(TaskRate(r, tasks[i], kHandFrameArm).rate);
  }
  const double hand = MeanOverTasks(r, kHandFrameArm), object = MeanOverTasks(r, 0);
  return out + Format("; mean %s (%+.1f points against the object-centric policy)",
                      Percent(hand).c_str(), 100 * (hand - object));
}

// The paper's novel objects (Table I of the paper is over these)
bool IsPaperObject(const CellResult& c) {
  return c.object == "travel_mug" || c.object == "measuring_spoon" || c.object == "glass";
}

// "handover on ashtray, pour on bowl": the infeasible cells of the result, each object and task
// once (with several seeds: "pour on bowl (seeds 1, 3)")
std::string InfeasibleList(const ExperimentResult& r) {
  std::vector<std::pair<std::string, std::string>> order;  // (task on object, seeds)
  for (const CellResult& c : r.cells) {
    if (!c.infeasible) continue;
    const std::string name = c.task + " on " + c.object;
    auto it =
        std::find_if(order.begin(), order.end(), [&](const auto& e) { return e.first == name; });
    if (it == order.end()) it = order.insert(order.end(), {name, ""});
    it->second += (it->second.empty() ? "" : ", ") + std::to_string(c.seed);
  }
  std::string list;
  for (const auto& [name, seeds] : order) {
    if (!list.empty()) list += ", ";
    list += name;
    if (r.config.seeds.size() > 1)
      list += (seeds.find(',') == std::string::npos ? " (seed " : " (seeds ") + seeds + ")";
  }
  return list;
}

double Mean(const std::vector<int>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// failed criteria of an arm's trials: name → count, and one example text each
std::map<std::string, std::pair<int, std::string>> FailureCounts(
    const std::vector<const ArmResult*>& arms) {
  std::map<std::string, std::pair<int, std::string>> counts;
  for (const ArmResult* arm : arms) {
    for (const TrialResult& t : arm->trials) {
      for (size_t i = 0; i < t.failed.size(); ++i) {
        auto& entry = counts[t.failed[i]];
        ++entry.first;
        if (entry.second.empty() && i < t.reasons.size()) entry.second = t.reasons[i];
      }
    }
  }
  return counts;
}

std::string FailureText(const std::map<std::string, std::pair<int, std::string>>& counts) {
  if (counts.empty()) return "–";
  std::vector<std::pair<int, std::string>> sorted;
  for (const auto& [name, entry] : counts) sorted.push_back({-entry.first, name});
  std::sort(sorted.begin(), sorted.end());
  std::string text;
  for (const auto& [negative, name] : sorted) {
    if (!text.empty()) text += ", ";
    text += name + " " + std::to_string(-negative) + " (e.g. " + counts.at(name).second + ")";
  }
  return text;
}

std::string Csv(const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      const bool quote = row[i].find_first_of(",\"\n") != std::string::npos;
      if (!quote) {
        out += row[i];
        continue;
      }
      out += '"';
      for (const char ch : row[i]) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      out += '"';
    }
    out += '\n';
  }
  return out;
}

std::string Num(double v, int digits = 6) { return Format("%.*g", digits, v); }

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// ----- raw records -----

std::string SelectionLines(const ExperimentResult& r) {
  std::string out;
  for (const CellResult& c : r.cells) {
    std::vector<int> position(c.candidates.size(), -1);
    for (size_t p = 0; p < c.one_shot_order.size(); ++p)
      position[static_cast<size_t>(c.one_shot_order[p])] = static_cast<int>(p);
    for (size_t i = 0; i < c.candidates.size(); ++i) {
      json line = json::parse(assessment::EvaluationToJson(c.candidates[i], false));
      json head = {{"object", c.object}, {"task", c.task},
                   {"index", i},         {"one_shot_position", position[i]},
                   {"delta", c.delta},   {"particles", c.particles}};
      head.update(line);
      out += head.dump() + "\n";
    }
  }
  return out;
}

json TrialJson(const CellResult& c, const ArmResult& arm, const TrialResult& t) {
  const TrialParams& p = t.params;
  const double angle = p.rotation_offset.norm();
  json j = {
      {"object", c.object},
      {"task", c.task},
      {"arm", arm.arm},
      {"grasp", arm.grasp_id},
      {"shared_with_other_arm", c.same_pick},
      {"trial", p.index},
      {"seed", p.seed},
      {"selection_seed", c.candidates[static_cast<size_t>(arm.candidate)].seed},
      {"friction", p.friction},
      {"fill", p.fill},
      {"particles", p.particles},
      {"position_offset_mm", ToVector(p.position_offset * 1e3)},
      {"rotation_offset_deg", angle * 180 / M_PI},
      {"rotation_axis",
       angle > 0 ? ToVector(p.rotation_offset / angle) : std::vector<double>{0, 0, 0}},
      {"target_offset_mm", p.moves_target ? json(ToVector(p.target_offset * 1e3)) : json(nullptr)},
      {"status", scenarios::StatusName(t.status)},
      {"success", t.success},
      {"failed", t.failed},
      {"reasons", t.reasons},
      {"liquid", {{"in_source", t.in_source}, {"in_target", t.in_target}, {"spilled", t.spilled}}}};
  return j;
}

std::string TrialLines(const ExperimentResult& r) {
  std::string out;
  for (const CellResult& c : r.cells) {
    for (int a = 0; a < kNumArms; ++a) {
      for (const TrialResult& t : Arm(c, a).trials) out += TrialJson(c, Arm(c, a), t).dump() + "\n";
    }
  }
  return out;
}

json ArmJson(const ArmResult& arm) {
  return {{"grasp", arm.grasp_id},
          {"candidate", arm.candidate},
          {"confidence", arm.confidence},
          {"accepted", arm.accepted},
          {"selection_success", arm.selection_success},
          {"fallback", arm.fallback},
          {"d_h_m", arm.d_h},
          {"successes", arm.successes()},
          {"trials", arm.trials.size()},
          {"contact_sheet", arm.contact_sheet}};
}

std::string CellLines(const ExperimentResult& r) {
  std::string out;
  for (const CellResult& c : r.cells) {
    std::vector<std::string> order;
    for (const int i : c.one_shot_order)
      order.push_back(c.candidates[static_cast<size_t>(i)].grasp.id);
    json j = {{"object", c.object},
              {"task", c.task},
              {"capacity", c.capacity},
              {"particles", c.particles},
              {"sampled", c.sampled},
              {"in_region_found", c.in_region_found},
              {"candidates", c.candidates.size()},
              {"delta", c.delta},
              {"rejected", c.rejected},
              {"selection_successes", c.selection_successes},
              {"one_shot",
               {{"found", c.one_shot_found},
                {"rollouts", c.one_shot_rollouts},
                {"choice_succeeded", c.one_shot_first_success},
                {"order", order}}},
              {"random_order",
               {{"permutations", c.random_order_rollouts.size()},
                {"mean_rollouts", Mean(c.random_order_rollouts)},
                {"median_rollouts", Median(c.random_order_rollouts)}}},
              {"exhaustive_rollouts", c.exhaustive_rollouts},
              {"same_pick", c.same_pick},
              {"stand_alone", ArmJson(c.stand_alone)},
              {"sagat", ArmJson(c.sagat)},
              {"sagat_argmax", ArmJson(c.sagat_argmax)},
              {"oracle", ArmJson(c.oracle)},
              {"stand_alone_hand", ArmJson(c.stand_alone_hand)},
              {"random_in_region", c.random_in_region},
              {"seed", c.seed},
              {"choice_exists", c.choice_exists()},
              {"auc", c.auc < 0 ? json(nullptr) : json(c.auc)},
              {"infeasible", c.infeasible}};
    out += j.dump() + "\n";
  }
  return out;
}

// ----- ROC -----

struct RocData {
  std::vector<double> confidence;
  std::vector<bool> success;
  std::vector<double> fpr, tpr, thresholds;  // one point per distinct threshold, from (0, 0)
  double auc = -1;                           // −1: one class only
  double delta = 0, delta_fpr = 0, delta_tpr = 0;
  int positives = 0, negatives = 0;
};

// The selection rollouts' C and ground truth of a task, of every object or of one.
void CollectSelectionScores(const ExperimentResult& r, const std::string& task,
                            const std::string* object, std::vector<double>* confidence,
                            std::vector<bool>* success) {
  for (const CellResult& c : r.cells) {
    if (c.task != task || (object != nullptr && c.object != *object)) continue;
    for (const auto& e : c.candidates) {
      confidence->push_back(e.confidence.confidence);
      success->push_back(e.run.success.success);
    }
  }
}

RocData CalcRoc(const ExperimentResult& r, const std::string& task) {
  RocData roc;
  for (const CellResult& c : r.cells)
    if (c.task == task) roc.delta = c.delta;
  CollectSelectionScores(r, task, nullptr, &roc.confidence, &roc.success);
  for (const bool s : roc.success) (s ? roc.positives : roc.negatives)++;
  if (roc.positives > 0 && roc.negatives > 0)
    roc.auc = assessment::CalcRocAuc(roc.confidence, roc.success);
  std::vector<size_t> order(roc.confidence.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return roc.confidence[a] > roc.confidence[b]; });
  const double p = std::max(1, roc.positives), n = std::max(1, roc.negatives);
  int tp = 0, fp = 0;
  roc.fpr.push_back(0);
  roc.tpr.push_back(0);
  roc.thresholds.push_back(std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < order.size(); ++i) {
    (roc.success[order[i]] ? tp : fp)++;
    if (i + 1 < order.size() && roc.confidence[order[i + 1]] == roc.confidence[order[i]]) continue;
    roc.fpr.push_back(fp / n);
    roc.tpr.push_back(tp / p);
    roc.thresholds.push_back(roc.confidence[order[i]]);
  }
  int tp_delta = 0, fp_delta = 0;
  for (size_t i = 0; i < roc.confidence.size(); ++i) {
    if (roc.confidence[i] > roc.delta) (roc.success[i] ? tp_delta : fp_delta)++;
  }
  roc.delta_fpr = fp_delta / n;
  roc.delta_tpr = tp_delta / p;
  return roc;
}

// What the report's sections share. Built once by WriteExperimentReport.
struct ReportContext {
  const ExperimentResult& result;
  std::vector<std::string> tasks, objects;  // in the configuration's order
  std::map<std::string, double> demo_mean;  // task → the demonstrations' mean d_h
  std::map<std::string, RocData> rocs;      // task → its pooled ROC
};

}  // namespace

double CalcSignTestP(int better, int worse) {
  const int n = better + worse;
  if (n == 0) return 1;
  const int k = std::min(better, worse);
  // Σ_{i ≤ k} C(n, i) / 2^n, in logs
  double tail = 0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  }
  return std::min(1.0, 2 * tail);
}

PairedDifference CalcPairedDifference(const std::vector<PairedCell>& cells, int resamples,
                                      uint64_t seed) {
  PairedDifference d;
  std::map<int, std::vector<const PairedCell*>> groups;
  for (const PairedCell& c : cells) {
    if (c.trials <= 0) continue;
    groups[c.group].push_back(&c);
    ++d.cells;
    d.better += c.successes_b > c.successes_a;
    d.worse += c.successes_b < c.successes_a;
  }
  d.sign_p = CalcSignTestP(d.better, d.worse);
  if (groups.empty()) return d;
  // the mean over the groups of the pooled difference of the given cells
  auto statistic = [&](const std::map<int, std::vector<const PairedCell*>>& g) {
    double sum = 0;
    for (const auto& [group, members] : g) {
      double delta = 0, trials = 0;
      for (const PairedCell* c : members) {
        delta += c->successes_b - c->successes_a;
        trials += c->trials;
      }
      sum += delta / trials;
    }
    return sum / g.size();
  };
  d.difference = statistic(groups);
  std::mt19937_64 rng = MakeGenerator(seed);
  std::vector<double> draws;
  std::map<int, std::vector<const PairedCell*>> resample;
  for (int b = 0; b < resamples; ++b) {
    for (const auto& [group, members] : groups) {
      auto& drawn = resample[group];
      drawn.clear();
      for (size_t i = 0; i < members.size(); ++i) drawn.push_back(members[rng() % members.size()]);
    }
    draws.push_back(statistic(resample));
  }
  std::sort(draws.begin(), draws.end());
  d.low = draws[static_cast<size_t>(std::floor(0.025 * (draws.size() - 1)))];
  d.high = draws[static_cast<size_t>(std::ceil(0.975 * (draws.size() - 1)))];
  return d;
}

Rate CalcWilsonRate(int successes, int trials) {
  Rate r;
  r.successes = successes;
  r.trials = trials;
  if (trials <= 0) return r;
  const double z = 1.96, n = trials, p = double(successes) / n;
  r.rate = p;
  const double denominator = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / denominator;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator;
  r.low = std::max(0.0, centre - half);
  r.high = std::min(1.0, centre + half);
  return r;
}

std::string FormatRate(const Rate& r) {
  return Format("%d/%d = %.1f %% [%.1f, %.1f]", r.successes, r.trials, 100 * r.rate, 100 * r.low,
                100 * r.high);
}

std::string FormatHeadline(const ExperimentResult& r) {
  const std::vector<std::string> tasks = TaskNames(r);
  const auto choice = [](const CellResult& c) { return c.choice_exists(); };
  int cells = 0;
  for (const CellResult& c : r.cells) cells += !c.infeasible && c.choice_exists();
  if (cells == 0) {
    return "No cell has a choice (in every one the selection rollouts all succeed or all fail), "
           "so no selector can differ from the stand-alone pick here.";
  }
  const PairedDifference sagat = CalcPairedDifference(PairedCells(r, tasks, 0, 1, choice));
  const PairedDifference argmax = CalcPairedDifference(PairedCells(r, tasks, 0, 2, choice));
  const PairedDifference oracle = CalcPairedDifference(PairedCells(r, tasks, 0, 3, choice));
  return Format(
      "Where a choice exists (%d of %zu cells, %s), +sagat (Algorithm 1) changes the "
      "mean success over tasks by %s against the stand-alone pick (better in %d cells, "
      "worse in %d, sign test p = %.3g; the 95 %% interval %s 0); the arg max of C by "
      "%s; the oracle pick is %s above stand-alone.",
      cells, r.cells.size(), DescribeSeeds(r.config).c_str(), FormatDifference(sagat).c_str(),
      sagat.better, sagat.worse, sagat.sign_p, sagat.contains_zero() ? "contains" : "excludes",
      FormatDifference(argmax).c_str(), FormatDifference(oracle).c_str());
}

std::string FormatTableOne(const ExperimentResult& r) {
  std::string out = Format("  %-10s %-30s %-30s %-12s %-30s %s\n", "task", "stand-alone",
                           "+sagat (Alg. 1)", "difference", "+sagat arg max", "difference");
  for (const std::string& task : TaskNames(r)) {
    const Rate a = TaskRate(r, task, 0), b = TaskRate(r, task, 1), m = TaskRate(r, task, 2);
    out += Format("  %-10s %-30s %-30s %+5.1f points %-30s %+.1f points\n", task.c_str(),
                  FormatRate(a).c_str(), FormatRate(b).c_str(), 100 * (b.rate - a.rate),
                  FormatRate(m).c_str(), 100 * (m.rate - a.rate));
  }
  const double a = MeanOverTasks(r, 0), b = MeanOverTasks(r, 1), m = MeanOverTasks(r, 2);
  out +=
      Format("  %-10s %-30s %-30s %+5.1f points %-30s %+.1f points\n", "mean", Percent(a).c_str(),
             Percent(b).c_str(), 100 * (b - a), Percent(m).c_str(), 100 * (m - a));
  out += "  " + DescribeHandFrameArm(r) + "\n";
  const std::string infeasible = InfeasibleList(r);
  if (!infeasible.empty())
    out += "  infeasible (no grasp tried succeeded; left out of the rates): " + infeasible + "\n";
  return out;
}

std::vector<std::string> FormatSkippedCells(const ExperimentResult& result) {
  struct Group {
    const SkippedCell* first;
    std::string seeds;
  };
  std::vector<Group> groups;
  for (const SkippedCell& skip : result.skipped) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.first->task == skip.task && g.first->object == skip.object;
    });
    if (it == groups.end()) it = groups.insert(groups.end(), {&skip, ""});
    it->seeds += (it->seeds.empty() ? "" : ", ") + std::to_string(skip.seed);
  }
  std::vector<std::string> lines;
  for (const Group& g : groups) {
    lines.push_back(g.first->task + " on " + g.first->object + " (" + g.first->reason + ")" +
                    (result.config.seeds.size() > 1 ? " in seeds " + g.seeds : ""));
  }
  return lines;
}

std::string FormatAucSummary(const ExperimentResult& r) {
  std::string out;
  for (const std::string& task : TaskNames(r)) {
    const RocData roc = CalcRoc(r, task);
    std::string pooled = "one class";
    if (roc.auc >= 0) {
      double low = 0, high = 0;
      assessment::CalcAucInterval(roc.confidence, roc.success, 2000, 0.95, 1, &low, &high);
      pooled = Format("%.3f [%.3f, %.3f]", roc.auc, low, high);
    }
    double min_within = 2, sum = 0;
    int both = 0;
    for (const CellResult& c : r.cells) {
      if (c.task != task || c.auc < 0) continue;
      min_within = std::min(min_within, c.auc);
      sum += c.auc;
      ++both;
    }
    out += Format("  ROC AUC %-9s pooled %s (%d / %d); within object: ", task.c_str(),
                  pooled.c_str(), roc.positives, roc.negatives);
    out +=
        both ? Format("min %.3f, mean %.3f over %d %s with both classes\n", min_within, sum / both,
                      both, r.config.seeds.size() > 1 ? "cells (object x seed)" : "objects")
             : std::string("no object has both classes\n");
  }
  return out;
}

namespace {

// The CSV tables, the ROC points per task and the raw records.
void WriteTables(const ReportContext& x,
                 const std::function<void(const std::string&, const std::string&)>& write) {
  const ExperimentResult& r = x.result;
  // CSV tables
  std::vector<std::vector<std::string>> table1 = {{"task", "object", "arm", "grasp", "successes",
                                                   "trials", "rate", "wilson_low", "wilson_high",
                                                   "infeasible"}};
  const int table_arms[] = {0, 1, 2, kHandFrameArm};
  for (const CellResult& c : r.cells) {
    for (const int a : table_arms) {
      const ArmResult& arm = Arm(c, a);
      const Rate rate = CalcWilsonRate(arm.successes(), static_cast<int>(arm.trials.size()));
      table1.push_back({c.task, c.object, arm.arm, arm.grasp_id, std::to_string(rate.successes),
                        std::to_string(rate.trials), Num(rate.rate), Num(rate.low), Num(rate.high),
                        c.infeasible ? "1" : "0"});
    }
  }
  for (const std::string& task : x.tasks) {
    for (const int a : table_arms) {
      const Rate rate = TaskRate(r, task, a);
      table1.push_back({task, "all",
                        a == 0   ? "stand_alone"
                        : a == 1 ? "sagat"
                        : a == 2 ? "sagat_argmax"
                                 : "stand_alone_hand",
                        "", std::to_string(rate.successes), std::to_string(rate.trials),
                        Num(rate.rate), Num(rate.low), Num(rate.high), ""});
    }
  }
  std::vector<std::vector<std::string>> rejection = {{"task", "object", "candidates", "rejected",
                                                      "rejection_rate", "selection_failures",
                                                      "delta"}};
  std::vector<std::vector<std::string>> spatial = {
      {"task", "object", "arm", "grasp", "d_h_cm", "demo_mean_cm"}};
  std::vector<std::vector<std::string>> efficiency = {
      {"task", "object", "candidates", "one_shot_found", "one_shot_rollouts",
       "random_mean_rollouts", "random_median_rollouts", "exhaustive_rollouts"}};
  for (const CellResult& c : r.cells) {
    const int n = static_cast<int>(c.candidates.size());
    rejection.push_back({c.task, c.object, std::to_string(n), std::to_string(c.rejected),
                         Num(double(c.rejected) / n), std::to_string(n - c.selection_successes),
                         Num(c.delta)});
    for (int a = 0; a < 2; ++a) {
      spatial.push_back({c.task, c.object, Arm(c, a).arm, Arm(c, a).grasp_id,
                         Num(100 * Arm(c, a).d_h), Num(100 * x.demo_mean.at(c.task))});
    }
    efficiency.push_back({c.task, c.object, std::to_string(n), c.one_shot_found ? "true" : "false",
                          std::to_string(c.one_shot_rollouts), Num(Mean(c.random_order_rollouts)),
                          Num(Median(c.random_order_rollouts)),
                          std::to_string(c.exhaustive_rollouts)});
  }

  for (const std::string& task : x.tasks) {
    const RocData& roc = x.rocs.at(task);
    std::vector<std::vector<std::string>> rows = {
        {"threshold", "false_positive_rate", "true_positive_rate"}};
    for (size_t i = 0; i < roc.fpr.size(); ++i)
      rows.push_back({Num(roc.thresholds[i], 10), Num(roc.fpr[i]), Num(roc.tpr[i])});
    write("roc_" + task + ".csv", Csv(rows));
  }
  write("table1.csv", Csv(table1));
  write("rejection.csv", Csv(rejection));
  write("spatial.csv", Csv(spatial));
  write("efficiency.csv", Csv(efficiency));
  write("selection.jsonl", SelectionLines(r));
  write("trials.jsonl", TrialLines(r));
  write("cells.jsonl", CellLines(r));
}

// table1.png and roc_<task>.png.
void WritePlots(const ReportContext& x, const std::string& dir, std::vector<std::string>* written) {
  const ExperimentResult& r = x.result;
  std::vector<std::string> plot_files;
  for (const std::string& task : x.tasks) {
    const RocData& roc = x.rocs.at(task);
    const std::string name = "roc_" + task + ".png";
    WriteRocPlot(dir + "/" + name, task, roc.fpr, roc.tpr, roc.auc, roc.delta, roc.delta_fpr,
                 roc.delta_tpr);
    written->push_back(dir + "/" + name);
  }
  {
    std::vector<double> rates[2], low[2], high[2];
    for (const std::string& task : x.tasks) {
      for (int a = 0; a < 2; ++a) {
        const Rate rate = TaskRate(r, task, a);
        rates[a].push_back(100 * rate.rate);
        low[a].push_back(100 * rate.low);
        high[a].push_back(100 * rate.high);
      }
    }
    WriteSuccessPlot(dir + "/table1.png", x.tasks, rates, low, high);
    written->push_back(dir + "/table1.png");
  }
}

void WritePairedTable(std::ostringstream& md, const ReportContext& x,
                      const std::function<bool(const CellResult&)>& keep);

// the configuration, the perturbations and the arms
void WriteIntroduction(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  const ExperimentConfig& cf = r.config;
  md << "# sagat experiment: " << cf.name << "\n\n";
  md << "**Headline.** " << FormatHeadline(r)
     << " The intervals of every arm, task and block of cells are under \"Paired differences\" "
        "below.\n\n";
  if (std::any_of(r.cells.begin(), r.cells.end(),
                  [](const CellResult& c) { return c.choice_exists() && !c.infeasible; })) {
    md << "Where a choice exists, each arm against the stand-alone pick:\n\n";
    WritePairedTable(md, x, [](const CellResult& c) { return c.choice_exists(); });
    md << "\n";
  }
  md << "Configuration `" << fs::path(cf.file).filename().string() << "`"
     << (cf.quick ? " (`--quick`)" : "") << ", library `"
     << fs::path(cf.library).filename().string() << "`, " << DescribeSeeds(cf) << ". "
     << x.objects.size() << " object" << (x.objects.size() == 1 ? "" : "s") << " × "
     << x.tasks.size() << " task" << (x.tasks.size() == 1 ? "" : "s")
     << "; per object and task up to " << cf.candidates_in_region
     << " candidates in G* (antipodal sampler, the detector score standing in for DeepGrasp), each "
        "forward simulated "
        "once with the camera (the selection rollouts); each arm's pick then runs in "
     << cf.trials << " perturbed trials judged by the task's ground truth.\n\n";
  const PerturbationRanges& p = cf.perturbations;
  md << "**Perturbations** (drawn per trial, the same draw for both arms of an object and task): "
        "gripper friction μ "
     << Format("uniform in [%.2f, %.2f]", p.friction.lo, p.friction.hi) << " (nominal 0.8); fill "
     << Format("× [%.2f, %.2f]", p.fill.lo, p.fill.hi)
     << " of the object's nominal particle count; a fresh seed (the particles' "
     << "spawn jitter); grasp pose error " << Format("%.1f mm", p.position_noise * 1e3)
     << " (uniform in a ball) and " << Format("%.1f°", p.rotation_noise * 180 / M_PI)
     << " (uniform angle, uniform axis) in the grasp frame; the pour target moved "
     << Format("%.0f mm", p.target_offset * 1e3)
     << " (uniform in a disc; the policy's goal follows the target). Trial seeds are never the "
        "selection rollout's "
        "(both are in `trials.jsonl`).\n\n";
  md << "**The arms.** *Stand-alone*: the candidate in G* with the highest detector score. "
        "*+sagat*: Algorithm 1 "
        "(one-shot order, the first candidate with C > δ). When no candidate passes δ, +sagat "
        "executes the "
        "candidate with the highest confidence (a fallback, counted below). *+sagat arg max*: the "
        "candidate with the highest confidence over all the candidates of the object and task "
        "(every one simulated), whether or not it passes δ.\n\n";
}

// Table I, per task and per object, and why trials failed
void WriteTableOne(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  md << "## Table I: task success\n\n";
  md << "Success over the perturbed trials, pooled over the objects; Wilson 95 % intervals in "
        "brackets.\n\n";
  md << "| task | stand-alone | +sagat (Algorithm 1) | difference | +sagat fallbacks | +sagat "
        "arg max | difference |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& task : x.tasks) {
    const Rate a = TaskRate(r, task, 0), b = TaskRate(r, task, 1), m = TaskRate(r, task, 2);
    int fallbacks = 0, cells = 0;
    for (const CellResult& c : r.cells) {
      if (c.task != task) continue;
      ++cells;
      fallbacks += c.sagat.fallback;
    }
    md << "| " << task << " | " << FormatRate(a) << " | " << FormatRate(b) << " | "
       << Format("%+.1f points", 100 * (b.rate - a.rate)) << " | " << fallbacks << " of " << cells
       << " objects | " << FormatRate(m) << " | " << Format("%+.1f points", 100 * (m.rate - a.rate))
       << " |\n";
  }
  md << "| mean over tasks | " << Percent(MeanOverTasks(r, 0)) << " | "
     << Percent(MeanOverTasks(r, 1)) << " | "
     << Format("%+.1f points", 100 * (MeanOverTasks(r, 1) - MeanOverTasks(r, 0))) << " | | "
     << Percent(MeanOverTasks(r, 2)) << " | "
     << Format("%+.1f points", 100 * (MeanOverTasks(r, 2) - MeanOverTasks(r, 0))) << " |\n";
  md << "| all trials | " << FormatRate(AllRate(r, 0)) << " | " << FormatRate(AllRate(r, 1))
     << " | | | " << FormatRate(AllRate(r, 2)) << " | |\n\n";
  md << "The policy's arm: " << DescribeHandFrameArm(r)
     << ". The same pick in the same trials, executed as the taught hand path from its grasp "
        "instead of the demonstrated motion of the object's action region.\n\n";
  if (const std::string infeasible = InfeasibleList(r); !infeasible.empty()) {
    md << "Infeasible, left out of the rates above (no candidate's selection rollout and no trial "
          "of any arm succeeded, so no grasp we tried can do the task there): "
       << infeasible << ".\n\n";
  }
  for (const std::string& line : FormatSkippedCells(r)) md << "Not evaluated: " << line << ".\n\n";
  md << "The paper (real and simulated PR2, three detectors) reports 79.2 % → 85.4 % mean success "
        "and +11.7 points on "
        "pour. The numbers above are this simulation's, measured as described; they are not tuned "
        "towards the paper's.\n\n";
  md << "![Table I](table1.png)\n\n";

  const bool several_seeds = r.config.seeds.size() > 1;
  md << "### Per object\n\n";
  md << (several_seeds ? "| task | object | seed " : "| task | object ")
     << "| stand-alone pick | stand-alone | +sagat pick | +sagat | difference "
        "| arg-max pick | +sagat arg max |\n|---|---|---|---|---|---|---|---|---|"
     << (several_seeds ? "---|" : "") << "\n";
  for (const CellResult& c : r.cells) {
    const Rate a =
        CalcWilsonRate(c.stand_alone.successes(), static_cast<int>(c.stand_alone.trials.size()));
    const Rate b = CalcWilsonRate(c.sagat.successes(), static_cast<int>(c.sagat.trials.size()));
    md << "| " << c.task << " | " << c.object << (c.infeasible ? " (infeasible)" : "") << " | ";
    if (several_seeds) md << c.seed << " | ";
    md << "`" << c.stand_alone.grasp_id << "` | " << FormatRate(a) << " | `" << c.sagat.grasp_id
       << "`" << (c.sagat.fallback ? " (fallback)" : "") << (c.same_pick ? " (same)" : "") << " | "
       << FormatRate(b) << " | " << Format("%+d", b.successes - a.successes) << " | `"
       << c.sagat_argmax.grasp_id << "`" << (c.sagat_argmax.accepted ? "" : " (below δ)") << " | "
       << FormatRate(CalcWilsonRate(c.sagat_argmax.successes(),
                                    static_cast<int>(c.sagat_argmax.trials.size())))
       << " |\n";
  }
  md << "\n### Why trials failed (ground truth)\n\n";
  md << "Failed criteria over all trials of each arm (a trial can fail several), with an example "
        "of each.\n\n";
  md << "| task | arm | failures | failed criteria |\n|---|---|---|---|\n";
  for (const std::string& task : x.tasks) {
    for (int a = 0; a < 2; ++a) {
      std::vector<const ArmResult*> arms;
      for (const CellResult& c : r.cells) {
        if (c.task == task) arms.push_back(&Arm(c, a));
      }
      const Rate rate = TaskRate(r, task, a);
      md << "| " << task << " | " << kArmNames[a] << " | " << rate.trials - rate.successes << " of "
         << rate.trials << " | " << FailureText(FailureCounts(arms)) << " |\n";
    }
  }
  md << "\nWhere the arms differ (successes of +sagat minus stand-alone, per object):\n\n";
  bool any_difference = false;
  for (const CellResult& c : r.cells) {
    const int d = c.sagat.successes() - c.stand_alone.successes();
    if (d == 0) continue;
    any_difference = true;
    const ArmResult& loser = d > 0 ? c.stand_alone : c.sagat;
    md << "- " << c.task << " on " << c.object << ": " << Format("%+d", d) << " ("
       << (d > 0 ? "+sagat won" : "+sagat lost") << "); the " << (d > 0 ? "stand-alone" : "+sagat")
       << " pick `" << loser.grasp_id << "` failed by " << FailureText(FailureCounts({&loser}))
       << ".\n";
  }
  if (!any_difference) md << "- none: on every object both arms succeeded equally often.\n";
}

// the rejection rates beside the ground truth's failures
void WriteRejection(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  md << "\n## Rejection rate\n\n";
  md << "The fraction of the G* candidates with C ≤ δ in their selection rollout (the paper's "
        "rejection figure), "
        "beside the fraction that failed by the ground truth in that same rollout.\n\n";
  md << "| task | δ | object | candidates | rejected (C ≤ δ) | failed (ground truth) "
        "|\n|---|---|---|---|---|---|\n";
  for (const CellResult& c : r.cells) {
    const int n = static_cast<int>(c.candidates.size());
    md << "| " << c.task << " | " << Format("%.4g", c.delta) << " | " << c.object << " | " << n
       << " | " << c.rejected << " (" << Percent(double(c.rejected) / n) << ") | "
       << n - c.selection_successes << " (" << Percent(double(n - c.selection_successes) / n)
       << ") |\n";
  }
  md << "\n| task | rejected, all objects | failed, all objects |\n|---|---|---|\n";
  for (const std::string& task : x.tasks) {
    int n = 0, rejected = 0, failed = 0;
    for (const CellResult& c : r.cells) {
      if (c.task != task) continue;
      n += static_cast<int>(c.candidates.size());
      rejected += c.rejected;
      failed += static_cast<int>(c.candidates.size()) - c.selection_successes;
    }
    md << "| " << task << " | " << FormatRate(CalcWilsonRate(rejected, n)) << " | "
       << FormatRate(CalcWilsonRate(failed, n)) << " |\n";
  }
}

// The paired-difference table over the cells that pass `keep`: per task and the mean, each arm
// against stand-alone with its bootstrap interval, the cells better / worse and the sign test.
void WritePairedTable(std::ostringstream& md, const ReportContext& x,
                      const std::function<bool(const CellResult&)>& keep) {
  const ExperimentResult& r = x.result;
  md << "| task | cells | stand-alone | +sagat − stand-alone | arg max − stand-alone | oracle "
        "− stand-alone | hand-frame policy − stand-alone | random in G* | sign test (+sagat) "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> rows = x.tasks;
  rows.push_back("");  // the mean over the tasks
  for (const std::string& task : rows) {
    PairedDifference d[kNumArms];
    for (int b = 1; b < kNumArms; ++b)
      d[b] = CalcPairedDifference(PairedCells(r, x.tasks, 0, b, keep, task));
    double sa = 0, random = 0;
    int n = 0, groups = 0;
    std::map<std::string, std::pair<double, int>> sa_by_task, random_by_task;
    for (const CellResult& c : r.cells) {
      if (c.infeasible || !keep(c) || (!task.empty() && c.task != task)) continue;
      auto& s = sa_by_task[c.task];
      s.first += c.stand_alone.trials.empty()
                     ? 0
                     : double(c.stand_alone.successes()) / c.stand_alone.trials.size();
      s.second += 1;
      random_by_task[c.task].first += c.random_in_region;
      ++n;
    }
    for (const auto& [t, v] : sa_by_task) {
      sa += v.first / v.second;
      random += random_by_task[t].first / v.second;
      ++groups;
    }
    if (n == 0) continue;
    const auto diff = [&](const PairedDifference& p) {
      return FormatDifference(p) + " " + std::to_string(p.better) + "/" + std::to_string(p.worse) +
             (p.contains_zero() ? " (interval contains 0)" : "");
    };
    const double gap = d[3].difference;
    md << "| " << (task.empty() ? "mean over tasks" : task) << " | " << n << " | "
       << Percent(sa / groups) << " | " << diff(d[1]) << " | " << diff(d[2]) << " | " << diff(d[3])
       << " | " << diff(d[kHandFrameArm]) << " | " << Percent(random / groups) << " | "
       << Format("p = %.3g", d[1].sign_p)
       << (gap > 0 ? Format("; +sagat closes %.0f %% of the gap to the oracle",
                            100 * d[1].difference / gap)
                   : std::string())
       << " |\n";
  }
}

// Replicates, the oracle and random arms, paired differences with intervals, the cells, and
// the paper's objects apart.
void WritePairedSection(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  const auto all = [](const CellResult&) { return true; };
  const auto choice = [](const CellResult& c) { return c.choice_exists(); };
  int differ = 0, none = 0, infeasible = 0, choices = 0;
  for (const CellResult& c : r.cells) {
    differ += c.stand_alone.candidate != c.sagat.candidate;
    none += c.selection_successes == 0;
    infeasible += c.infeasible;
    choices += c.choice_exists();
  }
  md << "\n## Paired differences, bounds and replicates\n\n";
  md << r.cells.size() << " cells (object × task × seed; " << DescribeSeeds(r.config)
     << "): " << differ << " where stand-alone and +sagat pick different grasps, " << none
     << " where no G* candidate succeeded in its selection rollout (no selector can help), "
     << infeasible << " infeasible (nothing succeeded at all; left out), and " << choices
     << " where a choice exists (some selection rollouts succeed and some fail).\n\n";
  md << "*Oracle*: the best detector score among the candidates whose selection rollout "
        "succeeded, judged in the same trials (an upper bound from this candidate set). *Random "
        "in G\\**: the fraction of selection rollouts that succeeded (the expected success of a "
        "uniformly random G* candidate in one nominal rollout; no trials). *Hand-frame policy*: "
        "the "
        "stand-alone pick in the same trials, executed as the taught hand path from its grasp "
        "(the policy before it became object-centric).\n\n";
  for (int scope = 0; scope < 3; ++scope) {
    const std::function<bool(const CellResult&)> keep =
        scope == 0   ? std::function<bool(const CellResult&)>(choice)
        : scope == 1 ? std::function<bool(const CellResult&)>(all)
                     : std::function<bool(const CellResult&)>(IsPaperObject);
    md << (scope == 0   ? "**Where a choice exists** (the headline)"
           : scope == 1 ? "**All feasible cells**"
                        : "**The paper's objects** (travel mug, measuring spoon, glass)")
       << ": difference to stand-alone in points, paired bootstrap 95 % interval over cells "
          "(2000 resamples, within each task), cells where the arm did better / worse, exact "
          "sign test.\n\n";
    WritePairedTable(md, x, keep);
    md << "\n";
  }
}

// the spatial similarity d_h
void WriteSpatial(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  md << "\n## Spatial similarity d_h\n\n";
  md << "The paper's d_h(S_O, g*) is the Euclidean distance between the segmented action region "
        "and the chosen grasp. "
        "Here: the distance in the object frame from the grasp centre (the origin of the gripper "
        "frame, between the "
        "pads) to the centre of the object's action-region part for the task (the opening for "
        "pour, the body for shake, "
        "the receiver's part for handover), in cm. The reference is the mean over the library's "
        "successful replays on "
        "the training object (its A): ";
  for (size_t i = 0; i < r.demo_spatial.size(); ++i) {
    md << (i ? ", " : "") << r.demo_spatial[i].task
       << Format(" %.2f cm (%zu replays)", 100 * r.demo_spatial[i].mean,
                 r.demo_spatial[i].d_h.size());
  }
  md << ".\n\n| task | object | d_h stand-alone (cm) | d_h +sagat (cm) | demonstrations' mean (cm) "
        "|\n|---|---|---|---|---|\n";
  for (const CellResult& c : r.cells) {
    md << "| " << c.task << " | " << c.object << " | " << Format("%.2f", 100 * c.stand_alone.d_h)
       << " | " << Format("%.2f", 100 * c.sagat.d_h) << " | "
       << Format("%.2f", 100 * x.demo_mean.at(c.task)) << " |\n";
  }
}

// the one-shot, random-order and exhaustive costs
void WriteEfficiency(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  const ExperimentConfig& cf = r.config;
  md << "\n## One-shot efficiency\n\n";
  md << "Rollouts spent until a candidate is accepted (C > δ), replayed on the selection rollouts: "
        "one-shot order "
        "(Algorithm 1), random order (mean and median over "
     << cf.random_orders
     << " seeded permutations) and exhaustive search (every candidate). When nothing passes, "
        "every order spends all candidates.\n\n";
  md << "| task | object | candidates | one-shot | random (mean / median) | exhaustive | one-shot "
        "choice succeeded |\n|---|---|---|---|---|---|---|\n";
  for (const CellResult& c : r.cells) {
    md << "| " << c.task << " | " << c.object << " | " << c.candidates.size() << " | "
       << c.one_shot_rollouts << (c.one_shot_found ? "" : " (none)") << " | "
       << Format("%.2f / %.1f", Mean(c.random_order_rollouts), Median(c.random_order_rollouts))
       << " | " << c.exhaustive_rollouts << " | "
       << (c.one_shot_found ? (c.one_shot_first_success ? "yes" : "no") : "–") << " |\n";
  }
  md << "\n| task | one-shot, total | random, total of the means | exhaustive, total "
        "|\n|---|---|---|---|\n";
  for (const std::string& task : x.tasks) {
    int one_shot = 0, exhaustive = 0;
    double random = 0;
    for (const CellResult& c : r.cells) {
      if (c.task != task) continue;
      one_shot += c.one_shot_rollouts;
      random += Mean(c.random_order_rollouts);
      exhaustive += c.exhaustive_rollouts;
    }
    md << "| " << task << " | " << one_shot << " | " << Format("%.1f", random) << " | "
       << exhaustive << " |\n";
  }
}

// the ROC of C against success, pooled and within object
void WriteRocSection(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  md << "\n## ROC of confidence against success\n\n";
  md << "Every selection rollout of the task (all objects): C against the ground truth of the "
        "same "
        "rollout; δ is "
        "the library's operating point (accept when C > δ).\n\n";
  md << "| task | successes / failures | AUC | at δ: true-positive rate | false-positive rate "
        "|\n|---|---|---|---|---|\n";
  for (const std::string& task : x.tasks) {
    const RocData& roc = x.rocs.at(task);
    md << "| " << task << " | " << roc.positives << " / " << roc.negatives << " | "
       << (roc.auc < 0 ? std::string("– (one class)") : Format("%.3f", roc.auc)) << " | "
       << Format("%.3f", roc.delta_tpr) << " | " << Format("%.3f", roc.delta_fpr) << " |\n";
  }
  const bool several_seeds = r.config.seeds.size() > 1;
  md << "\nWithin each object (the selection rollouts of one object and task"
     << (several_seeds ? ", pooled over the seeds" : "")
     << "; – where they are all one class), the pooled AUC's stratified bootstrap 95 % interval, "
        "and the smallest AUC of one "
     << (several_seeds ? "object and seed" : "object") << ":\n\n";
  md << "| task | pooled AUC [95 %] |";
  for (const std::string& o : x.objects) md << " " << o << " |";
  md << " min within | objects with both classes |\n|---|---|";
  for (size_t k = 0; k < x.objects.size(); ++k) md << "---|";
  md << "---|---|\n";
  for (const std::string& task : x.tasks) {
    const RocData& roc = x.rocs.at(task);
    md << "| " << task << " | ";
    if (roc.auc < 0) {
      md << "– |";
    } else {
      double low = 0, high = 0;
      assessment::CalcAucInterval(roc.confidence, roc.success, 2000, 0.95, 1, &low, &high);
      md << Format("%.3f [%.3f, %.3f]", roc.auc, low, high) << " |";
    }
    double min_within = 2;  // over cells: an object in one seed
    for (const CellResult& c : r.cells)
      if (c.task == task && c.auc >= 0) min_within = std::min(min_within, c.auc);
    int both = 0;
    for (const std::string& o : x.objects) {
      std::vector<double> confidence;
      std::vector<bool> success;
      CollectSelectionScores(r, task, &o, &confidence, &success);
      const auto positives = std::count(success.begin(), success.end(), true);
      if (positives == 0 || positives == static_cast<long>(success.size())) {
        md << " – |";
        continue;
      }
      md << " " << Format("%.2f", assessment::CalcRocAuc(confidence, success)) << " |";
      ++both;
    }
    md << " " << (min_within <= 1 ? Format("%.2f", min_within) : std::string("–")) << " | " << both
       << " |\n";
  }
  md << "\n";
  for (const std::string& task : x.tasks) md << "![ROC " << task << "](roc_" << task << ".png) ";
  md << "\n";
}

// the picks' contact sheets where they differ
void WritePictures(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  const ExperimentConfig& cf = r.config;
  if (!cf.pictures) return;
  const bool several_seeds = cf.seeds.size() > 1;
  md << "\n## Pictures\n\n";
  md << "The selection rollouts of the two picks of every cell where they differ, as the robot's "
        "camera saw them (contact sheets; the action region outlined; each captioned with the "
        "candidate, its C against delta and the ground truth).\n\n";
  md << (several_seeds ? "| task | object | seed | stand-alone | +sagat |\n|---|---|---|---|---|\n"
                       : "| task | object | stand-alone | +sagat |\n|---|---|---|---|\n");
  for (const CellResult& c : r.cells) {
    if (c.stand_alone.contact_sheet.empty() && c.sagat.contact_sheet.empty()) continue;
    const auto picture = [](const ArmResult& arm) {
      return (arm.contact_sheet.empty() ? std::string("– (no task frames)")
                                        : "![](pictures/" + arm.contact_sheet + ")") +
             " `" + arm.grasp_id + "`";
    };
    md << "| " << c.task << " | " << c.object << " | ";
    if (several_seeds) md << c.seed << " | ";
    md << picture(c.stand_alone) << " | " << picture(c.sagat) << " |\n";
  }
}

// where the raw records are, and the particles per cell
void WriteRecords(std::ostringstream& md, const ReportContext& x) {
  const ExperimentResult& r = x.result;
  const ExperimentConfig& cf = r.config;
  md << "\n## Records\n\n";
  md << "`selection.jsonl` (one line per candidate and its selection rollout), `trials.jsonl` (one "
        "line per perturbed "
        "trial of each arm, with its seed and parameters), `cells.jsonl` (per object and task: "
        "picks, counts and "
        "costs); the CSV tables `table1.csv`, `rejection.csv`, `spatial.csv`, `efficiency.csv`, "
        "`roc_<task>.csv`. "
        "Particles per object (the training fill carried over by cavity capacity";
  if (cf.particle_scale != 1) md << Format(", × %.2f", cf.particle_scale);
  md << "): ";
  // once per object and task (every seed fills alike)
  std::vector<std::string> listed;
  for (const CellResult& c : r.cells) {
    const std::string name = c.object + "/" + c.task;
    if (std::find(listed.begin(), listed.end(), name) != listed.end()) continue;
    md << (listed.empty() ? "" : ", ") << name << " " << c.particles;
    listed.push_back(name);
  }
  md << ". Run times are in `timing.json`.\n";
}

}  // namespace

std::vector<std::string> WriteExperimentReport(const ExperimentResult& r, const std::string& dir) {
  fs::create_directories(dir);
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomically(dir + "/" + name, text);
    written.push_back(dir + "/" + name);
  };
  ReportContext x{r, TaskNames(r), {}, {}, {}};
  for (const CellResult& c : r.cells) {
    if (std::find(x.objects.begin(), x.objects.end(), c.object) == x.objects.end())
      x.objects.push_back(c.object);
  }
  for (const DemoSpatial& d : r.demo_spatial) x.demo_mean[d.task] = d.mean;
  for (const CellResult& c : r.cells) x.demo_mean.emplace(c.task, 0.0);
  for (const std::string& task : x.tasks) x.rocs[task] = CalcRoc(r, task);

  WriteTables(x, write);
  WritePlots(x, dir, &written);
  std::ostringstream md;
  for (const auto section :
       {WriteIntroduction, WriteTableOne, WritePairedSection, WriteRejection, WriteSpatial,
        WriteEfficiency, WriteRocSection, WritePictures, WriteRecords}) {
    section(md, x);
  }
  written.insert(written.begin(), dir + "/report.md");
  WriteFileAtomically(dir + "/report.md", md.str());

  json timing = {{"sampling_s", r.timing.sampling}, {"selection_s", r.timing.selection},
                 {"trials_s", r.timing.trials},     {"pictures_s", r.timing.pictures},
                 {"total_s", r.timing.total},       {"threads", r.timing.threads},
                 {"rollouts", r.timing.rollouts},   {"resumed_trials", r.timing.resumed_trials}};
  write("timing.json", timing.dump(1) + "\n");
  return written;
}

}  // namespace sagat::experiments
