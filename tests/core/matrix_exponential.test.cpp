// core/matrix_exponential.hpp: e^X against analytic exponentials, Eigen's unsupported
// MatrixFunctions (an independent Padé implementation, tests only) and the ODE it solves; the
// Van Loan held-input discretization against its closed form A⁻¹(Φ − I)B; phi_functions<K> against
// the Taylor series, the recurrence φ_k = I/k! + M φ_{k+1}, the scalar closed forms.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>

#include "nlhinf/core/matrix_exponential.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

namespace {
template <int N>
double relative(const Matrix<double, N, N>& a, const Matrix<double, N, N>& b) {
  return (a - b).norm() / b.norm();
}
}  // namespace

TEST_CASE("matrix_exponential: diagonal matrices give the exponentials of the diagonal") {
  // Entries from −40 to 5 exercise many squarings; the scalar exponentials are libm's (≤ 1 ulp);
  // scaling and squaring loses about s·ε with s ≤ 6 squarings here: 1e-14 relative per entry.
  Matrix<double, 4, 4> d = Matrix<double, 4, 4>::Zero();
  d.diagonal() << -40.0, -3.0, 0.001, 5.0;
  const Matrix<double, 4, 4> e = matrix_exponential(d);
  for (int i = 0; i < 4; ++i) CHECK(e(i, i) == Approx(std::exp(d(i, i))).epsilon(1e-14));
  CHECK((e - Matrix<double, 4, 4>(e.diagonal().asDiagonal())).norm() == 0.0);
  CHECK(matrix_exponential(Matrix<double, 3, 3>::Zero().eval()) == Matrix<double, 3, 3>::Identity());
}

TEST_CASE("matrix_exponential: a repeated root gives t·e^{-at} (2×2 Jordan block)") {
  // exp([[−a, 1], [0, −a]] t) = e^{−at} [[1, t], [0, 1]]: the form of the Dryden v and w filters.
  // Up to s = 6 squarings (at at = 51), each doubling the relative error: ≤ 2⁶·2ε ≈ 3e-14.
  for (const double a : {0.05, 1.0, 17.0}) {
    for (const double t : {1e-3, 0.01, 0.5, 3.0}) {
      Matrix<double, 2, 2> x;
      x << -a * t, t, 0, -a * t;
      const Matrix<double, 2, 2> e = matrix_exponential(x);
      const double decay = std::exp(-a * t);
      CHECK(e(0, 0) == Approx(decay).epsilon(5e-14));
      CHECK(e(1, 1) == Approx(decay).epsilon(5e-14));
      CHECK(e(0, 1) == Approx(t * decay).epsilon(5e-14));
      CHECK(e(1, 0) == 0.0);
    }
  }
}

TEST_CASE("matrix_exponential: a skew matrix gives a rotation (cos, sin), also after many turns") {
  // ‖X‖ up to 100 rad: ~7 squarings, each doubling the relative error of the previous: 1e-13.
  for (const double angle : {1e-6, 0.3, 2.0, 10.0, 100.0}) {
    Matrix<double, 2, 2> x;
    x << 0, -angle, angle, 0;
    const Matrix<double, 2, 2> e = matrix_exponential(x);
    Matrix<double, 2, 2> r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    INFO("angle " << angle);
    CHECK((e - r).norm() < 1e-13);
    CHECK((e.transpose() * e - Matrix<double, 2, 2>::Identity()).norm() < 1e-13);
  }
}

TEST_CASE("matrix_exponential agrees with Eigen's MatrixFunctions (Padé) on random 8×8 and 12×12 matrices") {
  // Two different algorithms (Taylor-18 vs Padé-13 with its own scaling): agreement to 1e-12
  // relative bounds both errors for matrices of norm ≤ 10.
  test::Random rng(2718);
  for (int trial = 0; trial < 20; ++trial) {
    Matrix<double, 8, 8> x8;
    Matrix<double, 12, 12> x12;
    const double scale = rng.log_uniform(-3, 0.5);
    for (int i = 0; i < 64; ++i) x8.data()[i] = scale * rng.uniform(-1, 1);
    for (int i = 0; i < 144; ++i) x12.data()[i] = scale * rng.uniform(-1, 1);
    const Eigen::MatrixXd ref8 = Eigen::MatrixXd(x8).exp();
    const Eigen::MatrixXd ref12 = Eigen::MatrixXd(x12).exp();
    CHECK(relative<8>(matrix_exponential(x8), Matrix<double, 8, 8>(ref8)) < 1e-12);
    CHECK(relative<12>(matrix_exponential(x12), Matrix<double, 12, 12>(ref12)) < 1e-12);
  }
}

TEST_CASE("matrix_exponential and discretize_held_input of dynamic matrices equal the fixed-size results bit for bit") {
  // The same loops run over the runtime size: identical operations in identical order.
  test::Random rng(4242);
  Matrix<double, 9, 9> a;
  Matrix<double, 9, 3> b;
  for (int i = 0; i < 81; ++i) a.data()[i] = rng.uniform(-4, 2);
  for (int i = 0; i < 27; ++i) b.data()[i] = rng.uniform(-1, 1);
  const Eigen::MatrixXd ad = a, bd = b;
  CHECK(Eigen::MatrixXd(matrix_exponential(a)) == matrix_exponential(ad));
  const auto fixed = discretize_held_input(a, b, 0.01);
  const auto dynamic = discretize_held_input(ad, bd, 0.01);
  CHECK(Eigen::MatrixXd(fixed.phi) == dynamic.phi);
  CHECK(Eigen::MatrixXd(fixed.gamma) == dynamic.gamma);
  Eigen::MatrixXd bad = ad;
  bad(2, 3) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd nan = matrix_exponential(bad);
  CHECK((nan.rows() == 9 && nan.cols() == 9 && nan.array().isNaN().all()));
}

TEST_CASE("matrix_exponential solves the ODE: e^{A(t+h)} = e^{Ah} e^{At} and d/dt e^{At} = A e^{At}") {
  test::Random rng(31);
  Matrix<double, 6, 6> a;
  for (int i = 0; i < 36; ++i) a.data()[i] = rng.uniform(-2, 1);
  const double t = 0.7, h = 1e-4;
  const Matrix<double, 6, 6> e = matrix_exponential((a * t).eval());
  const Matrix<double, 6, 6> ep = matrix_exponential((a * (t + h)).eval());
  const Matrix<double, 6, 6> em = matrix_exponential((a * (t - h)).eval());
  CHECK(relative<6>(ep, (matrix_exponential((a * h).eval()) * e).eval()) < 1e-13);
  // Central difference: truncation h²‖A‖³‖e^{At}‖/6 ≈ 1e-7 relative, rounding ε/h ≈ 2e-12.
  CHECK(relative<6>(((ep - em) / (2 * h)).eval(), (a * e).eval()) < 1e-6);
}

TEST_CASE("matrix_exponential of a non-finite matrix is NaN, never a hang") {
  Matrix<double, 3, 3> x = Matrix<double, 3, 3>::Identity();
  x(1, 2) = std::numeric_limits<double>::infinity();
  CHECK(matrix_exponential(x).array().isNaN().all());
  x(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(matrix_exponential(x).array().isNaN().all());
}

TEST_CASE("Van Loan: the held-input Γ equals A⁻¹(e^{AΔt} − I)B when A is invertible, and ΔtB when A = 0") {
  test::Random rng(99);
  Matrix<double, 5, 5> a;
  Matrix<double, 5, 2> b;
  for (int i = 0; i < 25; ++i) a.data()[i] = rng.uniform(-3, 1);
  a.diagonal().array() -= 4.0;  // well away from singular
  for (int i = 0; i < 10; ++i) b.data()[i] = rng.uniform(-5, 5);
  const double dt = 0.02;
  const auto d = discretize_held_input(a, b, dt);
  const Matrix<double, 5, 5> phi = matrix_exponential((a * dt).eval());
  CHECK(relative<5>(d.phi, phi) < 1e-14);
  const Matrix<double, 5, 2> gamma = a.partialPivLu().solve((phi - Matrix<double, 5, 5>::Identity()) * b);
  // A⁻¹(Φ − I) cancels: (Φ − I) is O(‖A‖Δt), so the reference itself has ~1e-14 relative error.
  CHECK((d.gamma - gamma).norm() / gamma.norm() < 1e-12);
  const auto zero = discretize_held_input(Matrix<double, 5, 5>::Zero().eval(), b, dt);
  CHECK((zero.gamma - dt * b).norm() < 1e-15 * b.norm());
  CHECK(zero.phi == Matrix<double, 5, 5>::Identity());
}

TEST_CASE("matrix_exponential in float matches double to float precision") {
  Matrix<double, 3, 3> x;
  x << -1.0, 0.5, 0.0, 0.2, -2.0, 1.0, 0.0, -0.3, -0.5;
  const Matrix<float, 3, 3> ef = matrix_exponential(Matrix<float, 3, 3>(x.cast<float>()));
  const Matrix<double, 3, 3> ed = matrix_exponential(x);
  CHECK((ef.cast<double>() - ed).norm() / ed.norm() < 1e-6);  // a few float ε
}

// ---- phi_functions<K>: φ0 … φK of M and of M/2 --------------------------------------------------

namespace {
using LongMatrix5 = Eigen::Matrix<long double, 5, 5>;

// Σ_j M^j/(j + k)! in long double (64-bit mantissa), 60 terms: for ‖M‖ ≤ 1 the tail after 60 terms
// is below 1/60! — the series itself, not the library's algorithm.
LongMatrix5 phi_taylor(const Matrix<double, 5, 5>& m, int k) {
  const LongMatrix5 ml = m.cast<long double>();
  LongMatrix5 term = LongMatrix5::Identity();  // M^j / (j + k)!, from j = 0
  for (int i = 1; i <= k; ++i) term /= static_cast<long double>(i);
  LongMatrix5 sum = term;
  for (int j = 1; j < 60; ++j) {
    term = (ml * term).eval() / static_cast<long double>(j + k);
    sum += term;
  }
  return sum;
}

// φ_k(a) = (e^a − Σ_{j<k} a^j/j!)/a^k, the scalar closed form, in long double.
long double phi_scalar(long double a, int k) {
  if (k == 0) return std::exp(a);
  long double sum = std::expm1(a), power = a, factorial = 1;  // e^a − 1
  for (int j = 1; j < k; ++j) {
    sum -= power / factorial;  // − a^j/j!
    power *= a;
    factorial *= static_cast<long double>(j + 1);
  }
  return sum / std::pow(a, static_cast<long double>(k));
}

Matrix<double, 5, 5> random_matrix(test::Random& rng, double norm) {
  Matrix<double, 5, 5> m;
  for (int i = 0; i < 25; ++i) m.data()[i] = rng.uniform(-1, 1);
  return m * (norm / m.cwiseAbs().colwise().sum().maxCoeff());  // ‖M‖₁ = norm
}

double l1_norm(const Matrix<double, 5, 5>& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); }
}  // namespace

TEST_CASE("phi_functions: phi_k(M) and phi_k(M/2) equal their Taylor series for small M") {
  // ‖M‖₁ from 1e-6 to 1: one halving, the degree-18 polynomial, one doubling. Measured max error
  // 3.2e-16 relative to ‖φ_k‖ (gcc 12 -O2): 1e-15 is a few ε with margin.
  test::Random rng(1978);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix<double, 5, 5> m = random_matrix(rng, rng.log_uniform(-6, 0));
    const auto phi = phi_functions<4>(m);
    REQUIRE(phi.finite);
    for (int k = 0; k <= 4; ++k) {
      const Matrix<double, 5, 5> full = phi_taylor(m, k).cast<double>();
      const Matrix<double, 5, 5> half = phi_taylor(Matrix<double, 5, 5>(m / 2), k).cast<double>();
      worst = std::max({worst, relative<5>(phi.at_full[k], full), relative<5>(phi.at_half[k], half)});
      CHECK(relative<5>(phi.at_full[k], full) < 1e-15);
      CHECK(relative<5>(phi.at_half[k], half) < 1e-15);
    }
  }
  INFO("worst " << worst);
  CHECK(worst < 1e-15);
}

TEST_CASE("phi_functions: the recurrence phi_k(M) = I/k! + M phi_{k+1}(M) holds for M of any size") {
  // Each side rounds to ≈ ε of |I/k!| + ‖M‖‖φ_{k+1}‖ per squaring, and ‖M‖₁ up to 50 takes up
  // to 7 squarings. Measured max 4.7e-16 of that scale (gcc 12 -O2): 3e-14 is 2^7 ε, with margin.
  test::Random rng(2009);
  double worst = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Matrix<double, 5, 5> m = random_matrix(rng, rng.log_uniform(-4, 1.7));
    const auto phi = phi_functions<5>(m);
    REQUIRE(phi.finite);
    double factorial = 1;
    for (int k = 0; k < 5; ++k) {
      if (k > 0) factorial *= k;
      const Matrix<double, 5, 5> id = Matrix<double, 5, 5>::Identity() / factorial;
      for (const bool half : {false, true}) {
        const auto& f = half ? phi.at_half : phi.at_full;
        const Matrix<double, 5, 5> arg = half ? Matrix<double, 5, 5>(m / 2) : m;
        const double scale = 1 / factorial + l1_norm(arg) * l1_norm(f[k + 1]);
        const double error = (f[k] - id - arg * f[k + 1]).cwiseAbs().colwise().sum().maxCoeff() / scale;
        worst = std::max(worst, error);
        CHECK(error < 3e-14);
      }
    }
  }
  INFO("worst " << worst);
  CHECK(worst < 3e-14);
}

TEST_CASE("phi_functions: the values at M/2 equal phi_functions of M/2 computed directly") {
  // For ‖M‖₁ > 2 the direct computation of M/2 halves once less to the same Y = M/2^s (halving is
  // exact) and doubles once less: the same operations, so the same bits. For ‖M‖₁ ≤ 2 both take
  // one halving, from different Y: agreement to rounding (measured 3.1e-16 relative, gcc 12 -O2).
  test::Random rng(59);
  for (int trial = 0; trial < 300; ++trial) {
    const double norm = rng.log_uniform(-3, 2);
    const Matrix<double, 5, 5> m = random_matrix(rng, norm);
    const auto phi = phi_functions<3>(m);
    const auto direct = phi_functions<3>(Matrix<double, 5, 5>(m / 2));
    REQUIRE(phi.finite);
    REQUIRE(direct.finite);
    INFO("norm " << l1_norm(m));
    for (int k = 0; k <= 3; ++k) {
      if (l1_norm(m) > 2)
        CHECK(phi.at_half[k] == direct.at_full[k]);
      else
        CHECK(relative<5>(phi.at_half[k], direct.at_full[k]) < 1e-15);
    }
  }
}

TEST_CASE("phi_functions: phi_0 is matrix_exponential, phi_1 gives the Van Loan Gamma") {
  test::Random rng(271);
  for (int trial = 0; trial < 100; ++trial) {
    const Matrix<double, 5, 5> m = random_matrix(rng, rng.log_uniform(-3, 1.5));
    // matrix_exponential is φ0 of phi_functions<0>: the same computation, bitwise.
    CHECK(phi_functions<0>(m).at_full[0] == matrix_exponential(m));
    // From a higher K, φ0 comes down the recurrence instead: equal to rounding (≤ 2^s ε, s ≤ 5
    // squarings here; measured 4.5e-16 relative, gcc 12 -O2).
    CHECK(relative<5>(phi_functions<4>(m).at_full[0], matrix_exponential(m)) < 1e-14);
    // Γ = Δt φ1(A Δt) B (Van Loan 1978 with C = 0).
    const Matrix<double, 5, 2> b = Matrix<double, 5, 2>::Ones();
    const double dt = 0.25;
    const auto held = discretize_held_input(Matrix<double, 5, 5>(m / dt), b, dt);
    const auto phi1 = phi_functions<1>(Matrix<double, 5, 5>(m / dt * dt));
    CHECK(held.phi == phi1.at_full[0]);
    CHECK(held.gamma == Matrix<double, 5, 2>(dt * (phi1.at_full[1] * b)));
  }
}

TEST_CASE("phi_functions of a diagonal matrix: the scalar closed forms phi_1(a) = (e^a - 1)/a, ...") {
  // φ_k(a) = (e^a − Σ_{j<k} a^j/j!)/a^k in long double (the reference). Up to ‖M‖₁ = 40 the
  // algorithm takes 6 squarings, each doubling the relative error: 2^6·2ε ≈ 3e-14; measured
  // max 6.2e-15 (gcc 12 -O2).
  Matrix<double, 5, 5> d = Matrix<double, 5, 5>::Zero();
  d.diagonal() << -40.0, -3.0, -0.5, 0.7, 5.0;
  const auto phi = phi_functions<4>(d);
  REQUIRE(phi.finite);
  for (int k = 0; k <= 4; ++k) {
    INFO("k = " << k);
    for (int i = 0; i < 5; ++i) {
      CHECK(phi.at_full[k](i, i) == Approx(double(phi_scalar(d(i, i), k))).epsilon(3e-14));
      CHECK(phi.at_half[k](i, i) == Approx(double(phi_scalar(d(i, i) / 2, k))).epsilon(3e-14));
    }
    // Diagonal in, diagonal out: every product and sum of diagonal matrices is exactly diagonal.
    CHECK((phi.at_full[k] - Matrix<double, 5, 5>(phi.at_full[k].diagonal().asDiagonal())).norm() == 0);
    CHECK((phi.at_half[k] - Matrix<double, 5, 5>(phi.at_half[k].diagonal().asDiagonal())).norm() == 0);
  }
  // φ_k(0) = I/k!: exact at M = 0.
  const auto zero = phi_functions<3>(Matrix<double, 5, 5>(Matrix<double, 5, 5>::Zero()));
  CHECK(zero.at_full[0] == Matrix<double, 5, 5>::Identity());
  CHECK(zero.at_full[1] == Matrix<double, 5, 5>::Identity());
  CHECK(zero.at_full[2] == Matrix<double, 5, 5>(Matrix<double, 5, 5>::Identity() / 2));
  CHECK(zero.at_full[3] == Matrix<double, 5, 5>(Matrix<double, 5, 5>::Identity() / 6));
}

TEST_CASE("phi_functions of a non-finite matrix: finite = false, nothing computed, never a hang") {
  Matrix<double, 3, 3> x = Matrix<double, 3, 3>::Identity();
  CHECK(phi_functions<2>(x).finite);
  for (const double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    x(2, 1) = bad;
    CHECK_FALSE(phi_functions<2>(x).finite);
    CHECK_FALSE(phi_functions<0>(x).finite);
    const auto d = discretize_held_input(x, Matrix<double, 3, 1>(Matrix<double, 3, 1>::Ones()), 0.1);
    CHECK(d.phi.array().isNaN().all());
    CHECK(d.gamma.array().isNaN().all());
  }
  // Finite entries whose norm is huge (1e300) still terminate (at most 2100 halvings) and say finite.
  x = Matrix<double, 3, 3>::Identity() * -1e300;
  CHECK(phi_functions<1>(x).finite);
  // float too.
  Matrix<float, 2, 2> xf = Matrix<float, 2, 2>::Identity();
  xf(0, 1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(phi_functions<1>(xf).finite);
}
