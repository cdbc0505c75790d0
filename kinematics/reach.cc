#include "sagat/kinematics/reach.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/kinematics/internal/kdl_arm.h"

namespace sagat::kinematics {
namespace {

// Two start postures closer than this in every joint (rad) count as one.
constexpr double kDistinctStart = 1e-2;
constexpr double kDegreesPerRadian = 57.295779513082323;

// The first primes: the bases of the Halton sequence, one per joint.
constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
constexpr int kNumPrimes = sizeof(kPrimes) / sizeof(kPrimes[0]);

// The k-th element (k ≥ 1) of the van der Corput sequence in base b, in [0, 1).
double Halton(int k, int b) {
  double f = 1, r = 0;
  for (; k > 0; k /= b) {
    f /= b;
    r += f * (k % b);
  }
  return r;
}

internal::KdlSettings MakeKdlSettings(const ReachOptions& options) {
  internal::KdlSettings settings;
  settings.max_iterations = options.max_iterations;
  settings.seed_iterations = options.seed_iterations;
  settings.quick_iterations = std::min(options.max_iterations, 10);
  settings.position_tolerance = options.position_tolerance;
  settings.orientation_tolerance = options.orientation_tolerance;
  return settings;
}

std::string FormatTime(double t) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", t);
  return text;
}

std::string FormatNumber(double v, const char* format) {
  char text[32];
  std::snprintf(text, sizeof(text), format, v);
  return text;
}

// Follows one hand path from one start posture, and explains a failure. The path's phases are
// its methods: the start postures, the path from one of them, the diagnosis of a failure.
class PathFollower {
 public:
  PathFollower(const ArmModel& arm, const std::vector<double>& times, const std::vector<Pose>& X_WE,
               const ReachOptions& options)
      : arm_(arm),
        times_(times),
        options_(options),
        kdl_(arm, MakeKdlSettings(options)),
        lower_(arm.lower_limits()),
        upper_(arm.upper_limits()),
        scratch_(arm.num_joints()) {
    // the path in the base frame
    const Pose X_BW = arm.X_WB().inverse();
    X_BE_.reserve(X_WE.size());
    for (const Pose& X : X_WE) X_BE_.push_back(X_BW * X);
    seeds_ = MakeSeeds();
  }

  ReachResult Run() {
    // the first sample's solutions within the limits, the most comfortable first
    ReachResult best;
    const std::vector<Eigen::VectorXd> starts = FindStarts();
    if (starts.empty()) {
      DiagnoseWithoutSeed(0, times_[0], X_BE_[0], &best);
      best.q.resize(arm_.num_joints(), 0);
      return best;
    }
    // the path from each start until one is followed to its end
    const int tries = std::min<int>(options_.max_starts, static_cast<int>(starts.size()));
    for (int s = 0; s < tries; ++s) {
      ReachResult result;
      result.starts_found = static_cast<int>(starts.size());
      result.starts_tried = s + 1;
      Follow(starts[s], &result);
      if (result.reachable) return result;
      // of the failures, keep the one that got furthest (the earliest start on a tie)
      if (s == 0 || result.first_failure_time > best.first_failure_time) best = std::move(result);
      best.starts_tried = s + 1;
    }
    return best;
  }

 private:
  // The seeds of the first sample: the home posture, the middle of the limits, the home
  // posture with each joint moved by ± a quarter of its range (within the limits), then
  // options_.quasi_random_seeds points of a Halton sequence spread over the joint box.
  std::vector<Eigen::VectorXd> MakeSeeds() {
    std::vector<Eigen::VectorXd> seeds;
    seeds.push_back(arm_.q_home());
    seeds.push_back(0.5 * (lower_ + upper_));
    for (int i = 0; i < arm_.num_joints(); ++i) {
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd q = arm_.q_home();
        q[i] = std::clamp(q[i] + sign * 0.25 * (upper_[i] - lower_[i]), lower_[i], upper_[i]);
        seeds.push_back(q);
      }
    }
    num_structured_seeds_ = seeds.size();
    for (int k = 1; k <= options_.quasi_random_seeds; ++k) {
      Eigen::VectorXd q(arm_.num_joints());
      for (int i = 0; i < arm_.num_joints(); ++i) {
        q[i] = lower_[i] + (upper_[i] - lower_[i]) * Halton(k, kPrimes[i % kNumPrimes]);
      }
      seeds.push_back(q);
    }
    return seeds;
  }

  bool WithinLimits(const Eigen::VectorXd& q) const {
    return (q.array() >= lower_.array()).all() && (q.array() <= upper_.array()).all();
  }

  bool WithinTolerance(const Eigen::VectorXd& q) { return kdl_.WithinTolerance(q); }

  // Liégeois's joint-range criterion: Σᵢ ((qᵢ − q̄ᵢ) / (upperᵢ − lowerᵢ))², q̄ the middle of
  // the range; small is far from the limits.
  double ComfortCost(const Eigen::VectorXd& q) const {
    return ((q - 0.5 * (lower_ + upper_)).array() / (upper_ - lower_).array()).square().sum();
  }

  // Solves the current goal from `seed` within the limits, the tolerances and `max_step` of the
  // seed: the limited solver first, then the free one (damped, so surer near singularities),
  // its solution kept only inside the limits.
  bool SolveNear(const Eigen::VectorXd& seed, double max_step, Eigen::VectorXd* q) {
    if (kdl_.SolveLimited(seed, false, q) && Step(seed, *q) <= max_step) return true;
    kdl_.SolveFree(seed, false, q);
    return Acceptable(seed, max_step, *q);
  }

  // The same from a seed of the first sample: the limited solver alone, with
  // seed_iterations and no step bound (the free one found no more solutions within the limits
  // here, at twice the cost).
  bool SolveFromSeed(const Eigen::VectorXd& seed, Eigen::VectorXd* q) {
    return kdl_.SolveLimited(seed, true, q);
  }

  static double Step(const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    return (to - from).cwiseAbs().maxCoeff();
  }

  bool Acceptable(const Eigen::VectorXd& seed, double max_step, const Eigen::VectorXd& q) {
    return WithinLimits(q) && Step(seed, q) <= max_step && WithinTolerance(q);
  }

  // The first sample's distinct solutions within the limits, the most comfortable first. The
  // structured seeds come first; the quasi-random ones are tried only if those found fewer
  // than max_starts distinct solutions (an easy pose is settled by the first few seeds); the
  // free solver only if the limited one found none.
  std::vector<Eigen::VectorXd> FindStarts() {
    kdl_.SetGoal(X_BE_[0]);
    std::vector<Eigen::VectorXd> starts;
    for (size_t i = 0; i < seeds_.size(); ++i) {
      if (i == num_structured_seeds_ && static_cast<int>(starts.size()) >= options_.max_starts) {
        break;
      }
      if (!SolveFromSeed(seeds_[i], &scratch_)) continue;
      // keep it unless it repeats one found before
      bool repeated = false;
      for (const Eigen::VectorXd& s : starts) {
        repeated = repeated || Step(s, scratch_) < kDistinctStart;
      }
      if (!repeated) starts.push_back(scratch_);
    }
    // none: the free solver's solutions within the limits, if any (costlier, so last)
    if (starts.empty()) {
      for (const Eigen::VectorXd& seed : seeds_) {
        kdl_.SolveFree(seed, true, &scratch_);
        if (Acceptable(seed, std::numeric_limits<double>::infinity(), scratch_)) {
          starts.push_back(scratch_);
          break;
        }
      }
    }
    std::stable_sort(starts.begin(), starts.end(),
                     [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
                       return ComfortCost(a) < ComfortCost(b);
                     });
    return starts;
  }

  // Follows the path from `start`, filling the joint path or the failure.
  void Follow(const Eigen::VectorXd& start, ReachResult* result) {
    const int n = static_cast<int>(X_BE_.size());
    result->q.resize(arm_.num_joints(), n);
    result->q.col(0) = start;
    max_speed_used_ = 0;
    Eigen::VectorXd q_prev = start;
    Eigen::VectorXd q = start;
    for (int k = 1; k < n; ++k) {
      // each sample seeded by the previous one, the step split while it is too long
      if (!Advance(q_prev, k, 0.0, 1.0, 0, &q, result)) {
        result->q.conservativeResize(Eigen::NoChange, k);
        result->max_speed_used = max_speed_used_;
        return;
      }
      result->q.col(k) = q;
      q_prev = q;
    }
    result->reachable = true;
    result->status = ReachStatus::kReachable;
    result->first_failure_time = std::numeric_limits<double>::quiet_NaN();
    result->message = "reachable";
    result->max_speed_used = max_speed_used_;
  }

  // The pose a fraction s of the way from sample k − 1 to sample k.
  Pose Between(int k, double s) const {
    return s >= 1.0 ? X_BE_[k] : Interpolate(X_BE_[k - 1], X_BE_[k], s);
  }

  // Reaches the pose at fraction s1 of the step into sample k from q_prev (at s0), halving the
  // step up to max_subdivisions times; on failure, diagnoses the pose that failed.
  bool Advance(const Eigen::VectorXd& q_prev, int k, double s0, double s1, int depth,
               Eigen::VectorXd* q, ReachResult* result) {
    // the step's duration bounds how far any joint may move in it
    const Pose goal = Between(k, s1);
    const double duration = (s1 - s0) * (times_[k] - times_[k - 1]);
    const double max_step = options_.max_joint_speed * duration;
    kdl_.SetGoal(goal);
    if (SolveNear(q_prev, max_step, q)) {
      max_speed_used_ = std::max(max_speed_used_, Step(q_prev, *q) / duration);
      return true;
    }
    if (depth >= options_.max_subdivisions) {
      const double t = times_[k - 1] + s1 * (times_[k] - times_[k - 1]);
      Diagnose(q_prev, k, t, duration, goal, result);
      return false;
    }
    const double middle = 0.5 * (s0 + s1);
    Eigen::VectorXd q_middle(q_prev.size());
    return Advance(q_prev, k, s0, middle, depth + 1, &q_middle, result) &&
           Advance(q_middle, k, middle, s1, depth + 1, q, result);
  }

  // Why the goal cannot be reached from q_prev in `duration`: the free solution from q_prev
  // names a joint past its limit or one that jumps; failing that, the seeds decide.
  void Diagnose(const Eigen::VectorXd& q_prev, int k, double t, double duration, const Pose& goal,
                ReachResult* result) {
    kdl_.SetGoal(goal);
    Eigen::VectorXd q(q_prev.size());
    kdl_.SolveFree(q_prev, false, &q);
    if (WithinTolerance(q)) {
      if (!WithinLimits(q)) {
        FailAtLimit(q, k, t, result);
      } else {
        FailByJump(q_prev, q, k, t, duration, result);
      }
      return;
    }
    DiagnoseWithoutSeed(k, t, goal, result, &q_prev, duration);
  }

  // Why a goal has no solution near a posture (or none at all, for the first sample): a free
  // solution from any seed inside the limits makes it a jump, outside them a limit; none at
  // all, out of reach.
  void DiagnoseWithoutSeed(int k, double t, const Pose& goal, ReachResult* result,
                           const Eigen::VectorXd* q_prev = nullptr, double duration = 0) {
    kdl_.SetGoal(goal);
    Eigen::VectorXd q(arm_.num_joints());
    Eigen::VectorXd best_inside, best_outside;
    double best_jump = 0, best_violation = 0;
    double best_position = std::numeric_limits<double>::infinity(), best_orientation = 0;
    for (const Eigen::VectorXd& seed : seeds_) {
      for (int solver = 0; solver < 2; ++solver) {
        if (solver == 0) {
          kdl_.SolveFree(seed, true, &q);
        } else {
          kdl_.SolveLimited(seed, true, &q);
        }
        double p = 0, r = 0;
        kdl_.Residual(q, &p, &r);
        if (!(p <= options_.position_tolerance && r <= options_.orientation_tolerance)) {
          if (p + r < best_position + best_orientation) {
            best_position = p;
            best_orientation = r;
          }
          continue;
        }
        if (WithinLimits(q)) {
          const double jump = q_prev ? Step(*q_prev, q) : 0;
          if (best_inside.size() == 0 || jump < best_jump) {
            best_inside = q;
            best_jump = jump;
          }
        } else {
          const double violation = Violation(q);
          if (best_outside.size() == 0 || violation < best_violation) {
            best_outside = q;
            best_violation = violation;
          }
        }
      }
    }
    if (best_inside.size() > 0 && q_prev) {
      FailByJump(*q_prev, best_inside, k, t, duration, result);
    } else if (best_outside.size() > 0) {
      FailAtLimit(best_outside, k, t, result);
    } else {
      FailOutOfReach(best_position, best_orientation, k, t, result);
    }
  }

  // The sum of how far each joint is past its limits (rad).
  double Violation(const Eigen::VectorXd& q) const {
    return (q - upper_).cwiseMax(0.0).sum() + (lower_ - q).cwiseMax(0.0).sum();
  }

  void Fail(ReachStatus status, int k, double t, ReachResult* result) const {
    result->reachable = false;
    result->status = status;
    result->first_failure_time = t;
    result->failure_sample = k;
  }

  void FailAtLimit(const Eigen::VectorXd& q, int k, double t, ReachResult* result) const {
    // the joint furthest past its limit
    Eigen::VectorXd past = (q - upper_).cwiseMax(lower_ - q);
    int j = 0;
    past.maxCoeff(&j);
    Fail(ReachStatus::kJointLimit, k, t, result);
    const bool above = q[j] > upper_[j];
    result->joint = j;
    result->joint_name = arm_.joint_name(j);
    result->joint_value = q[j];
    result->joint_bound = above ? upper_[j] : lower_[j];
    result->message = "unreachable at t = " + FormatTime(t) + " s: " + result->joint_name +
                      " past its limit (" + FormatNumber(q[j], "%.4f") + " rad " +
                      (above ? "> " : "< ") + FormatNumber(result->joint_bound, "%.4f") + ")";
  }

  void FailByJump(const Eigen::VectorXd& q_prev, const Eigen::VectorXd& q, int k, double t,
                  double duration, ReachResult* result) const {
    int j = 0;
    const double jump = (q - q_prev).cwiseAbs().maxCoeff(&j);
    Fail(ReachStatus::kDiscontinuous, k, t, result);
    result->joint = j;
    result->joint_name = arm_.joint_name(j);
    result->joint_value = jump;
    result->joint_bound = options_.max_joint_speed * duration;
    result->message = "unreachable at t = " + FormatTime(t) + " s: " + result->joint_name +
                      " would move at " + FormatNumber(jump / duration, "%.3g") + " rad/s (" +
                      FormatNumber(jump, "%.3g") + " rad in " + FormatNumber(duration, "%.2g") +
                      " s; more than " + FormatNumber(options_.max_joint_speed, "%.3g") +
                      " rad/s: a jump between branches or a singularity)";
  }

  void FailOutOfReach(double position_error, double orientation_error, int k, double t,
                      ReachResult* result) const {
    Fail(ReachStatus::kOutOfReach, k, t, result);
    result->position_error = position_error;
    result->orientation_error = orientation_error;
    result->message =
        "unreachable at t = " + FormatTime(t) + " s: out of reach (the closest hand found is " +
        FormatNumber(1000 * position_error, "%.1f") + " mm and " +
        FormatNumber(orientation_error * kDegreesPerRadian, "%.2f") + " deg from the pose)";
  }

  const ArmModel& arm_;
  const std::vector<double>& times_;
  const ReachOptions& options_;
  internal::KdlArm kdl_;
  Eigen::VectorXd lower_, upper_;
  std::vector<Pose> X_BE_;
  std::vector<Eigen::VectorXd> seeds_;
  size_t num_structured_seeds_ = 0;
  Eigen::VectorXd scratch_;
  double max_speed_used_ = 0;
};

void CheckInputs(const std::vector<double>& times, const std::vector<Pose>& X_WE,
                 const ReachOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError("", "reach options", error);
  if (times.empty()) ThrowInputError("", "times", "a path needs at least one sample");
  if (times.size() != X_WE.size()) {
    std::ostringstream s;
    s << times.size() << " times but " << X_WE.size() << " poses";
    ThrowInputError("", "X_WE", s.str());
  }
  for (size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      ThrowInputError("", "times[" + std::to_string(k) + "]", "not finite");
    }
    if (k > 0 && !(times[k] > times[k - 1])) {
      std::ostringstream s;
      s << "times must increase: " << times[k] << " after " << times[k - 1];
      ThrowInputError("", "times[" + std::to_string(k) + "]", s.str());
    }
    if (!X_WE[k].matrix().allFinite()) {
      ThrowInputError("", "X_WE[" + std::to_string(k) + "]", "pose not finite");
    }
  }
}

}  // namespace

bool ReachOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(position_tolerance > 0 && std::isfinite(position_tolerance))) {
    why << "position_tolerance must be positive, got " << position_tolerance;
  } else if (!(orientation_tolerance > 0 && std::isfinite(orientation_tolerance))) {
    why << "orientation_tolerance must be positive, got " << orientation_tolerance;
  } else if (!(max_joint_speed > 0 && std::isfinite(max_joint_speed))) {
    why << "max_joint_speed must be positive, got " << max_joint_speed;
  } else if (max_subdivisions < 0 || max_subdivisions > 16) {
    why << "max_subdivisions must be in [0, 16], got " << max_subdivisions;
  } else if (max_iterations < 1) {
    why << "max_iterations must be at least 1, got " << max_iterations;
  } else if (seed_iterations < 1) {
    why << "seed_iterations must be at least 1, got " << seed_iterations;
  } else if (quasi_random_seeds < 0) {
    why << "quasi_random_seeds must not be negative, got " << quasi_random_seeds;
  } else if (max_starts < 1) {
    why << "max_starts must be at least 1, got " << max_starts;
  }
  if (error) *error = why.str();
  return why.str().empty();
}

const char* ReachStatusName(ReachStatus status) {
  switch (status) {
    case ReachStatus::kReachable:
      return "reachable";
    case ReachStatus::kJointLimit:
      return "joint_limit";
    case ReachStatus::kOutOfReach:
      return "out_of_reach";
    case ReachStatus::kDiscontinuous:
      return "discontinuous";
  }
  return "unknown";
}

ReachResult CheckPathReachable(const ArmModel& arm, const std::vector<double>& times,
                               const std::vector<Pose>& X_WE, const ReachOptions& options) {
  CheckInputs(times, X_WE, options);
  PathFollower follower(arm, times, X_WE, options);
  return follower.Run();
}

ReachResult CheckPoseReachable(const ArmModel& arm, const Pose& X_WE, const ReachOptions& options) {
  return CheckPathReachable(arm, {0.0}, {X_WE}, options);
}

}  // namespace sagat::kinematics
