// design/riccati.hpp: the stabilizing Riccati solution against closed forms (scalar LQR and H∞,
// the double integrator's LQR), against the Hamiltonian's stable eigenvalues on pseudo-random
// problems (the closed loop A + RX must have exactly them), and its refusals: eigenvalues on the
// imaginary axis, a stable subspace that is not a graph, invalid data.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <nlhinf/design/riccati.hpp>

#include "design_fixtures.hpp"

using namespace nlhinf;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

/// Eigenvalues of a real square matrix by margins.hpp's complex QR (not the solver's path).
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m) {
  constexpr int max = 2 * analysis::max_loop_states;
  analysis::detail::ComplexSquare<double, max> h = m.cast<std::complex<double>>();
  analysis::detail::ComplexColumn<double, max> values;
  REQUIRE(analysis::detail::eigenvalues_in_place<double, max>(h, values));
  std::vector<std::complex<double>> out(values.data(), values.data() + values.size());
  std::sort(out.begin(), out.end(),
            [](auto x, auto y) { return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag(); });
  return out;
}

/// A deterministic pseudo-random number in [−1, 1).
double next(unsigned long long& state) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
}

}  // namespace

TEST_CASE("riccati: scalar LQR, 2 a x - x^2 b^2 / r + q = 0, its positive root") {
  for (double a : {-3.0, -1.0, 0.0, 0.5, 2.0, 40.0})
    for (double q : {1e-3, 1.0, 7.0})
      for (double b2r : {0.1, 1.0, 25.0}) {
        const RiccatiSolution s = solve_riccati(scalar(a), scalar(-b2r), scalar(q));
        INFO("a " << a << " q " << q << " b^2/r " << b2r);
        REQUIRE(s.ok());
        // (a + s) r / b², s = sqrt(a² + b² q / r), written without cancellation for either sign of a.
        const double root = std::sqrt(a * a + b2r * q);
        const double exact = a > 0 ? (a + root) / b2r : q / (root - a);
        CHECK_THAT(s.x(0, 0), WithinRel(exact, 1e-13));
        CHECK(s.residual < 1e-14);
        CHECK_THAT(s.closed_loop_abscissa, WithinRel(-std::sqrt(a * a + b2r * q), 1e-12));
      }
}

TEST_CASE("riccati: the double integrator's LQR (Q = I, R = 1) is X = [sqrt3 1; 1 sqrt3]") {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const RiccatiSolution s = solve_riccati(a, -b * b.transpose(), Eigen::MatrixXd::Identity(2, 2));
  REQUIRE(s.ok());
  CHECK_THAT(s.x(0, 0), WithinRel(std::sqrt(3.0), 1e-14));
  CHECK_THAT(s.x(0, 1), WithinRel(1.0, 1e-14));
  CHECK_THAT(s.x(1, 0), WithinRel(1.0, 1e-14));
  CHECK_THAT(s.x(1, 1), WithinRel(std::sqrt(3.0), 1e-14));
}

TEST_CASE("riccati: scalar H-infinity (a = b1 = b2 = q = 1) is solvable exactly for gamma^2 > 1/2") {
  // r x² + 2x + 1 = 0, r = γ⁻² − 1: real roots iff r ≤ 1, the stabilizing one (1 + r x < 0) is
  // x = (−1 − sqrt(1 − r))/r for either sign of r; at r = 0 (γ = 1) the equation is linear and its
  // root x = −1/2 does not stabilize.
  for (double g2 : {0.5 * (1 + 1e-6), 0.51, 0.6, 0.9, 1.5, 4.0, 1e4}) {
    const double r = 1 / g2 - 1;
    INFO("gamma^2 " << g2);
    const RiccatiSolution s = solve_riccati(scalar(1), scalar(r), scalar(1));
    REQUIRE(s.ok());
    CHECK_THAT(s.x(0, 0), WithinRel((-1 - std::sqrt(1 - r)) / r, 1e-9));
    CHECK(s.closed_loop_abscissa < 0);
  }
  for (double g2 : {0.1, 0.49, 0.5 * (1 - 1e-6)}) {
    INFO("gamma^2 " << g2);
    CHECK(solve_riccati(scalar(1), scalar(1 / g2 - 1), scalar(1)).status == RiccatiStatus::no_stabilizing);
  }
  CHECK(solve_riccati(scalar(1), scalar(0), scalar(1)).status == RiccatiStatus::singular_subspace);
}

TEST_CASE("riccati: on pseudo-random problems A + RX has exactly the Hamiltonian's stable eigenvalues") {
  unsigned long long state = 12345;
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 8;
    Eigen::MatrixXd a(n, n), b(n, 2), c(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        a(i, j) = 3 * next(state);
        c(i, j) = next(state);
      }
      for (int j = 0; j < 2; ++j) b(i, j) = next(state);
    }
    const Eigen::MatrixXd q = c.transpose() * c + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd r = -b * b.transpose();
    const RiccatiSolution s = solve_riccati(a, r, q);
    INFO("trial " << trial << " n " << n);
    REQUIRE(s.ok());  // (A, B) generically stabilizable, Q ≻ 0: the LQR solution exists
    ++solved;
    CHECK(s.residual < 1e-12);
    CHECK((s.x - s.x.transpose()).norm() <= 1e-14 * s.x.norm());
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.x).eigenvalues().minCoeff() > 0);  // LQR: X ≻ 0
    Eigen::MatrixXd h(2 * n, 2 * n);
    h << a, r, -q, -a.transpose();
    std::vector<std::complex<double>> stable;
    for (const auto& l : eigenvalues(h))
      if (l.real() < 0) stable.push_back(l);
    REQUIRE(static_cast<int>(stable.size()) == n);
    // Each closed-loop eigenvalue matched with the nearest stable one not yet taken.
    for (const auto& l : eigenvalues(a + r * s.x)) {
      auto nearest = std::min_element(stable.begin(), stable.end(),
                                      [&](auto x, auto y) { return std::abs(x - l) < std::abs(y - l); });
      CHECK(std::abs(*nearest - l) <= 1e-8 * (1 + std::abs(l)));
      stable.erase(nearest);
    }
  }
  CHECK(solved == 40);
}

TEST_CASE("riccati: invalid data are refused") {
  CHECK(solve_riccati(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0)).status ==
        RiccatiStatus::invalid_input);
  CHECK(solve_riccati(Eigen::MatrixXd::Identity(2, 2), scalar(-1), Eigen::MatrixXd::Identity(2, 2)).status ==
        RiccatiStatus::invalid_input);
  CHECK(solve_riccati(scalar(std::nan("")), scalar(-1), scalar(1)).status == RiccatiStatus::invalid_input);
  CHECK(solve_riccati(scalar(1), scalar(-1), scalar(INFINITY)).status == RiccatiStatus::invalid_input);
  CHECK(std::string(describe(RiccatiStatus::no_stabilizing)).find("imaginary axis") != std::string::npos);
}

TEST_CASE("riccati: the H-infinity problem at the trim (Eq. 15, B1 = B2) is solvable exactly for gamma > rho_u") {
  // In every mode the disturbance enters as the control does (g1 = g2), so for γ > ρu the H∞
  // Riccati AᵀX + XA + (γ⁻² − ρu⁻²) X B Bᵀ X + Q = 0 is an LQR Riccati with weight (ρu⁻² − γ⁻²)⁻¹
  // on u: solvable, B = diag(m_s⁻¹ I, I_M⁻¹) being invertible. At γ ≤ ρu it is not: A has modes
  // on the imaginary axis (−S(Ω0) on σ, the free rigid body) that h1 sees, and a disturbance at
  // such a frequency must be cancelled by u, so ‖z‖ ≥ ρu ‖d‖. gamma_min = ρu, not attained.
  for (const DesignProblem& p : {design_test::f16_mode1(), design_test::lynx_mode1()}) {
    const Linearization<double> lin = linearize(p.body, p.trim);
    const Eigen::MatrixXd a = lin.a, b = lin.b2;
    REQUIRE((lin.b1 - lin.b2).norm() == 0);
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(6, 6);  // h1² = ½ρσ m_s σᵀσ + ½ρω ωᵀ I_M ω (Eq. 21)
    q.topLeftCorner(3, 3) = 0.5 * p.weights.rho_sigma * p.body.mass() * Eigen::Matrix3d::Identity();
    q.bottomRightCorner(3, 3) = 0.5 * p.weights.rho_omega * p.body.inertia();
    double on_axis = 1e300;
    for (const auto& l : eigenvalues(a)) on_axis = std::min(on_axis, std::abs(l.real()));
    CHECK(on_axis < 1e-12);
    const double ru = p.weights.rho_u;
    const auto solve = [&](double gamma) {
      return solve_riccati(a, (1 / (gamma * gamma) - 1 / (ru * ru)) * b * b.transpose(), q);
    };
    for (double factor : {1 + 1e-3, 1.1, 2.0, 1e3}) {
      INFO("gamma / rho_u = " << factor);
      const RiccatiSolution s = solve(factor * ru);
      REQUIRE(s.ok());
      CHECK(s.residual < 1e-12);
      CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.x).eigenvalues().minCoeff() > 0);
    }
    for (double factor : {1.0, 1 - 1e-3, 0.5}) {
      INFO("gamma / rho_u = " << factor);
      CHECK_FALSE(solve(factor * ru).ok());
    }
  }
}
