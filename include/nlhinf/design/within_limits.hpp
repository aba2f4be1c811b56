#pragma once
/// @file
/// Designs under implementation limits (docs/gain-design.md#designs-under-implementation-limits):
///
/// - design_min_gamma: the smallest γ for which the paper's certificate holds for some gains whose
///   loop meets the limits, at the problem's weights ρσ, ρω, ρη, ρu;
/// - design_max_performance: at the problem's γ and ρu, the largest common scale s of ρσ, ρω, ρη
///   (ratios kept) for which some gains meeting the limits are certified.
///
/// Why it is tractable. The laws feed back each loop separately (u_σ = −Cσ σ/ρu², u_ω from ω and
/// ε, Eqs. 31 and 45), and the linearized rates and attitude do not depend on σ (Eq. 15), so the
/// force channels' margins depend on Cσ alone and the moment channels' on (Cω, Cωε) alone: the
/// limits cut a box [0, Cσ_max] × {moment gains meeting them}. The certificate is monotone in Cσ and
/// Cω (more gain never uncertifies: M's a and Schur complement, A's a, c and ac − b² improve), so
/// the optimum takes the largest admissible Cσ and, for each Cωε, the largest admissible Cω: the
/// frontier. Without an attitude gain (mode 1) that is one point; with one (mode 2, hover) a 1-D
/// search over Cωε along the frontier (a log scan, then golden-section refinement). The frontier
/// is found by a downward log scan and bisection on the loop's margins (coarse frequency grid,
/// crossings still refined to 1e-10); the result is re-timed on the full grid. For a given set of
/// gains the objective (the least γ, the largest s) is a bisection on the mode's own certificate,
/// which is monotone in both.
///
/// Part of nlhinf::design: allocates (the margins' sampled loop), never throws, deterministic.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/design/bandwidth_limit.hpp"
#include "nlhinf/design/bounds.hpp"
#include "nlhinf/design/certify.hpp"
#include "nlhinf/design/implementation_limits.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/design/result.hpp"

namespace nlhinf {

/// A design under limits: the certified problem (normalized or physical units: its γ for
/// max_performance and its weights), the factors taking its gains to the physical loop's, the
/// physical loop, and the limits.
struct LimitedProblem {
  DesignProblem problem;
  ControlGains<double> to_physical{1.0, 1.0, 1.0};
  LoopModel model;
  ImplementationLimits limits;
};

/// Search settings; the defaults are the documented ones.
struct LimitedDesignOptions {
  int search_points_per_decade = 30;   ///< margins' grid density during the search (the result: 300)
  double gain_tolerance = 1e-5;        ///< relative width of each frontier bisection
  double objective_tolerance = 1e-10;  ///< relative width of each γ / s bisection
  double back_off = 1e-6;              ///< the result steps this much (relative) inside the certified side
  int scan_per_decade = 2;             ///< frontier and Cωε scans
  int scan_decades_down = 10;          ///< below the bounds solution's gain
  int scan_decades_up = 2;             ///< above it
  int golden_steps = 16;               ///< Cωε refinement along the frontier
};

/// The outcome of a design under limits.
struct LimitedDesignResult {
  DesignStatus status = DesignStatus::invalid_problem;
  Status problem_status = Status::ok;
  ControlGains<double> gains;  ///< the problem's units; those the mode does not use are 0
  DesignWeightsd weights;   ///< effective: the designed γ (min_gamma) or the scaled ρσ, ρω, ρη (max_performance)
  double weight_scale = 1;  ///< s (max_performance), 1 for min_gamma
  double lambda_max = std::numeric_limits<double>::quiet_NaN();  ///< the certificate at gains and weights
  LoopTiming timing;                                             ///< the gains' loop, full frequency grid
  bool limits_met = false;                                       ///< judge(timing, limits).met()
  int loop_evaluations = 0;                                      ///< margins evaluations of the search
};

namespace detail {

/// The search of within_limits.hpp; `objective(gains)` is larger for better gains (−γ or s), −∞
/// where no γ / s certifies them.
class FrontierSearch {
 public:
  FrontierSearch(const LimitedProblem& p, const LimitedDesignOptions& o) : p_(p), o_(o) {
    coarse_.points_per_decade = o.search_points_per_decade;
  }

  [[nodiscard]] int evaluations() const noexcept { return evaluations_; }

  /// Whether the channels of `group` meet the limits with these (problem-unit) gains.
  bool admissible(const ControlGains<double>& g, ChannelGroup group) {
    ++evaluations_;
    const LoopTiming t =
        loop_timing(linear_loop(p_.model, physical_gains(g, p_.to_physical)), p_.limits.sample_rate_hz, group, coarse_);
    return judge(t, p_.limits).met();
  }

  /// The largest admissible value of gain `index` (0 Cσ, 1 Cω) with the others as in `g`, for
  /// the channels of `group`: a downward scan from `reference` × 10^up, then bisection to
  /// gain_tolerance. Returns the admissible end; 0 when nothing in the scan is admissible. When
  /// `warm` > 0 the scan starts there instead (doubling or halving to bracket).
  double frontier(ControlGains<double> g, int index, ChannelGroup group, double reference, double warm = 0) {
    const auto ok = [&](double x) {
      (index == 0 ? g.c_sigma : index == 1 ? g.c_omega : g.c_omega_eps) = x;
      return admissible(g, group);
    };
    double lo = 0, hi = 0;  // admissible, inadmissible
    if (warm > 0) {
      int i = 0;
      if (ok(warm)) {
        lo = warm;
        hi = 2 * warm;
        while (ok(hi)) {
          lo = hi;
          hi *= 2;
          if (++i == 40) return lo;  // unbounded as far as it matters
        }
      } else {
        hi = warm;
        lo = warm / 2;
        while (!ok(lo)) {
          hi = lo;
          lo /= 2;
          if (++i == 40) return 0;
        }
      }
    } else {
      const double step = std::pow(10.0, 1.0 / o_.scan_per_decade);
      double x = reference * std::pow(10.0, o_.scan_decades_up);
      if (ok(x)) return x;  // admissible at the top of the scan: the limits do not bind there
      hi = x;
      const int points = (o_.scan_decades_up + o_.scan_decades_down) * o_.scan_per_decade;
      int j = 0;
      for (; j < points; ++j) {
        x /= step;
        if (ok(x)) break;
        hi = x;
      }
      if (j == points) return 0;
      lo = x;
    }
    while (hi - lo > o_.gain_tolerance * hi) {
      const double mid = std::sqrt(lo * hi);
      (ok(mid) ? lo : hi) = mid;
    }
    return lo;
  }

 private:
  const LimitedProblem& p_;
  const LimitedDesignOptions& o_;
  analysis::MarginOptions<double> coarse_;
  int evaluations_ = 0;
};

/// λmax of the problem's certificate at gains g and weights w.
[[nodiscard]] inline double lambda_at(const DesignProblem& p, const DesignWeightsd& w, const ControlGains<double>& g) {
  DesignProblem q = p;
  q.weights = w;
  return certificate_lambda_max(q, g);
}

/// The least γ > ρu certifying g at p's other weights (bisection on k = ½(ρu⁻² − γ⁻²) ∈ (0, ½ρu⁻²),
/// on which λmax is monotone); +∞ when no γ does.
[[nodiscard]] inline double least_gamma(const DesignProblem& p, const ControlGains<double>& g, double tolerance) {
  const double ru2 = 1.0 / (p.weights.rho_u * p.weights.rho_u);
  const auto gamma_of = [&](double k) { return 1.0 / std::sqrt(ru2 - 2 * k); };
  DesignWeightsd w = p.weights;
  const auto certified = [&](double k) {
    w.gamma = gamma_of(k);
    return std::isfinite(w.gamma) && lambda_at(p, w, g) < 0;
  };
  double hi = 0.5 * ru2 * (1 - 1e-12);  // γ ≈ 1e6 ρu
  if (!certified(hi)) return std::numeric_limits<double>::infinity();
  double lo = 0;
  for (int i = 0; i < 300 && hi - lo > tolerance * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (certified(mid) ? hi : lo) = mid;
  }
  return gamma_of(hi);
}

/// The largest s certifying g with ρσ, ρω, ρη scaled by s (λmax grows with s; bisection in log s);
/// 0 when no s > 0 does (to 1e-300).
[[nodiscard]] inline double largest_scale(const DesignProblem& p, const ControlGains<double>& g, double tolerance) {
  DesignWeightsd w = p.weights;
  const auto certified = [&](double s) {
    w.rho_sigma = s * p.weights.rho_sigma;
    w.rho_omega = s * p.weights.rho_omega;
    w.rho_eta = s * p.weights.rho_eta;
    return lambda_at(p, w, g) < 0;
  };
  double lo = 1, hi = 1;
  if (certified(1)) {
    for (int i = 0; i < 2000 && certified(hi * 4); ++i) lo = hi *= 4;
    hi = lo * 4;
  } else {
    int i = 0;
    for (; i < 2000 && !certified(lo / 4); ++i) hi = lo /= 4;
    if (i == 2000 || !(lo > 1e-300)) return 0;
    hi = lo;
    lo /= 4;
  }
  for (int i = 0; i < 300 && hi - lo > tolerance * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (certified(mid) ? lo : hi) = mid;
  }
  return lo;
}

enum class LimitedObjective { min_gamma, max_performance };

[[nodiscard]] inline LimitedDesignResult design_within_limits(const LimitedProblem& lp, LimitedObjective objective,
                                                              const LimitedDesignOptions& o) {
  LimitedDesignResult r;
  const DesignProblem& p = lp.problem;
  DesignProblem checked = p;
  if (objective == LimitedObjective::min_gamma) checked.weights.gamma = 2 * p.weights.rho_u;  // any valid γ
  if (const Status s = validate(checked); s != Status::ok) {
    r.problem_status = s;
    return r;
  }
  const GainSet used = gains_used_by(p.mode);
  if (!used.c_omega) {  // no moment loop: the loop's attitude drifts, no limit can be met
    r.problem_status = Status::mode_without_certificate;
    return r;
  }
  // The scan references: the bounds solution of the problem as given (γ = 2ρu for min_gamma).
  const ControlGains<double> reference = scaled_bounds(checked, 1.1);
  const auto value = [&](const ControlGains<double>& g) {
    if (objective == LimitedObjective::min_gamma) return -least_gamma(p, g, o.objective_tolerance);
    return largest_scale(checked, g, o.objective_tolerance);
  };
  FrontierSearch search(lp, o);
  // While one group's frontier is sought the other group's gains sit at moderate values: they do
  // not enter its channels, and tiny ones would stretch the margins' frequency grid for nothing.
  const double moderate = 1e-2;
  const double none = -std::numeric_limits<double>::infinity();
  double best = none;
  ControlGains<double> g{reference.c_sigma, moderate * reference.c_omega,
                         used.c_omega_eps ? moderate * reference.c_omega_eps : 0.0};
  if (!used.c_omega_eps) {
    // Mode 1: the moment frontier first (σ does not enter the moment channels; Ω0 may make slow
    // rate loops unstable, so the rate gain goes first), then the velocity frontier beside it.
    g.c_omega = search.frontier(g, 1, ChannelGroup::moments, reference.c_omega);
    if (g.c_omega > 0) g.c_sigma = search.frontier(g, 0, ChannelGroup::forces, reference.c_sigma);
    if (g.c_omega > 0 && g.c_sigma > 0) best = value(g);
  } else {
    // Attitude modes (Ω0 = 0: any positive moment gains are stable): the velocity frontier first, then
    // Cωε along the moment frontier — a log scan with warm-started frontiers, then golden section
    // in log Cωε between the best scan point's neighbours.
    g.c_sigma = search.frontier(g, 0, ChannelGroup::forces, reference.c_sigma);
    if (g.c_sigma > 0) {
      const double c_sigma = g.c_sigma;
      ControlGains<double> probe{c_sigma, 0.0, 0.0};
      // min_gamma: e = ½ρηπ² − kCωε² < 0 needs Cωε > π ρu sqrt(ρη) whatever γ (k < ½ρu⁻²).
      const double eps_floor = objective == LimitedObjective::min_gamma
                                   ? Constantsd::pi() * p.weights.rho_u * std::sqrt(p.weights.rho_eta)
                                   : 0.0;
      double warm = 0;
      const auto at = [&](double eps, double& rate) {
        probe.c_omega_eps = eps;
        rate = 0;
        if (!(eps > eps_floor)) return none;
        rate = search.frontier(probe, 1, ChannelGroup::moments, reference.c_omega, warm);
        if (rate > 0) warm = rate;
        return rate > 0 ? value(ControlGains<double>{c_sigma, rate, eps}) : none;
      };
      const double step = std::pow(10.0, 1.0 / o.scan_per_decade);
      const int points = (o.scan_decades_up + o.scan_decades_down) * o.scan_per_decade;
      std::vector<double> epss, values, rates;
      int best_j = -1;
      double eps = reference.c_omega_eps * std::pow(10.0, o.scan_decades_up);
      for (int j = 0; j <= points; ++j, eps /= step) {
        double rate = 0;
        const double v = at(eps, rate);
        epss.push_back(eps);
        values.push_back(v);
        rates.push_back(rate);
        if (v > none && (best_j < 0 || v > values[static_cast<std::size_t>(best_j)])) best_j = j;
      }
      if (best_j >= 0) {
        const auto at_j = [&](int j) { return static_cast<std::size_t>(std::clamp(j, 0, points)); };
        double best_log = std::log(epss[at_j(best_j)]), best_rate = rates[at_j(best_j)];
        best = values[at_j(best_j)];
        double lo = std::log(epss[at_j(best_j + 1)]), hi = std::log(epss[at_j(best_j - 1)]);
        constexpr double phi = 0.6180339887498949;
        warm = best_rate;
        double r1 = 0, r2 = 0;
        double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
        double f1 = at(std::exp(x1), r1), f2 = at(std::exp(x2), r2);
        const auto keep = [&](double f, double x, double rate) {
          if (f > best) best = f, best_log = x, best_rate = rate;
        };
        for (int i = 0; i < o.golden_steps; ++i) {
          keep(f1, x1, r1);
          keep(f2, x2, r2);
          if (f1 < f2) {
            lo = x1, x1 = x2, f1 = f2, r1 = r2;
            x2 = lo + phi * (hi - lo);
            f2 = at(std::exp(x2), r2);
          } else {
            hi = x2, x2 = x1, f2 = f1, r2 = r1;
            x1 = hi - phi * (hi - lo);
            f1 = at(std::exp(x1), r1);
          }
        }
        keep(f1, x1, r1);
        keep(f2, x2, r2);
        g.c_omega = best_rate;
        g.c_omega_eps = std::exp(best_log);
      }
    }
  }
  const ControlGains<double> best_gains = g;
  r.loop_evaluations = search.evaluations();
  r.gains = best_gains;
  r.weights = p.weights;
  if (!(best > -std::numeric_limits<double>::infinity()) || !(objective == LimitedObjective::min_gamma || best > 0)) {
    r.status = DesignStatus::infeasible;
  } else if (objective == LimitedObjective::min_gamma) {
    r.weights.gamma = -best * (1 + o.back_off);
    r.status = DesignStatus::ok;
  } else {
    r.weight_scale = best * (1 - o.back_off);
    r.weights.rho_sigma *= r.weight_scale;
    r.weights.rho_omega *= r.weight_scale;
    r.weights.rho_eta *= r.weight_scale;
    r.status = DesignStatus::ok;
  }
  if (objective == LimitedObjective::min_gamma && r.status != DesignStatus::ok) r.weights.gamma = checked.weights.gamma;
  r.lambda_max = lambda_at(p, r.weights, r.gains);
  // The law depends on ρu alone of the weights, so the model's loop is the designed one.
  r.timing = loop_timing(linear_loop(lp.model, physical_gains(r.gains, lp.to_physical)), lp.limits.sample_rate_hz);
  r.limits_met = judge(r.timing, lp.limits).met();
  if (r.status == DesignStatus::ok && (!(r.lambda_max < 0) || !r.limits_met)) r.status = DesignStatus::infeasible;
  return r;
}

}  // namespace detail

/// The smallest γ certified, at the problem's ρσ, ρω, ρη, ρu, for gains meeting the limits (the
/// problem's own γ is not used). infeasible: no γ (up to 1e6 ρu) certifies any admissible gains;
/// the best point found is returned.
[[nodiscard]] inline LimitedDesignResult design_min_gamma(const LimitedProblem& problem,
                                                          const LimitedDesignOptions& options = {}) {
  return detail::design_within_limits(problem, detail::LimitedObjective::min_gamma, options);
}

/// At the problem's γ and ρu, the largest s such that gains meeting the limits are certified with
/// ρσ, ρω, ρη multiplied by s. infeasible: no s > 0 certifies any admissible gains.
[[nodiscard]] inline LimitedDesignResult design_max_performance(const LimitedProblem& problem,
                                                                const LimitedDesignOptions& options = {}) {
  return detail::design_within_limits(problem, detail::LimitedObjective::max_performance, options);
}

}  // namespace nlhinf
