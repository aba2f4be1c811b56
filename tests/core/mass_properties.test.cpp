// Mass properties: validation (ill-conditioned vs not positive definite), the inertia sign convention
// (ERRATA 9) and the F-16's mirrored product of inertia (ERRATA 25), ‖I_M‖ (ERRATA 8), r_g.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/detail/symmetric.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

TEST_CASE("F-16 inertia norm is the spectral norm 63118 slug ft^2 as printed (ERRATA 8)") {
  const auto body = test::f16();
  CHECK(std::abs(body.inertia_norm() - 63118.0) <= 0.5);
  CHECK(body.inertia_norm() == Approx(63117.98).margin(0.01));
  // The Frobenius norm would give 84 787, contradicting the paper's printed value.
  CHECK(body.inertia().norm() == Approx(84787.47).margin(0.01));
  // Independent closed form: y decouples (Ixy = Iyz = 0), so the eigenvalues are Iyy and those of
  // [[Ixx, 982], [982, Izz]]: (Ixx + Izz)/2 ± sqrt(((Izz − Ixx)/2)² + 982²).
  const double largest_xz = (9496.0 + 63100.0) / 2 + std::sqrt(std::pow((63100.0 - 9496.0) / 2, 2) + 982.0 * 982.0);
  CHECK(body.inertia_norm() == Approx(std::max(largest_xz, 55814.0)).epsilon(1e-14));
}

TEST_CASE("Products of inertia enter I_M with a minus sign (ERRATA 9): F-16 I_M[0][2] = +982") {
  const auto body = test::f16();
  CHECK(body.inertia()(0, 2) == 982.0);
  CHECK(body.inertia()(2, 0) == 982.0);
  CHECK(body.inertia()(0, 0) == 9496.0);
  CHECK(body.inertia()(1, 1) == 55814.0);
  CHECK(body.inertia()(2, 2) == 63100.0);
  CHECK(body.inertia()(0, 1) == 0.0);
  const Matrix3<double> m = inertia_matrix(InertiaComponents<double>{1, 2, 3, 0.1, 0.2, 0.3});
  CHECK(m(0, 1) == -0.1);
  CHECK(m(1, 2) == -0.3);
  CHECK(m(2, 0) == -0.2);
}

TEST_CASE("Radius of gyration r_g = sqrt(|I_M| / m_s)") {
  const auto body = test::f16();
  CHECK(body.radius_of_gyration() == Approx(std::sqrt(63117.983743 / 636.6)).epsilon(1e-9));
  CHECK(body.radius_of_gyration() == Approx(9.9573).epsilon(1e-4));
  // Lynx: ‖I_M‖ is I_yy (the x-z block's eigenvalues are smaller).
  CHECK(test::lynx().inertia_norm() == Approx(10256.42).epsilon(1e-12));
}

TEST_CASE("Inverse inertia is the inverse of I_M") {
  const auto body = test::f16();
  CHECK((body.inertia() * body.inertia_inverse() - Matrix3<double>::Identity()).norm() < 1e-14);
}

TEST_CASE("Invalid mass properties are refused with a status, never UB") {
  const InertiaComponents<double> ok{9496, 55814, 63100, 0, -982, 0};
  CHECK(MassPropertiesd::create(636.6, ok).ok());
  CHECK(MassPropertiesd::create(0.0, ok).status() == Status::non_positive_mass);
  CHECK(MassPropertiesd::create(-1.0, ok).status() == Status::non_positive_mass);
  CHECK(MassPropertiesd::create(std::nan(""), ok).status() == Status::non_finite_input);
  CHECK(MassPropertiesd::create(HUGE_VAL, ok).status() == Status::non_finite_input);
  InertiaComponents<double> nan_inertia = ok;
  nan_inertia.yy = std::nan("");
  CHECK(MassPropertiesd::create(636.6, nan_inertia).status() == Status::non_finite_input);
  // Indefinite: a product of inertia larger than the moments it couples.
  CHECK(MassPropertiesd::create(1.0, InertiaComponents<double>{1, 1, 1, 2, 0, 0}).status() ==
        Status::inertia_not_positive_definite);
  // Negative moment.
  CHECK(MassPropertiesd::create(1.0, InertiaComponents<double>{-1, 1, 1, 0, 0, 0}).status() ==
        Status::inertia_not_positive_definite);
  // Singular (a point mass on a line): I_M⁻¹ would not exist.
  CHECK(MassPropertiesd::create(1.0, InertiaComponents<double>{0, 1, 1, 0, 0, 0}).status() ==
        Status::inertia_not_positive_definite);
  // Non-symmetric full matrix.
  Matrix3<double> asym = Matrix3<double>::Identity();
  asym(0, 1) = 0.5;
  CHECK(MassPropertiesd::create(1.0, asym).status() == Status::inertia_not_symmetric);
  // A failed result holds no vehicle: it is false and tells why.
  const auto bad = MassPropertiesd::create(-1.0, ok);
  CHECK(!bad);
  CHECK_FALSE(bad.ok());
  CHECK(bad.status() == Status::non_positive_mass);
}

TEMPLATE_TEST_CASE("Mass properties in float and double agree", "", float, double) {
  const auto body = test::f16<TestType>();
  CHECK(double(body.inertia_norm()) == Approx(63117.983743).epsilon(1e-6));
  CHECK(double(body.radius_of_gyration()) == Approx(9.957338).epsilon(1e-6));
}

TEST_CASE("MassProperties: positive definite but ill-conditioned is inertia_ill_conditioned, not positive definite") {
  using Limits = std::numeric_limits<double>;
  CHECK(MassPropertiesd::conditioning_limit() == 16 * Limits::epsilon());
  CHECK(MassPropertiesf::conditioning_limit() == 16 * std::numeric_limits<float>::epsilon());
  // diag(1, 1, r): the Jacobi eigenvalues of a diagonal matrix are its entries, exactly, so the
  // threshold λmin > 16 ε λmax is tested at the ulp.
  const auto with_smallest = [](double r) {
    Matrix3<double> m = Matrix3<double>::Identity();
    m(2, 2) = r;
    return MassPropertiesd::create(1.0, m).status();
  };
  const double limit = MassPropertiesd::conditioning_limit();
  CHECK(with_smallest(2 * limit) == Status::ok);
  CHECK(with_smallest(limit * (1 + 4 * Limits::epsilon())) == Status::ok);
  CHECK(with_smallest(limit) == Status::inertia_ill_conditioned);  // λmin must exceed the limit
  CHECK(with_smallest(0.5 * limit) == Status::inertia_ill_conditioned);
  CHECK(with_smallest(Limits::denorm_min()) == Status::inertia_ill_conditioned);  // positive, tiny
  CHECK(with_smallest(0.0) == Status::inertia_not_positive_definite);             // singular
  CHECK(with_smallest(-Limits::denorm_min()) == Status::inertia_not_positive_definite);
  CHECK(with_smallest(-1.0) == Status::inertia_not_positive_definite);
  // A coupled case: [[1, 1 − δ], [1 − δ, 1]] has eigenvalues 2 − δ and δ. δ = 1e-15 (ratio 5e-16,
  // below 16 ε = 3.6e-15) is refused as ill-conditioned; δ = 1e-3 is accepted.
  for (const double delta : {1e-15, 1e-3}) {
    Matrix3<double> m = Matrix3<double>::Identity();
    m(0, 1) = m(1, 0) = 1 - delta;
    CHECK(MassPropertiesd::create(1.0, m).status() == (delta < 1e-9 ? Status::inertia_ill_conditioned : Status::ok));
  }
  // The thresholds scale with the inertia: the same shapes 1e6 times larger, same statuses.
  CHECK(MassPropertiesd::create(1.0, InertiaComponents<double>{1e6, 1e6, 1e6 * 0.5 * limit, 0, 0, 0}).status() ==
        Status::inertia_ill_conditioned);
  CHECK(MassPropertiesd::create(1.0, InertiaComponents<double>{1e6, 1e6, 1e6 * 2 * limit, 0, 0, 0}).ok());
  // float: its own ε.
  CHECK(MassPropertiesf::create(1.0f, InertiaComponents<float>{1, 1, 1e-6f, 0, 0, 0}).status() ==
        Status::inertia_ill_conditioned);
  CHECK(MassPropertiesf::create(1.0f, InertiaComponents<float>{1, 1, 1e-5f, 0, 0, 0}).ok());
  CHECK(std::string(describe(Status::inertia_ill_conditioned)) != describe(Status::inertia_not_positive_definite));
}

TEST_CASE(
    "ERRATA 25: the paper's F-16 (Ixz = -982) is the mirror image of the Stevens & Lewis / JSBSim F-16 in the x-z "
    "product") {
  // As printed (Sec. VII.C, Eq. 13): I_M[0][2] = −Ixz = +982.
  const auto paper = MassPropertiesd::create(636.6, InertiaComponents<double>{9496, 55814, 63100, 0, -982, 0});
  // Stevens & Lewis' Jxz = +982 = ∫xz dm, entering I_M as −982 (JSBSim's f16.xml likewise).
  const auto mirror = MassPropertiesd::create(636.6, InertiaComponents<double>{9496, 55814, 63100, 0, 982, 0});
  REQUIRE(paper.ok());
  REQUIRE(mirror.ok());
  const Matrix3<double>& ip = paper.value().inertia();
  const Matrix3<double>& im = mirror.value().inertia();
  CHECK(ip(0, 2) == 982.0);
  CHECK(ip(2, 0) == 982.0);
  CHECK(im(0, 2) == -982.0);
  CHECK(im(2, 0) == -982.0);
  CHECK(test::f16().inertia() == ip);  // the suite's F-16 is the paper's
  // I_M transforms as R I_M Rᵀ under a change of axes R. Reversing z (R = diag(1, 1, −1)) or x
  // (diag(−1, 1, 1)) flips the sign of the x–z product: either maps one vehicle onto the other
  // (Ixy = Iyz = 0, so the other products they would flip are zero). Reversing y — the
  // reflection in the x–z plane — leaves Ixz unchanged: the two are not mirror images in that plane.
  const Matrix3<double> reverse_z = Vector3<double>(1, 1, -1).asDiagonal();
  const Matrix3<double> reverse_x = Vector3<double>(-1, 1, 1).asDiagonal();
  const Matrix3<double> reverse_y = Vector3<double>(1, -1, 1).asDiagonal();
  CHECK(reverse_z * ip * reverse_z.transpose() == im);  // sign changes only: exact
  CHECK(reverse_x * ip * reverse_x.transpose() == im);
  CHECK(reverse_y * ip * reverse_y.transpose() == ip);
  // Same spectrum (a similarity), so the same ‖I_M‖ (ERRATA 8), r_g and condition.
  const Vector3<double> ep = detail::symmetric_eigenvalues(ip), em = detail::symmetric_eigenvalues(im);
  CHECK((ep - em).cwiseAbs().maxCoeff() <= 1e-15 * ep.maxCoeff());
  CHECK(paper.value().inertia_norm() == Approx(mirror.value().inertia_norm()).epsilon(1e-15));
  CHECK(paper.value().inertia_norm() == Approx(63117.98).margin(0.01));
  CHECK(paper.value().radius_of_gyration() == Approx(mirror.value().radius_of_gyration()).epsilon(1e-15));
  // The inverse inertia is mirrored the same way.
  CHECK((reverse_z * paper.value().inertia_inverse() * reverse_z - mirror.value().inertia_inverse()).norm() <=
        1e-15 * mirror.value().inertia_inverse().norm());
  // The analytic bounds read only m_s and ‖I_M‖ (Eqs. 30a, 30b, 43, 49, 53): identical for both.
  const auto w = test::paper_weights();
  const auto trim = test::f16_trim();
  const double cs = 1.1 * VelocityBodyRateModed::c_sigma_bound(paper.value(), w);
  CHECK(VelocityBodyRateModed::c_sigma_bound(paper.value(), w) ==
        VelocityBodyRateModed::c_sigma_bound(mirror.value(), w));
  CHECK(VelocityBodyRateModed::c_omega_bound(paper.value(), trim, w, cs) ==
        Approx(VelocityBodyRateModed::c_omega_bound(mirror.value(), trim, w, cs)).epsilon(1e-15));
  const Trimd level{trim.velocity, Vector3<double>::Zero()};
  const auto ga = scaled_gain_bounds<VelocityAttitudeModed>(paper.value(), level, w, 1.1);
  const auto gb = scaled_gain_bounds<VelocityAttitudeModed>(mirror.value(), level, w, 1.1);
  for (int i = 0; i < 3; ++i) CHECK(ga[i] == Approx(gb[i]).epsilon(1e-15));
  // And the certificates barely move (docs/errata.md, ERRATA 25): the normalized velocity +
  // body-rate mode at 1.1 × its bounds, λ̄max = −0.0096332 (paper) and −0.0096345 (mirror); at the
  // printed gains (0.0356, 0.0281) +0.267425 and +0.267427 (both +0.2674 to four digits).
  const auto lambda_max = [&](const MassPropertiesd& body, const ControlGainsd* gains) {
    const auto n = Normalizationd::create(body, 500.0).value();
    const auto nb = n.normalize(body);
    const auto nt = n.normalize(trim);
    const ControlGainsd g = gains ? *gains : scaled_gain_bounds<VelocityBodyRateModed>(nb, nt, w, 1.1);
    return VelocityBodyRateModed::create(nb, nt, w, g).value().certificate().lambda_max;
  };
  const ControlGainsd printed{0.0356, 0.0281, 0};
  CHECK(lambda_max(paper.value(), nullptr) == Approx(-0.0096332).margin(5e-8));
  CHECK(lambda_max(mirror.value(), nullptr) == Approx(-0.0096345).margin(5e-8));
  CHECK(lambda_max(paper.value(), &printed) == Approx(0.26742).margin(5e-6));
  CHECK(lambda_max(mirror.value(), &printed) == Approx(0.26743).margin(5e-6));
  // But the dynamics is mirrored, not the same: from rest, a pure roll moment makes the paper's
  // F-16 yaw one way and the mirror the other (I_M⁻¹ is mirrored: dΩ/dt of the mirror = R dΩ/dt).
  const Vector3<double> zero = Vector3<double>::Zero(), roll_moment(1e4, 0, 0);
  const auto dp = total_dynamics(paper.value(), zero, zero, zero, roll_moment);
  const auto dm = total_dynamics(mirror.value(), zero, zero, zero, roll_moment);
  CHECK(dp.body_rate(2) * dm.body_rate(2) < 0);
  CHECK((reverse_z * dp.body_rate - dm.body_rate).norm() <= 1e-15 * dm.body_rate.norm());
}
