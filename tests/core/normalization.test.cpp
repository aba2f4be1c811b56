// Normalization of Sec. VII.B (Eqs. 57-58, ERRATA 10).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "nlhinf/core/normalization.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

TEST_CASE("F-16 reference scales: r_g, time r_g/U0, force m U0^2/r_g, moment m U0^2") {
  const auto body = test::f16();
  const auto n = Normalizationd::create(body, 500.0).value();
  const double rg = std::sqrt(body.inertia_norm() / 636.6);
  CHECK(n.length() == Approx(rg).epsilon(1e-9));
  CHECK(n.time() == Approx(rg / 500).epsilon(1e-9));
  CHECK(n.velocity() == 500);
  CHECK(n.rate() == Approx(500 / rg).epsilon(1e-9));
  CHECK(n.force() == Approx(636.6 * 500 * 500 / rg).epsilon(1e-9));
  CHECK(n.moment() == Approx(636.6 * 500 * 500).epsilon(1e-12));
  CHECK(n.inertia() == Approx(body.inertia_norm()).epsilon(1e-12));
  // Eq. (58) applied to the printed gains C̄σ = 0.0356, C̄ω = 0.0281.
  const auto g = n.to_physical(ControlGains<double>{0.0356, 0.0281, 1.0});
  CHECK(g.c_sigma == Approx(636.6 * 500 / rg * 0.0356).epsilon(1e-12));
  CHECK(g.c_sigma == Approx(1138.0).epsilon(1e-4));
  CHECK(g.c_omega == Approx(636.6 * 500 * rg * 0.0281).epsilon(1e-12));
  CHECK(g.c_omega == Approx(89060.7).epsilon(1e-5));
  CHECK(g.c_omega_eps == Approx(636.6 * 500 * 500).epsilon(1e-12));
  CHECK(n.gain_eta() == Approx(n.gain_omega() * n.gain_omega_eps()).epsilon(1e-15));
}

TEST_CASE("Normalized vehicle: unit mass, unit inertia norm, trim divided by the scales") {
  const auto body = test::f16();
  const auto n = Normalizationd::create(body, 500.0).value();
  const auto nb = n.normalize(body);
  CHECK(nb.mass() == 1.0);
  CHECK(nb.inertia_norm() == Approx(1.0).epsilon(1e-14));
  CHECK(nb.radius_of_gyration() == Approx(1.0).epsilon(1e-14));
  const auto nt = n.normalize(test::f16_trim());
  CHECK((nt.velocity - Vector3<double>(1, 0.04, 0.004)).norm() < 1e-15);
  CHECK((nt.body_rate - Vector3<double>::Constant(0.1 * n.length() / 500)).norm() < 1e-15);
}

TEST_CASE("Gains: normalize and to_physical are inverse (Eq. 58 both directions)") {
  const auto n = Normalizationd::create(test::lynx(), 715.0).value();
  const ControlGains<double> g{12.5, 400.0, 3.3};
  const auto back = n.to_physical(n.normalize(g));
  CHECK(back.c_sigma == Approx(g.c_sigma).epsilon(1e-15));
  CHECK(back.c_omega == Approx(g.c_omega).epsilon(1e-15));
  CHECK(back.c_omega_eps == Approx(g.c_omega_eps).epsilon(1e-15));
}

TEST_CASE("Eq. (57): the normalized equations of motion are Eq. (14) scaled, at random states") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const auto n = Normalizationd::create(body, 500.0).value();
  const auto nb = n.normalize(body);
  const auto nt = n.normalize(trim);
  test::Random rng(57);
  for (int i = 0; i < 200; ++i) {
    const Vector3<double> sb = rng.vector3<double>(0.5), wb = rng.vector3<double>(0.5);
    const Vector3<double> fb = rng.vector3<double>(1), mb = rng.vector3<double>(1);
    const auto bar = perturbation_dynamics(nb, nt, sb, wb, fb, mb);  // Eq. (57), barred
    const auto phys =
        perturbation_dynamics(body, trim, Vector3<double>(sb * n.velocity()), Vector3<double>(wb * n.rate()),
                              Vector3<double>(fb * n.force()), Vector3<double>(mb * n.moment()));
    // dσ/dt = (U0 / (r_g/U0)) dσ̄/dt̄ and dω/dt = ((U0/r_g) / (r_g/U0)) dω̄/dt̄.
    CHECK(test::relative_error(phys.velocity, (bar.velocity * n.velocity() / n.time()).eval()) < 1e-12);
    CHECK(test::relative_error(phys.body_rate, (bar.body_rate * n.rate() / n.time()).eval()) < 1e-12);
  }
}

TEST_CASE("Eq. (58) keeps the laws unit-free: u = -C x / rho_u^2 maps to u_bar = -C_bar x_bar / rho_u^2") {
  const auto n = Normalizationd::create(test::f16(), 500.0).value();
  const ControlGains<double> bar{0.9, 3.6, 4.0};
  const auto g = n.to_physical(bar);
  const Vector3<double> sigma_bar(0.1, -0.2, 0.05), omega_bar(0.01, 0.03, -0.02), eps(0.1, 0.2, -0.1);
  // Eq. (31a)/(45): force.
  CHECK(test::relative_error((-g.c_sigma * sigma_bar * n.velocity()).eval(),
                             (-bar.c_sigma * sigma_bar * n.force()).eval()) < 1e-14);
  // Eq. (31b)/(45): moment, with ε dimensionless.
  CHECK(test::relative_error((-(g.c_omega * omega_bar * n.rate() + g.c_omega_eps * eps)).eval(),
                             (-(bar.c_omega * omega_bar + bar.c_omega_eps * eps) * n.moment()).eval()) < 1e-14);
}

TEST_CASE("Reference speed must be positive and finite") {
  const auto body = test::f16();
  CHECK(Normalizationd::create(body, 0.0).status() == Status::non_positive_speed);
  CHECK(Normalizationd::create(body, -3.0).status() == Status::non_positive_speed);
  CHECK(Normalizationd::create(body, std::nan("")).status() == Status::non_finite_input);
}

TEST_CASE("Normalization refuses scales that over- or underflow: scale_not_representable") {
  const Matrix3<double> unit = Matrix3<double>::Identity();
  // A valid vehicle whose scales are fine.
  CHECK(Normalizationd::create(test::f16(), 500.0).ok());
  // m_s = 1e-308 with the F-16's inertia: r_g = sqrt(63118/1e-308) overflows.
  const auto feather = MassPropertiesd::create(1e-308, InertiaComponents<double>{9496, 55814, 63100, 0, -982, 0});
  REQUIRE(feather.ok());  // the vehicle itself is valid: mass > 0, I_M ≻ 0
  CHECK(std::isinf(feather.value().radius_of_gyration()));
  CHECK(Normalizationd::create(feather.value(), 500.0).status() == Status::scale_not_representable);
  // m_s = 1e308, I_M = I: r_g = 1e-154, so the force scale m_s U0²/r_g overflows.
  const auto lead = MassPropertiesd::create(1e308, unit);
  REQUIRE(lead.ok());
  CHECK(Normalizationd::create(lead.value(), 500.0).status() == Status::scale_not_representable);
  // A reference speed so small that the moment scale m_s U0² underflows (below the normal range).
  CHECK(Normalizationd::create(test::f16(), 1e-160).status() == Status::scale_not_representable);
  // Or so large that it overflows.
  CHECK(Normalizationd::create(test::f16(), 1e300).status() == Status::scale_not_representable);
  // The other refusals come first and keep their own statuses.
  CHECK(Normalizationd::create(feather.value(), 0.0).status() == Status::non_positive_speed);
  CHECK(Normalizationd::create(feather.value(), HUGE_VAL).status() == Status::non_finite_input);
  CHECK(std::string(describe(Status::scale_not_representable)).find("overflows") != std::string::npos);
}

TEST_CASE("Normalization with the trim: the same scales, and a normalized trim that is not finite is refused") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const auto with_trim = Normalizationd::create(body, trim, 500.0);
  const auto without = Normalizationd::create(body, 500.0);
  REQUIRE(with_trim.ok());
  REQUIRE(without.ok());
  CHECK(with_trim.value().length() == without.value().length());
  CHECK(with_trim.value().time() == without.value().time());
  CHECK(with_trim.value().force() == without.value().force());
  CHECK(with_trim.value().moment() == without.value().moment());
  // Ω̄0 = Ω0 r_g/U0: with U0 = 1e-10 ft/s every scale is representable, but a body rate of 1e300
  // rad/s becomes ≈ 1e311, which overflows.
  CHECK(Normalizationd::create(body, 1e-10).ok());
  CHECK(Normalizationd::create(body, Trimd{trim.velocity, Vector3<double>(1e300, 0, 0)}, 1e-10).status() ==
        Status::scale_not_representable);
  // Σ̄0 = Σ0/U0 overflows the same way.
  CHECK(Normalizationd::create(body, Trimd{Vector3<double>(1e300, 0, 0), Vector3<double>::Zero()}, 1e-10).status() ==
        Status::scale_not_representable);
  // A non-finite trim is a non-finite input; the vehicle's and speed's refusals come first.
  Trimd nan_trim = trim;
  nan_trim.body_rate(2) = std::nan("");
  CHECK(Normalizationd::create(body, nan_trim, 500.0).status() == Status::non_finite_input);
  CHECK(Normalizationd::create(body, nan_trim, 0.0).status() == Status::non_positive_speed);
  CHECK(Normalizationd::create(body, trim, -1.0).status() == Status::non_positive_speed);
  // The hover trim (zero) is always representable.
  CHECK(Normalizationd::create(test::lynx(), Trimd{}, 715.0).ok());
}
