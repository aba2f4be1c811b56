#pragma once
/// @file
/// How a closed-loop integration ended. No integrator throws: each reports one of these, with the
/// time reached, its counters and (CVODE) its flag and message.

#include <string>

namespace nlhinf::sim {

/// Outcome of an integration (or of one segment of it).
enum class IntegrationStatus {
  ok = 0,
  non_finite_state,    ///< the state or its derivative became NaN or infinite (the run diverged)
  too_many_steps,      ///< the step budget (max_steps) was used up before the end
  integrator_failure,  ///< CVODE failed (error test, convergence, step size underflow, ...): see its flag
  setup_failure,       ///< the integrator could not be set up (out of memory, invalid option, a method
                       ///< that cannot integrate this loop)
};

/// A short English description, for messages.
[[nodiscard]] constexpr const char* describe(IntegrationStatus status) noexcept {
  switch (status) {
    case IntegrationStatus::ok: return "ok";
    case IntegrationStatus::non_finite_state: return "the state became NaN or infinite (the run diverged)";
    case IntegrationStatus::too_many_steps: return "the step budget (simulation.max_steps) was used up";
    case IntegrationStatus::integrator_failure: return "CVODE failed";
    case IntegrationStatus::setup_failure: return "the integrator could not be set up";
  }
  return "unknown integration status";
}

/// How one call of an integrator (a restart, a step, a segment) went.
struct StepReport {
  IntegrationStatus status = IntegrationStatus::ok;
  double time = 0;      ///< the time reached
  int flag = 0;         ///< CVODE's return flag (CV_SUCCESS = 0, CV_TSTOP_RETURN = 1 are not errors); else 0
  std::string message;  ///< what failed (CVODE's error message and flag name), empty when ok

  [[nodiscard]] bool ok() const noexcept { return status == IntegrationStatus::ok; }
};

/// Counters of a whole integration.
struct SimulationStatistics {
  long steps = 0;                           ///< integrator steps (RK4 or ETDRK4 steps, or CVODE internal steps)
  long rhs_evaluations = 0;                 ///< right-hand sides, all purposes (CVODE's Jacobian ones included)
  long jacobian_rhs_evaluations = 0;        ///< CVODE BDF: right-hand sides for difference-quotient Jacobians
  long segments = 0;                        ///< segments integrated (holds, cut at controller samples)
  long restarts = 0;                        ///< CVODE re-initializations
  long error_test_failures = 0;             ///< CVODE
  long nonlinear_convergence_failures = 0;  ///< CVODE
};

/// How a simulation ended.
struct SimulationReport {
  IntegrationStatus status = IntegrationStatus::ok;
  double time = 0;      ///< time reached (the duration when ok)
  int flag = 0;         ///< CVODE's flag of a CVODE failure, else 0
  std::string message;  ///< what failed (CVODE's message), empty when ok
  SimulationStatistics statistics;

  [[nodiscard]] bool ok() const noexcept { return status == IntegrationStatus::ok; }
};

}  // namespace nlhinf::sim
