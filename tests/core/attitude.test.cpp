// Attitude: Euler 3-2-1 <-> quaternion (formula above Eq. 34), DCM (Eq. 32, ERRATA 7),
// quaternion kinematics (Eq. 34), geodesic metric (Eqs. 9 and 36), re-normalization.
#include <catch2/catch.hpp>

#include <Eigen/LU>

#include "nlhinf/core/attitude.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using Q4 = Quaternion<double>;

namespace {
constexpr double pi = 3.14159265358979323846;
Euler321<double> random_euler(test::Random& rng) {
  // Away from gimbal lock (|θ| < 89°), where the 3-2-1 angles are unique.
  return Euler321<double>{rng.uniform(-pi, pi), rng.uniform(-1.55, 1.55), rng.uniform(-pi, pi)};
}
double angle_difference(double a, double b) { return std::remainder(a - b, 2 * pi); }
}  // namespace

TEST_CASE("Euler 3-2-1 -> quaternion -> Euler round trip, and the quaternion is a unit vector") {
  test::Random rng(34);
  for (int i = 0; i < 2000; ++i) {
    const auto e = random_euler(rng);
    const Q4 q = quaternion_from_euler(e);
    CHECK(std::abs(q.norm() - 1) < 1e-15);
    const auto back = euler_from_quaternion(q);
    // asin near ±90° pitch amplifies rounding: 1e-9 rad is far below any physical significance.
    CHECK(std::abs(angle_difference(back.roll, e.roll)) < 1e-9);
    CHECK(std::abs(back.pitch - e.pitch) < 1e-9);
    CHECK(std::abs(angle_difference(back.yaw, e.yaw)) < 1e-9);
  }
}

TEST_CASE("Quaternion -> Euler -> quaternion round trip up to the sign of q") {
  test::Random rng(35);
  for (int i = 0; i < 2000; ++i) {
    const Q4 q = rng.quaternion<double>();
    const Q4 back = quaternion_from_euler(euler_from_quaternion(q));
    CHECK(std::min((back - q).norm(), (back + q).norm()) < 1e-7);  // worst case near gimbal lock
  }
}

TEST_CASE("Eq. (32): the 3-2-1 DCM from Euler angles equals the DCM of the matching quaternion") {
  test::Random rng(32);
  for (int i = 0; i < 1000; ++i) {
    const auto e = random_euler(rng);
    const Matrix3<double> from_euler = direction_cosine_matrix(e);
    const Matrix3<double> from_q = direction_cosine_matrix(quaternion_from_euler(e));
    CHECK((from_euler - from_q).norm() < 1e-14);
    CHECK((from_euler * from_euler.transpose() - Matrix3<double>::Identity()).norm() < 1e-14);
    CHECK(from_euler.determinant() == Approx(1).epsilon(1e-14));
  }
  // Inertial -> body: a pure yaw ψ sees the inertial x axis at −ψ in body axes.
  const double psi = 0.3;
  const V3 x_body = direction_cosine_matrix(Euler321<double>{0, 0, psi}) * V3::UnitX();
  CHECK((x_body - V3(std::cos(psi), -std::sin(psi), 0)).norm() < 1e-15);
  // Pure pitch θ: Π = R2(θ), whose third column is [−sin θ, 0, cos θ].
  const double theta = 0.2;
  const V3 z_body = direction_cosine_matrix(Euler321<double>{0, theta, 0}) * V3::UnitZ();
  CHECK((z_body - V3(-std::sin(theta), 0, std::cos(theta))).norm() < 1e-15);
}

TEST_CASE("ERRATA 7: the DCM of Eq. (32) as printed is not a rotation matrix") {
  // First row printed [cψ, cθ sψ, −sθ] (the standard row is [cθ cψ, cθ sψ, −sθ]); (2,1) printed
  // "cψ sθ sφ − sφ cφ". A rotation matrix has unit rows; the printed one does not.
  const double phi = 0.4, theta = 0.5, psi = 0.6;
  const V3 printed_row0(std::cos(psi), std::cos(theta) * std::sin(psi), -std::sin(theta));
  CHECK(std::abs(printed_row0.norm() - 1) > 0.05);
  const V3 standard_row0 = direction_cosine_matrix(Euler321<double>{phi, theta, psi}).row(0).transpose();
  CHECK(std::abs(standard_row0.norm() - 1) < 1e-15);
}

TEST_CASE("Eq. (34) quaternion kinematics: unit norm preserved, matches dPi/dt = -S(omega) Pi") {
  test::Random rng(341);
  for (int i = 0; i < 500; ++i) {
    const Q4 q = rng.quaternion<double>();
    const V3 w = rng.vector3<double>(2);
    const Q4 dq = quaternion_rate(q, w);
    CHECK(std::abs(q.dot(dq)) < 1e-15);  // d|q|²/dt = 0
    // Π(q) is quadratic in q: a central difference along dq is exact up to rounding.
    const double h = 1e-4;
    const Matrix3<double> dpi =
        (direction_cosine_matrix(Q4(q + h * dq)) - direction_cosine_matrix(Q4(q - h * dq))) / (2 * h);
    const Matrix3<double> pi_q = direction_cosine_matrix(q);
    CHECK((dpi + cross_product_matrix(w) * pi_q).norm() < 1e-9);
    // The paper's Eq. (33), dΠ/dt = Π S(ω), holds for the transpose (body → inertial).
    CHECK((dpi.transpose() - pi_q.transpose() * cross_product_matrix(w)).norm() < 1e-9);
  }
}

TEST_CASE("Eq. (34) at small angles: eps_dot = omega / 2 at the identity") {
  const V3 w(0.3, -0.2, 0.1);
  const Q4 dq = quaternion_rate(identity_quaternion<double>(), w);
  CHECK(dq(0) == 0);
  CHECK((dq.tail<3>() - 0.5 * w).norm() == 0);
}

TEST_CASE("Geodesic metric: D = 0 exactly at the identity (Eqs. 9 and 36)") {
  CHECK(geodesic_distance(identity_quaternion<double>()) == 0.0);
  CHECK(geodesic_distance(Q4(-1, 0, 0, 0)) == 0.0);  // −q is the same attitude
  CHECK(geodesic_distance(Matrix3<double>(Matrix3<double>::Identity())) == 0.0);
  CHECK(geodesic_distance(identity_quaternion<float>()) == 0.0f);
}

TEST_CASE("Geodesic metric: D from the quaternion (Eq. 36) equals Eq. (9) from the DCM") {
  test::Random rng(9);
  for (int i = 0; i < 2000; ++i) {
    const Q4 q = rng.quaternion<double>();
    const double d36 = geodesic_distance(q);
    const double d9 = geodesic_distance(direction_cosine_matrix(q));
    CHECK(d36 >= 0);
    CHECK(d36 <= pi);
    // Eq. (9) via arccos loses digits where its argument is near 1 (small angles): error ≲ sqrt(ε).
    CHECK(std::abs(d36 - d9) < 1e-7);
    CHECK(std::abs(d36 - 2 * std::acos(std::min(1.0, std::abs(q(0))))) < 1e-7);
  }
}

TEST_CASE("Geodesic metric is the rotation angle about any axis") {
  test::Random rng(91);
  for (int i = 0; i < 500; ++i) {
    const double angle = rng.uniform(0, pi);
    V3 axis = rng.vector3<double>(1);
    axis.normalize();
    Q4 q;
    q << std::cos(angle / 2), std::sin(angle / 2) * axis;
    CHECK(geodesic_distance(q) == Approx(angle).margin(1e-14));
  }
}

TEST_CASE("A drifted quaternion is re-normalized, a zero or NaN quaternion is refused") {
  const Q4 drifted = 1.003 * quaternion_from_euler(Euler321<double>{0.1, 0.2, 0.3});
  const auto r = normalize_quaternion(drifted);
  REQUIRE(r.ok());
  CHECK(std::abs(r.value().norm() - 1) < 1e-15);
  CHECK((r.value() - drifted / 1.003).norm() < 1e-15);
  CHECK(normalize_quaternion(Q4(Q4::Zero())).status() == Status::zero_quaternion);
  CHECK(normalize_quaternion(Q4(std::nan(""), 0, 0, 0)).status() == Status::zero_quaternion);
  CHECK(normalize_quaternion(Q4(0, HUGE_VAL, 0, 0)).status() == Status::zero_quaternion);
  // A refusal holds no quaternion at all (value() of a failed Result stops the program).
  CHECK_FALSE(normalize_quaternion(Q4(Q4::Zero())).ok());
  CHECK_FALSE(normalize_quaternion(Q4(Q4::Zero())));
}

TEMPLATE_TEST_CASE("Attitude functions in float agree with double", "", float, double) {
  const Euler321<TestType> e{TestType(0.4), TestType(-0.3), TestType(1.2)};
  const Quaternion<TestType> q = quaternion_from_euler(e);
  const auto back = euler_from_quaternion(q);
  CHECK(double(back.roll) == Approx(0.4).margin(1e-5));
  CHECK(double(back.pitch) == Approx(-0.3).margin(1e-5));
  CHECK(double(back.yaw) == Approx(1.2).margin(1e-5));
  CHECK((direction_cosine_matrix(e) - direction_cosine_matrix(q)).norm() < TestType(1e-5));
}
