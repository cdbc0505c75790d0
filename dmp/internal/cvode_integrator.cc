#include "sagat/dmp/internal/cvode_integrator.h"

#include <cmath>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

namespace sagat::dmp::internal {

struct CvodeIntegrator::Handles {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* cvode_mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;

  ~Handles() {
    // free in reverse order of creation; the context goes last
    if (cvode_mem != nullptr) CVodeFree(&cvode_mem);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }
};

namespace {

// CVODE reports errors through this handler instead of printing them to stderr.
void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                  void* user_data) {
  auto* last = static_cast<std::string*>(user_data);
  *last = std::string(module) + "::" + function + " (" + std::to_string(error_code) + "): " + msg;
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(int size, OdeRhs rhs, const CvodeSettings& settings)
    : size_(size), rhs_(std::move(rhs)), settings_(settings), handles_(new Handles) {
  Handles& h = *handles_;
  // one context per integrator, passed last to every constructor
  if (!Check(SUNContext_Create(nullptr, &h.context), "SUNContext_Create")) return;
  h.y = N_VNew_Serial(size_, h.context);
  if (h.y == nullptr) {
    message_ = "N_VNew_Serial failed";
    return;
  }
  N_VConst(0.0, h.y);
  // fused vector operations: fewer passes over the (small) state in each step
  if (!Check(N_VEnableFusedOps_Serial(h.y, SUNTRUE), "N_VEnableFusedOps_Serial")) return;
  h.cvode_mem = CVodeCreate(settings_.bdf ? CV_BDF : CV_ADAMS, h.context);
  if (h.cvode_mem == nullptr) {
    message_ = "CVodeCreate failed";
    return;
  }
  Check(CVodeSetErrHandlerFn(h.cvode_mem, ErrorHandler, &last_cvode_error_),
        "CVodeSetErrHandlerFn");
}

CvodeIntegrator::~CvodeIntegrator() = default;

bool CvodeIntegrator::Check(int retval, const char* call) {
  if (retval >= 0) return true;
  if (message_.empty()) {
    message_ = std::string(call) + " failed with code " + std::to_string(retval);
    if (!last_cvode_error_.empty()) message_ += ": " + last_cvode_error_;
  }
  return false;
}

int CvodeIntegrator::Rhs(double t, void* y, void* ydot, void* self) {
  auto* me = static_cast<CvodeIntegrator*>(self);
  const Eigen::Map<const Eigen::VectorXd> y_map(N_VGetArrayPointer(static_cast<N_Vector>(y)),
                                                me->size_);
  Eigen::Map<Eigen::VectorXd> ydot_map(N_VGetArrayPointer(static_cast<N_Vector>(ydot)), me->size_);
  me->rhs_(t, y_map, ydot_map);
  // a non-finite derivative is unrecoverable
  return ydot_map.allFinite() ? 0 : -1;
}

bool CvodeIntegrator::Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& y0, double t_stop) {
  if (!ok()) return false;
  Handles& h = *handles_;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h.y), size_) = y0;
  auto rhs = [](realtype t, N_Vector y, N_Vector ydot, void* self) {
    return Rhs(t, y, ydot, self);
  };
  if (!initialised_) {
    // first start: allocate, then set tolerances, solver and limits
    if (!Check(CVodeInit(h.cvode_mem, rhs, t0, h.y), "CVodeInit")) return false;
    if (!Check(CVodeSetUserData(h.cvode_mem, this), "CVodeSetUserData")) return false;
    if (!Check(CVodeSStolerances(h.cvode_mem, settings_.rtol, settings_.atol),
               "CVodeSStolerances")) {
      return false;
    }
    if (!Check(CVodeSetMaxNumSteps(h.cvode_mem, settings_.max_num_steps), "CVodeSetMaxNumSteps")) {
      return false;
    }
    if (settings_.max_order > 0 &&
        !Check(CVodeSetMaxOrd(h.cvode_mem, settings_.max_order), "CVodeSetMaxOrd")) {
      return false;
    }
    if (settings_.bdf) {
      h.nls = SUNNonlinSol_Newton(h.y, h.context);
      h.matrix = SUNDenseMatrix(size_, size_, h.context);
      h.linear_solver = SUNLinSol_Dense(h.y, h.matrix, h.context);
      if (h.nls == nullptr || h.matrix == nullptr || h.linear_solver == nullptr) {
        message_ = "creating the Newton solver failed";
        return false;
      }
      if (!Check(CVodeSetLinearSolver(h.cvode_mem, h.linear_solver, h.matrix),
                 "CVodeSetLinearSolver")) {
        return false;
      }
    } else {
      // non-stiff: fixed-point iteration, no Jacobian
      h.nls = SUNNonlinSol_FixedPoint(h.y, 0, h.context);
      if (h.nls == nullptr) {
        message_ = "SUNNonlinSol_FixedPoint failed";
        return false;
      }
    }
    if (!Check(CVodeSetNonlinearSolver(h.cvode_mem, h.nls), "CVodeSetNonlinearSolver")) {
      return false;
    }
    initialised_ = true;
  } else if (!Check(CVodeReInit(h.cvode_mem, t0, h.y), "CVodeReInit")) {
    return false;
  }
  // the stop time persists across re-initialisations, so set it for every segment
  return Check(CVodeSetStopTime(h.cvode_mem, t_stop), "CVodeSetStopTime");
}

bool CvodeIntegrator::Advance(double t_out, Eigen::Ref<Eigen::VectorXd> y_out) {
  if (!ok() || !initialised_) {
    if (message_.empty()) message_ = "Advance before Reset";
    return false;
  }
  Handles& h = *handles_;
  realtype t_reached = 0;
  if (!Check(CVode(h.cvode_mem, t_out, h.y, &t_reached, CV_NORMAL), "CVode")) return false;
  if (std::abs(t_reached - t_out) > 1e-12 * std::max(1.0, std::abs(t_out))) {
    message_ = "CVode stopped at t = " + std::to_string(t_reached) +
               " before t_out = " + std::to_string(t_out);
    return false;
  }
  y_out = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(h.y), size_);
  return true;
}

long CvodeIntegrator::num_steps() const {
  long n = 0;
  if (handles_->cvode_mem != nullptr && initialised_) CVodeGetNumSteps(handles_->cvode_mem, &n);
  return n;
}

long CvodeIntegrator::num_rhs_evals() const {
  long n = 0;
  if (handles_->cvode_mem != nullptr && initialised_) {
    CVodeGetNumRhsEvals(handles_->cvode_mem, &n);
  }
  return n;
}

}  // namespace sagat::dmp::internal
