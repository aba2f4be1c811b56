#pragma once
/// @file
/// The "matrix-inequality solution" of Sec. VII.D.1: each gain = margin × its analytic bound,
/// evaluated in order (Cσ first, then Cωε, then Cω at those values): the mode's gain_bounds()
/// (Eq. 30 for velocity_body_rate, Eq. 43 for velocity_attitude, Eqs. 53, 49 for hover, Eq. 53
/// for hover_velocity_only). Also the start of the optimizing designs.

#include <cmath>
#include <limits>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/design/certify.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/design/result.hpp"

namespace nlhinf {

/// margin × the analytic bounds of the problem's mode, in order (scaled_gain_bounds: Cσ and Cωε,
/// then Cω at those); a gain is +∞ or NaN when its bound leaves none, 0 when the mode does not
/// use it (or has no certificate).
[[nodiscard]] inline ControlGains<double> scaled_bounds(const DesignProblem& pr, double margin) noexcept {
  return visit_mode(pr.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (ModeProperties<M>::has_certificate) {
      return scaled_gain_bounds<M>(pr.body, pr.trim, pr.weights, margin);
    } else {
      return ControlGains<double>{};
    }
  });
}

/// The analytic bounds of the problem's mode (its gain_bounds()), Cω's at `at` (its Cσ, Cωε); 0
/// for the gains the mode does not use.
[[nodiscard]] inline ControlGains<double> analytic_bounds(const DesignProblem& pr,
                                                          const ControlGains<double>& at) noexcept {
  return visit_mode(pr.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (ModeProperties<M>::has_certificate) {
      return M::gain_bounds(pr.body, pr.trim, pr.weights, at);
    } else {
      return ControlGains<double>{};
    }
  });
}

namespace detail {
/// True when every gain the mode uses is finite and > 0.
inline bool usable_gains(ModeId mode, const ControlGains<double>& g) noexcept {
  const DecisionVector d = decision_of(mode, g);
  for (int i = 0; i < decision_size(mode); ++i)
    if (!(d.p[i] > 0) || !std::isfinite(d.p[i])) return false;
  return true;
}

/// Which target a design checks (DesignResult::target_met).
enum class DesignTarget { none, lambda_at_most, energy_equal };

/// Fills gains, J, the certification (λmax from the mode class, sampled HJPDI), target_met,
/// feasibility and the status of a result from its gains.
inline void finish_result(DesignResult& r, const DesignProblem& pr, const ControlGains<double>& g,
                          const DesignOptions& o, DesignTarget target) noexcept {
  r.gains_bar = g;
  r.J = gain_energy(pr.mode, g);
  r.certification = certify(pr, g, o.hjpdi_samples, o.seed);
  r.lambda_max_bar = r.certification.lambda_max;
  r.lambda_evaluations += 1;
  switch (target) {
    case DesignTarget::none: r.target_met = true; break;
    case DesignTarget::lambda_at_most:  // λmax ≤ β within a relative tolerance (rounding of the two eigensolvers)
      r.target_met = r.lambda_max_bar <= r.target + o.target_tolerance * std::fmax(1.0, std::abs(r.target));
      break;
    case DesignTarget::energy_equal: r.target_met = std::abs(r.J - r.target) <= o.target_tolerance * r.target; break;
  }
  r.feasible = r.certification.negative_definite && r.target_met;
  if (r.feasible && !r.certification.hjpdi_negative) {
    r.status = DesignStatus::certification_failed;
    r.feasible = false;
  } else {
    r.status = r.feasible ? DesignStatus::ok : DesignStatus::infeasible;
  }
}
}  // namespace detail

/// Sec. VII.D.1 with the literal equations: each gain = margin × its analytic bound (margin > 1,
/// as the bounds are strict), certified. invalid_problem when the problem fails validate() or
/// margin ≤ 1 or is not finite.
[[nodiscard]] inline DesignResult design_bounds(const DesignProblem& problem, double margin,
                                                const DesignOptions& options = {}) noexcept {
  DesignResult r;
  r.target = margin;
  r.problem_status = validate(problem);
  if (r.problem_status != Status::ok || !is_valid_margin(margin)) {
    r.status = DesignStatus::invalid_problem;
    return r;
  }
  const ControlGains<double> g = scaled_bounds(problem, margin);
  if (!detail::usable_gains(problem.mode, g)) {  // cannot happen for a valid problem; kept as a guard
    r.status = DesignStatus::infeasible;
    return r;
  }
  r.solver = DesignSolver::analytic_bounds;
  detail::finish_result(r, problem, g, options, detail::DesignTarget::none);
  return r;
}

}  // namespace nlhinf
