#pragma once
/// @file
/// What a gain design returns, and the options (stopping rules, sampling) every design shares.
/// Like the core, nlhinf::design never throws: a design reports a DesignStatus and, when it found
/// one, the best point with its certification. It may allocate (NLopt does); it is not real-time.

#include <cstdint>

#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/design/certify.hpp"

namespace nlhinf {

/// Outcome of a design.
enum class DesignStatus {
  ok = 0,                ///< designed and certified: λmax < 0 and the design's target met
  infeasible,            ///< the request cannot be met; the best point found is returned (feasible = false)
  invalid_problem,       ///< the problem or a parameter was refused (see DesignResult::problem_status)
  optimizer_failed,      ///< NLopt could not run (out of memory, refused arguments); no point
  certification_failed,  ///< λmax < 0 but a sampled HJPDI was ≥ 0: an internal inconsistency
};

/// A short English description of a design status, for messages.
[[nodiscard]] constexpr const char* describe(DesignStatus status) noexcept {
  switch (status) {
    case DesignStatus::ok: return "ok";
    case DesignStatus::infeasible: return "the design request cannot be met";
    case DesignStatus::invalid_problem: return "the design problem is invalid";
    case DesignStatus::optimizer_failed: return "the optimizer (NLopt) could not run";
    case DesignStatus::certification_failed:
      return "lambda_max < 0 but the HJPDI was not negative at every sampled state (internal inconsistency)";
  }
  return "unknown design status";
}

/// Which method produced the returned gains.
enum class DesignSolver {
  none = 0,         ///< no point (invalid problem, optimizer failure)
  analytic_bounds,  ///< margin × the analytic bounds (Eqs. 30, 43, 49, 53)
  closed_form,      ///< an exact formula (one gain at a fixed J: max_convergence)
  bisection,        ///< one gain: the smallest with λmax ≤ β, by bisection (min_energy)
  slsqp,            ///< NLopt LD_SLSQP with analytic gradients (then polished, see gain-design.md)
  cobyla,           ///< NLopt LN_COBYLA, the derivative-free fallback
};

/// The name of a solver ("slsqp", ...).
[[nodiscard]] constexpr const char* name_of(DesignSolver solver) noexcept {
  switch (solver) {
    case DesignSolver::none: return "none";
    case DesignSolver::analytic_bounds: return "analytic_bounds";
    case DesignSolver::closed_form: return "closed_form";
    case DesignSolver::bisection: return "bisection";
    case DesignSolver::slsqp: return "slsqp";
    case DesignSolver::cobyla: return "cobyla";
  }
  return "unknown";
}

/// Options shared by the designs. The defaults are the documented stopping rules
/// (docs/gain-design.md); they are tuned for the normalized problem's O(1) magnitudes.
struct DesignOptions {
  double start_margin = 1.1;       ///< the bounds solution (margin × each bound) the searches start from
  double xtol_rel = 1e-10;         ///< NLopt relative step tolerance, each local solve
  double ftol_rel = 1e-14;         ///< NLopt relative objective tolerance, each local solve
  int max_evaluations = 300;       ///< NLopt evaluation limit, each local solve (COBYLA: 4×)
  int restarts = 3;                ///< SLSQP restarts from the best point while they gain > 1e-12 relative
  int scan_points = 12;            ///< start scan: directions per angle (n − 1 angles, see gain-design.md)
  double gain_floor = 1e-6;        ///< lower bound of each gain, relative to the design's J scale (E > 0 needs > 0)
  double max_gain = 1e8;           ///< min_energy: the largest normalized gain tried for a feasible start
  double target_tolerance = 1e-9;  ///< relative: λmax ≤ β + tol·max(1, |β|), |J − E| ≤ tol·E count as met
  int hjpdi_samples = 1000;        ///< states at which certify() evaluates the HJPDI
  std::uint64_t seed = 1;          ///< SplitMix64 seed of those states
};

/// A designed (or best-found) set of gains with its certification.
struct DesignResult {
  DesignStatus status = DesignStatus::invalid_problem;
  Status problem_status = Status::ok;  ///< the core's reason when status = invalid_problem because of it
  DesignSolver solver = DesignSolver::none;
  ControlGains<double> gains_bar;  ///< normalized gains; those the mode does not use are 0
  double lambda_max_bar = 0;       ///< certified λmax (the mode class's certificate())
  double J = 0;                    ///< ‖gains the mode uses‖ (normalized, the paper's J)
  double target = 0;               ///< β (min_energy), the energy E (max_convergence) or the margin (bounds)
  bool target_met = false;         ///< λmax ≤ β, or J = E, within target_tolerance
  bool feasible = false;           ///< λmax < 0 and target_met (docs/cli.md's `feasible`)
  /// at_floor[i] (0 = Cσ, 1 = Cω, 2 = Cωε): that gain ended on its floor (gain_floor × the J scale),
  /// so the optimum is an infimum approached as it → 0 (e.g. max_convergence at a small J).
  bool at_floor[3] = {false, false, false};
  Certification certification;  ///< λmax recomputed and the sampled HJPDI
  int lambda_evaluations = 0;   ///< evaluations of the certificate's eigenvalues, all phases
  int nlopt_result = 0;         ///< the last local solve's nlopt_result (0 when none ran)
};

}  // namespace nlhinf
