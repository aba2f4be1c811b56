// design/min_energy.hpp (Sec. VII.D.2): minimize J subject to lambda_max <= beta — against
// independent references, with the constraint active, a KKT check, and the paper's claim.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include <nlhinf/design/min_energy.hpp>
#include <nlhinf/detail/symmetric.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;
using nlhinf::DesignResult;
using nlhinf::DesignStatus;

namespace {

/// Relative agreement required by the issue: 1e-4. The design converges to ~1e-10 (SLSQP, then
/// the ray restoration to 4ε); the references to ~1e-12.
constexpr double kAgreement = 1e-4;

void check_certified(const DesignResult& r, double beta) {
  CHECK(r.status == DesignStatus::ok);
  CHECK(r.feasible);
  CHECK(r.target_met);
  CHECK(r.certification.hjpdi_negative);
  CHECK(r.certification.hjpdi_samples == 1000);
  // Constraint active: λmax = β (the restoration puts it on the feasible side within rounding).
  CHECK(r.lambda_max_bar <= beta + 1e-9 * std::abs(beta));
  CHECK(r.lambda_max_bar == Approx(beta).epsilon(1e-9));
}

}  // namespace

TEST_CASE(
    "min_energy, F-16 and Lynx velocity + body rate: J_min within 1e-4 of an independent ray-bisection reference, "
    "constraint active") {
  struct Case {
    const char* name;
    DesignProblem p;
  };
  for (const Case& c : {Case{"F-16", f16_mode1()}, Case{"Lynx (assumed forward flight)", lynx_mode1()}}) {
    for (double beta : {-0.01, -1.0, -11.78, -50.0}) {
      INFO(c.name << ", beta = " << beta);
      const DesignResult r = nlhinf::design_min_energy(c.p, beta);
      check_certified(r, beta);
      double cs = 0, cw = 0;
      const double reference = mode1_min_energy_oracle(c.p, beta, &cs, &cw);
      CHECK(r.J == Approx(reference).epsilon(kAgreement));
      CHECK(r.J <= reference * (1 + 1e-9));  // and not worse than the reference
      CHECK(r.gains_bar.c_sigma == Approx(cs).epsilon(1e-3));
      CHECK(r.gains_bar.c_omega == Approx(cw).epsilon(1e-3));
    }
  }
}

TEST_CASE("min_energy, velocity + attitude and hover: J_min within 1e-4 of the closed form of Eq. (42)") {
  struct Case {
    const char* name;
    DesignProblem p;
  };
  for (const Case& c : {Case{"F-16 velocity_attitude", f16_mode2()}, Case{"Lynx velocity_attitude", lynx_mode2()},
                        Case{"Lynx hover", lynx_hover()}}) {
    for (double beta : {-0.01, -1.0, -11.78, -50.0}) {
      INFO(c.name << ", beta = " << beta);
      const DesignResult r = nlhinf::design_min_energy(c.p, beta);
      check_certified(r, beta);
      CHECK(r.J == Approx(attitude_min_energy_oracle(c.p, beta)).epsilon(kAgreement));
      // Cωε at the least value with A22 = e ≤ β (it only raises c and J beyond that).
      const Constants k = constants(c.p);
      CHECK(r.gains_bar.c_omega_eps == Approx(std::sqrt((k.e0 - beta) / k.k)).epsilon(kAgreement));
    }
  }
}

TEST_CASE(
    "min_energy, hover: the two loops are designed separately (Sec. VI) — C_sigma from Eq. (53)'s loop alone, "
    "(C_omega, C_omega_eps) from the attitude loop alone") {
  const DesignProblem both = lynx_hover();
  const DesignProblem velocity_only = lynx_hover(hover_velocity_only());
  for (double beta : {-0.5, -11.78}) {
    const DesignResult r = nlhinf::design_min_energy(both, beta);
    const DesignResult v = nlhinf::design_min_energy(velocity_only, beta);
    CHECK(r.gains_bar.c_sigma == Approx(v.gains_bar.c_sigma).epsilon(1e-8));
    // Attitude loop alone: c = (3/2 Cωε + ¼)‖Ī‖ − kCω² = β at the least Cωε.
    const Constants k = constants(both);
    const double ce = std::sqrt((k.e0 - beta) / k.k);
    CHECK(r.gains_bar.c_omega == Approx(std::sqrt(((1.5 * ce + 0.25) * k.n - beta) / k.k)).epsilon(1e-8));
    // J spans both loops: J² = C̄σ² + C̄ω² + C̄ωε².
    CHECK(r.J * r.J == Approx(v.J * v.J + r.gains_bar.c_omega * r.gains_bar.c_omega +
                              r.gains_bar.c_omega_eps * r.gains_bar.c_omega_eps)
                           .epsilon(1e-12));
  }
}

TEST_CASE(
    "min_energy, hover velocity loop only: the closed form C_sigma = sqrt((1/4 - beta)/k) agrees with a bisection on "
    "the loop's certificate") {
  const DesignProblem p = lynx_hover(hover_velocity_only());
  const Constants k = constants(p);  // a0 = ¼ m̄ ρσ (m̄ = 1), k = ½(ρu⁻² − γ⁻²) = 3/8, both exact
  for (double beta : {-0.01, -1.0, -11.78}) {
    INFO("beta = " << beta);
    const DesignResult r = nlhinf::design_min_energy(p, beta);
    CHECK(r.solver == nlhinf::DesignSolver::bisection);
    check_certified(r, beta);
    // The closed form of the least C̄σ with A11 = ¼ m̄ρσ − kC̄σ² ≤ β. The design bisects the gain axis
    // until its bracket is ≤ 4ε wide and returns the feasible end, so it lies within 4 ulps above the
    // threshold of the rounded λ(C̄σ); that threshold differs from the exact one by the rounding of
    // λ (≤ ε(a0 + kC̄σ²) absolute, i.e. ≤ 1 ulp of C̄σ for these β), and the closed form has its own
    // ≤ 2 ulps (division and sqrt): 8 ulps cover the sum.
    const double closed_form = std::sqrt((k.a0 - beta) / k.k);
    CHECK(std::abs(r.gains_bar.c_sigma - closed_form) <= 8 * std::numeric_limits<double>::epsilon() * closed_form);
    double lo = 1e-6, hi = 1e3;  // λ(Cσ) = A11 decreases in Cσ: an independent bisection
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (lambda(p, mid, 0) <= beta ? hi : lo) = mid;
    }
    CHECK(r.gains_bar.c_sigma == Approx(hi).epsilon(1e-12));
  }
}

namespace {

/// The smooth pieces of λmax, read off the mode class's own certificate matrix (no design code):
/// mode 1 λmax(M) (the only active piece at its optimum, a < β there); velocity_attitude A22 and
/// λmax of the [σ; ω] block; hover A11, A22, A33.
std::vector<double> pieces(const DesignProblem& p, const nlhinf::DecisionVector& x) {
  const ControlGains<double> g = nlhinf::gains_of(p.mode, x.p);
  if (p.mode == velocity_attitude()) {
    const auto a = nlhinf::VelocityAttitudeModed::create(p.body, p.trim, p.weights, g).value().certificate_matrix();
    Eigen::Matrix<double, 6, 6> sw;
    const int idx[6] = {0, 1, 2, 6, 7, 8};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) sw(i, j) = a(idx[i], idx[j]);
    return {a(3, 3), nlhinf::detail::largest_eigenvalue(sw)};
  }
  if (p.mode == hover()) {
    const auto a = nlhinf::HoverModed::create(p.body, p.trim, p.weights, g).value().certificate_matrix();
    return {a(0, 0), a(3, 3), a(6, 6)};
  }
  return {nlhinf::certificate_lambda_max(p, g)};  // velocity_body_rate, hover_velocity_only
}

}  // namespace

TEST_CASE(
    "min_energy, KKT check: no feasible neighbour has a smaller J, and -grad J is a non-negative combination of the "
    "active pieces' gradients") {
  for (const DesignProblem& p : {f16_mode1(), lynx_mode1(), f16_mode2(), lynx_hover()}) {
    const double beta = -1.0;
    const DesignResult r = nlhinf::design_min_energy(p, beta);
    REQUIRE(r.feasible);
    const nlhinf::DecisionVector x = nlhinf::decision_of(p.mode, r.gains_bar);
    const int n = nlhinf::decision_size(p.mode);
    INFO(p.mode.name());
    // Neighbours at distance 1e-3 J in 500 deterministic directions: every feasible one (mode
    // class λmax ≤ β) is at least as far from 0 (rounding: 1e-12 relative).
    nlhinf::detail::SplitMix64 rng(3);
    int feasible_neighbours = 0;
    for (int k = 0; k < 500; ++k) {
      double d[3] = {rng.symmetric_unit(), rng.symmetric_unit(), rng.symmetric_unit()};
      double norm = 0;
      for (int i = 0; i < n; ++i) norm += d[i] * d[i];
      nlhinf::DecisionVector q = x;
      for (int i = 0; i < n; ++i) q.p[i] += 1e-3 * r.J * d[i] / std::sqrt(norm);
      if (nlhinf::certificate_lambda_max(p, nlhinf::gains_of(p.mode, q.p)) <= beta) {
        ++feasible_neighbours;
        CHECK(nlhinf::gain_energy(p.mode, nlhinf::gains_of(p.mode, q.p)) >= r.J * (1 - 1e-12));
      }
    }
    CHECK(feasible_neighbours > 10);
    // First-order (KKT) condition: −∇(J²/2) = −x = Σ μ_i ∇piece_i over the active pieces
    // (piece = β), μ_i ≥ 0; gradients by central differences of the mode class's matrices.
    const std::vector<double> at = pieces(p, x);
    std::vector<Eigen::Vector3d> gradients;
    for (std::size_t i = 0; i < at.size(); ++i) {
      if (std::abs(at[i] - beta) > 1e-8) continue;  // inactive
      Eigen::Vector3d grad = Eigen::Vector3d::Zero();
      for (int j = 0; j < n; ++j) {
        nlhinf::DecisionVector a = x, b = x;
        const double h = 1e-7 * r.J;
        a.p[j] += h;
        b.p[j] -= h;
        grad(j) = (pieces(p, a)[i] - pieces(p, b)[i]) / (2 * h);
      }
      gradients.push_back(grad);
    }
    REQUIRE(!gradients.empty());
    Eigen::MatrixXd g(n, static_cast<int>(gradients.size()));
    for (std::size_t i = 0; i < gradients.size(); ++i) g.col(static_cast<int>(i)) = gradients[i].head(n);
    Eigen::VectorXd minus_x(n);
    for (int j = 0; j < n; ++j) minus_x(j) = -x.p[j];
    const Eigen::VectorXd mu = (g.transpose() * g).ldlt().solve(g.transpose() * minus_x);
    CHECK((g * mu - minus_x).norm() <= 1e-6 * minus_x.norm());
    CHECK(mu.minCoeff() >= 0);
  }
}

TEST_CASE(
    "Paper Sec. VII.D claim holds with the literal equations: J_min increases as beta decreases (F-16, every mode)") {
  for (const DesignProblem& p : {f16_mode1(), f16_mode2(), lynx_hover()}) {
    double previous = 0;
    for (double beta : {-0.001, -0.01, -0.1, -1.0, -5.0, -11.78, -20.0, -50.0, -200.0}) {
      const DesignResult r = nlhinf::design_min_energy(p, beta);
      REQUIRE(r.feasible);
      INFO(p.mode.name() << ": beta = " << beta << ", J_min = " << r.J);
      CHECK(r.J > previous);
      previous = r.J;
    }
  }
}

TEST_CASE(
    "min_energy with the paper's beta = -11.78 (F-16 mode 1, literal Eq. 28): J_min = 9.0032 at (6.2959, 6.4358), not "
    "the printed 0.0437 at (0.0379, 0.0217)") {
  const DesignResult r = nlhinf::design_min_energy(f16_mode1(), -11.78);
  CHECK(r.feasible);
  CHECK(r.J == Approx(9.0032).margin(5e-5));
  CHECK(r.gains_bar.c_sigma == Approx(6.2959).margin(5e-5));
  CHECK(r.gains_bar.c_omega == Approx(6.4358).margin(5e-5));
  // The printed optimum does not even satisfy the constraint it claims: λmax > 0 there.
  CHECK(lambda(f16_mode1(), 0.0379, 0.0217) > 0);
}

TEST_CASE("min_energy is deterministic: two runs give identical bits") {
  for (const DesignProblem& p : {f16_mode1(), f16_mode2(), lynx_hover()}) {
    const DesignResult a = nlhinf::design_min_energy(p, -11.78), b = nlhinf::design_min_energy(p, -11.78);
    CHECK(std::memcmp(&a.gains_bar, &b.gains_bar, sizeof a.gains_bar) == 0);
    CHECK(std::memcmp(&a.lambda_max_bar, &b.lambda_max_bar, sizeof(double)) == 0);
    CHECK(a.lambda_evaluations == b.lambda_evaluations);
  }
}

TEST_CASE("min_energy refuses invalid problems and reports unreachable beta as infeasible with the best point") {
  SECTION("gamma <= rho_u: invalid_problem with the core's status") {
    DesignProblem p = f16_mode1();
    p.weights.gamma = 1.0;
    const DesignResult r = nlhinf::design_min_energy(p, -1.0);
    CHECK(r.status == DesignStatus::invalid_problem);
    CHECK(r.problem_status == nlhinf::Status::gamma_not_above_rho_u);
    CHECK_FALSE(r.feasible);
  }
  SECTION("non-finite beta, and a mode premise violated (attitude mode with Omega0 != 0)") {
    CHECK(nlhinf::design_min_energy(f16_mode1(), std::nan("")).status == DesignStatus::invalid_problem);
    DesignProblem p = f16_mode2();
    p.trim.body_rate << 0.01, 0, 0;
    const DesignResult r = nlhinf::design_min_energy(p, -1.0);
    CHECK(r.status == DesignStatus::invalid_problem);
    CHECK(r.problem_status == nlhinf::Status::trim_body_rate_not_zero);
  }
  SECTION("beta below every lambda_max reachable with gains <= max_gain: infeasible, the point of lowest lambda_max") {
    nlhinf::DesignOptions o;
    o.max_gain = 100;
    const DesignResult r = nlhinf::design_min_energy(f16_mode1(), -1e6, o);
    CHECK(r.status == DesignStatus::infeasible);
    CHECK_FALSE(r.feasible);
    CHECK_FALSE(r.target_met);
    CHECK(r.lambda_max_bar < 0);  // certified negative definite, just not ≤ β
    CHECK(r.gains_bar.c_omega <= 100);
    CHECK(r.gains_bar.c_omega > 25);  // the largest scaled bounds point tried
  }
}

TEST_CASE(
    "Both optimizing designs agree with the independent references on 24 pseudo-random problems (vehicles, trims, "
    "weights with gamma near rho_u)") {
  // Weights with ρu up to 0.95 γ make k = ½(ρu⁻² − γ⁻²) small and the gains span two decades —
  // the case that once stalled SLSQP in linear gains (see gain-design.md, "Formulations").
  nlhinf::detail::SplitMix64 rng(2024);
  const auto uniform = [&](double a, double b) { return a + (b - a) * 0.5 * (rng.symmetric_unit() + 1); };
  for (int i = 0; i < 24; ++i) {
    DesignWeightsd w{uniform(1.1, 5), uniform(0.2, 3), uniform(0.2, 3), uniform(0.2, 3), 1.0};
    w.rho_u = uniform(0.3, 0.95) * w.gamma;
    const MassPropertiesd body = i % 2 == 0 ? f16_body() : lynx_body();
    DesignProblem p;
    switch (i % 3) {
      case 0:
        p = problem(velocity_body_rate(), body,
                    trim_of(uniform(50, 600), uniform(-50, 50), uniform(-30, 30), uniform(-0.5, 0.5),
                            uniform(-0.5, 0.5), uniform(-0.5, 0.5)),
                    uniform(50, 600), w);
        break;
      case 1:
        p = problem(velocity_attitude(), body, trim_of(uniform(50, 600), uniform(-50, 50), uniform(-30, 30), 0, 0, 0),
                    uniform(50, 600), w);
        break;
      default: p = problem(hover(), body, trim_of(0, 0, 0, 0, 0, 0), uniform(300, 800), w); break;
    }
    const double beta = -std::pow(10.0, uniform(-3, 2));
    const double energy = std::pow(10.0, uniform(-1.5, 1.5));
    INFO("problem " << i << " (" << p.mode.name() << "), beta = " << beta << ", E = " << energy);
    const DesignResult e = nlhinf::design_min_energy(p, beta);
    const DesignResult c = nlhinf::design_max_convergence(p, energy);
    const bool mode1 = p.mode == velocity_body_rate();
    const double j_ref = mode1 ? mode1_min_energy_oracle(p, beta) : attitude_min_energy_oracle(p, beta);
    const double i_ref = mode1 ? mode1_max_convergence_oracle(p, energy) : attitude_max_convergence_oracle(p, energy);
    CHECK(e.feasible);
    CHECK(e.J == Approx(j_ref).epsilon(kAgreement));
    CHECK(std::abs(c.lambda_max_bar - i_ref) <= kAgreement * std::max(1.0, std::abs(i_ref)));
  }
}
