#pragma once
/// @file
/// The minimum-energy solution of Sec. VII.D.2: minimize J = ‖gains‖ subject to
/// λmax(certificate) ≤ β, in the normalized problem (the paper's J and β).
///
/// Method (docs/gain-design.md): the constraint is split into the smooth groups of
/// certificate_structure.hpp (one inequality each), and NLopt LD_SLSQP with their analytic
/// gradients minimizes ‖p‖² from two deterministic starts — the bounds solution scaled along its
/// ray until λmax ≤ β, and the best of a scan of rays — each polished by moving along its ray onto
/// λmax = β exactly (feasible side), with LN_COBYLA as the fallback when SLSQP fails. The smaller
/// J wins. For hover the groups of the two loops share no gain, so this is the two loops'
/// separate minimum-energy designs. With one gain (hover_velocity_only) the optimum is the
/// smallest gain with λmax ≤ β, found by bisection along the gain axis to 4 ulps (for the hover
/// velocity loop it is C̄σ = sqrt((¼ m̄ ρσ − β)/k), k = ½(ρu⁻² − γ⁻², or the floor when β ≥ ¼ m̄ ρσ).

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

/// One start of min_energy: SLSQP, COBYLA (then SLSQP) when SLSQP fails or stalls, restarts, each
/// result polished onto the constraint. Keeps the polished feasible point of least ‖p‖ in `best`
/// and which solver produced it.
inline void min_energy_local(GroupEvaluator& ev, MinEnergyData& data, const DesignOptions& o, const double* start,
                             double* best, double& best_norm2, DesignSolver& best_solver, nlopt_result& last,
                             bool& could_not_run) noexcept {
  const int n = ev.size();
  LocalProblem lp;
  lp.n = static_cast<unsigned>(n);
  lp.m = static_cast<unsigned>(ev.at(start).count);
  for (int i = 0; i < n; ++i) {
    lp.lower[i] = std::log(data.box.lower[i] / data.unit);
    lp.upper[i] = std::log(data.box.upper[i] / data.unit);
  }
  lp.objective = min_energy_objective;
  lp.inequalities = min_energy_constraints;
  lp.data = &data;
  lp.initial_step = 0.05;  // COBYLA: 5 % steps in each log-gain

  const auto consider = [&](const double* p_in, DesignSolver solver) {  // p, not x
    double p[3];
    data.box.clamp(p_in, p, n);
    if (!restore_onto_constraint(ev, data.beta, p)) return;
    if (!(ev.lambda_max(p) <= data.beta)) return;
    const double norm2 = squared_norm(p, n);
    if (norm2 < best_norm2) {
      best_norm2 = norm2;
      for (int i = 0; i < n; ++i) best[i] = p[i];
      best_solver = solver;
    }
  };

  // One NLopt run from `from` (p units); returns its code and whether it moved at all.
  const auto run = [&](nlopt_algorithm algorithm, const double* from, int evaluations, DesignSolver solver,
                       bool& moved) {
    double x[4] = {0, 0, 0, 0};
    data.to_variables(from, x, n);
    data.have_best = false;
    data.best_norm2 = std::numeric_limits<double>::infinity();
    const nlopt_result r = run_local(algorithm, lp, o, evaluations, x);
    last = r;
    moved = false;
    if (cannot_run(r)) {
      could_not_run = true;
      return r;
    }
    double p[3];
    data.to_gains(x, p, n);
    for (int i = 0; i < n; ++i) moved = moved || std::abs(p[i] - from[i]) > 1e-8 * data.unit;
    consider(p, solver);
    if (data.have_best) consider(data.best, solver);
    return r;
  };

  bool moved = false;
  const nlopt_result r = run(NLOPT_LD_SLSQP, start, o.max_evaluations, DesignSolver::slsqp, moved);
  if (needs_fallback(r) || !moved) {
    // SLSQP failed, ran out of evaluations or stalled at its start (its first QP step can be
    // rejected on a badly curved constraint): derivative-free COBYLA from the best point so far,
    // then SLSQP again from there to converge fast.
    double from[3];
    for (int i = 0; i < n; ++i) from[i] = std::isfinite(best_norm2) ? best[i] : start[i];
    bool cobyla_moved = false;
    (void)run(NLOPT_LN_COBYLA, from, 4 * o.max_evaluations, DesignSolver::cobyla, cobyla_moved);
    if (cobyla_moved && std::isfinite(best_norm2)) {
      for (int i = 0; i < n; ++i) from[i] = best[i];
      (void)run(NLOPT_LD_SLSQP, from, o.max_evaluations, DesignSolver::cobyla, moved);
    }
  }
  // Restarts: SLSQP's quasi-Newton model can stall on a curved constraint (tiny steps end it by
  // xtol); a fresh start from the best point resets it. Stop when a restart gains < 1e-12 relative.
  for (int restart = 0; restart < o.restarts && std::isfinite(best_norm2); ++restart) {
    const double before = best_norm2;
    double from[3];
    for (int i = 0; i < n; ++i) from[i] = best[i];
    (void)run(NLOPT_LD_SLSQP, from, o.max_evaluations, best_solver, moved);
    if (!(best_norm2 < before - 1e-12 * std::abs(before))) break;
  }
}

}  // namespace detail

/// Sec. VII.D.2: the gains of least J = ‖(C̄σ, C̄ω[, C̄ωε])‖ with λmax(certificate) ≤ β, certified.
/// Any β < 0 is reachable (λmax → −∞ as the gains grow); DesignStatus::infeasible (with the
/// point of lowest λmax tried) when no gains up to options.max_gain reach β, or when the optimum
/// does not have λmax < 0 (β ≥ 0). invalid_problem for an invalid problem or a non-finite β.
[[nodiscard]] inline DesignResult design_min_energy(const DesignProblem& problem, double beta,
                                                    const DesignOptions& options = {}) noexcept {
  DesignResult r;
  r.target = beta;
  r.problem_status = validate(problem);
  if (r.problem_status != Status::ok || !std::isfinite(beta)) {
    r.status = DesignStatus::invalid_problem;
    return r;
  }
  const DesignOptions& o = options;
  const int n = decision_size(problem.mode);
  const ControlGains<double> start_gains = scaled_bounds(problem, o.start_margin);
  if (!detail::usable_gains(problem.mode, start_gains) || !(o.start_margin > 1)) {
    r.status = DesignStatus::invalid_problem;
    return r;
  }

  if (n == 1) {  // one gain (hover_velocity_only): the smallest gain with λmax ≤ β
    // λmax falls as the gain grows (the velocity loop's a = ¼ m̄ ρσ − k Cσ²): bracket and bisect.
    detail::GroupEvaluator ev(problem);
    const double start = decision_of(problem.mode, start_gains).p[0];
    const double floor = o.gain_floor * start;
    const auto feasible = [&](double gain) {
      const double p[1] = {gain};
      return ev.lambda_max(p) <= beta;
    };
    double hi = start;
    while (!feasible(hi) && 2 * hi <= o.max_gain) hi *= 2;
    double gain = hi;
    if (!feasible(hi)) {
      r.solver = DesignSolver::analytic_bounds;  // β below every λmax up to max_gain: the lowest tried
    } else if (feasible(floor)) {
      gain = floor;
      r.solver = DesignSolver::bisection;
    } else {
      double lo = floor;
      while (hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (feasible(mid) ? hi : lo) = mid;
      }
      gain = hi;
      r.solver = DesignSolver::bisection;
    }
    r.at_floor[0] = gain <= floor * (1 + 1e-6);
    r.lambda_evaluations = ev.evaluations();
    const double p[1] = {gain};
    detail::finish_result(r, problem, gains_of(problem.mode, p), o, detail::DesignTarget::lambda_at_most);
    return r;
  }

  detail::GroupEvaluator ev(problem);
  // A feasible start: the bounds solution scaled by 2, 4, … until λmax ≤ β.
  const DecisionVector bounds_point = decision_of(problem.mode, start_gains);
  double largest = 0;
  for (int i = 0; i < n; ++i) largest = std::fmax(largest, bounds_point.p[i]);
  double start[3] = {0, 0, 0}, lowest[3] = {0, 0, 0};
  double lowest_lambda = std::numeric_limits<double>::infinity();
  for (double tau = 1;; tau *= 2) {
    for (int i = 0; i < n; ++i) start[i] = tau * bounds_point.p[i];
    const double lambda = ev.lambda_max(start);
    if (lambda < lowest_lambda) {
      lowest_lambda = lambda;
      for (int i = 0; i < n; ++i) lowest[i] = start[i];
    }
    if (lambda <= beta) break;
    if (2 * tau * largest > o.max_gain) {  // β lies below every λmax reachable within max_gain
      r.solver = DesignSolver::analytic_bounds;
      r.lambda_evaluations = ev.evaluations();
      detail::finish_result(r, problem, gains_of(problem.mode, lowest), o, detail::DesignTarget::lambda_at_most);
      return r;
    }
  }

  detail::MinEnergyData data;
  data.evaluator = &ev;
  data.beta = beta;
  const double r0 = std::sqrt(detail::squared_norm(start, n));
  data.unit = r0;
  data.spread = detail::group_spread(ev, start, r0);
  for (int i = 0; i < n; ++i) {
    data.box.lower[i] = o.gain_floor * r0;
    data.box.upper[i] = r0;  // the optimum has J ≤ J(start) = r0, so each gain ≤ r0
  }

  // Start 1: the feasible bounds point, moved along its ray onto λmax = β.
  double first[3];
  for (int i = 0; i < n; ++i) first[i] = start[i];
  (void)detail::restore_onto_constraint(ev, beta, first);
  // Start 2: the best of a scan of rays (first feasible radius on each).
  double second[3] = {0, 0, 0};
  double second_radius = std::numeric_limits<double>::infinity();
  for (int j = 0; j < detail::scan_size(n, o.scan_points); ++j) {
    double d[3];
    detail::scan_direction(n, o.scan_points, j, d);
    bool inside = true;
    for (int i = 0; i < n; ++i) inside = inside && d[i] * r0 >= data.box.lower[i];
    if (!inside) continue;
    const double radius = detail::first_feasible_radius(ev, d, beta, 0.25 * r0, r0);
    if (radius < second_radius) {
      second_radius = radius;
      for (int i = 0; i < n; ++i) second[i] = radius * d[i];
    }
  }

  double best[3];
  for (int i = 0; i < n; ++i) best[i] = first[i];
  double best_norm2 =
      ev.lambda_max(first) <= beta ? detail::squared_norm(first, n) : std::numeric_limits<double>::infinity();
  DesignSolver solver = DesignSolver::analytic_bounds;
  nlopt_result last = NLOPT_SUCCESS;
  bool could_not_run = false;
  detail::min_energy_local(ev, data, o, first, best, best_norm2, solver, last, could_not_run);
  if (std::isfinite(second_radius))
    detail::min_energy_local(ev, data, o, second, best, best_norm2, solver, last, could_not_run);
  r.nlopt_result = static_cast<int>(last);
  r.lambda_evaluations = ev.evaluations();
  if (could_not_run && solver == DesignSolver::analytic_bounds) {
    r.status = DesignStatus::optimizer_failed;
    return r;
  }
  if (!std::isfinite(best_norm2)) {  // nothing feasible survived polishing: return the start
    for (int i = 0; i < n; ++i) best[i] = start[i];
  }
  r.solver = solver;
  for (int i = 0; i < n; ++i) r.at_floor[i] = best[i] <= data.box.lower[i] * (1 + 1e-6);
  detail::finish_result(r, problem, gains_of(problem.mode, best), o, detail::DesignTarget::lambda_at_most);
  return r;
}

}  // namespace nlhinf
