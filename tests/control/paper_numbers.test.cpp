// Every number of the paper's Sec. VII this suite can recompute, pinned: the analytic bounds that
// do follow from the equations (docs/errata.md, ERRATA 21) and the Sec. VII.D values that do not.
#include <catch2/catch.hpp>

#include <cmath>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;

namespace {
// True when x rounds to `printed` at the printed number of significant digits.
bool matches_significant_digits(double x, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - (digits - 1));
  return std::abs(x - printed) <= 0.5 * unit;
}
struct F16 {
  MassPropertiesd body = test::f16();
  Trim<double> trim = test::f16_trim();
  Trim<double> trim_attitude{V3(500, 20, 2), V3::Zero()};
  DesignWeightsd w = test::paper_weights();
  Normalizationd n = Normalizationd::create(body, 500.0).value();
  MassPropertiesd nb = n.normalize(body);
};
}  // namespace

TEST_CASE("ERRATA table: F-16 Eq. (30a) bound 0.8165 normalized, 20.601 slug/s physical") {
  const F16 f;
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_sigma_bound(f.nb, f.w), 0.8165, 4));
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_sigma_bound(f.body, f.w), 20.601, 5));
}

TEST_CASE("ERRATA table: F-16 Eq. (30b) bound 3.3101 at 1.1 x C_sigma bound, 1.569 as C_sigma -> infinity") {
  const F16 f;
  const auto nt = f.n.normalize(f.trim);
  const double cs = 1.1 * VelocityBodyRateModed::c_sigma_bound(f.nb, f.w);
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_omega_bound(f.nb, nt, f.w, cs), 3.3101, 5));
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_omega_bound(f.nb, nt, f.w, 1e12), 1.569, 4));
  const double cs_phys = 1.1 * VelocityBodyRateModed::c_sigma_bound(f.body, f.w);
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_omega_bound(f.body, f.trim, f.w, cs_phys), 1.0342e6, 5));
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_omega_bound(f.body, f.trim, f.w, 1e15), 4.396e5, 4));
}

TEST_CASE("ERRATA table: F-16 attitude mode Eq. (43a) 3.6276 and corrected Eq. (43c) 5.0435 / 1.0196e6") {
  const F16 f;
  const double ce = VelocityAttitudeModed::c_omega_eps_bound(f.w);
  CHECK(matches_significant_digits(ce, 3.6276, 5));
  const auto nt = f.n.normalize(f.trim_attitude);
  const double cs = 1.1 * VelocityAttitudeModed::c_sigma_bound(f.nb, f.w);
  CHECK(matches_significant_digits(VelocityAttitudeModed::c_omega_bound(f.nb, nt, f.w, cs, ce), 5.0435, 5));
  const double cs_phys = 1.1 * VelocityAttitudeModed::c_sigma_bound(f.body, f.w);
  CHECK(matches_significant_digits(VelocityAttitudeModed::c_omega_bound(f.body, f.trim_attitude, f.w, cs_phys, ce),
                                   1.0196e6, 5));
}

TEST_CASE("ERRATA table: Lynx hover Eq. (53) 0.8165 / 14.038 and corrected Eq. (49) 3.8958 / 394.54") {
  const auto lynx = test::lynx();
  const auto w = test::paper_weights();
  // Any reference speed: the normalized bounds do not depend on it (m̄ = 1, ‖Ī_M‖ = 1).
  const auto nl = Normalizationd::create(lynx, 715.0).value().normalize(lynx);
  const double ce = HoverAttitudeLoop<double>::c_omega_eps_bound(w);
  CHECK(matches_significant_digits(HoverVelocityLoop<double>::c_sigma_bound(nl, w), 0.8165, 4));
  CHECK(matches_significant_digits(HoverVelocityLoop<double>::c_sigma_bound(lynx, w), 14.038, 5));
  CHECK(matches_significant_digits(HoverAttitudeLoop<double>::c_omega_bound(nl, w, ce), 3.8958, 5));
  CHECK(matches_significant_digits(HoverAttitudeLoop<double>::c_omega_bound(lynx, w, ce), 394.54, 5));
}

TEST_CASE("Paper inconsistency, Sec. VII.D: J reproduces (0.0454, 0.0437) but lambda_max(M) is +0.2674, not -11.78") {
  const F16 f;
  const auto nt = f.n.normalize(f.trim);
  // J = sqrt(C̄σ² + C̄ω²) of the printed gains does reproduce both printed values...
  CHECK(matches_significant_digits(std::hypot(0.0356, 0.0281), 0.0454, 3));
  CHECK(matches_significant_digits(std::hypot(0.0379, 0.0217), 0.0437, 3));
  // ...but the literal normalized M of Eq. (28) at those gains is positive definite in part:
  const auto mode = VelocityBodyRateModed::create(f.nb, nt, f.w, {0.0356, 0.0281, 0}).value();
  const double lmax_bar = mode.certificate().lambda_max;
  CHECK(matches_significant_digits(lmax_bar, 0.2674, 4));
  CHECK(lmax_bar > 0);  // the paper prints −11.78
  // because C̄σ = 0.0356 is far below Eq. (30a)'s 0.8165, M11 > 0:
  CHECK(mode.schur_test().lambda_max_leading > 0);
  // The minimum-energy point (0.0379, 0.0217) is not negative definite either.
  const auto min_energy = VelocityBodyRateModed::create(f.nb, nt, f.w, {0.0379, 0.0217, 0}).value();
  CHECK(min_energy.certificate().lambda_max > 0);
  // In physical units, through Eq. (58), the printed gains give λmax = +1.07e7.
  const auto g = f.n.to_physical(ControlGains<double>{0.0356, 0.0281, 0});
  const auto phys = VelocityBodyRateModed::create(f.body, f.trim, f.w, g).value();
  CHECK(matches_significant_digits(phys.certificate().lambda_max, 1.07e7, 3));
  // And Eq. (30b) in physical units needs Cω > 4.4e5 ft·lb·s however large Cσ is.
  CHECK(matches_significant_digits(VelocityBodyRateModed::c_omega_bound(f.body, f.trim, f.w, 1e15), 4.4e5, 2));
  CHECK(g.c_omega < 4.4e5);
}
