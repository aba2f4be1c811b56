// detail/symmetric.hpp: the eigen-decomposition (Jacobi with accumulated rotations) behind the analytic
// gradients of λmax.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <nlhinf/detail/symmetric.hpp>

namespace {

template <int N>
Eigen::Matrix<double, N, N> pseudo_random_symmetric(unsigned seed) {
  Eigen::Matrix<double, N, N> m;
  unsigned state = seed;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i <= j; ++i) {
      state = state * 1103515245u + 12345u;  // a fixed LCG: the same matrices every run
      m(i, j) = m(j, i) = static_cast<double>((state >> 8) % 20001) / 10000.0 - 1.0;
    }
  return m;
}

template <int N>
void check_decomposition(const Eigen::Matrix<double, N, N>& m) {
  const auto es = nlhinf::detail::symmetric_eigen_system(m);
  const double scale = m.cwiseAbs().maxCoeff();
  // V orthonormal, A V = V Λ, values ascending and equal to symmetric_eigenvalues (same rotations).
  CHECK((es.vectors.transpose() * es.vectors - Eigen::Matrix<double, N, N>::Identity()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK((m * es.vectors - es.vectors * es.values.asDiagonal()).cwiseAbs().maxCoeff() < 1e-14 * scale);
  for (int i = 1; i < N; ++i) CHECK(es.values(i - 1) <= es.values(i));
  CHECK((es.values - nlhinf::detail::symmetric_eigenvalues(m)).cwiseAbs().maxCoeff() <= 4e-16 * scale);
}

}  // namespace

TEST_CASE("Jacobi eigenvectors: A V = V diag(lambda), V orthonormal, the same values as symmetric_eigenvalues") {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    check_decomposition<3>(pseudo_random_symmetric<3>(seed));
    check_decomposition<5>(pseudo_random_symmetric<5>(seed));
    check_decomposition<6>(pseudo_random_symmetric<6>(seed));
  }
  SECTION("repeated eigenvalues (the certificates' M11 = a I3 structure) still give an orthonormal basis") {
    Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
    m.diagonal() << 2, 2, 2, -1, -1, 5;
    check_decomposition<6>(m);
  }
  SECTION("graded matrix (physical units): relative accuracy of the small eigenvalue") {
    Eigen::Matrix<double, 3, 3> m;
    m << 1e12, 1e3, 0, 1e3, 1, 0, 0, 0, -1e-3;
    const auto es = nlhinf::detail::symmetric_eigen_system(m);
    CHECK(es.values(0) == Approx(-1e-3).epsilon(1e-12));
    CHECK(es.values(1) == Approx(1 - 1e-6).epsilon(1e-9));  // 1 − (1e3)²/1e12
  }
}

TEST_CASE("Jacobi eigenvectors: non-finite input gives NaN values and identity vectors") {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 1) = m(1, 0) = std::numeric_limits<double>::quiet_NaN();
  const auto es = nlhinf::detail::symmetric_eigen_system(m);
  CHECK(std::isnan(es.values(2)));
  CHECK(es.vectors == Eigen::Matrix3d::Identity());
}
