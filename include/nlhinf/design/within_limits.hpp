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
/// is found by a downward log scan (stopped where the failing limit's slack starts to fall: past
/// the peak of the delay margin in the rate gain, no lower gain can do better) and a bracketed
/// search on the limits' slacks (shrink_bracket: regula falsi, Illinois, with bisection and an
/// overshoot where it creeps). Each evaluation times a delay-free loop exactly
/// (design/channel_crossovers.hpp: the crossovers as imaginary eigenvalues of a Hamiltonian, no
/// frequency grid); a delayed loop falls back on the coarse frequency grid of the options. For a
/// given set of gains the objective (the least γ, the largest s) is the same bracketed search on
/// the mode's own λmax, which is monotone in both.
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
  int search_points_per_decade = 30;   ///< a delayed loop's margins grid during the search (the result: 300)
  double gain_tolerance = 1e-5;        ///< relative width of each frontier bracket
  double objective_tolerance = 1e-10;  ///< relative width of each γ / s bracket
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

/// One probe of a bracketed search: which side x is on, and up to three values (one per
/// condition: a limit's slack, −λmax), each ≥ 0 where the condition holds and < 0 where it fails;
/// +∞ for a condition not set or not evaluated, −∞ where it cannot be measured (an unstable loop).
struct Probe {
  static constexpr int size = 3;
  bool good = false;
  double values[size] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity()};
  /// A probe of one condition.
  [[nodiscard]] static Probe of(bool good, double value) noexcept {
    Probe p;
    p.good = good;
    p.values[0] = std::isnan(value) ? -std::numeric_limits<double>::infinity() : value;
    return p;
  }
};

/// How far a loop's timing is inside each limit: log(delay margin / required), log(max crossover /
/// crossover), −log(hold spectral radius); +∞ for a limit not set (and for the hold without
/// `with_hold`: not evaluated), −∞ for each limit set when the loop is unstable or its figure NaN.
[[nodiscard]] inline Probe limit_probe(const LoopTiming& t, const ImplementationLimits& limits, bool good,
                                       bool with_hold) noexcept {
  Probe p;
  p.good = good;
  const double none = -std::numeric_limits<double>::infinity();
  const auto set = [&](int i, double x) { p.values[i] = std::isnan(x) || !t.stable ? none : x; };
  if (limits.required_delay_margin_s() > 0) set(0, std::log(t.delay_margin_s / limits.required_delay_margin_s()));
  if (std::isfinite(limits.max_crossover_rad_s)) set(1, std::log(limits.max_crossover_rad_s / t.crossover_rad_s));
  if (with_hold && limits.sample_rate_hz > 0) set(2, -std::log(t.hold_spectral_radius));
  return p;
}

/// Shrinks the bracket [good, bad] (either order) until |good − bad| ≤ tolerance × max(|good|, |bad|)
/// or `steps` probes, in x or, when `logarithmic`, in log x. Each probe is regula falsi on the
/// condition that fails worst at the bad end (Illinois: an end kept twice has its value halved;
/// where one end creeps without halving the bracket — a kink of λmax where two eigenvalues cross
/// — the probe overshoots it by twice its last move; never nearer an end than half the
/// tolerance), then projected toward the midpoint as the ITP method does (Oliveira, I. F. D.,
/// Takahashi, R. H. C., "An Enhancement of the Bisection Method Average Performance Preserving
/// Minmax Optimality", ACM Trans. Math. Softw. 47(1), 2020): never more than bisection's count of
/// probes plus `extra_probes`, whatever the values do; bisection where they are not finite.
template <class At>
void shrink_bracket(double& good, Probe p_good, double& bad, Probe p_bad, bool logarithmic, double tolerance, int steps,
                    At&& at) {
  constexpr int extra_probes = 8;  // n_0 of ITP: the probes the estimate may waste per run
  const auto coordinate = [logarithmic](double x) { return logarithmic ? std::log(x) : x; };
  const auto point = [logarithmic](double u) { return logarithmic ? std::exp(u) : u; };
  const auto closed = [&] { return std::abs(good - bad) <= tolerance * std::max(std::abs(good), std::abs(bad)); };
  int probes = 0;
  while (probes < steps && !closed()) {
    // One run to the absolute width 2ε in the coordinate; a linear bracket closing in on a root
    // much nearer 0 than its far end needs another run at the smaller scale.
    const double eps = 0.45 * tolerance * (logarithmic ? 1.0 : std::max(std::abs(good), std::abs(bad)));
    double u_good = coordinate(good), u_bad = coordinate(bad);
    const double width0 = std::abs(u_bad - u_good);
    if (!(eps > 0) || !(width0 > 2 * eps)) break;
    const int most = static_cast<int>(std::ceil(std::log2(width0 / (2 * eps)))) + extra_probes;
    int side = 0;           // the end the last probe moved: 1 good, −1 bad
    double last_move = 0;   // how far (in the coordinate) it moved
    bool creeping = false;  // it moved the same end as the probe before, without halving the bracket
    for (int j = 0; probes < steps && std::abs(u_bad - u_good) > 2 * eps; ++j) {
      const double width = std::abs(u_bad - u_good), half = 0.5 * (u_good + u_bad);
      double u = half;
      int worst = 0;
      for (int i = 1; i < Probe::size; ++i)
        if (p_bad.values[i] < p_bad.values[worst]) worst = i;
      // A bad end exactly on the root (λmax = 0 is not certified) still counts as below zero.
      const double f_good = std::max(p_good.values[worst], 0.0);
      const double f_bad = std::min(p_bad.values[worst], -std::numeric_limits<double>::min());
      if (std::isfinite(f_good) && std::isfinite(f_bad)) {
        if (creeping) {
          const double from = side == 1 ? u_good : u_bad, to = side == 1 ? u_bad : u_good;
          u = from + (to > from ? 2 : -2) * last_move;
        } else {
          u = u_good + f_good / (f_good - f_bad) * (u_bad - u_good);
        }
        const double min_step = std::min(eps, 0.25 * width);
        const double toward_bad = u_bad > u_good ? min_step : -min_step;
        if (std::abs(u - u_good) < min_step) u = u_good + toward_bad;
        if (std::abs(u - u_bad) < min_step) u = u_bad - toward_bad;
        // ITP's projection: within the radius that keeps the run's probe count.
        const double radius = std::max(eps * std::ldexp(1.0, most - j) - 0.5 * width, 0.0);
        if (std::abs(u - half) > radius) u = half + (u > half ? radius : -radius);
      }
      const double x = point(u);
      if (!((x - good) * (x - bad) < 0)) break;  // no representable point inside
      const Probe e = at(x);
      ++probes;
      const int moved = e.good ? 1 : -1;
      const double move = std::abs(u - (e.good ? u_good : u_bad));
      if (e.good) {
        good = x;
        u_good = u;
        p_good = e;
        if (side == 1)  // the same end twice: halve the other's value (Illinois)
          for (double& v : p_bad.values) v *= 0.5;
      } else {
        bad = x;
        u_bad = u;
        p_bad = e;
        if (side == -1)
          for (double& v : p_good.values) v *= 0.5;
      }
      creeping = moved == side && std::abs(u_bad - u_good) > 0.5 * width;
      side = moved;
      last_move = move;
    }
  }
}

/// The search of within_limits.hpp; `objective(gains)` is larger for better gains (−γ or s), −∞
/// where no γ / s certifies them.
class FrontierSearch {
 public:
  FrontierSearch(const LimitedProblem& p, const LimitedDesignOptions& o) : p_(p), o_(o) {
    coarse_.points_per_decade = o.search_points_per_decade;
  }

  [[nodiscard]] int evaluations() const noexcept { return evaluations_; }

  /// Whether the channels of `group` meet the limits with these (problem-unit) gains, and by how
  /// much (limit_probe).
  Probe evaluate(const ControlGains<double>& g, ChannelGroup group) {
    ++evaluations_;
    const analysis::LinearLoop<double> loop = linear_loop(p_.model, physical_gains(g, p_.to_physical));
    LoopTiming t = loop_timing(loop, 0.0, group, coarse_);
    const LimitVerdict continuous = judge(t, p_.limits);
    // The hold (a matrix exponential and an eigenvalue problem) only where it can still decide.
    const bool sampled = p_.limits.sample_rate_hz > 0;
    if (!(continuous.stable && continuous.delay && continuous.crossover))
      return limit_probe(t, p_.limits, false, false);
    if (sampled) t.hold_spectral_radius = zero_order_hold_spectral_radius(loop, 1.0 / p_.limits.sample_rate_hz);
    return limit_probe(t, p_.limits, judge(t, p_.limits).met(), sampled);
  }

  /// The largest admissible value of gain `index` (0 Cσ, 1 Cω) with the others as in `g`, for
  /// the channels of `group`: a downward scan from `reference` × 10^up, then a bracketed search to
  /// gain_tolerance. Returns the admissible end; 0 when nothing in the scan is admissible. When
  /// `warm` > 0 the scan starts there instead (doubling or halving to bracket).
  double frontier(ControlGains<double> g, int index, ChannelGroup group, double reference, double warm = 0) {
    const auto at = [&](double x) {
      (index == 0 ? g.c_sigma : index == 1 ? g.c_omega : g.c_omega_eps) = x;
      return evaluate(g, group);
    };
    double lo = 0, hi = 0;  // admissible, inadmissible
    Probe e_lo, e_hi;
    if (warm > 0) {
      int i = 0;
      if (const Probe e = at(warm); e.good) {
        lo = warm;
        e_lo = e;
        hi = 2 * warm;
        while ((e_hi = at(hi)).good) {
          lo = hi;
          e_lo = e_hi;
          hi *= 2;
          if (++i == 40) return lo;  // unbounded as far as it matters
        }
      } else {
        hi = warm;
        e_hi = e;
        lo = warm / 2;
        while (!(e_lo = at(lo)).good) {
          hi = lo;
          e_hi = e_lo;
          lo /= 2;
          if (++i == 40) return 0;
        }
      }
    } else {
      const double step = std::pow(10.0, 1.0 / o_.scan_per_decade);
      double x = reference * std::pow(10.0, o_.scan_decades_up);
      e_hi = at(x);
      if (e_hi.good) return x;  // admissible at the top of the scan: the limits do not bind there
      hi = x;
      const int points = (o_.scan_decades_up + o_.scan_decades_down) * o_.scan_per_decade;
      int j = 0;
      for (; j < points; ++j) {
        x /= step;
        if ((e_lo = at(x)).good) break;
        // Falling slack with both points out: past the peak of the margin in this gain (a rate
        // loop's delay margin peaks where the attitude loop's phase lead meets the rate loop's
        // bandwidth), so no lower gain meets the limits either.
        if (falling(e_hi, e_lo)) return 0;
        hi = x;
        e_hi = e_lo;
      }
      if (j == points) return 0;
      lo = x;
    }
    shrink_bracket(lo, e_lo, hi, e_hi, true, o_.gain_tolerance, 200, at);
    return lo;
  }

 private:
  /// Whether a condition failing at both probes fails by more at `next` than at `previous`.
  static bool falling(const Probe& previous, const Probe& next) noexcept {
    int worst = 0;
    for (int i = 1; i < Probe::size; ++i)
      if (next.values[i] < next.values[worst]) worst = i;
    const double a = previous.values[worst], b = next.values[worst];
    return std::isfinite(a) && std::isfinite(b) && a < 0 && b < a - 1e-9;
  }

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

/// The least γ > ρu certifying g at p's other weights, to `tolerance` relative in
/// k = ½(ρu⁻² − γ⁻²) ∈ (0, ½ρu⁻²), on which λmax is monotone (shrink_bracket on −λmax); +∞ when
/// no γ does.
[[nodiscard]] inline double least_gamma(const DesignProblem& p, const ControlGains<double>& g, double tolerance) {
  const double ru2 = 1.0 / (p.weights.rho_u * p.weights.rho_u);
  const auto gamma_of = [&](double k) { return 1.0 / std::sqrt(ru2 - 2 * k); };
  DesignWeightsd w = p.weights;
  const auto probe = [&](double k) {
    w.gamma = gamma_of(k);
    const double l = std::isfinite(w.gamma) ? lambda_at(p, w, g) : std::numeric_limits<double>::quiet_NaN();
    return Probe::of(l < 0, -l);
  };
  double good = 0.5 * ru2 * (1 - 1e-12);  // γ ≈ 1e6 ρu
  const Probe top = probe(good);
  if (!top.good) return std::numeric_limits<double>::infinity();
  double bad = 0;  // γ = ρu: never certified
  shrink_bracket(good, top, bad, Probe::of(false, -std::numeric_limits<double>::infinity()), false, tolerance, 300,
                 probe);
  return gamma_of(good);
}

/// The largest s certifying g with ρσ, ρω, ρη scaled by s (λmax grows with s): bracketed from
/// `start` (a step of 5 %, then factors of 4), then shrink_bracket on −λmax, which is smoother in s
/// than in log s; 0 when no s > 0 does (λmax ≥ 0 at s = 1e-300, its s → 0 limit). A start near the
/// answer (a neighbouring design's) saves most of the probes.
[[nodiscard]] inline double largest_scale(const DesignProblem& p, const ControlGains<double>& g, double tolerance,
                                          double start = 1) {
  DesignWeightsd w = p.weights;
  const auto probe = [&](double s) {
    w.rho_sigma = s * p.weights.rho_sigma;
    w.rho_omega = s * p.weights.rho_omega;
    w.rho_eta = s * p.weights.rho_eta;
    const double l = lambda_at(p, w, g);
    return Probe::of(l < 0, -l);
  };
  if (!(start > 1e-300) || !std::isfinite(start)) start = 1;
  double good = start, bad = start, factor = 1.05;
  Probe at_good = probe(start), at_bad;
  if (at_good.good) {
    for (int i = 0; i < 2000; ++i, factor = 4) {
      bad = good * factor;
      at_bad = probe(bad);
      if (!at_bad.good) break;
      good = bad;
      at_good = at_bad;
    }
    if (at_bad.good) return good;
  } else {
    at_bad = at_good;
    // λmax falls to its s → 0 limit: when even that is ≥ 0 no s certifies g.
    if (!probe(1e-300).good) return 0;
    int i = 0;
    for (; i < 2000; ++i, factor = 4) {
      good = bad / factor;
      if (!(good > 1e-300)) return 0;
      at_good = probe(good);
      if (at_good.good) break;
      bad = good;
      at_bad = at_good;
    }
    if (i == 2000) return 0;
  }
  shrink_bracket(good, at_good, bad, at_bad, false, tolerance, 300, probe);
  return good;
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
  double last_scale = 1;  // each scale search starts from the previous one's answer
  const auto value = [&](const ControlGains<double>& g) {
    if (objective == LimitedObjective::min_gamma) return -least_gamma(p, g, o.objective_tolerance);
    const double scale = largest_scale(checked, g, o.objective_tolerance, last_scale);
    if (scale > 0) last_scale = scale;
    return scale;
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
