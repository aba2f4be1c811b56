// Rigid-body dynamics of Sec. III: Eqs. (11), (12), trim, (14) (as printed and as PerturbationDynamics
// evaluates it, regrouped), (15).
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <vector>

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
  const auto body = MassPropertiesd::create(636.6, inertia).value();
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

namespace {
// The printed Eq. (14), term by term: the six products of (14a) and (14b) exactly as the paper
// writes them, with S of Eq. (7) as a matrix (independent of the library's cross()).
RigidBodyRates<double> printed_eq14(const MassPropertiesd& body, const Trimd& trim, const V3& sigma, const V3& omega,
                                    const V3& force, const V3& moment) {
  const Matrix3<double>& im = body.inertia();
  const Matrix3<double> s_omega = cross_product_matrix(omega), s_rate0 = cross_product_matrix(trim.body_rate);
  RigidBodyRates<double> d;
  d.velocity = -s_omega * sigma - s_rate0 * sigma - s_omega * trim.velocity + force / body.mass();  // (14a)
  d.body_rate = -body.inertia_inverse() * (s_omega * im * omega) -
                body.inertia_inverse() * (s_omega * im * trim.body_rate) -
                body.inertia_inverse() * (s_rate0 * im * omega) + body.inertia_inverse() * moment;  // (14b)
  return d;
}

// Random states whose blocks have independent log-uniform magnitudes (and are sometimes exactly
// zero), so that the second-degree terms dominate in some samples and the trim terms in others.
Sample log_uniform_sample(test::Random& rng) {
  auto block = [&](double scale, double decades) {
    return rng.uniform() < 0.1 ? V3(V3::Zero()) : V3(rng.vector3<double>(1) * scale * rng.log_uniform(-decades, 0));
  };
  return Sample{block(500, 6), block(3, 8), block(1e5, 6), block(1e6, 6)};
}

// The rounding reference of Eq. (14) at a state: the sum of the magnitudes of every term of any of
// the forms compared (printed, regrouped, Eq. 12 about the trim), per row. Each form rounds each
// term to a few ε of its own size, so a correct evaluation differs from another by a few ε of
// this sum; a wrong sign or index gives an O(1) relative difference.
struct RoundingScale {
  double velocity, body_rate;
};
RoundingScale rounding_scale(const MassPropertiesd& body, const Trimd& trim, const Sample& s) {
  const double w0 = trim.body_rate.norm(), w = s.omega.norm(), rate = w0 + w, n_i = body.inertia_norm();
  const double v0 = trim.velocity.norm(), v = s.sigma.norm();
  const double inv = body.inertia_inverse().norm();  // ≥ ‖I_M⁻¹‖₂
  return RoundingScale{rate * (v + v0) + w * v0 + w0 * v + s.force.norm() / body.mass(),
                       inv * (s.moment.norm() + n_i * (rate * rate + w0 * w0 + w * w + 2 * w * w0))};
}

struct Vehicle {
  const char* name;
  MassPropertiesd body;
  Trimd trim;
};
std::vector<Vehicle> eq14_vehicles() {
  return {{"F-16, paper trim", test::f16(), test::f16_trim()},
          {"Lynx, turning", test::lynx(), Trimd{V3(120, -5, 8), V3(0.05, -0.2, 0.3)}},
          {"all products of inertia, fast rates",
           MassPropertiesd::create(636.6, InertiaComponents<double>{9496, 55814, 63100, 310, -982, 127}).value(),
           Trimd{V3(-40, 300, 25), V3(-1.5, 0.8, 2.0)}}};
}
constexpr double eps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("Eq. (14) regrouped (PerturbationDynamics) equals the printed (14a)/(14b) at random states") {
  // Measured (gcc 12 -O2, 3 vehicles × 20000 states): max |regrouped − printed| / (ε · rounding
  // scale) is 1.4 for dσ/dt and 1.6 for dω/dt; 8 ε of the scale leaves a factor 5 for other
  // compilers and FMA contraction, and a missing or mis-signed term is O(1) of the scale.
  double worst_velocity = 0, worst_rate = 0;
  for (const auto& v : eq14_vehicles()) {
    INFO(v.name);
    const PerturbationDynamics<double> eq14(v.body, v.trim);
    test::Random rng(1414);
    for (int i = 0; i < 20000; ++i) {
      const Sample s = log_uniform_sample(rng);
      const auto regrouped = eq14(s.sigma, s.omega, s.force, s.moment);
      const auto printed = printed_eq14(v.body, v.trim, s.sigma, s.omega, s.force, s.moment);
      const RoundingScale scale = rounding_scale(v.body, v.trim, s);
      const double ev = (regrouped.velocity - printed.velocity).norm() / (eps * scale.velocity + 1e-300);
      const double ew = (regrouped.body_rate - printed.body_rate).norm() / (eps * scale.body_rate + 1e-300);
      worst_velocity = std::max(worst_velocity, ev);
      worst_rate = std::max(worst_rate, ew);
      CHECK(ev <= 8);
      CHECK(ew <= 8);
    }
  }
  INFO("worst velocity " << worst_velocity << " eps, worst rate " << worst_rate << " eps");
  CHECK(worst_velocity <= 8);
  CHECK(worst_rate <= 8);
}

TEST_CASE("Eq. (14) regrouped equals Eq. (12) about the trim: Sigma = Sigma0 + sigma, u = trim force and moment + u") {
  // Eq. (12) in total variables with u_Σ = u_Σ0 + u_σ, u_Ω = u_Ω0 + u_ω (below Eq. 13) cancels the
  // trim terms numerically; Eq. (14) has them cancelled analytically. Same rounding reference as
  // above, plus the trim force and moment Eq. (12) adds and cancels; measured max 1.1 ε (dσ/dt)
  // and 1.7 ε (dω/dt) of it (gcc 12 -O2): 8 ε as above.
  for (const auto& v : eq14_vehicles()) {
    INFO(v.name);
    const PerturbationDynamics<double> eq14(v.body, v.trim);
    const V3 u0 = trim_force(v.body, v.trim), m0 = trim_moment(v.body, v.trim);
    test::Random rng(1212);
    for (int i = 0; i < 20000; ++i) {
      const Sample s = log_uniform_sample(rng);
      const auto pert = eq14(s.sigma, s.omega, s.force, s.moment);
      const auto total = total_dynamics(v.body, V3(v.trim.velocity + s.sigma), V3(v.trim.body_rate + s.omega),
                                        V3(u0 + s.force), V3(m0 + s.moment));
      const RoundingScale scale = rounding_scale(v.body, v.trim, s);
      // Eq. (12) also rounds Σ0 + σ, Ω0 + ω and the trim force: their ε|·| enter the same sum.
      CHECK((pert.velocity - total.velocity).norm() <= 8 * eps * (scale.velocity + u0.norm() / v.body.mass()) + 1e-300);
      CHECK((pert.body_rate - total.body_rate).norm() <=
            8 * eps * (scale.body_rate + v.body.inertia_inverse().norm() * m0.norm()) + 1e-300);
    }
  }
}

TEST_CASE("Eq. (14) regrouped: the trim is an exact equilibrium and perturbation_dynamics is PerturbationDynamics") {
  for (const auto& v : eq14_vehicles()) {
    INFO(v.name);
    const PerturbationDynamics<double> eq14(v.body, v.trim);
    const V3 zero = V3::Zero();
    // σ = ω = 0, no force or moment: −Ω0 × 0 − 0 × Σ0 and −Ω0 × I_M Ω0 + Ω0 × I_M Ω0 cancel exactly.
    const auto at_trim = eq14(zero, zero, zero, zero);
    CHECK(at_trim.velocity == zero);
    CHECK(at_trim.body_rate == zero);
    CHECK(eq14.body().inertia() == v.body.inertia());
    CHECK(eq14.trim().velocity == v.trim.velocity);
    CHECK(eq14.trim().body_rate == v.trim.body_rate);
    test::Random rng(141);
    for (int i = 0; i < 100; ++i) {
      const Sample s = log_uniform_sample(rng);
      const auto a = eq14(s.sigma, s.omega, s.force, s.moment);
      const auto b = perturbation_dynamics(v.body, v.trim, s.sigma, s.omega, s.force, s.moment);
      CHECK(a.velocity == b.velocity);  // one implementation: bitwise
      CHECK(a.body_rate == b.body_rate);
    }
  }
  // The same holds in float.
  const auto body = test::f16<float>();
  const auto trim = test::f16_trim<float>();
  const Vector3<float> zero = Vector3<float>::Zero();
  const auto at_trim = PerturbationDynamics<float>(body, trim)(zero, zero, zero, zero);
  CHECK(at_trim.velocity == zero);
  CHECK(at_trim.body_rate == zero);
}
