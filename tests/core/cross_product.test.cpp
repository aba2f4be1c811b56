// Definition 2 and Lemma 2 of the paper: the cross-product matrix S(K) and properties (8a)-(8f).
#include <catch2/catch.hpp>

#include <Eigen/Geometry>  // Eigen's own cross product, as independent evidence

#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/detail/symmetric.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

namespace {
// Each property is an identity; in floating point it holds to a few ulps of the operands'
// magnitude (products of two O(1) numbers), so 32 ε relative to the scale is ample and still
// catches any sign or index error (those give O(1) errors).
template <class Scalar>
Scalar identity_tolerance() {
  return Scalar(32) * std::numeric_limits<Scalar>::epsilon();
}
}  // namespace

TEMPLATE_TEST_CASE("Eq. (7): S(K) J equals the cross product K x J", "", float, double) {
  test::Random rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Vector3<TestType> k = rng.vector3<TestType>(1), j = rng.vector3<TestType>(1);
    CHECK((cross_product_matrix(k) * j - k.cross(j)).norm() <= identity_tolerance<TestType>());
    CHECK((cross(k, j) - k.cross(j)).norm() <= identity_tolerance<TestType>());
  }
  // The printed layout, entry by entry.
  const Matrix3<TestType> s = cross_product_matrix(Vector3<TestType>(1, 2, 3));
  CHECK(s(0, 1) == -3);
  CHECK(s(0, 2) == 2);
  CHECK(s(1, 0) == 3);
  CHECK(s(1, 2) == -1);
  CHECK(s(2, 0) == -2);
  CHECK(s(2, 1) == 1);
  CHECK(s.diagonal().isZero(0));
}

TEMPLATE_TEST_CASE("Eqs. (8a)-(8f): properties of S(K) on random vectors", "", float, double) {
  using V = Vector3<TestType>;
  test::Random rng(8);
  const TestType tol = identity_tolerance<TestType>();
  for (int i = 0; i < 1000; ++i) {
    const V k = rng.vector3<TestType>(1), j = rng.vector3<TestType>(1);
    const auto sk = cross_product_matrix(k);
    CHECK((sk.transpose() + sk).norm() == 0);                                              // (8a) exact
    CHECK((cross_product_matrix(V(k + j)) - sk - cross_product_matrix(j)).norm() <= tol);  // (8b)
    CHECK((sk * j + cross_product_matrix(j) * k).norm() <= tol);                           // (8c)
    CHECK((sk * k).norm() <= tol);                                                         // (8d)
    CHECK(std::abs(j.dot(sk * j)) <= tol);                                                 // (8e)
    // (8f) with the spectral norm: Sᵀ(K)S(K) = ‖K‖² I3 − K Kᵀ, whose eigenvalues are ‖K‖², ‖K‖², 0,
    // so the singular values of S(K) are ‖K‖, ‖K‖, 0 and ‖S(K)‖₂ = ‖K‖.
    const Matrix3<TestType> sts = sk.transpose() * sk;
    CHECK((sts - (k.squaredNorm() * Matrix3<TestType>::Identity() - k * k.transpose())).norm() <= tol);
    CHECK(std::sqrt(detail::largest_eigenvalue(sts)) == Approx(k.norm()).epsilon(1e-5));
  }
}

TEST_CASE("Eq. (8f) needs the spectral norm: the Frobenius norm of S(K) is sqrt(2) |K|") {
  const Vector3<double> k(1, -2, 2);
  CHECK(cross_product_matrix(k).norm() == Approx(std::sqrt(2.0) * 3).epsilon(1e-15));
  CHECK(std::sqrt(detail::largest_eigenvalue((cross_product_matrix(k).transpose() * cross_product_matrix(k)).eval())) ==
        Approx(3).epsilon(1e-12));
}
