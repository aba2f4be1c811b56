// Rigid-body dynamics of Sec. III: Eqs. (11), (12), trim, (14), (15).
#include <catch2/catch.hpp>

#include "nlhinf/core/rigid_body.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;

namespace {
// Random states on the F-16's scale: velocities of hundreds of ft/s, rates of a few rad/s, forces
// and moments of the order the controller produces.
struct Sample {
  V3 sigma, omega, force, moment;
};
Sample sample(test::Random& rng) {
  return Sample{rng.vector3<double>(200), rng.vector3<double>(2), rng.vector3<double>(1e5), rng.vector3<double>(1e6)};
}
}  // namespace

TEST_CASE("Trim force and moment make (Sigma0, Omega0) an equilibrium of Eq. (12)") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const auto d = total_dynamics(body, trim.velocity, trim.body_rate, trim_force(body, trim), trim_moment(body, trim));
  // Both sides of Eq. (12) are O(m |Ω0||Σ0|) = 3e4 lbf; exact cancellation up to rounding.
  CHECK(d.velocity.norm() < 1e-12);
  CHECK(d.body_rate.norm() < 1e-12);
  // u_Σ0 = m S(Ω0) Σ0 and u_Ω0 = S(Ω0) I_M Ω0, with S of Eq. (7).
  CHECK((trim_force(body, trim) - body.mass() * cross_product_matrix(trim.body_rate) * trim.velocity).norm() < 1e-9);
  CHECK((trim_moment(body, trim) - cross_product_matrix(trim.body_rate) * body.inertia() * trim.body_rate).norm() <
        1e-9);
}

TEST_CASE("Eq. (12) in total variables and Eq. (14) about trim agree at random states") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  test::Random rng(14);
  for (int i = 0; i < 1000; ++i) {
    const Sample s = sample(rng);
    const auto total = total_dynamics(body, V3(trim.velocity + s.sigma), V3(trim.body_rate + s.omega),
                                      V3(trim_force(body, trim) + s.force), V3(trim_moment(body, trim) + s.moment));
    const auto pert = perturbation_dynamics(body, trim, s.sigma, s.omega, s.force, s.moment);
    // Same quantity evaluated with different groupings: agreement to ~1e-13 relative.
    CHECK(test::relative_error(total.velocity, pert.velocity) < 1e-12);
    CHECK(test::relative_error(total.body_rate, pert.body_rate) < 1e-12);
  }
}

TEST_CASE("Eq. (12) satisfies the scalar equations (11a)-(11f) with products of inertia") {
  // Eqs. (11d)-(11f) are implicit in Ṗ, Q̇, Ṙ; plugging Eq. (12)'s rates in must leave zero residuals.
  const auto inertia = InertiaComponents<double>{9496, 55814, 63100, 310, -982, 127};  // all products non-zero
  const auto body = MassPropertiesd::create(636.6, inertia).value;
  test::Random rng(11);
  for (int i = 0; i < 200; ++i) {
    const V3 vel = rng.vector3<double>(500), rate = rng.vector3<double>(2);
    const V3 force = rng.vector3<double>(1e5), moment = rng.vector3<double>(1e6);
    const auto d = total_dynamics(body, vel, rate, force, moment);
    const double m = body.mass(), U = vel(0), V = vel(1), W = vel(2), P = rate(0), Q = rate(1), R = rate(2);
    const double Pd = d.body_rate(0), Qd = d.body_rate(1), Rd = d.body_rate(2);
    const double Ixx = inertia.xx, Iyy = inertia.yy, Izz = inertia.zz, Ixy = inertia.xy, Ixz = inertia.xz,
                 Iyz = inertia.yz;
    CHECK(m * d.velocity(0) == Approx(m * (-W * Q + V * R) + force(0)).epsilon(1e-12));  // (11a)
    CHECK(m * d.velocity(1) == Approx(m * (-U * R + W * P) + force(1)).epsilon(1e-12));  // (11b)
    CHECK(m * d.velocity(2) == Approx(m * (-V * P + U * Q) + force(2)).epsilon(1e-12));  // (11c)
    const double scale = 1e6;
    CHECK(Ixx * Pd -
              (Ixz * (Rd + P * Q) + Ixy * (Qd - P * R) + Iyz * (Q * Q - R * R) + (Iyy - Izz) * Q * R + moment(0)) ==
          Approx(0).margin(1e-9 * scale));  // (11d)
    CHECK(Iyy * Qd -
              (Ixy * (Pd + Q * R) + Iyz * (Rd - P * Q) + Ixz * (R * R - P * P) + (Izz - Ixx) * P * R + moment(1)) ==
          Approx(0).margin(1e-9 * scale));  // (11e)
    CHECK(Izz * Rd -
              (Iyz * (Qd + P * R) + Ixz * (Pd - Q * R) + Ixy * (P * P - Q * Q) + (Ixx - Iyy) * P * Q + moment(2)) ==
          Approx(0).margin(1e-9 * scale));  // (11f)
  }
}

TEST_CASE("Eq. (15) is the Jacobian of Eq. (14) at trim (central differences)") {
  for (const bool use_lynx : {false, true}) {
    const auto body = use_lynx ? test::lynx() : test::f16();
    const auto trim = use_lynx ? Trim<double>{V3(120, -5, 8), V3(0.05, -0.2, 0.3)} : test::f16_trim();
    const auto lin = linearize(body, trim);
    // Eq. (14) is quadratic in (σ, ω) and linear in u, so central differences are exact but for
    // rounding: error ≈ ε |f| / h. With h = 1e-3 (ft/s, rad/s) that is < 1e-9 relative.
    const double h = 1e-3;
    auto f = [&](const Vector6<double>& x, const Vector6<double>& u) {
      const auto d =
          perturbation_dynamics(body, trim, V3(x.head<3>()), V3(x.tail<3>()), V3(u.head<3>()), V3(u.tail<3>()));
      Vector6<double> out;
      out << d.velocity, d.body_rate;
      return out;
    };
    Matrix6<double> a_fd, b_fd;
    const Vector6<double> zero = Vector6<double>::Zero();
    for (int j = 0; j < 6; ++j) {
      Vector6<double> e = zero;
      e(j) = h;
      a_fd.col(j) = (f(e, zero) - f(-e, zero)) / (2 * h);
      b_fd.col(j) = (f(zero, e) - f(zero, -e)) / (2 * h);
    }
    CHECK((lin.a - a_fd).norm() <= 1e-9 * lin.a.norm());
    CHECK((lin.b2 - b_fd).norm() <= 1e-9 * lin.b2.norm());
    CHECK(lin.b1 == lin.b2);
    // The printed blocks: A12 = S(Σ0), A21 = 0.
    CHECK((lin.a.topRightCorner<3, 3>() - cross_product_matrix(trim.velocity)).norm() == 0);
    CHECK(lin.a.bottomLeftCorner<3, 3>().isZero(0));
  }
}

TEST_CASE("Torque-free rotation conserves kinetic energy and angular momentum magnitude (Eq. 12b)") {
  const auto body = test::f16();
  test::Random rng(12);
  for (int i = 0; i < 500; ++i) {
    const V3 vel = rng.vector3<double>(500), rate = rng.vector3<double>(3);
    const auto d = total_dynamics(body, vel, rate, V3(V3::Zero()), V3(V3::Zero()));
    const V3 h = body.inertia() * rate;
    const double scale = h.norm() * rate.norm();
    CHECK(std::abs(rate.dot(body.inertia() * d.body_rate)) <= 1e-12 * scale);          // d(½ΩᵀIΩ)/dt = 0
    CHECK(std::abs(h.dot(body.inertia() * d.body_rate)) <= 1e-12 * scale * h.norm());  // d(½|IΩ|²)/dt = 0
    CHECK(std::abs(vel.dot(d.velocity)) <= 1e-12 * vel.squaredNorm() * rate.norm());   // |Σ| constant without force
  }
}
