// Certificates: λmax of a symmetric matrix and the Schur-complement test of Eq. (10).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "nlhinf/core/certificate.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

namespace {
// A random orthogonal N×N matrix: the product of 3N² plane rotations by random angles.
template <int N>
Matrix<double, N, N> random_orthogonal(test::Random& rng) {
  Matrix<double, N, N> q = Matrix<double, N, N>::Identity();
  for (int k = 0; k < 3 * N * N; ++k) {
    const int i = int(rng.uniform() * N), j = (i + 1 + int(rng.uniform() * (N - 1))) % N;
    const double angle = rng.uniform(-3.2, 3.2), c = std::cos(angle), s = std::sin(angle);
    const Vector<double, N> qi = q.col(i), qj = q.col(j);
    q.col(i) = c * qi - s * qj;
    q.col(j) = s * qi + c * qj;
  }
  return q;
}

// Q diag(λ) Qᵀ with the given eigenvalues.
template <int N>
Matrix<double, N, N> with_spectrum(test::Random& rng, const Vector<double, N>& lambda) {
  const Matrix<double, N, N> q = random_orthogonal<N>(rng);
  return q * lambda.asDiagonal() * q.transpose();
}

// A random symmetric N×N matrix with eigenvalues in [lo, hi], so negative definite and indefinite
// cases both occur.
template <int N>
Matrix<double, N, N> random_symmetric(test::Random& rng, double lo, double hi) {
  Vector<double, N> lambda;
  for (int i = 0; i < N; ++i) lambda(i) = rng.uniform(lo, hi);
  return with_spectrum<N>(rng, lambda);
}

template <int N>
Vector<double, N> sorted(Vector<double, N> v) {
  std::sort(v.data(), v.data() + N);
  return v;
}
}  // namespace

TEST_CASE("Eq. (10): M < 0 iff M11 < 0 and M22 - M12^T M11^-1 M12 < 0, on random symmetric matrices") {
  test::Random rng(10);
  int negative = 0, indefinite = 0;
  for (int i = 0; i < 4000; ++i) {
    const Matrix6<double> m = random_symmetric<6>(rng, -1.0, 0.15);
    const double lmax = detail::largest_eigenvalue(m);
    if (std::abs(lmax) < 1e-9) continue;  // on the boundary the sign is decided by rounding
    const auto schur = schur_complement_test<3>(m);
    CHECK(schur.negative_definite() == (lmax < 0));
    (lmax < 0 ? negative : indefinite) += 1;
  }
  // Both outcomes were exercised in numbers.
  CHECK(negative > 500);
  CHECK(indefinite > 500);
}

TEST_CASE("Eq. (10) with other block sizes (9x9, leading 6x6 and 3x3)") {
  test::Random rng(101);
  for (int i = 0; i < 1000; ++i) {
    const Matrix<double, 9, 9> m = random_symmetric<9>(rng, -1.0, 0.1);
    const double lmax = detail::largest_eigenvalue(m);
    if (std::abs(lmax) < 1e-9) continue;
    CHECK(schur_complement_test<6>(m).negative_definite() == (lmax < 0));
    CHECK(schur_complement_test<3>(m).negative_definite() == (lmax < 0));
  }
}

TEST_CASE("Schur test reports lambda_max of M11 and leaves the complement NaN when M11 is not negative") {
  Matrix6<double> m = -Matrix6<double>::Identity();
  m(0, 0) = 0.5;
  const auto t = schur_complement_test<3>(m);
  CHECK(t.lambda_max_leading == Approx(0.5));
  CHECK(std::isnan(t.lambda_max_complement));
  CHECK_FALSE(t.negative_definite());
}

TEST_CASE("Certificate lambda_max is the largest eigenvalue, NaN for a NaN matrix") {
  Matrix3<double> m;
  m << -3, 1, 0, 1, -2, 0, 0, 0, -1;
  const auto c = make_certificate(m);
  // Eigenvalues of [[-3,1],[1,-2]] are (-5 ± sqrt 5)/2; the largest overall is -1.
  CHECK(c.lambda_max == Approx(-1).epsilon(1e-14));
  CHECK(c.negative_definite());
  m(1, 1) = std::nan("");
  const auto bad = make_certificate(m);
  CHECK(std::isnan(bad.lambda_max));
  CHECK_FALSE(bad.negative_definite());
}

TEMPLATE_TEST_CASE_SIG("Jacobi eigenvalues recover a known spectrum Q diag(lambda) Q^T", "", ((int N), N), 3, 6, 9) {
  test::Random rng(600 + N);
  for (int i = 0; i < 300; ++i) {
    Vector<double, N> lambda;
    for (int k = 0; k < N; ++k) lambda(k) = rng.uniform(-10, 10);
    if (i % 3 == 0) lambda(1) = lambda(0);  // repeated eigenvalues
    const Matrix<double, N, N> m = with_spectrum<N>(rng, lambda);
    // Backward stable: errors ≈ ε‖M‖ (the orthogonal Q itself carries ≈ N² ε of rounding).
    CHECK((detail::symmetric_eigenvalues(m) - sorted<N>(lambda)).cwiseAbs().maxCoeff() <= 1e-13 * 10);
  }
}

TEST_CASE("Jacobi eigenvalues keep relative accuracy on graded matrices (blocks 1e12 apart)") {
  // A certificate in physical units: a 1e12 block weakly coupled to an O(1) block. Congruence by
  // D = diag(1e6, 1, ...) of a well-conditioned matrix with known spectrum; the small eigenvalue
  // must be resolved to many digits, far below ε × 1e12 = 1e-4.
  Matrix3<double> m;
  m << -1e12, 1e5, 0, 1e5, -2.0, 0.5, 0, 0.5, -3.0;
  const auto values = detail::symmetric_eigenvalues(m);
  // Exact eigenvalues: Schur complement of the huge entry, ≈ [[-2 + 1e-2, 0.5], [0.5, -3]].
  const double a = -2.0 + 1e10 / 1e12, b = 0.5, d = -3.0;
  const double top = (a + d) / 2 + std::sqrt((a - d) * (a - d) / 4 + b * b);
  CHECK(values(2) == Approx(top).epsilon(1e-9));
  CHECK(values(0) == Approx(-1e12 - 1e-2).epsilon(1e-15));
}

TEST_CASE("Jacobi eigenvalues: diagonal input is returned sorted and exact, NaN input gives NaN") {
  const Vector<double, 6> d = (Vector<double, 6>() << 3, -1, 2.5, 1e-300, -7, 0).finished();
  const Matrix6<double> m = d.asDiagonal();
  const auto values = detail::symmetric_eigenvalues(m);
  CHECK(values == sorted<6>(d));
  Matrix6<double> bad = m;
  bad(2, 4) = bad(4, 2) = std::nan("");
  CHECK(std::isnan(detail::largest_eigenvalue(bad)));
  bad(2, 4) = bad(4, 2) = HUGE_VAL;
  CHECK(std::isnan(detail::largest_eigenvalue(bad)));
}

TEST_CASE(
    "CertificateGroups: lambda_max is the largest group, NaN if any group is NaN, add stores value and gradient") {
  CertificateGroups<double> g;
  CHECK(g.count == 0);
  CHECK(g.lambda_max() == -std::numeric_limits<double>::infinity());  // the max of nothing
  g.add(-3.0, 1.0, 2.0, 3.0);
  g.add(-1.0, -4.0, 0.0, 0.5, false);
  g.add(-2.0, 0.0, 0.0, 0.0);
  CHECK(g.count == 3);
  CHECK(g.lambda_max() == -1.0);
  CHECK(g.value[0] == -3.0);
  CHECK(g.gradient[0][0] == 1.0);
  CHECK(g.gradient[0][1] == 2.0);
  CHECK(g.gradient[0][2] == 3.0);
  CHECK(g.gradient[1][0] == -4.0);
  CHECK(g.gradient[1][2] == 0.5);
  CHECK(g.simple[0]);
  CHECK_FALSE(g.simple[1]);
  CHECK(g.simple[2]);
  // NaN wins wherever it is (a certificate of a NaN matrix certifies nothing).
  CertificateGroups<double> nan_last;
  nan_last.add(5.0, 0, 0, 0);
  nan_last.add(std::nan(""), 0, 0, 0);
  CHECK(std::isnan(nan_last.lambda_max()));
  CertificateGroups<double> nan_first;
  nan_first.add(std::nan(""), 0, 0, 0);
  nan_first.add(5.0, 0, 0, 0);
  CHECK(std::isnan(nan_first.lambda_max()));
  CertificateGroups<float> f;
  f.add(-0.5f, 0, 0, 0);
  CHECK(f.lambda_max() == -0.5f);
}
