#pragma once
/// @file
/// Internals of the optimizing designs: NLopt's C interface (status codes, no exceptions) driving
/// LD_SLSQP and LN_COBYLA on the smooth reformulations of docs/gain-design.md, the deterministic
/// start scans, and the polishing steps (restoration onto λmax = β along the ray, projection onto
/// J = E). Namespace nlhinf::detail: not part of the public API.

#include <nlopt.h>

#include <cmath>
#include <limits>

#include "nlhinf/design/certificate_structure.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/design/result.hpp"

namespace nlhinf::detail {

/// Evaluates the certificate groups, remembering the last point (NLopt asks for the objective and
/// the constraints of one point separately) and counting the evaluations.
class GroupEvaluator {
 public:
  explicit GroupEvaluator(const DesignProblem& problem) noexcept
      : problem_(&problem), n_(decision_size(problem.mode)) {}

  [[nodiscard]] int size() const noexcept { return n_; }
  [[nodiscard]] int evaluations() const noexcept { return evaluations_; }
  [[nodiscard]] const DesignProblem& problem() const noexcept { return *problem_; }

  /// The groups at p (n entries, each > 0).
  const DecisionGroups& at(const double* p) noexcept {
    bool same = cached_;
    for (int i = 0; i < n_ && same; ++i) same = p[i] == last_[i];
    if (!same) {
      for (int i = 0; i < n_; ++i) last_[i] = p[i];
      cache_ = certificate_groups(*problem_, last_);
      cached_ = true;
      ++evaluations_;
    }
    return cache_;
  }
  /// λmax at p (the largest group).
  double lambda_max(const double* p) noexcept { return at(p).lambda_max(); }

 private:
  const DesignProblem* problem_;
  int n_;
  int evaluations_ = 0;
  bool cached_ = false;
  double last_[3] = {0, 0, 0};
  DecisionGroups cache_;
};

inline double squared_norm(const double* p, int n) noexcept {
  double s = 0;
  for (int i = 0; i < n; ++i) s += p[i] * p[i];
  return s;
}

/// Box of the decision variables: floor ≤ p_i ≤ ceiling.
struct Box {
  double lower[3] = {0, 0, 0};
  double upper[3] = {0, 0, 0};
  void clamp(const double* in, double* out, int n) const noexcept {
    for (int i = 0; i < n; ++i) out[i] = std::fmin(std::fmax(in[i], lower[i]), upper[i]);
  }
};

// The callbacks work in scaled variables so that every quantity SLSQP sees is O(1): the gains as
// p = unit · exp(x) for min_energy (unit = r0, the start's J) and p = unit · x for max_convergence
// (unit = E), and the constraints divided by `spread`, the variation of the certificate over that
// scale (unit × the largest group gradient at the start). Without it, max_convergence at a small E (the
// paper's 0.0454) is a problem whose objective varies by 1e-4 of its value over the whole sphere,
// and SLSQP stops at its start.

/// unit × the largest gradient norm of the groups at p: how much λmax varies over that scale.
inline double group_spread(GroupEvaluator& ev, const double* p, double unit) noexcept {
  const DecisionGroups& g = ev.at(p);
  double spread = 0;
  for (int i = 0; i < g.count; ++i) {
    double s2 = 0;
    for (int j = 0; j < ev.size(); ++j) s2 += g.gradient[i][j] * g.gradient[i][j];
    spread = std::fmax(spread, unit * std::sqrt(s2));
  }
  return spread > 0 && std::isfinite(spread) ? spread : 1.0;
}

// ---- min_energy: minimize Σ exp(2 x_i) subject to (g_i(p) − β)/spread ≤ 0, p_i = unit·exp(x_i) --
// Logarithmic gains: SLSQP's steps become relative changes, so a first quasi-Newton step cannot
// throw a gain onto its floor, where a group's gradient vanishes (b = ½Cσ m_s s → 0 flattens h+
// in Cσ) and SLSQP stalls at an infeasible corner — seen with γ near ρu, where the gains span
// two decades (C̄σ ≈ 6, C̄ω ≈ 90).

struct MinEnergyData {
  GroupEvaluator* evaluator = nullptr;
  Box box;  ///< on p
  double beta = 0;
  double unit = 0;  ///< r0
  double spread = 0;
  bool have_best = false;  ///< best point seen with max g ≤ β (NLopt's returned x may be worse)
  double best_norm2 = std::numeric_limits<double>::infinity();
  double best[3] = {0, 0, 0};  ///< p

  /// p of the optimizer's x, and back.
  void to_gains(const double* x, double* p, int n) const noexcept {
    for (int i = 0; i < n; ++i) p[i] = unit * std::exp(x[i]);
    box.clamp(p, p, n);
  }
  void to_variables(const double* p, double* x, int n) const noexcept {
    for (int i = 0; i < n; ++i) x[i] = std::log(std::fmin(std::fmax(p[i], box.lower[i]), box.upper[i]) / unit);
  }
};

inline double min_energy_objective(unsigned n, const double* x, double* grad, void*) {
  double f = 0;
  for (unsigned i = 0; i < n; ++i) {
    const double q = std::exp(2.0 * x[i]);  // (p_i/unit)²
    f += q;
    if (grad != nullptr) grad[i] = 2.0 * q;
  }
  return f;
}

inline void min_energy_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<MinEnergyData*>(data);
  double p[3];
  d->to_gains(x, p, static_cast<int>(n));
  const DecisionGroups& g = d->evaluator->at(p);
  double worst = -std::numeric_limits<double>::infinity();
  for (unsigned i = 0; i < m; ++i) {
    result[i] = (g.value[i] - d->beta) / d->spread;
    worst = std::fmax(worst, g.value[i]);
    if (grad != nullptr)  // ∂g/∂x_j = ∂g/∂p_j · p_j
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = g.gradient[i][j] * p[j] / d->spread;
  }
  if (worst <= d->beta) {
    const double norm2 = squared_norm(p, static_cast<int>(n));
    if (norm2 < d->best_norm2) {
      d->best_norm2 = norm2;
      for (unsigned j = 0; j < n; ++j) d->best[j] = p[j];
      d->have_best = true;
    }
  }
}

// ---- max_convergence: minimize y subject to (g_i(E·x) − t0)/spread − y ≤ 0 and ‖x‖² = 1 --------
// (t = t0 + spread · y is the epigraph variable, t0 the start's λmax.)

struct MaxConvergenceData {
  GroupEvaluator* evaluator = nullptr;
  Box box;            ///< on p
  double unit = 0;    ///< E
  double offset = 0;  ///< t0
  double spread = 0;
};

inline double max_convergence_objective(unsigned n, const double* x, double* grad, void*) {
  if (grad != nullptr) {
    for (unsigned i = 0; i + 1 < n; ++i) grad[i] = 0;
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

inline void max_convergence_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                                        void* data) {
  auto* d = static_cast<MaxConvergenceData*>(data);
  const unsigned gains = n - 1;
  double p[3];
  for (unsigned i = 0; i < gains; ++i) p[i] = d->unit * x[i];
  d->box.clamp(p, p, static_cast<int>(gains));
  const DecisionGroups& g = d->evaluator->at(p);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = (g.value[i] - d->offset) / d->spread - x[gains];
    if (grad != nullptr) {
      for (unsigned j = 0; j < gains; ++j) grad[i * n + j] = g.gradient[i][j] * d->unit / d->spread;
      grad[i * n + gains] = -1.0;
    }
  }
}

inline double max_convergence_energy(unsigned n, const double* x, double* grad, void*) {
  double s = 0;
  for (unsigned i = 0; i + 1 < n; ++i) {
    s += x[i] * x[i];
    if (grad != nullptr) grad[i] = 2.0 * x[i];
  }
  if (grad != nullptr) grad[n - 1] = 0;
  return s - 1.0;
}

// ---- one local solve --------------------------------------------------------------------------

/// What one NLopt run needs. `equality` may be null.
struct LocalProblem {
  unsigned n = 0;  ///< variables
  unsigned m = 0;  ///< inequality constraints (the groups)
  double lower[4] = {0, 0, 0, 0};
  double upper[4] = {0, 0, 0, 0};
  nlopt_func objective = nullptr;
  nlopt_mfunc inequalities = nullptr;
  nlopt_func equality = nullptr;
  void* data = nullptr;
  /// Use options.ftol_rel. Off for the epigraph form: there an iteration may move p alone, leave
  /// the objective t unchanged and so satisfy any ftol test without having converged.
  bool use_ftol = true;
  double initial_step = 0;  ///< COBYLA's initial step (0: NLopt's own choice)
};

/// Runs `algorithm` from x (overwritten by NLopt's final point) and returns NLopt's result code.
/// Stopping rule: xtol_rel, ftol_rel (when use_ftol) and the evaluation limit of the options; constraint
/// tolerances 1e-12 (in the scaled units of the callbacks).
inline nlopt_result run_local(nlopt_algorithm algorithm, const LocalProblem& lp, const DesignOptions& o,
                              int max_evaluations, double* x) noexcept {
  nlopt_opt opt = nlopt_create(algorithm, lp.n);
  if (opt == nullptr) return NLOPT_OUT_OF_MEMORY;
  const double tolerances[DecisionGroups::capacity] = {1e-12, 1e-12, 1e-12};
  nlopt_result r = nlopt_set_lower_bounds(opt, lp.lower);
  if (r > 0) r = nlopt_set_upper_bounds(opt, lp.upper);
  if (r > 0) r = nlopt_set_min_objective(opt, lp.objective, lp.data);
  if (r > 0) r = nlopt_add_inequality_mconstraint(opt, lp.m, lp.inequalities, lp.data, tolerances);
  if (r > 0 && lp.equality != nullptr) r = nlopt_add_equality_constraint(opt, lp.equality, lp.data, 1e-12);
  if (r > 0) r = nlopt_set_xtol_rel(opt, o.xtol_rel);
  if (r > 0 && lp.use_ftol) r = nlopt_set_ftol_rel(opt, o.ftol_rel);
  if (r > 0) r = nlopt_set_maxeval(opt, max_evaluations);
  // The initial step is COBYLA's trust radius; SLSQP would use it to cap its first steps.
  if (r > 0 && lp.initial_step > 0 && algorithm == NLOPT_LN_COBYLA) r = nlopt_set_initial_step1(opt, lp.initial_step);
  if (r > 0) {
    double f = 0;
    r = nlopt_optimize(opt, x, &f);
  }
  nlopt_destroy(opt);
  return r;
}

/// A local solve's result code asks for the derivative-free fallback: NLopt failed
/// (FAILURE, ROUNDOFF_LIMITED, FORCED_STOP) or stopped on the evaluation limit.
[[nodiscard]] inline bool needs_fallback(nlopt_result r) noexcept {
  return r == NLOPT_FAILURE || r == NLOPT_ROUNDOFF_LIMITED || r == NLOPT_FORCED_STOP || r == NLOPT_MAXEVAL_REACHED;
}
/// NLopt could not run at all.
[[nodiscard]] inline bool cannot_run(nlopt_result r) noexcept {
  return r == NLOPT_OUT_OF_MEMORY || r == NLOPT_INVALID_ARGS;
}

// ---- polishing --------------------------------------------------------------------------------

/// Moves p along its ray onto the constraint: the smallest τ (to a relative 4ε) with
/// max g(τ p) ≤ β, bracketed by expanding steps of 1e-9, 2e-9, … around τ = 1 (up to ×4 or ÷4).
/// Returns false (p unchanged) when no feasible τ ≤ 4 exists. Near a local minimum of J the
/// constraint's gradient points against p (KKT), so max g decreases outward along the ray.
inline bool restore_onto_constraint(GroupEvaluator& ev, double beta, double* p) noexcept {
  const int n = ev.size();
  double q[3];
  const auto lambda_at = [&](double tau) {
    for (int i = 0; i < n; ++i) q[i] = tau * p[i];
    return ev.lambda_max(q);
  };
  double feasible = 1, infeasible = 1;
  if (lambda_at(1) <= beta) {
    bool found = false;  // shrink until infeasible
    for (double step = 1e-9; step < 0.75; step *= 2) {
      if (!(lambda_at(1 - step) <= beta)) {
        infeasible = 1 - step;
        found = true;
        break;
      }
      feasible = 1 - step;
    }
    if (!found) {  // still feasible at τ = 1/4: keep the smallest feasible τ seen
      for (int i = 0; i < n; ++i) p[i] *= feasible;
      return true;
    }
  } else {
    bool found = false;  // grow until feasible
    for (double step = 1e-9; step < 3.0; step *= 2) {
      if (lambda_at(1 + step) <= beta) {
        feasible = 1 + step;
        found = true;
        break;
      }
      infeasible = 1 + step;
    }
    if (!found) return false;
  }
  for (int it = 0; it < 200 && feasible - infeasible > 4 * std::numeric_limits<double>::epsilon() * feasible; ++it) {
    const double mid = 0.5 * (feasible + infeasible);
    if (mid <= infeasible || mid >= feasible) break;
    if (lambda_at(mid) <= beta)
      feasible = mid;
    else
      infeasible = mid;
  }
  for (int i = 0; i < n; ++i) p[i] *= feasible;
  return true;
}

/// p scaled onto the sphere ‖p‖ = E.
inline void project_onto_energy(double* p, int n, double energy) noexcept {
  const double norm = std::sqrt(squared_norm(p, n));
  if (norm > 0)
    for (int i = 0; i < n; ++i) p[i] *= energy / norm;
}

// ---- deterministic start scans ----------------------------------------------------------------

/// Direction j of a scan of the positive orthant of the unit sphere in R^n: the midpoints of
/// `points` (n = 2) or points × points (n = 3) equal cells in the angles.
inline int scan_size(int n, int points) noexcept { return n == 2 ? points : (n == 3 ? points * points : 1); }

inline void scan_direction(int n, int points, int j, double* d) noexcept {
  const double quarter = 1.5707963267948966;  // π/2
  if (n == 2) {
    const double theta = (j + 0.5) * quarter / points;
    d[0] = std::cos(theta);
    d[1] = std::sin(theta);
  } else {
    const int row = j / points, column = j % points;  // of the points × points grid
    const double theta = (row + 0.5) * quarter / points;
    const double phi = (column + 0.5) * quarter / points;
    d[0] = std::cos(theta);
    d[1] = std::sin(theta) * std::cos(phi);
    d[2] = std::sin(theta) * std::sin(phi);
  }
}

/// Smallest r (relative 1e-5: a start, which SLSQP refines) with λmax(r d) ≤ β along the unit direction d, found by
/// doubling from r_start and bisection (a start heuristic: it assumes the ray stays feasible beyond); +∞ when no r ≤
/// r_max is feasible.
inline double first_feasible_radius(GroupEvaluator& ev, const double* d, double beta, double r_start,
                                    double r_max) noexcept {
  const int n = ev.size();
  double q[3];
  const auto feasible_at = [&](double r) {
    for (int i = 0; i < n; ++i) q[i] = r * d[i];
    return ev.lambda_max(q) <= beta;
  };
  double hi = r_start;
  while (!feasible_at(hi)) {
    hi *= 2;
    if (hi > r_max) return std::numeric_limits<double>::infinity();
  }
  double lo = 0.5 * hi;
  while (lo > 1e-6 * r_start && feasible_at(lo)) {
    hi = lo;
    lo *= 0.5;
  }
  while (hi - lo > 1e-5 * hi) {
    const double mid = 0.5 * (lo + hi);
    (feasible_at(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace nlhinf::detail
