#include "sagat/analysis/spill.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sagat/batch/pool.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/rng.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/success.h"

namespace sagat::analysis {

using scenarios::CheckFillFraction;
using scenarios::FrameObserver;
using scenarios::GoalFrame;
using scenarios::GraspCandidate;
using scenarios::ObjectModel;
using scenarios::Phase;
using scenarios::RolloutOptions;
using scenarios::RolloutRecord;
using scenarios::RolloutStatus;
using scenarios::SceneCache;
using scenarios::SceneState;
using scenarios::SettledScene;
using scenarios::SuccessReport;
using scenarios::TaskRun;
using scenarios::TaskSpec;

namespace {

using physics::ParticleFate;
constexpr int kFates = physics::kNumParticleFates;
constexpr double kDeg = 180 / M_PI;
double Tilt(const Pose& X_WO) { return std::acos(std::clamp(X_WO.linear()(2, 2), -1.0, 1.0)); }

rendering::Camera ScaledCamera(const rendering::Camera& camera, int factor) {
  rendering::Camera scaled = camera;
  scaled.width *= factor;
  scaled.height *= factor;
  scaled.fx *= factor;
  scaled.fy *= factor;
  scaled.cx = (camera.cx + 0.5) * factor - 0.5;
  scaled.cy = (camera.cy + 0.5) * factor - 0.5;
  return scaled;
}

double TargetRadius(const TaskSpec& task) {
  return task.has_target ? task.target_shape.top_radius : 0;
}

std::string Percent(double share) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", 100 * share);
  return text;
}

const char* const kFateLabels[kFates] = {"in the source", "in the target", "on the table",
                                         "on the floor", "in flight"};

}  // namespace

LiquidVolume CalcLiquidVolume(const ObjectModel& object, const TaskSpec& task) {
  const physics::Cavity& cavity = object.geometry.cavity;
  if (cavity.empty()) ThrowInputError(object.spec.name, "cavity", "the object holds no liquid");
  LiquidVolume v;
  v.cavity_ml = cavity.CalcVolume() * 1e6;
  v.capacity = CalcParticleCapacity(object, task);
  if (v.capacity == 0) {
    ThrowInputError(object.spec.name, "cavity",
                    "holds no particle of radius " + std::to_string(task.liquid.radius) + " m");
  }
  v.particles = task.particles;
  v.fill = double(task.particles) / v.capacity;
  v.particle_mass_g = 1e3 * task.liquid.particle_mass();
  return v;
}

double CalcCavityVolumeBelow(const physics::Cavity& cavity, double z) {
  if (cavity.empty()) return 0;
  const Eigen::AlignedBox3d& b = cavity.bounds();
  constexpr double kStep = 1e-3;
  long inside = 0, below = 0;
  for (double pz = b.min().z() + 0.5 * kStep; pz < b.max().z(); pz += kStep) {
    for (double py = b.min().y() + 0.5 * kStep; py < b.max().y(); py += kStep) {
      for (double px = b.min().x() + 0.5 * kStep; px < b.max().x(); px += kStep) {
        if (!cavity.Contains(Eigen::Vector3d(px, py, pz))) continue;
        ++inside;
        below += pz <= z;
      }
    }
  }
  return inside ? cavity.CalcVolume() * 1e6 * below / inside : 0;
}

const char* RimSideName(RimSide side) {
  switch (side) {
    case RimSide::kHandle:
      return "handle";
    case RimSide::kPlusY:
      return "+y";
    case RimSide::kOpposite:
      return "opposite";
    case RimSide::kMinusY:
      return "-y";
  }
  return "?";
}

RimSide RimSideOf(double azimuth) {
  const double a = std::fabs(azimuth);
  if (a < M_PI / 4) return RimSide::kHandle;
  if (a > 3 * M_PI / 4) return RimSide::kOpposite;
  return azimuth > 0 ? RimSide::kPlusY : RimSide::kMinusY;
}

void SpillRecorder::Observe(const SceneState& state) {
  const std::vector<ParticleFate>& fates = *state.fates;
  const std::vector<Eigen::Vector3d>& p_W = *state.particles;
  if (previous_.size() != fates.size()) {
    previous_.assign(fates.size(), ParticleFate::kInSource);
    last_exit_.assign(fates.size(), -1);
  }
  const double t = state.frame->t;
  const Pose X_OW = state.frame->X_WO.inverse();
  // a particle leaving the source: where it crossed, in the object frame
  for (size_t i = 0; i < fates.size(); ++i) {
    if (previous_[i] == ParticleFate::kInSource && fates[i] != ParticleFate::kInSource) {
      ParticleExit exit;
      exit.particle = static_cast<int>(i);
      exit.t = t;
      exit.p_O = X_OW * p_W[i];
      exit.azimuth = std::atan2(exit.p_O.y(), exit.p_O.x());
      exit.side = RimSideOf(exit.azimuth);
      if (last_exit_[i] < 0) {
        last_exit_[i] = static_cast<int>(exits_.size());
        exits_.push_back(exit);
      } else {
        exits_[last_exit_[i]] = exit;
      }
    }
  }
  previous_ = fates;
  Frame frame;
  frame.t = t;
  frame.fates = state.frame->fates;
  frame.tilt = Tilt(state.frame->X_WO);
  frame.p_WO = state.frame->X_WO.translation();
  frames_.push_back(frame);
  // the liquid at rest, up to the task's start
  if (state.frame->phase == Phase::kSettle || state.frame->phase == Phase::kClose) {
    settled_p_O_.clear();
    for (size_t i = 0; i < fates.size(); ++i) {
      if (fates[i] == ParticleFate::kInSource) settled_p_O_.push_back(X_OW * p_W[i]);
    }
  }
  final_p_W_ = p_W;
  final_fates_ = fates;
}

FrameObserver SpillRecorder::observer() {
  return [this](const SceneState& state) { Observe(state); };
}

SpillReport SpillRecorder::Finish(const RolloutRecord& record, const ObjectModel& object,
                                  LiquidVolume volume, const SpillOptions& options) const {
  // the settled level and the volume below it
  if (!settled_p_O_.empty()) {
    std::vector<double> z;
    for (const Eigen::Vector3d& p : settled_p_O_) z.push_back(p.z());
    std::sort(z.begin(), z.end());
    const size_t k =
        std::min(z.size() - 1, static_cast<size_t>(std::floor(0.95 * (z.size() - 1) + 0.5)));
    volume.level = z[k] + record.task.liquid.radius;
    volume.fill_ml = CalcCavityVolumeBelow(object.geometry.cavity, volume.level);
    volume.ml_per_particle = volume.particles > 0 ? volume.fill_ml / volume.particles : 0;
  }
  SpillReport r;
  r.object = record.object_name;
  r.grasp_id = record.grasp.id;
  r.seed = record.seed;
  r.status = record.status;
  r.message = record.message;
  r.volume = volume;
  r.task_start = record.task_start_time;
  r.final_p_W = final_p_W_;
  r.final_fates = final_fates_;
  r.rate_window = options.rate_window;
  if (frames_.empty()) return r;
  // the exits that count: particles outside the source at the end, each at its last exit
  for (const ParticleExit& e : exits_) {
    if (final_fates_[e.particle] == ParticleFate::kInSource) continue;
    ParticleExit kept = e;
    kept.final_fate = final_fates_[e.particle];
    r.exits.push_back(kept);
  }
  std::sort(r.exits.begin(), r.exits.end(), [](const ParticleExit& a, const ParticleExit& b) {
    return a.t != b.t ? a.t < b.t : a.particle < b.particle;
  });
  // per frame: what had left by then (monotone), the rate over a centred window, the tilt
  const int n = static_cast<int>(final_fates_.size());
  const double ml = volume.ml_per_particle;
  size_t next_exit = 0;
  std::vector<int> exits_at(frames_.size(), 0);
  for (size_t k = 0; k < frames_.size(); ++k) {
    SpillFrame f;
    f.t = frames_[k].t;
    f.fates = frames_[k].fates;
    f.tilt = frames_[k].tilt;
    f.p_WO = frames_[k].p_WO;
    while (next_exit < r.exits.size() && r.exits[next_exit].t <= f.t + 1e-12) {
      ++next_exit;
      ++exits_at[k];
    }
    f.left_source = static_cast<int>(next_exit);
    r.frames.push_back(f);
    r.max_tilt = std::max(r.max_tilt, f.tilt);
  }
  for (size_t k = 0; k < r.frames.size(); ++k) {
    const double t = r.frames[k].t;
    size_t a = k, b = k;
    while (a > 0 && r.frames[a - 1].t >= t - 0.5 * options.rate_window - 1e-12) --a;
    while (b + 1 < r.frames.size() && r.frames[b + 1].t <= t + 0.5 * options.rate_window + 1e-12)
      ++b;
    // particles that left in (t_a−1, t_b] over that span
    const int before = a > 0 ? r.frames[a - 1].left_source : 0;
    const double span = (a > 0 ? r.frames[b].t - r.frames[a - 1].t : r.frames[b].t - r.frames[a].t);
    const int count = r.frames[b].left_source - before;
    r.frames[k].outflow_ml_s = span > 0 ? count * ml / span : 0;
    if (r.frames[k].outflow_ml_s > r.peak_outflow_ml_s) {
      r.peak_outflow_ml_s = r.frames[k].outflow_ml_s;
      r.peak_outflow_time = t;
    }
  }
  // the pour's start and end on the curve of what left
  const int left = static_cast<int>(r.exits.size());
  if (left > 0) {
    const int start_count =
        std::max(1, static_cast<int>(std::ceil(options.start_share * left - 1e-9)));
    const int end_count = std::max(1, static_cast<int>(std::ceil(options.end_share * left - 1e-9)));
    r.pour_start = r.exits[start_count - 1].t;
    r.pour_end = r.exits[end_count - 1].t;
  }
  // the final figures
  const physics::FateCounts& last = r.frames.back().fates;
  for (int k = 0; k < kFates; ++k) r.final_fractions[k] = n ? double(last[k]) / n : 0;
  r.poured_ml = last[1] * ml;
  r.spilled_table_ml = last[2] * ml;
  r.spilled_floor_ml = last[3] * ml;
  r.spilled_ml = r.spilled_table_ml + r.spilled_floor_ml;
  r.in_flight_ml = last[4] * ml;
  r.left_source_ml = (n - last[0]) * ml;
  r.spilled_share = n - last[0] > 0 ? double(last[2] + last[3]) / (n - last[0]) : 0;
  for (const ParticleExit& e : r.exits) {
    ++r.left_by_side[static_cast<int>(e.side)];
    if (e.final_fate == ParticleFate::kSpilledTable ||
        e.final_fate == ParticleFate::kSpilledFloor) {
      ++r.spilled_by_side[static_cast<int>(e.side)];
    }
  }
  return r;
}

SpillReport RunSpill(const ObjectModel& object, const TaskSpec& task, const GraspCandidate& grasp,
                     const SpillMotion& motion, uint64_t seed, const SpillOptions& options,
                     const SpillMedia& media, SceneCache* scenes) {
  SpillReport report;
  try {
    const LiquidVolume volume = CalcLiquidVolume(object, task);
    SpillRecorder recorder;
    RolloutOptions rollout;
    std::shared_ptr<const SettledScene> scene;
    if (scenes) scene = scenes->Get(0, object, task, seed);
    rollout.observer = recorder.observer();
    if (!media.video_path.empty()) {
      SAGAT_DEMAND(media.view != nullptr);
      rollout.camera_view = media.view;
      rollout.camera = ScaledCamera(task.camera, std::max(1, media.video_scale));
      rollout.camera_outputs.video_path = media.video_path;
      for (int k = 0; k < kFates; ++k) {
        const auto fate = static_cast<ParticleFate>(k);
        rollout.camera_outputs.liquid_fate_colors.push_back(FateColor(fate).cast<float>() / 255.0f);
        rollout.camera_outputs.legend.push_back({physics::FateName(fate), FateColor(fate)});
      }
    }
    RolloutRecord record;
    SuccessReport verdict;
    if (motion.policy) {
      TaskRun run = scene ? RunTask(*scene, object, task, *motion.policy, grasp, rollout)
                          : RunTask(object, task, *motion.policy, grasp, seed, rollout);
      record = std::move(run.record);
      verdict = std::move(run.success);
    } else {
      record =
          scene ? RunRollout(*scene, object, task, grasp, motion.trajectory, motion.frame, rollout)
                : RunRollout(object, task, grasp, motion.trajectory, motion.frame, seed, rollout);
      verdict = EvaluateSuccess(record, task, object);
    }
    // the report carries the record's status and message, whatever they are
    report = recorder.Finish(record, object, volume, options);
    report.success = verdict.success;
    report.reasons = std::move(verdict.reasons);
  } catch (const InputError& e) {
    report.status = RolloutStatus::kInvalidInput;
    report.message = e.what();
  }
  report.object = object.spec.name;
  report.grasp_id = grasp.id;
  report.seed = seed;
  if (report.label.empty()) report.label = grasp.id;
  report.X_WT = task.X_WT;
  report.target_radius = TargetRadius(task);
  return report;
}

namespace {

// runs `count` pours on a pool; pour(i) gives report i
std::vector<SpillReport> RunPours(size_t count, const std::vector<std::string>& ids,
                                  const std::function<SpillReport(size_t)>& pour, int num_threads,
                                  const std::function<void()>& on_done) {
  std::vector<batch::WorkItem> items;
  for (size_t i = 0; i < count; ++i) items.push_back({i, ids[i]});
  std::vector<SpillReport> reports(count);
  struct PourWorker : batch::Worker {
    PourWorker(const std::function<SpillReport(size_t)>& p, std::vector<SpillReport>* r)
        : pour(p), reports(r) {}
    batch::ItemResult Evaluate(const batch::WorkItem& item) override {
      SpillReport& report = (*reports)[item.index];
      report = pour(item.index);
      return {item.id, "{}", IsFailure(report.status)};
    }
    const std::function<SpillReport(size_t)>& pour;
    std::vector<SpillReport>* reports;
  };
  batch::RunThreadPool(
      items, [&] { return std::make_unique<PourWorker>(pour, &reports); }, num_threads,
      [&](batch::ItemResult) {
        if (on_done) on_done();
      },
      batch::WorkerErrors::kPropagate);
  return reports;
}

}  // namespace

std::vector<SpillReport> RunSpillCandidates(const ObjectModel& object, const TaskSpec& task,
                                            const std::vector<GraspCandidate>& candidates,
                                            const SpillMotion& motion, uint64_t seed,
                                            const SpillOptions& options, int num_threads,
                                            const std::function<void()>& on_done) {
  std::vector<std::string> ids;
  for (const GraspCandidate& c : candidates) ids.push_back(c.id);
  SceneCache scenes(1);
  return RunPours(
      candidates.size(), ids,
      [&](size_t i) {
        return RunSpill(object, task, candidates[i], motion, seed, options, {}, &scenes);
      },
      num_threads, on_done);
}

SpillSweep ParseSpillSweep(const std::string& text) {
  static const std::vector<std::string> kNames = {"fill",      "speed",      "target_dx",
                                                  "target_dy", "grip_force", "friction"};
  const size_t eq = text.find('=');
  SpillSweep sweep;
  sweep.parameter = text.substr(0, eq);
  if (eq == std::string::npos ||
      std::find(kNames.begin(), kNames.end(), sweep.parameter) == kNames.end()) {
    ThrowInputError("", "--sweep",
                    "'" + text +
                        "': expected NAME=FROM:TO:STEP or NAME=a,b,c with NAME one of "
                        "fill, speed, target_dx, target_dy, grip_force, friction");
  }
  const std::string values = text.substr(eq + 1);
  auto number = [&](const std::string& s) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty() || !std::isfinite(v)) {
      ThrowInputError("", "--sweep", "'" + text + "': '" + s + "' is not a number");
    }
    return v;
  };
  std::vector<std::string> parts;
  const char separator = values.find(':') != std::string::npos ? ':' : ',';
  std::stringstream in(values);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  if (separator == ':') {
    if (parts.size() != 3)
      ThrowInputError("", "--sweep", "'" + text + "': a range is FROM:TO:STEP");
    const double from = number(parts[0]), to = number(parts[1]), step = number(parts[2]);
    if (!(step > 0) || to < from) {
      ThrowInputError("", "--sweep", "'" + text + "': needs STEP > 0 and TO >= FROM");
    }
    for (int i = 0;; ++i) {
      const double v = from + i * step;
      if (v > to + 1e-9 * step) break;
      if (i >= 200) ThrowInputError("", "--sweep", "'" + text + "': more than 200 values");
      sweep.values.push_back(std::round(v * 1e12) / 1e12);
    }
  } else {
    for (const std::string& part : parts) sweep.values.push_back(number(part));
    if (sweep.values.size() > 200)
      ThrowInputError("", "--sweep", "'" + text + "': more than 200 values");
  }
  if (sweep.values.empty()) ThrowInputError("", "--sweep", "'" + text + "': no value");
  return sweep;
}

void ApplySweepValue(const std::string& parameter, double value, const ObjectModel& object,
                     TaskSpec* task, SpillMotion* motion) {
  if (parameter == "fill") {
    // a swept value is always a request, 0 too (a FillRequest reads 0 as "not given")
    CheckFillFraction(value);
    task->particles = ChooseFill(object, *task, {-1, value}).particles;
  } else if (parameter == "speed") {
    if (!(value > 0)) ThrowInputError("", "speed", "must be > 0, got " + std::to_string(value));
    SAGAT_DEMAND(motion != nullptr);
    if (motion->policy) {
      const double base =
          task->policy.duration > 0 ? task->policy.duration : motion->policy->demo_time_scale();
      task->policy.duration = base / value;
    } else {
      const PoseTrajectory& old = motion->trajectory;
      std::vector<double> times;
      for (const double t : old.times())
        times.push_back(old.start_time() + (t - old.start_time()) / value);
      motion->trajectory = PoseTrajectory(times, old.poses());
    }
  } else if (parameter == "target_dx" || parameter == "target_dy") {
    const Pose X_WT_old = task->X_WT;
    task->X_WT.translation()[parameter == "target_dx" ? 0 : 1] += value;
    // the pour keeps its aim: a goal given relative to the target stays where it was
    if (motion && motion->policy && task->policy.goal_frame == GoalFrame::kTarget) {
      task->policy.goal = task->X_WT.inverse() * X_WT_old * task->policy.goal;
      task->policy.X_TF = task->X_WT.inverse() * X_WT_old * task->policy.X_TF;
    }
  } else if (parameter == "grip_force") {
    task->gripper.grip_force = value;
  } else if (parameter == "friction") {
    task->gripper.friction = value;
  } else {
    ThrowInputError("", "--sweep", "unknown parameter '" + parameter + "'");
  }
}

std::vector<SpillReport> RunSpillSweep(const ObjectModel& object, const TaskSpec& task,
                                       const GraspCandidate& grasp, const SpillMotion& motion,
                                       const SpillSweep& sweep, uint64_t seed,
                                       const SpillOptions& options, int num_threads,
                                       const std::function<void()>& on_done) {
  std::vector<std::string> labels;
  for (const double v : sweep.values) {
    char text[64];
    std::snprintf(text, sizeof(text), "%s=%g", sweep.parameter.c_str(), v);
    labels.push_back(text);
  }
  return RunPours(
      sweep.values.size(), labels,
      [&](size_t i) {
        TaskSpec swept = task;
        SpillMotion swept_motion = motion;
        SpillReport report;
        try {
          ApplySweepValue(sweep.parameter, sweep.values[i], object, &swept, &swept_motion);
          report = RunSpill(object, swept, grasp, swept_motion, seed, options);
        } catch (const InputError& e) {
          report.object = object.spec.name;
          report.grasp_id = grasp.id;
          report.status = RolloutStatus::kInvalidInput;
          report.message = e.what();
        }
        report.label = labels[i];
        return report;
      },
      num_threads, on_done);
}

std::string SpillReportToJson(const SpillReport& r, bool with_series) {
  using nlohmann::json;
  auto time_or_null = [](double t) { return t >= 0 ? json(t) : json(nullptr); };
  json j;
  j["format"] = "sagat.spill/1";
  j["object"] = r.object;
  j["grasp"] = r.grasp_id;
  j["label"] = r.label;
  j["seed"] = r.seed;
  j["status"] = StatusName(r.status);
  j["success"] = r.success;
  j["reasons"] = r.reasons;
  j["message"] = r.message;
  j["volume"] = {{"cavity_ml", r.volume.cavity_ml},
                 {"capacity_particles", r.volume.capacity},
                 {"ml_per_particle", r.volume.ml_per_particle},
                 {"particles", r.volume.particles},
                 {"fill", r.volume.fill},
                 {"level_m", r.volume.level},
                 {"fill_ml", r.volume.fill_ml},
                 {"particle_mass_g", r.volume.particle_mass_g}};
  json fractions;
  for (int k = 0; k < kFates; ++k) {
    fractions[physics::FateName(static_cast<ParticleFate>(k))] = r.final_fractions[k];
  }
  j["final_fractions"] = fractions;
  j["ml"] = {{"poured", r.poured_ml},
             {"spilled", r.spilled_ml},
             {"spilled_table", r.spilled_table_ml},
             {"spilled_floor", r.spilled_floor_ml},
             {"in_flight", r.in_flight_ml},
             {"left_source", r.left_source_ml},
             {"remaining", r.volume.fill_ml - r.left_source_ml}};
  j["spilled_share_of_outflow"] = r.spilled_share;
  j["pour"] = {{"start_s", time_or_null(r.pour_start)},
               {"end_s", time_or_null(r.pour_end)},
               {"duration_s", r.pour_start >= 0 ? json(r.pour_end - r.pour_start) : json(nullptr)},
               {"task_start_s", r.task_start},
               {"peak_outflow_ml_s", r.peak_outflow_ml_s},
               {"peak_outflow_time_s", time_or_null(r.peak_outflow_time)}};
  j["max_tilt_deg"] = r.max_tilt * kDeg;
  json sides_left, sides_spilled;
  for (int s = 0; s < kNumRimSides; ++s) {
    sides_left[RimSideName(static_cast<RimSide>(s))] = r.left_by_side[s];
    sides_spilled[RimSideName(static_cast<RimSide>(s))] = r.spilled_by_side[s];
  }
  j["rim_exits"] = {{"left", sides_left}, {"spilled", sides_spilled}};
  if (with_series) {
    json series;
    std::vector<double> t, tilt, rate;
    std::vector<int> left;
    std::vector<std::vector<int>> counts(kFates);
    for (const SpillFrame& f : r.frames) {
      t.push_back(f.t);
      tilt.push_back(f.tilt * kDeg);
      rate.push_back(f.outflow_ml_s);
      left.push_back(f.left_source);
      for (int k = 0; k < kFates; ++k) counts[k].push_back(f.fates[k]);
    }
    series["t"] = t;
    for (int k = 0; k < kFates; ++k)
      series[physics::FateName(static_cast<ParticleFate>(k))] = counts[k];
    series["left_source"] = left;
    series["outflow_ml_s"] = rate;
    series["tilt_deg"] = tilt;
    j["series"] = series;
    json exits = json::array();
    for (const ParticleExit& e : r.exits) {
      exits.push_back({{"particle", e.particle},
                       {"t", e.t},
                       {"p_O", {e.p_O.x(), e.p_O.y(), e.p_O.z()}},
                       {"azimuth_deg", e.azimuth * kDeg},
                       {"side", RimSideName(e.side)},
                       {"final", physics::FateName(e.final_fate)}});
    }
    j["exits"] = exits;
    json finals = json::array();
    for (size_t i = 0; i < r.final_p_W.size(); ++i) {
      finals.push_back({r.final_p_W[i].x(), r.final_p_W[i].y(), r.final_p_W[i].z(),
                        physics::FateName(r.final_fates[i])});
    }
    j["final_positions"] = finals;
  }
  return j.dump(1);
}

std::string SpillTableCsv(const std::vector<SpillReport>& reports) {
  std::ostringstream out;
  out << "label,grasp,status,success,particles,fill,fill_ml,poured_ml,spilled_ml,spilled_table_ml,"
         "spilled_floor_ml,in_flight_ml,remaining_ml,poured_pct,spilled_pct,"
         "spilled_share_of_outflow,pour_start_s,pour_end_s,peak_outflow_ml_s,max_tilt_deg,"
         "exits_handle,exits_plus_y,exits_opposite,exits_minus_y,message\n";
  for (const SpillReport& r : reports) {
    std::string message = r.message;
    std::replace(message.begin(), message.end(), '"', '\'');
    char row[1024];
    std::snprintf(
        row, sizeof(row),
        "%s,%s,%s,%d,%d,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.4f,%.3f,%.3f,%.2f,"
        "%.1f,%d,%d,%d,%d,",
        r.label.c_str(), r.grasp_id.c_str(), StatusName(r.status), r.success ? 1 : 0,
        r.volume.particles, r.volume.fill, r.volume.fill_ml, r.poured_ml, r.spilled_ml,
        r.spilled_table_ml, r.spilled_floor_ml, r.in_flight_ml, r.volume.fill_ml - r.left_source_ml,
        100 * physics::AtFate(r.final_fractions, ParticleFate::kInTarget),
        100 * physics::Spilled(r.final_fractions), r.spilled_share, r.pour_start, r.pour_end,
        r.peak_outflow_ml_s, r.max_tilt * kDeg, r.left_by_side[0], r.left_by_side[1],
        r.left_by_side[2], r.left_by_side[3]);
    out << row << '"' << message << "\"\n";
  }
  return out.str();
}

plot::PlotColor FateColor(ParticleFate fate) {
  switch (fate) {
    case ParticleFate::kInSource:
      return {0, 114, 178};  // blue
    case ParticleFate::kInTarget:
      return {0, 158, 115};  // bluish green
    case ParticleFate::kSpilledTable:
      return {230, 159, 0};  // orange
    case ParticleFate::kSpilledFloor:
      return {213, 94, 0};  // vermillion
    case ParticleFate::kInFlight:
      return {204, 121, 167};  // reddish purple
  }
  return {0, 0, 0};
}

namespace {

void AddPourMarks(const SpillReport& r, plot::Plot* plot) {
  if (r.pour_start >= 0) {
    plot->reference_lines.push_back({plot::ReferenceLine::kVertical, r.pour_start, "pour starts"});
    plot->reference_lines.push_back({plot::ReferenceLine::kVertical, r.pour_end, "ends"});
  }
}

// the time axis spans the record
void FitTime(const SpillReport& r, plot::Plot* plot) {
  if (r.frames.size() < 2) return;
  plot->x_axis.min = r.frames.front().t;
  plot->x_axis.max = r.frames.back().t;
}

std::string Subtitle(const SpillReport& r) { return r.object + ", grasp " + r.grasp_id; }

// one quantity of the frames over time, with the pour's start and end
plot::Plot TimeSeriesPlot(const SpillReport& r, const std::string& title,
                          const std::string& y_label, const std::string& label,
                          const plot::PlotColor& color,
                          const std::function<double(const SpillFrame&)>& value) {
  plot::Plot plot;
  plot.title = title + Subtitle(r);
  plot.x_axis.label = "time (s)";
  plot.y_axis.label = y_label;
  plot::LineSeries series;
  series.label = label;
  series.color = color;
  for (const SpillFrame& f : r.frames) {
    series.x.push_back(f.t);
    series.y.push_back(value(f));
  }
  plot.lines.push_back(series);
  plot.legend = plot::LegendPosition::kUpperLeft;
  AddPourMarks(r, &plot);
  FitTime(r, &plot);
  return plot;
}

}  // namespace

plot::Plot MakeFatePlot(const SpillReport& r) {
  plot::Plot plot;
  plot.title = "Where the liquid is: " + Subtitle(r);
  plot.x_axis.label = "time (s)";
  plot.y_axis = {"share of the liquid", 0, 1};
  plot.legend = plot::LegendPosition::kOutsideRight;
  plot::StackedArea area;
  // bottom to top: target, table, floor, in flight, source
  const ParticleFate order[] = {ParticleFate::kInTarget, ParticleFate::kSpilledTable,
                                ParticleFate::kSpilledFloor, ParticleFate::kInFlight,
                                ParticleFate::kInSource};
  for (const ParticleFate fate : order) {
    area.labels.push_back(kFateLabels[static_cast<int>(fate)] + std::string(" (") +
                          Percent(physics::AtFate(r.final_fractions, fate)) + " %)");
    area.colors.push_back(FateColor(fate));
    area.layers.emplace_back();
  }
  for (const SpillFrame& f : r.frames) {
    const int n = std::max(1, std::accumulate(f.fates.begin(), f.fates.end(), 0));
    area.x.push_back(f.t);
    for (int k = 0; k < kFates; ++k)
      area.layers[k].push_back(double(physics::AtFate(f.fates, order[k])) / n);
  }
  plot.areas.push_back(area);
  AddPourMarks(r, &plot);
  FitTime(r, &plot);
  return plot;
}

plot::Plot MakeOutflowPlot(const SpillReport& r) {
  char label[96];
  std::snprintf(label, sizeof(label), "%.2f s average (peak %.0f mL/s)", r.rate_window,
                r.peak_outflow_ml_s);
  return TimeSeriesPlot(r, "Outflow from the source: ", "outflow (mL/s)", label,
                        FateColor(ParticleFate::kInSource),
                        [](const SpillFrame& f) { return f.outflow_ml_s; });
}

plot::Plot MakeLandingPlot(const SpillReport& r, const TaskSpec& task) {
  plot::Plot plot;
  plot.title = "Where the spilled liquid landed (top view)";
  plot.legend = plot::LegendPosition::kOutsideRight;
  plot.x_axis.label = "world x (cm)";
  plot.y_axis.label = "world y (cm)";
  plot.equal_aspect = true;
  plot::PlotPolygon table;
  const Eigen::Vector2d lo = 100 * (task.table.center - task.table.half_size);
  const Eigen::Vector2d hi = 100 * (task.table.center + task.table.half_size);
  table.points = {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
  table.color = {150, 105, 60};
  table.label = "table edge";
  plot.polygons.push_back(table);
  if (r.target_radius > 0) {
    plot.circles.push_back({100 * r.X_WT.translation().head<2>(), 100 * r.target_radius,
                            FateColor(ParticleFate::kInTarget), false, 2, "target rim"});
  }
  plot::LineSeries rest, path;
  rest.x = {100 * task.X_WO.translation().x()};
  rest.y = {100 * task.X_WO.translation().y()};
  rest.line = plot::LineStyle::kNone;
  rest.marker = plot::MarkerShape::kCross;
  rest.marker_size = 5;
  rest.color = plot::PlotColor(60, 60, 60);
  rest.label = "source at rest";
  path.label = "source during the pour";
  path.color = plot::PlotColor(60, 60, 60);
  path.line = plot::LineStyle::kDashed;
  path.line_width = 1.5;
  for (const SpillFrame& f : r.frames) {
    if (r.pour_start < 0 || f.t < r.pour_start || f.t > r.pour_end) continue;
    path.x.push_back(100 * f.p_WO.x());
    path.y.push_back(100 * f.p_WO.y());
  }
  plot.lines.push_back(rest);
  if (!path.x.empty()) plot.lines.push_back(path);
  const ParticleFate shown[] = {ParticleFate::kSpilledTable, ParticleFate::kSpilledFloor,
                                ParticleFate::kInFlight, ParticleFate::kInTarget};
  for (const ParticleFate fate : shown) {
    plot::LineSeries points;
    points.line = plot::LineStyle::kNone;
    points.marker = plot::MarkerShape::kCircle;
    points.marker_size = fate == ParticleFate::kInTarget ? 2 : 3;
    points.color = FateColor(fate);
    int count = 0;
    for (size_t i = 0; i < r.final_fates.size(); ++i) {
      if (r.final_fates[i] != fate) continue;
      points.x.push_back(100 * r.final_p_W[i].x());
      points.y.push_back(100 * r.final_p_W[i].y());
      ++count;
    }
    char label[96];
    std::snprintf(label, sizeof(label), "%s: %d (%.1f mL)", kFateLabels[static_cast<int>(fate)],
                  count, count * r.volume.ml_per_particle);
    points.label = label;
    plot.lines.push_back(points);
  }
  return plot;
}

plot::Plot MakeRimExitPlot(const SpillReport& r, const ObjectModel& object) {
  plot::Plot plot;
  plot.title = "Where the liquid crossed the rim (object frame, top view)";
  plot.x_axis.label = "object x (cm), handle along +x";
  plot.y_axis.label = "object y (cm)";
  plot.equal_aspect = true;
  plot.legend = plot::LegendPosition::kOutsideRight;
  const Eigen::AlignedBox3d& b = object.geometry.cavity.bounds();
  const double rim = 0.25 * (b.sizes().x() + b.sizes().y());
  plot.circles.push_back({100 * b.center().head<2>(), 100 * rim, {90, 90, 90}, false, 2, "rim"});
  // the sides' borders (±45°, ±135°)
  for (const double a : {M_PI / 4, 3 * M_PI / 4, -M_PI / 4, -3 * M_PI / 4}) {
    plot::PlotPolygon border;
    border.points = {{0, 0}, {100 * 1.6 * rim * std::cos(a), 100 * 1.6 * rim * std::sin(a)}};
    border.closed = false;
    border.color = {190, 190, 190};
    border.line = plot::LineStyle::kDotted;
    border.line_width = 1;
    plot.polygons.push_back(border);
  }
  const ParticleFate shown[] = {ParticleFate::kInTarget, ParticleFate::kSpilledTable,
                                ParticleFate::kSpilledFloor, ParticleFate::kInFlight};
  for (const ParticleFate fate : shown) {
    plot::LineSeries points;
    points.line = plot::LineStyle::kNone;
    points.marker = plot::MarkerShape::kCircle;
    points.marker_size = 3;
    points.color = FateColor(fate);
    for (const ParticleExit& e : r.exits) {
      if (e.final_fate != fate) continue;
      points.x.push_back(100 * e.p_O.x());
      points.y.push_back(100 * e.p_O.y());
    }
    points.label = std::string("then ") + kFateLabels[static_cast<int>(fate)] + " (" +
                   std::to_string(points.x.size()) + ")";
    plot.lines.push_back(points);
  }
  // the range: the rim and what lies a little beyond it; the counts per side in a corner
  const double half = 100 * 2.8 * rim;
  plot.x_axis.min = plot.y_axis.min = -half;
  plot.x_axis.max = plot.y_axis.max = half;
  for (int s = 0; s < kNumRimSides; ++s) {
    char text[96];
    std::snprintf(text, sizeof(text), "%s side: %d left, %d spilled",
                  RimSideName(static_cast<RimSide>(s)), r.left_by_side[s], r.spilled_by_side[s]);
    plot.notes.push_back({Eigen::Vector2d(-0.95 * half, -0.62 * half - s * 0.11 * half), text});
  }
  return plot;
}

plot::Plot MakeTiltPlot(const SpillReport& r) {
  const std::string label =
      "tilt (max " + std::to_string(static_cast<int>(std::lround(r.max_tilt * kDeg))) + "°)";
  return TimeSeriesPlot(r, "Tilt of the container: ", "tilt from upright (°)", label,
                        plot::PaletteColor(7), [](const SpillFrame& f) { return f.tilt * kDeg; });
}

plot::Plot MakeSpillBarPlot(const std::vector<SpillReport>& reports, const std::string& title) {
  plot::Plot plot;
  plot.title = title;
  plot.y_axis.label = "share of the liquid (%)";
  plot::BarChart chart;
  plot::BarSeries spilled, poured;
  spilled.label = "spilled (table + floor)";
  spilled.color = FateColor(ParticleFate::kSpilledFloor);
  poured.label = "in the target";
  poured.color = FateColor(ParticleFate::kInTarget);
  for (const SpillReport& r : reports) {
    chart.categories.push_back(r.ok() ? r.label : r.label + " (" + StatusName(r.status) + ")");
    spilled.values.push_back(100 * physics::Spilled(r.final_fractions));
    poured.values.push_back(100 * physics::AtFate(r.final_fractions, ParticleFate::kInTarget));
  }
  chart.series = {spilled, poured};
  plot.bars.push_back(chart);
  plot.legend = plot::LegendPosition::kOutsideRight;
  plot.y_axis.min = 0;
  plot.y_axis.max = 100;
  return plot;
}

plot::Plot MakeSweepPlot(const std::vector<SpillReport>& reports, const SpillSweep& sweep) {
  plot::Plot plot;
  plot.title = "Spill against " + sweep.parameter;
  const std::map<std::string, std::string> axis_names = {
      {"fill", "fill (share of the particles the cavity holds as spawned)"},
      {"speed", "speed (times the demonstrated motion)"},
      {"target_dx", "target moved along x (m), the pour's aim kept"},
      {"target_dy", "target moved along y (m), the pour's aim kept"},
      {"grip_force", "grip force (N)"},
      {"friction", "pad friction coefficient"}};
  const auto name = axis_names.find(sweep.parameter);
  plot.x_axis.label = name != axis_names.end() ? name->second : sweep.parameter;
  plot.y_axis = {"share of the liquid (%)", -2, 102};  // room for the 0 and 100 % lines
  plot::LineSeries spilled, poured, left;
  spilled.label = "spilled (table + floor)";
  spilled.color = FateColor(ParticleFate::kSpilledFloor);
  spilled.marker = plot::MarkerShape::kCircle;
  poured.label = "in the target";
  poured.color = FateColor(ParticleFate::kInTarget);
  poured.marker = plot::MarkerShape::kSquare;
  left.label = "left the source";
  left.color = FateColor(ParticleFate::kInSource);
  left.marker = plot::MarkerShape::kTriangle;
  left.line = plot::LineStyle::kDashed;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < reports.size() && i < sweep.values.size(); ++i) {
    const SpillReport& r = reports[i];
    const bool has = !r.frames.empty();
    for (auto* s : {&spilled, &poured, &left}) s->x.push_back(sweep.values[i]);
    spilled.y.push_back(has ? 100 * physics::Spilled(r.final_fractions) : nan);
    const double in_target = physics::AtFate(r.final_fractions, ParticleFate::kInTarget);
    const double in_source = physics::AtFate(r.final_fractions, ParticleFate::kInSource);
    poured.y.push_back(has ? 100 * in_target : nan);
    left.y.push_back(has ? 100 * (1 - in_source) : nan);
  }
  plot.lines = {spilled, poured, left};
  plot.legend = plot::LegendPosition::kOutsideRight;
  return plot;
}

void WriteSpillPlots(const SpillReport& report, const ObjectModel& object, const TaskSpec& task,
                     const std::string& dir) {
  EnsureDirectory(dir);
  const std::vector<std::string>& files = SpillPlotFiles();
  plot::WritePlotPng(dir + "/" + files[0], MakeFatePlot(report), 1000, 520);
  plot::WritePlotPng(dir + "/" + files[1], MakeOutflowPlot(report), 900, 500);
  plot::WritePlotPng(dir + "/" + files[2], MakeLandingPlot(report, task), 1000, 640);
  plot::WritePlotPng(dir + "/" + files[3], MakeRimExitPlot(report, object), 1000, 640);
  plot::WritePlotPng(dir + "/" + files[4], MakeTiltPlot(report), 900, 500);
}

}  // namespace sagat::analysis
