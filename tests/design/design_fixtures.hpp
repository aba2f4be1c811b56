#pragma once
// Shared by the design tests: the paper's vehicles as normalized design problems, and independent
// reference solutions ("oracles") of the two optimizing designs that share no code with
// nlhinf::design — they use only the mode classes' own certificate() or formulas derived
// separately from Eq. (42).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <nlhinf/design.hpp>

namespace design_test {

using nlhinf::ControlGains;
using nlhinf::DesignProblem;
using nlhinf::DesignWeightsd;
using nlhinf::InertiaComponents;
using nlhinf::MassPropertiesd;
using nlhinf::ModeId;
using nlhinf::Trim;

inline MassPropertiesd f16_body() {  // paper Sec. VII.C
  return MassPropertiesd::create(636.6, InertiaComponents<double>{9496.0, 55814.0, 63100.0, 0.0, -982.0, 0.0}).value();
}
inline MassPropertiesd lynx_body() {  // paper Sec. VII, Fig. 7 text
  return MassPropertiesd::create(295.6, InertiaComponents<double>{2041.1, 10256.42, 9005.61, 0.0, -1500.9, 0.0})
      .value();
}
/// The registered modes the designs apply to, by name (ModeId::of<...>()).
inline ModeId velocity_body_rate() { return ModeId::of<nlhinf::VelocityBodyRateMode>(); }
inline ModeId velocity_attitude() { return ModeId::of<nlhinf::VelocityAttitudeMode>(); }
inline ModeId hover() { return ModeId::of<nlhinf::HoverMode>(); }
inline ModeId hover_velocity_only() { return ModeId::of<nlhinf::HoverVelocityOnlyMode>(); }

inline Trim<double> trim_of(double u, double v, double w, double p, double q, double r) {
  Trim<double> t;
  t.velocity << u, v, w;
  t.body_rate << p, q, r;
  return t;
}

/// Normalized problem of Sec. VII.B (γ = 2, every ρ = 1 unless given).
inline DesignProblem problem(ModeId mode, const MassPropertiesd& body, const Trim<double>& trim, double speed,
                             const DesignWeightsd& w = DesignWeightsd{}) {
  const auto r = nlhinf::normalized_design_problem(mode, body, trim, w, speed);
  if (!r.ok()) throw std::logic_error("bad test problem");
  return r.value();
}
/// F-16, Sec. VII.C: Σ0 = [500, 20, 2] ft/s, Ω0 = [0.1, 0.1, 0.1] rad/s, U0 = 500 ft/s.
inline DesignProblem f16_mode1() {
  return problem(velocity_body_rate(), f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500);
}
/// F-16 velocity + attitude: the same Σ0 with Ω0 = 0 (the mode's premise).
inline DesignProblem f16_mode2() { return problem(velocity_attitude(), f16_body(), trim_of(500, 20, 2, 0, 0, 0), 500); }
/// Lynx in an ASSUMED forward flight (not from the paper), to run mode 1 on a second vehicle:
/// Σ0 = [150, 5, 10] ft/s, Ω0 = [0.05, 0.1, −0.05] rad/s, U0 = 150 ft/s.
inline DesignProblem lynx_mode1() {
  return problem(velocity_body_rate(), lynx_body(), trim_of(150, 5, 10, 0.05, 0.1, -0.05), 150);
}
/// Lynx velocity + attitude in the same assumed forward flight with Ω0 = 0.
inline DesignProblem lynx_mode2() {
  return problem(velocity_attitude(), lynx_body(), trim_of(150, 5, 10, 0, 0, 0), 150);
}
/// Lynx hover (Σ0 = Ω0 = 0) with the scenarios' assumed 715 ft/s rotor tip speed.
inline DesignProblem lynx_hover(ModeId mode = hover()) {
  return problem(mode, lynx_body(), trim_of(0, 0, 0, 0, 0, 0), 715);
}

/// λmax from the mode class alone (no nlhinf::design code).
inline double lambda(const DesignProblem& p, double cs, double cw, double ce = 0) {
  return nlhinf::certificate_lambda_max(p, ControlGains<double>{cs, cw, ce});
}
/// The same at other weights w (the problem's γ, ρ's replaced).
inline double lambda(const DesignProblem& p, const DesignWeightsd& w, const ControlGains<double>& g) {
  DesignProblem q = p;
  q.weights = w;
  return nlhinf::certificate_lambda_max(q, g);
}

/// Minimum of a unimodal function on [a, b] by golden-section search (to a relative 1e-12 of the bracket).
inline double golden_minimize(const std::function<double(double)>& f, double a, double b, double* fmin = nullptr) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 200 && (b - a) > 1e-12 * (std::abs(a) + std::abs(b)); ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  const double x = 0.5 * (a + b);
  if (fmin != nullptr) *fmin = f(x);
  return x;
}

/// Grid of `points` + golden-section refinement around the best grid point, on [a, b].
inline double grid_then_golden(const std::function<double(double)>& f, double a, double b, int points, double* fmin) {
  int best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= points; ++i) {
    const double v = f(a + (b - a) * i / points);
    if (v < best_value) {
      best_value = v;
      best = i;
    }
  }
  const double lo = a + (b - a) * std::max(0, best - 1) / points,
               hi = a + (b - a) * std::min(points, best + 1) / points;
  return golden_minimize(f, lo, hi, fmin);
}

/// Mode 1 oracle, min_energy: min over the angle θ of the smallest radius r with λmax(r cos θ,
/// r sin θ) ≤ β (bisection on r; the mode class's λmax). Returns J_min.
inline double mode1_min_energy_oracle(const DesignProblem& p, double beta, double* cs = nullptr, double* cw = nullptr) {
  const auto radius = [&](double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    double hi = 1;
    while (!(lambda(p, hi * c, hi * s) <= beta)) hi *= 2;
    double lo = hi / 2;
    while (lambda(p, lo * c, lo * s) <= beta) {
      hi = lo;
      lo /= 2;
    }
    for (int i = 0; i < 80 && hi - lo > 1e-15 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (lambda(p, mid * c, mid * s) <= beta ? hi : lo) = mid;
    }
    return hi;
  };
  double j = 0;
  const double theta = grid_then_golden(radius, 0.02, 1.55, 48, &j);
  if (cs != nullptr) *cs = j * std::cos(theta);
  if (cw != nullptr) *cw = j * std::sin(theta);
  return j;
}

/// Mode 1 oracle, max_convergence: min over the quarter circle J = E of the mode class's λmax.
inline double mode1_max_convergence_oracle(const DesignProblem& p, double energy) {
  double best = 0;
  (void)grid_then_golden([&](double t) { return lambda(p, energy * std::cos(t), energy * std::sin(t)); }, 1e-7,
                         1.5707963267948966 - 1e-7, 400, &best);
  return best;
}

// ---- closed forms and 1-D reformulations of Eq. (42), derived independently ----------------------
// With k = ½(ρu⁻² − γ⁻²): a = ¼m̄ρσ − kCσ², e = ½ρηπ² − kCωε², c = (3/2 Cωε + ¼ρω)‖Ī‖ − kCω²,
// b = ½Cσ m̄ ‖Σ̄0‖. A ⪯ t I  ⇔  e ≤ t, a ≤ t, c ≤ t and (t − a)(t − c) ≥ b².

struct Constants {
  double k, a0, e0, n, s, m, rho_omega;
};
inline Constants constants(const DesignProblem& p) {
  const double pi = 3.14159265358979323846;
  const auto& w = p.weights;
  return Constants{0.5 * (1 / (w.rho_u * w.rho_u) - 1 / (w.gamma * w.gamma)),
                   0.25 * p.body.mass() * w.rho_sigma,
                   0.5 * w.rho_eta * pi * pi,
                   p.body.inertia_norm(),
                   p.trim.velocity.norm(),
                   p.body.mass(),
                   w.rho_omega};
}

/// Least X + Y (X = Cσ², Y = Cω²) with (kX − A)(kY − C) ≥ ¼m²s²X, kX ≥ A, kY ≥ C, X, Y ≥ 0.
/// For A > 0 the objective X + Y(X) is convex in X; for A ≤ 0 it increases, so X = 0.
inline double velocity_rate_energy2(const Constants& c, double A, double C, double* x_out = nullptr) {
  const double q = 0.25 * c.m * c.m * c.s * c.s;
  const auto y_of = [&](double x) {
    const double extra = (A <= 0 && x == 0) ? 0.0 : q * x / (c.k * x - A);
    return std::max(0.0, (C + extra) / c.k);
  };
  if (A <= 0) {
    if (x_out != nullptr) *x_out = 0;
    return y_of(0);
  }
  // The minimum lies sqrt(qA/k)/k above A/k (setting the derivative to 0); bracket it generously.
  const double lo = A / c.k * (1 + 1e-15);
  const double hi = lo + 10 * (1 + std::sqrt(q * A / c.k) / c.k);
  double fx = 0;
  const double x = golden_minimize([&](double xx) { return xx + y_of(xx); }, lo, hi, &fx);
  if (x_out != nullptr) *x_out = x;
  return fx;
}

/// Least energy J² with every group ≤ t (velocity_attitude when attitude = true and s > 0; hover).
inline double energy2_for(const DesignProblem& p, double t) {
  const Constants c = constants(p);
  const double z = std::max(0.0, (c.e0 - t) / c.k);                      // e ≤ t
  const double C = (1.5 * std::sqrt(z) + 0.25 * c.rho_omega) * c.n - t;  // c ≤ t with that Cωε
  const double A = c.a0 - t;
  if (p.mode == hover()) return std::max(0.0, A / c.k) + std::max(0.0, C / c.k) + z;
  return velocity_rate_energy2(c, A, C) + z;
}

/// Oracle, max_convergence for velocity_attitude and hover: the least t with energy2_for(t) ≤ E²
/// (energy2_for decreases in t), by bisection.
inline double attitude_max_convergence_oracle(const DesignProblem& p, double energy) {
  const Constants c = constants(p);
  double hi = std::max({c.a0, c.e0, 0.25 * c.rho_omega * c.n});  // energy2_for(hi) = 0
  double lo = hi - 1;
  while (energy2_for(p, lo) <= energy * energy) lo = hi - 2 * (hi - lo);
  for (int i = 0; i < 200 && hi - lo > 1e-14 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (energy2_for(p, mid) <= energy * energy ? hi : lo) = mid;
  }
  return hi;
}

/// Oracle, min_energy for velocity_attitude and hover: J_min = sqrt(energy2_for(β)); for
/// velocity_attitude the inner minimum also has the closed form kX = A + (m̄s/2) sqrt(A/k).
inline double attitude_min_energy_oracle(const DesignProblem& p, double beta) {
  return std::sqrt(energy2_for(p, beta));
}

}  // namespace design_test
