#include "sagat/dmp/fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "sagat/common/checksum.h"
#include "sagat/common/error.h"
#include "sagat/common/read_file.h"
#include "sagat/dmp/generate.h"
#include "sagat/dmp/internal/basis.h"
#include "sagat/dmp/internal/differentiator.h"
#include "sagat/dmp/internal/so3.h"

namespace sagat::dmp {
namespace {

using internal::ExpRotation;
using internal::LogRotation;

// The demonstration as arrays: times from 0, positions, sign-continuous unit quaternions.
struct Demo {
  std::vector<double> t;
  Eigen::MatrixXd y;  // n × 3
  std::vector<Eigen::Quaterniond> q;
  Eigen::MatrixXd yd, ydd;  // n × 3: ẏ, ÿ
  Eigen::MatrixXd w, wd;    // n × 3: ω, ω̇ (world frame)
  int size() const { return static_cast<int>(t.size()); }
};

void CheckOptions(const FitOptions& options, int num_samples, const DemoProvenance& provenance,
                  const std::string& field_basis) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError(provenance.path, "fit options", error);
  if (num_samples < options.num_basis) {
    ThrowInputError(provenance.path, field_basis,
                    "the demonstration has " + std::to_string(num_samples) +
                        " samples, fewer than the " + std::to_string(options.num_basis) +
                        " basis functions");
  }
  if (num_samples < options.smoothing_degree + 1) {
    ThrowInputError(provenance.path, "samples",
                    "the demonstration has " + std::to_string(num_samples) +
                        " samples; the differentiator needs at least " +
                        std::to_string(options.smoothing_degree + 1));
  }
}

Demo MakeDemo(const PoseTrajectory& trajectory, const FitOptions& options) {
  Demo d;
  const int n = static_cast<int>(trajectory.size());
  d.t.resize(n);
  d.y.resize(n, 3);
  d.q.resize(n);
  for (int i = 0; i < n; ++i) {
    d.t[i] = trajectory.times()[i] - trajectory.times()[0];
    const Pose& X = trajectory.poses()[i];
    d.y.row(i) = X.translation().transpose();
    // rotation matrices lose the sign: make it continuous again
    Eigen::Quaterniond q(X.rotation());
    q.normalize();
    if (i > 0 && q.dot(d.q[i - 1]) < 0) q.coeffs() = -q.coeffs();
    d.q[i] = q;
  }
  // position derivatives by the smoothing differentiator
  Eigen::MatrixXd smoothed;
  internal::SmoothDerivatives(d.t, d.y, options.smoothing_half_window, options.smoothing_degree,
                              &smoothed, &d.yd, &d.ydd);
  // angular velocity and acceleration in a chart centred on each sample: with
  // φ_j = Log(q_j ⊗ q_i⁻¹), ω(t_i) = φ̇(t_i) and ω̇(t_i) = φ̈(t_i) exactly
  d.w.resize(n, 3);
  d.wd.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const internal::LocalPolynomialKernel k = internal::CalcLocalPolynomialKernel(
        d.t, i, options.smoothing_half_window, options.smoothing_degree);
    const Eigen::Quaterniond q_inv = d.q[i].conjugate();
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    Eigen::Vector3d wd = Eigen::Vector3d::Zero();
    for (int j = 0; j < k.weights.cols(); ++j) {
      const Eigen::Vector3d phi = LogRotation(d.q[k.first + j] * q_inv);
      w += k.weights(1, j) * phi;
      wd += k.weights(2, j) * phi;
    }
    d.w.row(i) = w.transpose();
    d.wd.row(i) = wd.transpose();
  }
  return d;
}

// Per-dimension range of the demo (positions, and rotation vectors from the start), floored.
Eigen::Matrix<double, 6, 1> CalcAmplitude(const Demo& d, const Eigen::Quaterniond& q_ref) {
  Eigen::MatrixXd r(d.size(), 3);
  for (int i = 0; i < d.size(); ++i) {
    r.row(i) = LogRotation(d.q[i] * q_ref.conjugate()).transpose();
  }
  Eigen::Matrix<double, 6, 1> a;
  a.head<3>() = (d.y.colwise().maxCoeff() - d.y.colwise().minCoeff()).transpose();
  a.tail<3>() = (r.colwise().maxCoeff() - r.colwise().minCoeff()).transpose();
  return a.cwiseMax(1e-3);
}

// Ridge regression of the targets F (n × 6) on the basis at the given phases.
Eigen::MatrixXd RegressWeights(DmpKind kind, const FitOptions& options,
                               const std::vector<double>& phases, const Eigen::MatrixXd& F,
                               const Eigen::Matrix<double, 6, 1>& amplitude) {
  const int n = static_cast<int>(phases.size());
  const int N = options.num_basis;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, N);
  for (int i = 0; i < n; ++i) {
    const double factor =
        internal::VisitBasis(kind, N, options.basis_width, options.gains.alpha_x, phases[i],
                             [&](int j, double psi) { Phi(i, j) = psi; });
    Phi.row(i) *= factor;
  }
  Eigen::MatrixXd A = Phi.transpose() * Phi;
  A.diagonal().array() += options.ridge * n;
  const Eigen::MatrixXd targets = F * amplitude.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd W = A.ldlt().solve(Phi.transpose() * targets);  // N × 6
  return W.transpose();
}

// Index of the sample the demonstrated motion starts from: the last one before the demo first
// leaves the rest tolerances around its first pose, or 0 if that is sooner than min_rest (or
// never: a demo that does not move has nothing to wait for); it leaves at least `min_samples`
// samples to fit.
int FindMotionStart(const Demo& d, const FitOptions& options, int min_samples) {
  const int n = d.size();
  int exit = n;
  for (int i = 1; i < n; ++i) {
    const double dp = (d.y.row(i) - d.y.row(0)).norm();
    const double dq = AngleBetween(d.q[i], d.q[0]);
    if (dp > options.rest_position_tolerance || dq > options.rest_angle_tolerance) {
      exit = i;
      break;
    }
  }
  if (exit == n || d.t[exit - 1] < options.min_rest) return 0;
  return std::min(exit - 1, std::max(n - min_samples, 0));
}

// The spring alone driven by one basis function, for each of them:
//   dy/du = z,  dz/du = −α_z β_z y − α_z z + φ_j(u),  y(0) = z(0) = 0  (u = s/τ, z = τ ẏ),
// with φ_j = x ψ_j / Σ ψ the gated, normalised basis function. Since the position dynamics
// are linear, a weight change Δw (dimensionless, one dimension of amplitude a) changes the
// path by a y_j(u) Δw_j; the same holds for the orientation linearised about the path.
struct BasisResponse {
  // rows y(1), z(1) and φ(1): the end of the motion (the terminal conditions' matrix)
  Eigen::Matrix<double, 3, Eigen::Dynamic> end;
  // N × N Gram matrices over a uniform grid in u ∈ (0, 1]: mean of y yᵀ (the path change) and
  // of φ φᵀ (the forcing change)
  Eigen::MatrixXd path_gram;
  Eigen::MatrixXd forcing_gram;
};

// By classical RK4 on a uniform grid, with at least 20 steps per basis spacing and 2000 over
// [0, 1] (the spring's time constant is 1/20), the Grams sampled at 4 points per spacing and
// at least 400.
BasisResponse CalcBasisResponse(const FitOptions& options) {
  const int N = options.num_basis;
  const DmpGains& k = options.gains;
  auto basis = [&](double u) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    const double factor =
        internal::VisitBasis(DmpKind::kDiscrete, N, options.basis_width, k.alpha_x,
                             std::exp(-k.alpha_x * u), [&](int j, double psi) { row[j] = psi; });
    return Eigen::RowVectorXd(factor * row);
  };
  // the 2 × N state (rows y, z)
  using State = Eigen::Matrix<double, 2, Eigen::Dynamic>;
  auto rate = [&](const State& s, const Eigen::RowVectorXd& input) {
    State ds(2, N);
    ds.row(0) = s.row(1);
    ds.row(1) = -k.alpha_z * k.beta_z * s.row(0) - k.alpha_z * s.row(1) + input;
    return ds;
  };
  const int num_points = std::max(400, 4 * (N - 1));
  const int substeps =
      static_cast<int>(std::ceil(std::max(2000, 20 * (N - 1)) / static_cast<double>(num_points)));
  const double h = 1.0 / (num_points * substeps);
  Eigen::MatrixXd path(num_points, N), forcing(num_points, N);
  State s = State::Zero(2, N);
  Eigen::RowVectorXd b0 = basis(0.0);
  for (int point = 0; point < num_points; ++point) {
    for (int step = 0; step < substeps; ++step) {
      const int i = point * substeps + step;
      const bool last = point + 1 == num_points && step + 1 == substeps;
      const Eigen::RowVectorXd b_half = basis((i + 0.5) * h);
      const Eigen::RowVectorXd b1 = basis(last ? 1.0 : (i + 1) * h);
      const State k1 = rate(s, b0);
      const State k2 = rate(s + 0.5 * h * k1, b_half);
      const State k3 = rate(s + 0.5 * h * k2, b_half);
      const State k4 = rate(s + h * k3, b1);
      s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      b0 = b1;
    }
    path.row(point) = s.row(0);
    forcing.row(point) = b0;
  }
  BasisResponse r;
  r.end.resize(3, N);
  r.end.topRows<2>() = s;
  r.end.row(2) = b0;
  r.path_gram = path.transpose() * path / num_points;
  r.forcing_gram = forcing.transpose() * forcing / num_points;
  return r;
}

// The end of the rollout from the demonstrated start to the demonstrated goal, per dimension
// (columns x y z rx ry rz) and in units of the amplitude: rows the pose error g − y(T) (the
// rotation vector Log(q_g ⊗ q̄(T)) for the orientation), −z(T) = −τ ẏ(T) and −f(u = 1): what
// the weights must still change for the terminal conditions.
Eigen::Matrix<double, 3, 6> CalcTerminalResidual(const DmpPolicy& policy,
                                                 const std::vector<double>& times) {
  const DmpPolicySpec& spec = policy.spec();
  GenerateOptions options;
  options.duration = spec.tau;
  options.output_times = times;
  const DmpRollout rollout =
      GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  if (!rollout.ok()) ThrowInputError(spec.demo.path, "fit", rollout.message);
  const Pose& X_end = rollout.trajectory.poses().back();
  Eigen::Matrix<double, 3, 6> r;
  r.block<1, 3>(0, 0) = (spec.p_goal - X_end.translation()).transpose();
  r.block<1, 3>(0, 3) = LogRotation(spec.q_goal * rollout.q_WE.back().conjugate()).transpose();
  r.block<1, 3>(1, 0) = -rollout.tau * rollout.v_WE.back().transpose();
  r.block<1, 3>(1, 3) = -rollout.tau * rollout.w_WE.back().transpose();
  r.row(2) = -policy.CalcForcing(std::exp(-spec.gains.alpha_x)).transpose();
  return r * spec.amplitude.cwiseInverse().asDiagonal();
}

// Changes the fitted weights of a discrete spec so that its rollout ends at rest at the goal
// with no forcing (the terminal conditions of dmp_policy.h), changing the reproduced path as
// little as possible: per dimension, Δw minimises Δwᵀ P Δw subject to C Δw = r, with P the
// mean squared change of the path plus μ times that of the quasi-static forcing f/(α_z β_z)
// (which keeps P well conditioned; μ = 1e-3), C the end rows of BasisResponse and r the
// terminal residual. Newton steps, each residual from a CVODE rollout: one is exact for the
// position up to the integration error, the orientation needs two or three.
void ImposeTerminalConditions(const FitOptions& options, const std::vector<double>& times,
                              DmpPolicySpec* spec) {
  constexpr double kForcingChangeWeight = 1e-3;  // μ
  constexpr int kMaxIterations = 5;
  constexpr double kTolerance = 1e-9;  // m and rad (the pose, τ × the velocity, the forcing)
  const BasisResponse response = CalcBasisResponse(options);
  const double spring = options.gains.alpha_z * options.gains.beta_z;
  Eigen::MatrixXd P =
      response.path_gram + (kForcingChangeWeight / (spring * spring)) * response.forcing_gram;
  P.diagonal().array() += 1e-12 * P.diagonal().mean();
  // Δw = P⁻¹ Cᵀ (C P⁻¹ Cᵀ)⁺ r (least squares if N is too small for all three conditions)
  const Eigen::MatrixXd K = P.ldlt().solve(Eigen::MatrixXd(response.end.transpose()));  // N × 3
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> M(response.end * K);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Matrix<double, 3, 6> r = CalcTerminalResidual(DmpPolicy(*spec), times);
    if ((r * spec->amplitude.asDiagonal()).cwiseAbs().maxCoeff() < kTolerance) break;
    spec->weights += (K * M.solve(Eigen::MatrixXd(r))).transpose();
  }
}

DmpPolicySpec BaseSpec(DmpKind kind, const FitOptions& options, const DemoProvenance& provenance,
                       const PoseTrajectory& trajectory) {
  DmpPolicySpec spec;
  spec.kind = kind;
  spec.gains = options.gains;
  spec.basis_width = options.basis_width;
  spec.ridge = options.ridge;
  spec.smoothing_half_window = options.smoothing_half_window;
  spec.smoothing_degree = options.smoothing_degree;
  spec.demo = provenance;
  spec.demo.num_samples = static_cast<int>(trajectory.size());
  spec.demo.duration = trajectory.duration();
  return spec;
}

}  // namespace

bool FitOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (num_basis < 2 || num_basis > 1000)
    why << "num_basis = " << num_basis << " must be in [2, 1000]; ";
  if (!(std::isfinite(basis_width) && basis_width > 0.1 && basis_width < 10)) {
    why << "basis_width = " << basis_width << " must be in (0.1, 10); ";
  }
  if (!(std::isfinite(ridge) && ridge >= 0)) why << "ridge = " << ridge << " must be >= 0; ";
  if (smoothing_degree < 2 || smoothing_degree > 8) {
    why << "smoothing_degree = " << smoothing_degree << " must be in [2, 8]; ";
  }
  if (2 * smoothing_half_window + 1 < smoothing_degree + 1) {
    why << "smoothing_half_window = " << smoothing_half_window
        << " gives fewer samples than the degree needs; ";
  }
  if (!(std::isfinite(period) && period >= 0)) why << "period = " << period << " must be >= 0; ";
  if (!(std::isfinite(rest_position_tolerance) && rest_position_tolerance >= 0)) {
    why << "rest_position_tolerance = " << rest_position_tolerance << " must be >= 0; ";
  }
  if (!(std::isfinite(rest_angle_tolerance) && rest_angle_tolerance >= 0)) {
    why << "rest_angle_tolerance = " << rest_angle_tolerance << " must be >= 0; ";
  }
  if (!(std::isfinite(min_rest) && min_rest >= 0)) {
    why << "min_rest = " << min_rest << " must be >= 0; ";
  }
  std::string gain_error;
  if (!gains.IsValid(&gain_error)) why << gain_error << "; ";
  const std::string text = why.str();
  if (text.empty()) return true;
  if (error != nullptr) *error = text.substr(0, text.size() - 2);
  return false;
}

DmpPolicy FitDiscreteDmp(const PoseTrajectory& demo, const FitOptions& options,
                         const DemoProvenance& provenance) {
  CheckOptions(options, static_cast<int>(demo.size()), provenance, "basis");
  const Demo d = MakeDemo(demo, options);
  const int n = d.size();
  DmpPolicySpec spec = BaseSpec(DmpKind::kDiscrete, options, provenance, demo);
  spec.tau = d.t.back();
  spec.p_start = d.y.row(0).transpose();
  spec.p_goal = d.y.row(n - 1).transpose();
  spec.q_start = d.q.front();
  spec.q_goal = d.q.back();
  const DmpGains& k = options.gains;
  const Eigen::Vector3d v_goal = LogRotation(spec.q_goal * spec.q_start.conjugate());

  // the rest at the start: the motion, its phase and its goal filter start after it
  const int first =
      FindMotionStart(d, options, std::max(options.num_basis, options.smoothing_degree + 1));
  spec.start_rest = d.t[first];
  const double tau = spec.tau - spec.start_rest;

  // forcing targets along the motion, with the delayed goal in closed form
  const int m = n - first;
  std::vector<double> phases(m);
  Eigen::MatrixXd F(m, 6);
  for (int j = 0; j < m; ++j) {
    const int i = first + j;
    const double u = (d.t[i] - spec.start_rest) / tau;
    phases[j] = std::exp(-k.alpha_x * u);
    const double e = std::exp(-k.alpha_g * u);
    const Eigen::Vector3d g = spec.p_goal + (spec.p_start - spec.p_goal) * e;
    const Eigen::Vector3d y = d.y.row(i).transpose();
    F.block<1, 3>(j, 0) = (tau * tau * d.ydd.row(i).transpose() -
                           k.alpha_z * (k.beta_z * (g - y) - tau * d.yd.row(i).transpose()))
                              .transpose();
    const Eigen::Quaterniond q_g = ExpRotation((1.0 - e) * v_goal) * spec.q_start;
    const Eigen::Vector3d e_o = LogRotation(q_g * d.q[i].conjugate());
    F.block<1, 3>(j, 3) = (tau * tau * d.wd.row(i).transpose() -
                           k.alpha_z * (k.beta_z * e_o - tau * d.w.row(i).transpose()))
                              .transpose();
  }
  spec.amplitude = CalcAmplitude(d, spec.q_start);
  spec.weights = RegressWeights(DmpKind::kDiscrete, options, phases, F, spec.amplitude);

  // then the least change that ends the motion at rest at the goal
  ImposeTerminalConditions(options, d.t, &spec);
  return DmpPolicy(std::move(spec));
}

double EstimatePeriod(const PoseTrajectory& demo, const std::string& file) {
  // resample uniformly, 6 signals normalised by their spread
  const int m = std::max<int>(static_cast<int>(demo.size()), 256);
  const double dt = demo.duration() / (m - 1);
  const Eigen::Quaterniond q0(demo.poses().front().rotation());
  Eigen::MatrixXd s(m, 6);
  Eigen::Quaterniond previous = q0;
  for (int i = 0; i < m; ++i) {
    const Pose X = demo.Sample(demo.start_time() + i * dt);
    Eigen::Quaterniond q(X.rotation());
    if (q.dot(previous) < 0) q.coeffs() = -q.coeffs();
    previous = q;
    s.block<1, 3>(i, 0) = X.translation().transpose();
    s.block<1, 3>(i, 3) = LogRotation(q * q0.conjugate()).transpose();
  }
  const Eigen::RowVectorXd mean_row = s.colwise().mean();
  s.rowwise() -= mean_row;
  Eigen::Matrix<double, 6, 1> inv_spread;
  for (int c = 0; c < 6; ++c) {
    const double spread = s.col(c).norm() / std::sqrt(m);
    inv_spread[c] = spread > 1e-9 ? 1.0 / spread : 0.0;
    s.col(c) *= inv_spread[c];
  }
  // normalised autocorrelation over lags up to 2/3 of the record
  const int max_lag = 2 * m / 3;
  std::vector<double> r(max_lag + 1, 0.0);
  const double r0 = s.squaredNorm() / m;
  if (!(r0 > 0)) ThrowInputError(file, "period", "the demonstration does not move");
  for (int lag = 0; lag <= max_lag; ++lag) {
    const int len = m - lag;
    r[lag] = (s.topRows(len).cwiseProduct(s.middleRows(lag, len))).sum() / len / r0;
  }
  // after the first zero crossing, the first local maximum close to the highest one
  int zero = 1;
  while (zero <= max_lag && r[zero] > 0) ++zero;
  double best = -1;
  for (int lag = zero; lag < max_lag; ++lag) best = std::max(best, r[lag]);
  int peak = -1;
  for (int lag = std::max(zero, 1); lag < max_lag; ++lag) {
    if (r[lag] >= 0.9 * best && r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1]) {
      peak = lag;
      break;
    }
  }
  if (peak < 0 || best < 0.5) {
    ThrowInputError(file, "period",
                    "no clear period in the demonstration (it needs at least 1.5 periods); "
                    "give the period explicitly");
  }
  // parabolic refinement of the peak
  const double a = r[peak - 1], b = r[peak], c = r[peak + 1];
  const double denominator = a - 2 * b + c;
  const double shift = std::abs(denominator) > 1e-15 ? 0.5 * (a - c) / denominator : 0.0;
  const double coarse = (peak + std::clamp(shift, -0.5, 0.5)) * dt;
  // then minimise the mismatch between the demo and itself one period later (golden section
  // search within one resampling step), on the same normalised signals
  const Eigen::Matrix<double, 6, 1> mean = mean_row.transpose();
  auto signal = [&](double t) {
    const Pose X = demo.Sample(t);
    Eigen::Quaterniond q(X.rotation());
    Eigen::Matrix<double, 6, 1> v;
    v.head<3>() = X.translation();
    v.tail<3>() = LogRotation(q * q0.conjugate());
    return Eigen::Matrix<double, 6, 1>((v - mean).cwiseProduct(inv_spread));
  };
  auto mismatch = [&](double period) {
    double sum = 0;
    int count = 0;
    for (const double t : demo.times()) {
      if (t + period > demo.end_time()) break;
      sum += (signal(t + period) - signal(t)).squaredNorm();
      ++count;
    }
    return sum / std::max(count, 1);
  };
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = coarse - dt, hi = coarse + dt;
  double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
  double f1 = mismatch(x1), f2 = mismatch(x2);
  for (int iteration = 0; iteration < 40; ++iteration) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - golden * (hi - lo);
      f1 = mismatch(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + golden * (hi - lo);
      f2 = mismatch(x2);
    }
  }
  return 0.5 * (lo + hi);
}

DmpPolicy FitRhythmicDmp(const PoseTrajectory& demo, const FitOptions& options,
                         const DemoProvenance& provenance) {
  CheckOptions(options, static_cast<int>(demo.size()), provenance, "basis");
  const double period = options.period > 0 ? options.period : EstimatePeriod(demo, provenance.path);
  if (demo.duration() < period * (1 - 1e-9)) {
    std::ostringstream s;
    s << "the demonstration lasts " << demo.duration() << " s, less than one period (" << period
      << " s)";
    ThrowInputError(provenance.path, "period", s.str());
  }
  const Demo d = MakeDemo(demo, options);
  const int n = d.size();
  DmpPolicySpec spec = BaseSpec(DmpKind::kRhythmic, options, provenance, demo);
  const double tau = period / (2 * M_PI);
  spec.tau = tau;
  spec.p_start = d.y.row(0).transpose();
  spec.q_start = d.q.front();

  // anchor: mean pose over whole periods (chordal mean of the sign-aligned quaternions)
  const double span = std::floor(d.t.back() / period + 1e-9) * period;
  Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (d.t[i] >= span - 1e-12 && count > 0) break;
    p_sum += d.y.row(i).transpose();
    q_sum += d.q[i].coeffs();
    ++count;
  }
  spec.p_goal = p_sum / count;
  spec.q_goal = Eigen::Quaterniond(Eigen::Vector4d(q_sum.normalized()));

  // forcing targets about the fixed anchor
  const DmpGains& k = options.gains;
  std::vector<double> phases(n);
  Eigen::MatrixXd F(n, 6);
  for (int i = 0; i < n; ++i) {
    phases[i] = d.t[i] / tau;
    const Eigen::Vector3d y = d.y.row(i).transpose();
    F.block<1, 3>(i, 0) =
        (tau * tau * d.ydd.row(i).transpose() -
         k.alpha_z * (k.beta_z * (spec.p_goal - y) - tau * d.yd.row(i).transpose()))
            .transpose();
    const Eigen::Vector3d e_o = LogRotation(spec.q_goal * d.q[i].conjugate());
    F.block<1, 3>(i, 3) = (tau * tau * d.wd.row(i).transpose() -
                           k.alpha_z * (k.beta_z * e_o - tau * d.w.row(i).transpose()))
                              .transpose();
  }
  spec.amplitude = CalcAmplitude(d, spec.q_goal);
  spec.weights = RegressWeights(DmpKind::kRhythmic, options, phases, F, spec.amplitude);
  return DmpPolicy(std::move(spec));
}

DemoProvenance ReadDemoProvenance(const std::string& path) {
  // checksum of the bytes as they are on disk
  DemoProvenance provenance;
  provenance.path = path;
  provenance.checksum = Fnv1a64Text(ReadWholeFile(path, "demonstration file"));
  return provenance;
}

DmpPolicy FitDmpFromCsv(const std::string& path, DmpKind kind, const FitOptions& options) {
  const PoseTrajectory demo = ReadTrajectoryCsv(path);
  const DemoProvenance provenance = ReadDemoProvenance(path);
  return kind == DmpKind::kDiscrete ? FitDiscreteDmp(demo, options, provenance)
                                    : FitRhythmicDmp(demo, options, provenance);
}

ReproductionError CalcReproductionError(const DmpPolicy& policy, const PoseTrajectory& demo) {
  const DmpPolicySpec& spec = policy.spec();
  const bool discrete = policy.kind() == DmpKind::kDiscrete;
  // reproduce at the demo's own times (rhythmic: three periods later, at the same phase)
  const double offset = discrete ? 0.0 : 3.0 * policy.demo_time_scale();
  GenerateOptions options;
  options.duration = discrete ? spec.tau : demo.duration() + offset;
  for (const double t : demo.times())
    options.output_times.push_back(t - demo.start_time() + offset);
  const DmpRollout rollout =
      GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  if (!rollout.ok()) ThrowInputError(spec.demo.path, "reproduction", rollout.message);
  ReproductionError e;
  e.num_samples = static_cast<int>(demo.size());
  double p2 = 0, o2 = 0;
  for (size_t i = 0; i < demo.size(); ++i) {
    const Pose& X_demo = demo.poses()[i];
    const Pose& X_dmp = rollout.trajectory.poses()[i];
    const double dp = (X_demo.translation() - X_dmp.translation()).norm();
    const double dq =
        AngleBetween(Eigen::Quaterniond(X_demo.rotation()), Eigen::Quaterniond(X_dmp.rotation()));
    p2 += dp * dp;
    o2 += dq * dq;
    e.position_max = std::max(e.position_max, dp);
    e.orientation_max = std::max(e.orientation_max, dq);
    if (i > 0) {
      e.path_length += (X_demo.translation() - demo.poses()[i - 1].translation()).norm();
    }
    e.final_position_error = dp;
    e.final_orientation_error = dq;
  }
  e.position_rms = std::sqrt(p2 / demo.size());
  e.orientation_rms = std::sqrt(o2 / demo.size());
  e.position_rms_percent = e.path_length > 0 ? 100.0 * e.position_rms / e.path_length : 0.0;
  return e;
}

}  // namespace sagat::dmp
