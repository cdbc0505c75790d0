#pragma once
/// @file
/// Task policies as dynamic movement primitives (DMPs) on the end-effector pose X_WE:
/// 3-D position plus unit-quaternion orientation, with one shared canonical phase.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/pose.h"

namespace sagat::dmp {

/// The two kinds of movement primitive.
enum class DmpKind {
  kDiscrete,  ///< point-to-point motion from a start to a goal (lift, tilt, pour, return)
  kRhythmic,  ///< periodic motion about an anchor pose (shaking)
};

/// "discrete" or "rhythmic".
const char* DmpKindName(DmpKind kind);

/// Gains of the transformation, goal and canonical systems (dimensionless; time enters
/// through τ). The defaults are critically damped; a goal displaced by 30 cm and 90° is
/// reached within ~0.01 mm and ~0.02° at the end of the run (the orientation part is not
/// linear, and a stiffer spring than the usual α_z = 25 shrinks its cross-coupling residual
/// 20-fold).
struct DmpGains {
  double alpha_z = 40.0;  ///< spring-damper gain α_z
  double beta_z = 10.0;   ///< spring gain β_z (α_z / 4: critically damped)
  double alpha_g = 12.5;  ///< goal (and amplitude) filter gain α_g
  double alpha_x = 4.0;   ///< canonical decay α_x (discrete only): x(τ) = exp(−α_x) ≈ 0.018

  /// True if every gain is finite and positive; otherwise says why in *error (nullable).
  bool IsValid(std::string* error) const;

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("alpha_z", self.alpha_z);
    visit("beta_z", self.beta_z);
    visit("alpha_g", self.alpha_g);
    visit("alpha_x", self.alpha_x);
  }
};

/// Where a policy's demonstration came from.
struct DemoProvenance {
  std::string path;      ///< demonstration file as given ("" if fitted from memory)
  std::string checksum;  ///< "fnv1a64:<16 hex digits>" of the file's bytes ("" if none)
  int num_samples = 0;   ///< rows used
  double duration = 0;   ///< s, last minus first time stamp

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("path", self.path);
    visit("checksum", self.checksum);
    visit("num_samples", self.num_samples);
    visit("duration", self.duration);
  }
};

/// Everything that defines a fitted policy; plain data, validated by DmpPolicy.
struct DmpPolicySpec {
  DmpKind kind = DmpKind::kDiscrete;
  DmpGains gains;
  /// Discrete: demonstration duration T_d (s), its rest at the start included. Rhythmic:
  /// period / (2π) (s per radian).
  double tau = 1.0;
  /// Discrete: how long the demonstration rests at its start before it moves (s, in [0, tau));
  /// the transformation system runs over the remaining tau − start_rest. Rhythmic: 0.
  double start_rest = 0;
  /// Basis width: standard deviation of each Gaussian over the spacing of the centres.
  double basis_width = 1.0;
  /// Pose at the first demonstration sample, in the world frame W.
  Eigen::Vector3d p_start = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_start = Eigen::Quaterniond::Identity();
  /// Discrete: pose at the last sample (the goal). Rhythmic: the anchor (mean pose) of the
  /// oscillation.
  Eigen::Vector3d p_goal = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_goal = Eigen::Quaterniond::Identity();
  /// Forcing amplitudes a (rows x y z in m, rx ry rz in rad): the demonstration's range per
  /// dimension, floored at 1e-3. Fixed at fitting time; never recomputed from (g − y0).
  Eigen::Matrix<double, 6, 1> amplitude = Eigen::Matrix<double, 6, 1>::Ones();
  /// Dimensionless weights (6 × N): rows x y z rx ry rz, one column per basis function.
  Eigen::MatrixXd weights;
  DemoProvenance demo;
  /// Fitting settings, recorded for provenance.
  double ridge = 0;
  int smoothing_half_window = 0;
  int smoothing_degree = 0;

  /// The field list (common/fields.h): operator== uses it.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("kind", self.kind);
    visit("gains", self.gains);
    visit("tau", self.tau);
    visit("start_rest", self.start_rest);
    visit("basis_width", self.basis_width);
    visit("p_start", self.p_start);
    visit("q_start", self.q_start);
    visit("p_goal", self.p_goal);
    visit("q_goal", self.q_goal);
    visit("amplitude", self.amplitude);
    visit("weights", self.weights);
    visit("demo", self.demo);
    visit("ridge", self.ridge);
    visit("smoothing_half_window", self.smoothing_half_window);
    visit("smoothing_degree", self.smoothing_degree);
  }
};

/// Exact (bitwise) equality of every field.
bool operator==(const DemoProvenance& a, const DemoProvenance& b);
bool operator==(const DmpPolicySpec& a, const DmpPolicySpec& b);

/// A fitted pose DMP. Immutable value type (copyable and movable); it holds no scratch, so
/// one policy may be shared read-only by any number of threads.
///
/// **Discrete transformation system** (positions y ∈ ℝ³ in W, orientation q a unit
/// quaternion, world-frame angular velocity ω). A run of duration T first rests at the start
/// for t_r = T · start_rest / T_d (the demonstrated rest, scaled with the duration): nothing
/// evolves, whatever the goal. From t_r on, with s = t − t_r, τ = T − t_r the duration of the
/// motion, z = τ ẏ and η = τ ω:
///
///     τ ż  = α_z (β_z (g − y) − z) + f_p(x)            τ ẏ = z
///     τ η̇  = α_z (β_z Log(q_g ⊗ q̄) − η) + f_o(x)       τ q̇ = ½ η ⊗ q
///     τ ẋ  = −α_x x,  x(s = 0) = 1                        (canonical phase, shared)
///     τ ġ  = α_g (g* − g),  g(s = 0) = y0                 (delayed goal, position)
///     τ ω_g = α_g Log(q_g* ⊗ q̄_g),  q_g(s = 0) = q0       (delayed goal, orientation)
///     f(x) = r · a ⊙ x Σ_i w_i ψ_i(u) / Σ_i ψ_i(u),  u = −ln(x)/α_x = s/τ ∈ [0, 1]
///     ψ_i(u) = exp(−(u − c_i)² / (2σ²)),  c_i = i/(N−1),  σ = basis_width/(N−1)
///
/// The normalising sum Σ ψ_i also holds three zero-weight Gaussians continuing the centres
/// past u = 1, and f = 0 for u > 1: past the end of the motion only the spring acts.
///
/// **Terminal conditions.** The weights are the ridge-regression fit to the demonstration
/// (fit.h), then changed so that the rollout from the demonstrated start to the demonstrated
/// goal ends at rest at the goal with the forcing faded out: y(T) = g*, ẏ(T) = 0 and
/// f(u = 1) = 0, and likewise for the orientation, with the least change of the reproduced
/// path. A demonstration that ends while still moving (a tremor, a cut-off) is so brought to
/// rest at its last pose by t = T instead of being followed through it, and the run ends
/// within ~1e-8 m and ~1e-8 rad of the demonstrated goal (the integrator's tolerance). For a
/// displaced goal the position dynamics differ by the spring's linear response to the filtered
/// goal offset, of which ~3e-5 is left at T; the orientation adds a cross-coupling residual
/// (with the default gains a goal displaced by 10 cm and 30° is reached within ~0.003 mm and
/// ~0.006°, by 30 cm and 90° within ~0.008 mm and ~0.02°).
///
/// Log is the rotation vector of the shortest rotation (Ude et al. 2014 use 2 log q).
/// The forcing term is scaled by the fixed amplitude a taken from the demonstration, not by
/// (g − y0) as in Ijspeert et al. 2013: it stays finite when the goal equals the start, keeps
/// the demonstrated shape there, and new goals are reached through the spring. The goal
/// filter starts at the start pose when the motion starts (after the rest), so a displaced
/// goal pulls the motion smoothly from rest (no acceleration jump), and goals changed during
/// execution are filtered the same way (a change during the rest takes effect when the
/// motion starts). r (amplitude scale, default 1) is constant for the discrete DMP.
///
/// **Rhythmic**: same transformation system about an anchor g (filtered the same way), with
/// phase φ, τ φ̇ = 1 (τ = period/2π, divided by the frequency scale), no gating, von Mises
/// basis ψ_i(φ) = exp(h (cos(φ − c_i) − 1)), c_i = 2π i/N, h = 1/(basis_width · 2π/N)², and
/// the amplitude r filtered from 0 to the requested scale: τ ṙ = α_g (r* − r).
///
/// Orientation is integrated as a rotation vector φ with q = Exp(φ) ⊗ q_ref, τ φ̇ =
/// J_l(φ)⁻¹ η, so q is unit by construction (the chart is re-anchored at q when |φ| > 3).
class DmpPolicy {
 public:
  /// @throws InputError if the spec is inconsistent (sizes, non-finite values, gains, a
  ///   non-unit quaternion beyond kQuaternionNormTolerance).
  explicit DmpPolicy(DmpPolicySpec spec);

  const DmpPolicySpec& spec() const { return spec_; }
  DmpKind kind() const { return spec_.kind; }
  int num_basis() const { return static_cast<int>(spec_.weights.cols()); }
  /// Demonstration start pose X_WE(0).
  Pose start_pose() const { return MakePose(spec_.p_start, spec_.q_start); }
  /// Discrete: demonstration goal pose; rhythmic: anchor pose.
  Pose goal_pose() const { return MakePose(spec_.p_goal, spec_.q_goal); }
  /// Discrete: the demonstration's duration (s). Rhythmic: its period (s).
  double demo_time_scale() const;

  /// The forcing term f / r (rows: x y z in m, rx ry rz in rad) at canonical phase `phase`
  /// (discrete: x ∈ (0, 1], and 0 for x < exp(−α_x), past the end of the motion; rhythmic: φ
  /// in rad).
  Eigen::Matrix<double, 6, 1> CalcForcing(double phase) const;

 private:
  DmpPolicySpec spec_;
};

/// The default goal for a new start: the start moved by the demonstration's own start-to-goal
/// motion (position added in W, rotation premultiplied in W). For the demonstration's start
/// it is the demonstration's goal; for a rhythmic policy it is the anchor moved likewise.
Pose DefaultGoal(const DmpPolicy& policy, const Pose& X_WE_start);

/// Applies a goal offset: position added in W, rotation premultiplied in W.
Pose ApplyOffset(const Pose& X_WG, const Pose& X_offset);

}  // namespace sagat::dmp
