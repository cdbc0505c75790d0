#include "sagat/dmp/generate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/dmp/internal/cvode_integrator.h"
#include "sagat/dmp/internal/so3.h"

namespace sagat::dmp {
namespace {

using internal::ExpRotation;
using internal::InverseLeftJacobianTimes;
using internal::LogRotation;
using Vector12d = Eigen::Matrix<double, 12, 1>;

// State integrated numerically: the transformation system. The canonical phase, the goal
// filters and the amplitude filter are linear first-order systems driven by piecewise
// constant targets; their exact solutions are evaluated in closed form instead.
constexpr int kY = 0;    // position y (m)
constexpr int kZ = 3;    // z = τ ẏ (m)
constexpr int kPhi = 6;  // rotation vector of q ⊗ q_ref⁻¹ (rad)
constexpr int kEta = 9;  // η = τ ω (rad)
constexpr int kStateSize = 12;
// re-anchor the orientation chart beyond this rotation-vector norm (rad; singular at 2π)
constexpr double kChartLimit = 3.0;

// The goal filter since the last goal change at t0 (or since the end of the rest, if later):
// τ ġ = α_g (g* − g) gives g(t) = g* + (g(t0) − g*) e(t), and τ ω_g = α_g Log(q_g* ⊗ q̄_g)
// moves q_g along the geodesic: q_g(t) = Exp((1 − e(t)) Log(q_g* ⊗ q_g(t0)⁻¹)) ⊗ q_g(t0),
// with e(t) = exp(−α_g max(t − t0, 0)/τ).
struct GoalSegment {
  double t0 = 0;
  Eigen::Vector3d p_from = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_to = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_from = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // Log(q_to ⊗ q_from⁻¹)
};

// The per-rollout part of the dynamics: the goal segment and the chart reference change
// during one rollout; the policy is only read.
struct Dynamics {
  const DmpPolicy* policy = nullptr;
  double tau = 1;   // of the motion (discrete: the duration less the rest)
  double rest = 0;  // s at the start during which nothing evolves (discrete)
  double amplitude_target = 1;
  GoalSegment goal;
  Eigen::Quaterniond q_ref = Eigen::Quaterniond::Identity();

  // canonical phase: x = exp(−α_x (t − t_r)/τ) after the rest (discrete) or φ = t/τ
  // (rhythmic)
  double Phase(double t) const {
    const DmpPolicySpec& spec = policy->spec();
    return spec.kind == DmpKind::kDiscrete
               ? std::exp(-spec.gains.alpha_x * std::max(t - rest, 0.0) / tau)
               : t / tau;
  }
  // forcing amplitude r: constant (discrete); from 0 towards r* (rhythmic)
  double Amplitude(double t) const {
    const DmpPolicySpec& spec = policy->spec();
    if (spec.kind == DmpKind::kDiscrete) return amplitude_target;
    return amplitude_target * (1.0 - std::exp(-spec.gains.alpha_g * t / tau));
  }
  void CalcGoal(double t, Eigen::Vector3d* p_goal, Eigen::Quaterniond* q_goal) const {
    const double e = std::exp(-policy->spec().gains.alpha_g * std::max(t - goal.t0, 0.0) / tau);
    *p_goal = goal.p_to + (goal.p_from - goal.p_to) * e;
    *q_goal = ExpRotation((1.0 - e) * goal.v) * goal.q_from;
  }
  // A new goal target from t0 on; the filter continues from where it is at t0 (at t0 = 0 from
  // goal.p_from, goal.q_from as set by the caller: the start pose). The filter holds still
  // during the rest, so a target set then starts to act when the motion starts.
  void StartGoalSegment(double t0, const Eigen::Vector3d& p_to, const Eigen::Quaterniond& q_to) {
    if (t0 > 0) {
      Eigen::Vector3d p_now;
      Eigen::Quaterniond q_now;
      CalcGoal(t0, &p_now, &q_now);
      goal.p_from = p_now;
      goal.q_from = q_now;
    }
    goal.t0 = std::max(t0, rest);
    goal.p_to = p_to;
    goal.v = LogRotation(q_to * goal.q_from.conjugate());
  }

  template <typename In, typename Out>
  void Calc(double t, const In& s, Out&& ds) const {
    const DmpGains& k = policy->spec().gains;
    const double inv_tau = 1.0 / tau;
    const Eigen::Matrix<double, 6, 1> f = Amplitude(t) * policy->CalcForcing(Phase(t));
    Eigen::Vector3d g;
    Eigen::Quaterniond q_g;
    CalcGoal(t, &g, &q_g);
    // position: spring-damper towards the filtered goal, plus forcing
    const Eigen::Vector3d y = s.template segment<3>(kY);
    const Eigen::Vector3d z = s.template segment<3>(kZ);
    ds.template segment<3>(kY) = z * inv_tau;
    ds.template segment<3>(kZ) = (k.alpha_z * (k.beta_z * (g - y) - z) + f.head<3>()) * inv_tau;
    // orientation in the chart q = Exp(φ) q_ref: unit by construction
    const Eigen::Vector3d phi = s.template segment<3>(kPhi);
    const Eigen::Vector3d eta = s.template segment<3>(kEta);
    const Eigen::Quaterniond q = ExpRotation(phi) * q_ref;
    const Eigen::Vector3d e_o = LogRotation(q_g * q.conjugate());
    ds.template segment<3>(kPhi) = InverseLeftJacobianTimes(phi, eta) * inv_tau;
    ds.template segment<3>(kEta) = (k.alpha_z * (k.beta_z * e_o - eta) + f.tail<3>()) * inv_tau;
  }
};

// Fixed-step classical RK4 over [t0, t1] in n equal steps.
void IntegrateRk4(const Dynamics& dynamics, double t0, double t1, double max_step, Vector12d* state,
                  long* num_steps, long* num_rhs) {
  const double span = t1 - t0;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / max_step - 1e-9)));
  const double h = span / n;
  Vector12d k1, k2, k3, k4;
  Vector12d& s = *state;
  for (long i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    dynamics.Calc(t, s, k1);
    dynamics.Calc(t + 0.5 * h, Vector12d(s + 0.5 * h * k1), k2);
    dynamics.Calc(t + 0.5 * h, Vector12d(s + 0.5 * h * k2), k3);
    dynamics.Calc(t + h, Vector12d(s + h * k3), k4);
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  *num_steps += n;
  *num_rhs += 4 * n;
}

}  // namespace

std::vector<double> OutputTimes(double duration, double rate) {
  std::vector<double> times;
  const long n = static_cast<long>(std::floor(duration * rate + 1e-9));
  times.reserve(n + 2);
  for (long k = 0; k <= n; ++k) times.push_back(k / rate);
  // end exactly at the duration; merge a last grid point closer than 1e-9 s
  if (duration - times.back() > 1e-9) {
    times.push_back(duration);
  } else {
    times.back() = duration;
  }
  return times;
}

bool GenerateOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  auto finite_positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) why << name << " = " << v << " must be finite and > 0; ";
  };
  if (!(std::isfinite(duration) && duration >= 0)) {
    why << "duration = " << duration << " must be finite and >= 0; ";
  }
  if (output_times.empty()) {
    finite_positive(rate, "rate");
    if (std::isfinite(rate) && std::isfinite(duration) && duration * rate > kMaxTrajectorySamples) {
      why << "duration * rate = " << duration * rate << " exceeds " << kMaxTrajectorySamples
          << " samples; ";
    }
  } else {
    if (output_times.size() < 2) why << "output_times needs at least 2 times; ";
    if (!(std::isfinite(output_times.front()) && output_times.front() >= 0)) {
      why << "output_times[0] = " << output_times.front() << " must be >= 0; ";
    }
    for (size_t i = 1; i < output_times.size(); ++i) {
      if (!(std::isfinite(output_times[i]) && output_times[i] > output_times[i - 1])) {
        why << "output_times must increase strictly (index " << i << "); ";
        break;
      }
    }
  }
  finite_positive(frequency_scale, "frequency_scale");
  if (!(std::isfinite(amplitude_scale) && amplitude_scale >= 0)) {
    why << "amplitude_scale = " << amplitude_scale << " must be finite and >= 0; ";
  }
  double previous = 0;
  for (size_t i = 0; i < goal_changes.size(); ++i) {
    const GoalChange& c = goal_changes[i];
    if (!(std::isfinite(c.time) && c.time > previous)) {
      why << "goal_changes[" << i << "].time = " << c.time
          << " must be finite, > 0 and increasing; ";
    }
    if (!c.X_WG.matrix().allFinite()) why << "goal_changes[" << i << "] pose is not finite; ";
    previous = c.time;
  }
  finite_positive(rtol, "rtol");
  finite_positive(atol, "atol");
  if (max_order < 0 || max_order > 12) {
    why << "max_order = " << max_order << " must be in [0, 12]; ";
  }
  if (max_num_steps <= 0) why << "max_num_steps = " << max_num_steps << " must be > 0; ";
  finite_positive(rk4_max_step, "rk4_max_step");
  const std::string text = why.str();
  if (text.empty()) return true;
  if (error != nullptr) *error = text.substr(0, text.size() - 2);
  return false;
}

namespace {

// One integration of a policy from its start at rest, in stages: the dynamics and the
// integrator set up (constructor), then every output time reached in turn (Run), restarting
// CVODE at each goal change and chart switch.
class PolicyIntegration {
 public:
  PolicyIntegration(const DmpPolicy& policy, const Pose& X_WE_start, const Pose& X_WG,
                    const GenerateOptions& options, DmpRollout* out)
      : options_(options), out_(*out) {
    // initial state: at rest at the start, goal filter starting at the start
    dynamics_.policy = &policy;
    dynamics_.tau = out_.tau;
    dynamics_.rest = out_.start_rest;
    dynamics_.amplitude_target = options.amplitude_scale;
    dynamics_.q_ref = Eigen::Quaterniond(X_WE_start.rotation());
    dynamics_.goal.p_from = X_WE_start.translation();
    dynamics_.goal.q_from = dynamics_.q_ref;
    const Eigen::Quaterniond q_goal(X_WG.rotation());
    dynamics_.StartGoalSegment(0.0, X_WG.translation(), q_goal);
    out_.X_WE_start = MakePose(X_WE_start.translation(), dynamics_.q_ref);
    out_.X_WG = MakePose(X_WG.translation(), q_goal);
    state_.segment<3>(kY) = X_WE_start.translation();
    if (options.integrator == Integrator::kCvode) {
      internal::CvodeSettings settings;
      settings.rtol = options.rtol;
      settings.atol = options.atol;
      settings.max_num_steps = options.max_num_steps;
      settings.max_order = options.max_order;
      cvode_ = std::make_unique<internal::CvodeIntegrator>(
          kStateSize,
          [this](double time, const Eigen::Ref<const Eigen::VectorXd>& y,
                 Eigen::Ref<Eigen::VectorXd> ydot) { dynamics_.Calc(time, y, ydot); },
          settings);
    }
  }

  // Reaches every output time (ascending), recording a sample at each; on a failure the
  // rollout's status says why and its series are empty.
  void Run(const std::vector<double>& times) {
    t_end_ = times.back();
    std::vector<Pose> poses;
    poses.reserve(times.size());
    out_.q_WE.reserve(times.size());
    out_.v_WE.reserve(times.size());
    out_.w_WE.reserve(times.size());
    for (const double t_out : times) {
      // goal changes up to this output time: a jump in g*, so CVODE restarts there
      while (next_change_ < options_.goal_changes.size() &&
             options_.goal_changes[next_change_].time <= t_out) {
        const GoalChange& change = options_.goal_changes[next_change_];
        if (change.time > t_ && !Advance(change.time)) return Fail(cvode_->message());
        dynamics_.StartGoalSegment(change.time, change.X_WG.translation(),
                                   Eigen::Quaterniond(change.X_WG.rotation()));
        ++next_change_;
        restart_ = true;
      }
      if (t_out > t_ && !Advance(t_out)) return Fail(cvode_->message());
      if (!state_.allFinite()) return Fail("the state became non-finite");
      // record the output sample
      const Eigen::Quaterniond q = ExpRotation(state_.segment<3>(kPhi)) * dynamics_.q_ref;
      out_.q_WE.push_back(q);
      out_.v_WE.push_back(state_.segment<3>(kZ) / out_.tau);
      out_.w_WE.push_back(state_.segment<3>(kEta) / out_.tau);
      poses.push_back(MakePose(state_.segment<3>(kY), q));
      // re-anchor the orientation chart before it nears its singularity at |φ| = 2π
      if (state_.segment<3>(kPhi).norm() > kChartLimit) {
        dynamics_.q_ref = q;
        state_.segment<3>(kPhi).setZero();
        ++out_.num_chart_switches;
        restart_ = true;
      }
    }
    if (cvode_ != nullptr) {
      out_.num_steps += cvode_->num_steps();
      out_.num_rhs_evals += cvode_->num_rhs_evals();
    }
    out_.trajectory = PoseTrajectory(times, std::move(poses));
  }

 private:
  // Integrates the state from t_ to t1 (t1 > t_), restarting CVODE after a discontinuity.
  bool Advance(double t1) {
    // at rest at the start until the motion starts: nothing to integrate
    if (t_ < out_.start_rest) {
      if (t1 <= out_.start_rest) {
        t_ = t1;
        return true;
      }
      t_ = out_.start_rest;
      restart_ = true;
    }
    if (cvode_ == nullptr) {
      IntegrateRk4(dynamics_, t_, t1, options_.rk4_max_step, &state_, &out_.num_steps,
                   &out_.num_rhs_evals);
    } else {
      if (restart_) {
        const double t_stop = next_change_ < options_.goal_changes.size()
                                  ? std::min(options_.goal_changes[next_change_].time, t_end_)
                                  : t_end_;
        // CVodeReInit zeroes the counters: bank them first
        out_.num_steps += cvode_->num_steps();
        out_.num_rhs_evals += cvode_->num_rhs_evals();
        if (!cvode_->Reset(t_, state_, t_stop)) return false;
        restart_ = false;
      }
      if (!cvode_->Advance(t1, y_out_)) return false;
      state_ = y_out_;
    }
    t_ = t1;
    return true;
  }

  void Fail(const std::string& message) {
    out_.status = GenerateStatus::kIntegratorFailed;
    out_.message = message;
    out_.q_WE.clear();
    out_.v_WE.clear();
    out_.w_WE.clear();
    out_.trajectory = PoseTrajectory();
  }

  const GenerateOptions& options_;
  DmpRollout& out_;
  Dynamics dynamics_;
  Vector12d state_ = Vector12d::Zero();
  std::unique_ptr<internal::CvodeIntegrator> cvode_;
  Eigen::VectorXd y_out_ = Eigen::VectorXd(kStateSize);
  double t_ = 0;
  double t_end_ = 0;
  bool restart_ = true;
  size_t next_change_ = 0;
};

}  // namespace

DmpRollout GenerateRollout(const DmpPolicy& policy, const Pose& X_WE_start, const Pose& X_WG,
                           const GenerateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError("", "generate options", error);
  SAGAT_THROW_UNLESS(X_WE_start.matrix().allFinite(), "start pose not finite");
  SAGAT_THROW_UNLESS(X_WG.matrix().allFinite(), "goal pose not finite");
  const DmpPolicySpec& spec = policy.spec();
  const bool discrete = spec.kind == DmpKind::kDiscrete;
  if (discrete && options.frequency_scale != 1.0) {
    ThrowInputError("", "frequency_scale",
                    "only rhythmic policies take a frequency scale; set the duration instead");
  }

  // resolve the duration, τ and the output times
  DmpRollout out;
  out.integrator = options.integrator;
  double duration = options.duration;
  if (duration == 0) {
    duration = discrete
                   ? spec.tau
                   : (spec.demo.duration > 0 ? spec.demo.duration : 3 * policy.demo_time_scale());
  }
  out.duration = duration;
  // the policy's own duration (its τ) is bounded like a requested one
  if (options.output_times.empty() &&
      !(std::isfinite(duration) && duration * options.rate <= kMaxTrajectorySamples)) {
    std::ostringstream why;
    why << "duration " << duration << " s at " << options.rate << " Hz is "
        << duration * options.rate << " samples, over the limit of " << kMaxTrajectorySamples;
    ThrowInputError("", options.duration == 0 ? "tau" : "duration", why.str());
  }
  // discrete: the demonstrated rest scaled with the duration, then the motion
  out.start_rest = discrete ? spec.start_rest * (duration / spec.tau) : 0.0;
  out.tau = discrete ? duration - out.start_rest : spec.tau / options.frequency_scale;
  const std::vector<double> times =
      options.output_times.empty() ? OutputTimes(duration, options.rate) : options.output_times;

  PolicyIntegration integration(policy, X_WE_start, X_WG, options, &out);
  integration.Run(times);
  return out;
}

PoseTrajectory GeneratePoseTrajectory(const DmpPolicy& policy, const Pose& X_WE_start,
                                      const Pose& X_WG, double tau, double rate,
                                      std::string* error) {
  GenerateOptions options;
  options.duration = tau;
  options.rate = rate;
  DmpRollout rollout = GenerateRollout(policy, X_WE_start, X_WG, options);
  if (error != nullptr) *error = rollout.message;
  return rollout.ok() ? std::move(rollout.trajectory) : PoseTrajectory();
}

}  // namespace sagat::dmp
