#pragma once
// RAII wrapper around one SUNDIALS CVODE integrator (6.4 API): it owns its SUNContext, the
// state N_Vector, cvode_mem and the fixed-point nonlinear solver, checks every return code
// and turns failures into a status (tier 3). The SUNDIALS types stay in the .cc file.

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace sagat::dmp::internal {

// The right-hand side y' = f(t, y). Must not throw.
using OdeRhs = std::function<void(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                  Eigen::Ref<Eigen::VectorXd> ydot)>;

struct CvodeSettings {
  double rtol = 1e-7;           // relative tolerance
  double atol = 1e-9;           // absolute tolerance (m, rad, dimensionless)
  long max_num_steps = 100000;  // CVodeSetMaxNumSteps (the CVODE default is 500)
  bool bdf = false;             // Adams–Moulton with fixed-point iteration unless true
  int max_order = 0;            // CVodeSetMaxOrd; 0 keeps the CVODE default (12 Adams, 5 BDF)
};

// Not copyable or movable (CVODE keeps a pointer to it as user data). Not thread-safe: one
// integrator per thread; separate integrators are independent (separate SUNContexts).
class CvodeIntegrator {
 public:
  CvodeIntegrator(int size, OdeRhs rhs, const CvodeSettings& settings);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // (Re)starts at (t0, y0), integrating no further than t_stop. Returns false on failure.
  bool Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& y0, double t_stop);
  // Advances to t_out (interpolated dense output, CV_NORMAL) and writes y(t_out). Returns
  // false on failure (see message()).
  bool Advance(double t_out, Eigen::Ref<Eigen::VectorXd> y_out);

  bool ok() const { return message_.empty(); }
  const std::string& message() const { return message_; }
  long num_steps() const;
  long num_rhs_evals() const;

 private:
  struct Handles;
  static int Rhs(double t, void* y, void* ydot, void* self);
  bool Check(int retval, const char* call);

  int size_;
  OdeRhs rhs_;
  CvodeSettings settings_;
  std::unique_ptr<Handles> handles_;
  bool initialised_ = false;
  std::string message_;
  std::string last_cvode_error_;
};

}  // namespace sagat::dmp::internal
