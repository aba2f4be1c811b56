#pragma once
/// @file
/// RAII wrapper of SUNDIALS CVODE (6.x) for a fixed-size system ẋ = f(x, n) with a held input n
/// (the gust noise): Adams–Moulton with fixed-point iteration (non-stiff) or BDF with Newton and a
/// dense direct solver (difference-quotient Jacobian).
///
/// Held input = a discontinuous right-hand side at every hold boundary. The driver therefore
/// integrates hold by hold: restart() at each boundary (CVodeInit the first time, CVodeReInit
/// after, with the new input and CVodeSetInitStep = CVODE's step size where it stopped), and
/// step() with a fresh CVodeSetStopTime at the boundary before every CVode call, so CVODE never
/// steps across a jump. Steps are taken in CV_ONE_STEP mode and outputs interpolated
/// (CVodeGetDky), so the trajectory does not depend on the output times. CVodeReInit resets
/// CVODE's counters: statistics() keeps the cumulative ones; the step budget max_steps is counted
/// over the whole integration.
///
/// Failures come back as a CvodeReport (status, time reached, CVODE's flag and message), never as
/// an exception or an abort; CVODE's own error printing is replaced by a handler that keeps the
/// last message. The right-hand side callback returns +1 (recoverable: CVODE retries with a
/// smaller step) when f is not finite.
///
/// Not real-time: this header needs SUNDIALS and allocates (once, at construction).

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Core>

#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/cvode_options.hpp"
#include "nlhinf/sim/loop_traits.hpp"
#include "nlhinf/sim/schedule.hpp"
#include "nlhinf/sim/status.hpp"

namespace nlhinf::sim {

/// Counters over the whole integration (CVODE's own are reset by every CVodeReInit).
struct CvodeStatistics {
  long steps = 0;                     ///< internal steps
  long rhs_evaluations = 0;           ///< f evaluations by the stepper
  long jacobian_rhs_evaluations = 0;  ///< f evaluations for difference-quotient Jacobians (BDF)
  long error_test_failures = 0;
  long nonlinear_convergence_failures = 0;
  long restarts = 0;  ///< CVodeReInit calls (hold boundaries)
};

/// How a restart(), step() or interpolate() went.
using CvodeReport = StepReport;

namespace detail {
/// A system's output-only states (System::output_only_index, output_only_size), or none.
template <class System, class = void>
struct output_only {
  static constexpr int index = 0;
  static constexpr int size = 0;
};
template <class System>
struct output_only<System, std::void_t<decltype(System::output_only_size)>> {
  static constexpr int index = System::output_only_index;
  static constexpr int size = System::output_only_size;
};
}  // namespace detail

/// CVODE for a `System` with Scalar = double, fixed-size State, Noise and
/// `State derivative(const State&, const Noise&) const noexcept`. Neither copyable nor movable
/// (CVODE keeps a pointer to it); the system must outlive it.
template <class System>
class CvodeIntegrator {
 public:
  using State = typename System::State;
  using Noise = typename System::Noise;
  static constexpr int size = State::RowsAtCompileTime;
  static_assert(size > 0, "CvodeIntegrator needs a fixed-size state");
  static constexpr int output_only_index = detail::output_only<System>::index;
  static constexpr int output_only_size = detail::output_only<System>::size;

  /// Creates the SUNDIALS context, vector, CVODE memory and (BDF) matrix and linear solver, or
  /// (Adams) the fixed-point solver. Check setup() before use.
  CvodeIntegrator(const System& system, const CvodeOptions& options, CvodeMethod method) noexcept
      : system_(&system), options_(options), method_(method) {
    setup_ = create();
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&&) = delete;
  CvodeIntegrator& operator=(CvodeIntegrator&&) = delete;
  ~CvodeIntegrator() = default;

  /// Whether construction succeeded (status setup_failure otherwise, with a message).
  [[nodiscard]] const CvodeReport& setup() const noexcept { return setup_; }

  /// Starts (or restarts, at a hold boundary) at t0 from x0 with the held input n.
  [[nodiscard]] CvodeReport restart(double t0, const State& x0, const Noise& n) noexcept {
    CvodeReport r;
    r.time = t0;
    if (!setup_.ok()) return setup_;
    noise_ = n;
    Eigen::Map<State>(N_VGetArrayPointer(y_.get())) = x0;
    int flag = 0;
    if (!initialized_) {
      flag = CVodeInit(memory(), &CvodeIntegrator::rhs, t0, y_.get());
      if (flag == CV_SUCCESS) {
        if constexpr (output_only_size > 0) {
          flag = CVodeWFtolerances(memory(), &CvodeIntegrator::error_weights);
        } else {
          flag = CVodeSStolerances(memory(), options_.rtol, options_.atol);
        }
      }
      if (flag == CV_SUCCESS && linear_solver_)
        flag = CVodeSetLinearSolver(memory(), linear_solver_.get(), matrix_.get());
      if (flag == CV_SUCCESS && nonlinear_solver_) flag = CVodeSetNonlinearSolver(memory(), nonlinear_solver_.get());
      if (flag == CV_SUCCESS && options_.max_step > 0) flag = CVodeSetMaxStep(memory(), options_.max_step);
      if (flag == CV_SUCCESS && options_.initial_step > 0) flag = CVodeSetInitStep(memory(), options_.initial_step);
      initialized_ = flag == CV_SUCCESS;
    } else {
      accumulate();
      // CVODE's next step size where it stopped: the best guess for the new hold (the last step
      // taken may have been cut short to land on the stop time).
      double h = 0;
      if (CVodeGetCurrentStep(memory(), &h) != CV_SUCCESS || !(h > 0)) h = options_.initial_step;
      flag = CVodeReInit(memory(), t0, y_.get());
      if (flag == CV_SUCCESS) flag = CVodeSetInitStep(memory(), h > 0 ? h : 0.0);
      ++total_.restarts;
    }
    if (flag != CV_SUCCESS) return failure(flag, t0, IntegrationStatus::setup_failure);
    return r;
  }

  /// One internal CVODE step (CV_ONE_STEP mode) toward t_stop, the end of the current hold, never
  /// past it (a fresh CVodeSetStopTime before every call: CVODE consumes it). report.time is the
  /// time reached; flag CV_TSTOP_RETURN when it is t_stop. One-step mode keeps the steps
  /// independent of the output times: outputs come from interpolate().
  [[nodiscard]] CvodeReport step(double t_stop) noexcept {
    CvodeReport r;
    if (!setup_.ok()) return setup_;
    if (total_.steps + segment_steps() >= options_.max_steps) {
      r.status = IntegrationStatus::too_many_steps;
      r.time = current_time();
      r.flag = CV_TOO_MUCH_WORK;
      try {
        r.message = "step budget of " + std::to_string(options_.max_steps) + " steps used up";
      } catch (...) {
      }
      return r;
    }
    int flag = CVodeSetStopTime(memory(), t_stop);
    if (flag != CV_SUCCESS) return failure(flag, current_time(), IntegrationStatus::setup_failure);
    double t = 0;
    flag = CVode(memory(), t_stop, y_.get(), &t, CV_ONE_STEP);
    if (flag < 0) {
      const IntegrationStatus s =
          flag == CV_TOO_MUCH_WORK ? IntegrationStatus::too_many_steps : IntegrationStatus::integrator_failure;
      return failure(flag, current_time(), s);
    }
    r.time = t;
    r.flag = flag;  // CV_SUCCESS or CV_TSTOP_RETURN
    return r;
  }

  /// x(t) from CVODE's interpolating polynomial (CVodeGetDky: within the local error tolerance),
  /// for t within the last step [t_n − h_last, t_n].
  [[nodiscard]] CvodeReport interpolate(double t, State& x) noexcept {
    CvodeReport r;
    r.time = t;
    if (!setup_.ok()) return setup_;
    const int flag = CVodeGetDky(memory(), t, 0, work_.get());
    if (flag != CV_SUCCESS) return failure(flag, t, IntegrationStatus::integrator_failure);
    x = Eigen::Map<const State>(N_VGetArrayPointer(work_.get()));
    return r;
  }

  /// The state at the time reached (the end of the last step).
  void state(State& x) const noexcept { x = Eigen::Map<const State>(N_VGetArrayPointer(y_.get())); }

  /// Cumulative counters, the current segment included.
  [[nodiscard]] CvodeStatistics statistics() const noexcept {
    CvodeStatistics s = total_;
    if (!initialized_) return s;
    long v = 0;
    if (CVodeGetNumSteps(memory(), &v) == CV_SUCCESS) s.steps += v;
    if (CVodeGetNumRhsEvals(memory(), &v) == CV_SUCCESS) s.rhs_evaluations += v;
    if (linear_solver_ && CVodeGetNumLinRhsEvals(memory(), &v) == CV_SUCCESS) s.jacobian_rhs_evaluations += v;
    if (CVodeGetNumErrTestFails(memory(), &v) == CV_SUCCESS) s.error_test_failures += v;
    if (CVodeGetNumNonlinSolvConvFails(memory(), &v) == CV_SUCCESS) s.nonlinear_convergence_failures += v;
    return s;
  }

  [[nodiscard]] const CvodeOptions& options() const noexcept { return options_; }
  [[nodiscard]] CvodeMethod method() const noexcept { return method_; }

 private:
  struct ContextDeleter {
    void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
  };
  struct VectorDeleter {
    void operator()(std::remove_pointer_t<N_Vector>* v) const noexcept { N_VDestroy(v); }
  };
  struct MatrixDeleter {
    void operator()(std::remove_pointer_t<SUNMatrix>* m) const noexcept { SUNMatDestroy(m); }
  };
  struct LinearSolverDeleter {
    void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const noexcept { SUNLinSolFree(s); }
  };
  struct NonlinearSolverDeleter {
    void operator()(std::remove_pointer_t<SUNNonlinearSolver>* s) const noexcept { SUNNonlinSolFree(s); }
  };
  struct MemoryDeleter {
    void operator()(void* m) const noexcept { CVodeFree(&m); }
  };

  CvodeReport create() noexcept {
    CvodeReport r;
    SUNContext context = nullptr;
    if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) return setup_error("SUNContext_Create failed");
    context_.reset(context);
    y_.reset(N_VNew_Serial(size, context_.get()));
    work_.reset(N_VNew_Serial(size, context_.get()));
    if (!y_ || !work_) return setup_error("N_VNew_Serial failed");
    N_VConst(0.0, y_.get());
    N_VConst(0.0, work_.get());
    const int lmm = method_ == CvodeMethod::bdf ? CV_BDF : CV_ADAMS;
    memory_.reset(CVodeCreate(lmm, context_.get()));
    if (!memory_) return setup_error("CVodeCreate failed");
    if (CVodeSetUserData(memory(), this) != CV_SUCCESS) return setup_error("CVodeSetUserData failed");
    if (CVodeSetErrHandlerFn(memory(), &CvodeIntegrator::error_handler, this) != CV_SUCCESS)
      return setup_error("CVodeSetErrHandlerFn failed");
    if (method_ == CvodeMethod::bdf) {
      matrix_.reset(SUNDenseMatrix(size, size, context_.get()));
      if (!matrix_) return setup_error("SUNDenseMatrix failed");
      linear_solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), context_.get()));
      if (!linear_solver_) return setup_error("SUNLinSol_Dense failed");
    } else {
      nonlinear_solver_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, context_.get()));
      if (!nonlinear_solver_) return setup_error("SUNNonlinSol_FixedPoint failed");
    }
    return r;
  }

  static CvodeReport setup_error(const char* what) noexcept {
    CvodeReport r;
    r.status = IntegrationStatus::setup_failure;
    try {
      r.message = what;
    } catch (...) {
    }
    return r;
  }

  CvodeReport failure(int flag, double t, IntegrationStatus status) const noexcept {
    CvodeReport r;
    r.status = status;
    r.time = t;
    r.flag = flag;
    try {
      char* name = CVodeGetReturnFlagName(flag);
      r.message = name != nullptr ? std::string(name) : std::string("flag ") + std::to_string(flag);
      std::free(name);  // CVODE allocates the name with malloc
      if (!last_error_.empty()) r.message += ": " + last_error_;
    } catch (...) {
    }
    return r;
  }

  /// Adds the current segment's counters to the totals (before CVodeReInit resets them).
  void accumulate() noexcept { total_ = statistics(); }

  [[nodiscard]] long segment_steps() const noexcept {
    long v = 0;
    if (initialized_ && CVodeGetNumSteps(memory(), &v) == CV_SUCCESS) return v;
    return 0;
  }
  [[nodiscard]] double current_time() const noexcept {
    double t = 0;
    if (initialized_ && CVodeGetCurrentTime(memory(), &t) == CV_SUCCESS) return t;
    return 0;
  }
  [[nodiscard]] void* memory() const noexcept { return memory_.get(); }

  /// CVODE's right-hand side: f(x, n) of the system; +1 (recoverable) when it is not finite.
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    const auto* self = static_cast<const CvodeIntegrator*>(user_data);
    const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
    const State dx = self->system_->derivative(x, self->noise_);
    Eigen::Map<State>(N_VGetArrayPointer(ydot)) = dx;
    return nlhinf::detail::all_finite(dx) ? 0 : 1;
  }

  /// Keeps CVODE's last error message instead of printing it.
  static void error_handler(int, const char* module, const char* function, char* message, void* user_data) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    try {
      self->last_error_ = std::string(module != nullptr ? module : "CVODE") + "/" +
                          (function != nullptr ? function : "?") + ": " + (message != nullptr ? message : "");
    } catch (...) {
    }
  }

  /// Error weights for the system's output-only states (System::output_only_index, size: e.g. the
  /// attitude of a law that does not read it): w_i = c/(rtol|y_i| + atol) for the others, with
  /// c = sqrt(N/(N − output_only_size)), so that CVODE's weighted RMS norm (which divides by N) is
  /// that of the other states alone, plus the output-only states' own share with their plain
  /// weights 1/(rtol|y_i| + atol). While the others set the steps (their errors at the tolerance,
  /// the output-only ones far below it) the steps are those the loop would take without them; where
  /// nothing else moves (a trim in a steady turn, a converged loop) the output-only states still
  /// hold CVODE to their tolerance, which a negligible weight would not (it let CVODE step over a
  /// 20-s turn at the F-16 trim in a few steps, q off by 0.54).
  static int error_weights(N_Vector y, N_Vector weights, void* user_data) noexcept {
    const auto* self = static_cast<const CvodeIntegrator*>(user_data);
    const double* yy = N_VGetArrayPointer(y);
    double* w = N_VGetArrayPointer(weights);
    const double rtol = self->options_.rtol, atol = self->options_.atol;
    const double scale = std::sqrt(double(size) / double(size - output_only_size));
    for (int i = 0; i < size; ++i) {
      const bool output_only = i >= output_only_index && i < output_only_index + output_only_size;
      w[i] = (output_only ? 1 : scale) * (1 / (rtol * std::abs(yy[i]) + atol));
    }
    return 0;
  }

  const System* system_;
  CvodeOptions options_;
  CvodeMethod method_;
  Noise noise_ = Noise::Zero();
  // Destroyed in reverse order: CVODE memory and solvers before the vector, the context last.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> work_;  ///< interpolation output
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> matrix_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter> linear_solver_;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter> nonlinear_solver_;
  std::unique_ptr<void, MemoryDeleter> memory_;
  bool initialized_ = false;
  CvodeStatistics total_;
  CvodeReport setup_;
  std::string last_error_;
};

/// CVODE as the stepper of the simulation driver (sim/simulate.hpp): one restart per segment (the
/// new held input), steps to its end, the outputs inside it interpolated; a loop that records its
/// steps (sim/plant_loop.hpp) is handed the state after each.
template <class Loop>
class CvodeStepper {
 public:
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;

  CvodeStepper(const Loop& loop, const CvodeOptions& options, CvodeMethod method) noexcept
      : loop_(&loop), integrator_(loop, options, method) {}

  /// Whether CVODE could be set up (status setup_failure otherwise, with a message).
  [[nodiscard]] const StepReport& setup() const noexcept { return integrator_.setup(); }

  /// Integrates x over the segment s with the input n held; sink(t, x) for each output strictly
  /// inside it (CVODE's interpolant, within its local error tolerance).
  template <class Sink>
  [[nodiscard]] StepReport advance(State& x, const Noise& n, const Segment& s, const std::vector<double>& outputs,
                                   double tolerance, Sink& sink) noexcept {
    StepReport r = integrator_.restart(s.begin, x, n);
    if (!r.ok()) return r;
    std::size_t j = s.interior_begin;
    for (;;) {
      r = integrator_.step(s.end);
      if (!r.ok()) return r;
      if constexpr (detail::is_plant_loop<Loop>::value) {
        if (loop_->history() != nullptr) {  // a continuous law with a delay: record the step
          State y = x;
          integrator_.state(y);
          loop_->record_step(y);
        }
      }
      const bool at_end = r.flag == CV_TSTOP_RETURN || r.time >= s.end;
      const double reached = at_end ? s.end - tolerance : r.time;
      while (j < s.interior_end && outputs[j] <= reached) {
        State y = x;  // (filled by interpolate; initialized for -Wmaybe-uninitialized)
        r = integrator_.interpolate(outputs[j], y);
        if (!r.ok()) return r;
        sink(outputs[j], static_cast<const State&>(y));
        ++j;
      }
      if (at_end) break;
    }
    integrator_.state(x);
    return StepReport{IntegrationStatus::ok, s.end, 0, {}};
  }

  /// The counters so far.
  [[nodiscard]] SimulationStatistics statistics() const noexcept {
    const CvodeStatistics c = integrator_.statistics();
    SimulationStatistics st;
    st.steps = c.steps;
    st.rhs_evaluations = c.rhs_evaluations + c.jacobian_rhs_evaluations;
    st.jacobian_rhs_evaluations = c.jacobian_rhs_evaluations;
    st.restarts = c.restarts;
    st.error_test_failures = c.error_test_failures;
    st.nonlinear_convergence_failures = c.nonlinear_convergence_failures;
    return st;
  }

 private:
  const Loop* loop_;
  CvodeIntegrator<Loop> integrator_;
};

}  // namespace nlhinf::sim
