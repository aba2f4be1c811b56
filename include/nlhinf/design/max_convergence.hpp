#pragma once
/// @file
/// The maximum-convergence-speed solution of Sec. VII.D.3: minimize I = λmax(certificate) subject
/// to J = ‖gains‖ = E, in the normalized problem (the paper fixes E = 0.0454).
///
/// Method (docs/gain-design.md): the epigraph form — minimize t subject to g_i(p) ≤ t for each
/// smooth group of certificate_structure.hpp and ‖p‖² = E² — solved by NLopt LD_SLSQP with
/// analytic gradients from two deterministic starts (the bounds solution projected onto the sphere
/// J = E, and the best point of a scan of the sphere's positive orthant), each projected back onto
/// J = E exactly; LN_COBYLA is the fallback when SLSQP fails. The lower λmax wins. On the sphere
/// the problem has 1 (velocity_body_rate) or 2 (attitude and hover modes) degrees of freedom.
/// For hover the loops compete for the one energy budget, so unlike min_energy this does not
/// split into the two loops. With one gain (hover_velocity_only) J = E fixes it: C̄σ = E.

#include <cmath>
#include <limits>

#include "nlhinf/design/bounds.hpp"
#include "nlhinf/design/certificate_structure.hpp"
#include "nlhinf/design/certify.hpp"
#include "nlhinf/design/detail/solver.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/design/result.hpp"

namespace nlhinf {

namespace detail {

/// One start of max_convergence: SLSQP on (p, t), projection onto J = E, COBYLA (then SLSQP) when
/// SLSQP fails or stalls, and restarts. Keeps the lowest λmax (after projection) in best / best_lambda.
inline void max_convergence_local(GroupEvaluator& ev, MaxConvergenceData& data, const DesignOptions& o,
                                  const double* start, double* best, double& best_lambda, DesignSolver& best_solver,
                                  nlopt_result& last, bool& could_not_run) noexcept {
  const int n = ev.size();
  const double energy = data.unit;
  LocalProblem lp;
  lp.n = static_cast<unsigned>(n + 1);
  lp.m = static_cast<unsigned>(ev.at(start).count);
  for (int i = 0; i < n; ++i) {
    lp.lower[i] = data.box.lower[i] / energy;
    lp.upper[i] = data.box.upper[i] / energy;
  }
  lp.lower[n] = -HUGE_VAL;
  lp.upper[n] = HUGE_VAL;
  lp.objective = max_convergence_objective;
  lp.inequalities = max_convergence_constraints;
  lp.equality = max_convergence_energy;
  lp.data = &data;
  lp.use_ftol = false;
  lp.initial_step = 0.05;

  const auto consider = [&](const double* x, DesignSolver solver) {
    double p[3];
    for (int i = 0; i < n; ++i) p[i] = energy * x[i];
    data.box.clamp(p, p, n);
    project_onto_energy(p, n, energy);
    const double lambda = ev.lambda_max(p);
    if (lambda < best_lambda) {
      best_lambda = lambda;
      for (int i = 0; i < n; ++i) best[i] = p[i];
      best_solver = solver;
    }
  };
  // One NLopt run from `from` (p units); returns its code and whether it moved at all.
  const auto run = [&](nlopt_algorithm algorithm, const double* from, int evaluations, DesignSolver solver,
                       bool& moved) {
    double x[4] = {0, 0, 0, 0};
    data.box.clamp(from, x, n);  // a start outside the bounds is NLOPT_INVALID_ARGS
    for (int i = 0; i < n; ++i) x[i] /= energy;
    data.offset = ev.lambda_max(from);
    data.spread = group_spread(ev, from, energy);
    x[n] = 0;  // t = t0
    const nlopt_result r = run_local(algorithm, lp, o, evaluations, x);
    last = r;
    moved = false;
    if (cannot_run(r)) {
      could_not_run = true;
      return r;
    }
    for (int i = 0; i < n; ++i) moved = moved || std::abs(energy * x[i] - from[i]) > 1e-8 * energy;
    consider(x, solver);
    return r;
  };

  bool moved = false;
  const nlopt_result r = run(NLOPT_LD_SLSQP, start, o.max_evaluations, DesignSolver::slsqp, moved);
  if (needs_fallback(r) || !moved) {
    // As min_energy_local: COBYLA from the best point so far, then SLSQP again from there.
    double from[3];
    for (int i = 0; i < n; ++i) from[i] = std::isfinite(best_lambda) ? best[i] : start[i];
    bool cobyla_moved = false;
    (void)run(NLOPT_LN_COBYLA, from, 4 * o.max_evaluations, DesignSolver::cobyla, cobyla_moved);
    if (cobyla_moved && std::isfinite(best_lambda)) {
      for (int i = 0; i < n; ++i) from[i] = best[i];
      (void)run(NLOPT_LD_SLSQP, from, o.max_evaluations, DesignSolver::cobyla, moved);
    }
  }
  // Restarts: SLSQP's quasi-Newton model can stall on a curved constraint (tiny steps end it by
  // xtol); a fresh start from the best point resets it. Stop when a restart gains < 1e-12 relative.
  for (int restart = 0; restart < o.restarts && std::isfinite(best_lambda); ++restart) {
    const double before = best_lambda;
    double from[3];
    for (int i = 0; i < n; ++i) from[i] = best[i];
    (void)run(NLOPT_LD_SLSQP, from, o.max_evaluations, best_solver, moved);
    if (!(best_lambda < before - 1e-12 * std::abs(before))) break;
  }
}

}  // namespace detail

/// Sec. VII.D.3: the gains with ‖(C̄σ, C̄ω[, C̄ωε])‖ = E and the least λmax(certificate), certified.
/// DesignStatus::infeasible, with that best point, when even it has λmax ≥ 0 (E too small: e.g.
/// the paper's E = 0.0454 for the F-16 gives λ̄max → 0.25 at best, approached as C̄σ → 0, which
/// at_floor reports). invalid_problem for an invalid problem or E not finite and > 0.
[[nodiscard]] inline DesignResult design_max_convergence(const DesignProblem& problem, double energy,
                                                         const DesignOptions& options = {}) noexcept {
  DesignResult r;
  r.target = energy;
  r.problem_status = validate(problem);
  if (r.problem_status != Status::ok || !is_valid_energy(energy)) {
    r.status = DesignStatus::invalid_problem;
    return r;
  }
  const DesignOptions& o = options;
  const int n = decision_size(problem.mode);
  if (n == 1) {  // one gain: J = that gain
    r.solver = DesignSolver::closed_form;
    detail::finish_result(r, problem, gains_of(problem.mode, &energy), o, detail::DesignTarget::energy_equal);
    return r;
  }
  const ControlGains<double> start_gains = scaled_bounds(problem, o.start_margin);
  if (!detail::usable_gains(problem.mode, start_gains) || !(o.start_margin > 1)) {
    r.status = DesignStatus::invalid_problem;
    return r;
  }

  detail::GroupEvaluator ev(problem);
  detail::MaxConvergenceData data;
  data.evaluator = &ev;
  data.unit = energy;
  data.offset = 0;
  data.spread = 1;
  for (int i = 0; i < n; ++i) {
    data.box.lower[i] = o.gain_floor * energy;
    data.box.upper[i] = energy;
  }

  // Start 1: the bounds solution's direction on the sphere J = E (kept above the floor).
  const DecisionVector bounds_point = decision_of(problem.mode, start_gains);
  double first[3];
  data.box.clamp(bounds_point.p, first, n);
  detail::project_onto_energy(first, n, energy);
  data.box.clamp(first, first, n);
  // Start 2: the best point of the scan of the sphere.
  double second[3] = {0, 0, 0};
  double second_lambda = std::numeric_limits<double>::infinity();
  for (int j = 0; j < detail::scan_size(n, o.scan_points); ++j) {
    double d[3], p[3];
    detail::scan_direction(n, o.scan_points, j, d);
    for (int i = 0; i < n; ++i) p[i] = energy * d[i];
    const double lambda = ev.lambda_max(p);
    if (lambda < second_lambda) {
      second_lambda = lambda;
      for (int i = 0; i < n; ++i) second[i] = p[i];
    }
  }

  double best[3];
  for (int i = 0; i < n; ++i) best[i] = first[i];
  double best_lambda = ev.lambda_max(first);
  if (!(best_lambda == best_lambda)) best_lambda = std::numeric_limits<double>::infinity();
  DesignSolver solver = DesignSolver::analytic_bounds;
  nlopt_result last = NLOPT_SUCCESS;
  bool could_not_run = false;
  detail::max_convergence_local(ev, data, o, first, best, best_lambda, solver, last, could_not_run);
  detail::max_convergence_local(ev, data, o, second, best, best_lambda, solver, last, could_not_run);
  r.nlopt_result = static_cast<int>(last);
  r.lambda_evaluations = ev.evaluations();
  if (could_not_run && solver == DesignSolver::analytic_bounds) {
    r.status = DesignStatus::optimizer_failed;
    return r;
  }
  r.solver = solver;
  for (int i = 0; i < n; ++i) r.at_floor[i] = best[i] <= data.box.lower[i] * (1 + 1e-6);
  detail::finish_result(r, problem, gains_of(problem.mode, best), o, detail::DesignTarget::energy_equal);
  return r;
}

}  // namespace nlhinf
