// OpenLoopMode (control/open_loop.hpp): u = 0, the vehicle of Eq. (14) left to itself, scored by
// h1 of Eq. (21).
#include <catch2/catch.hpp>

#include <cmath>

#include "nlhinf/control/open_loop.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using Mode = OpenLoopModed;

namespace {
// Eq. (14) as printed, with S of Eq. (7) as a matrix.
Vector6<double> printed_eq14(const MassPropertiesd& body, const Trimd& trim, const Vector6<double>& x,
                             const Vector6<double>& force_moment) {
  const V3 s = x.head<3>(), w = x.tail<3>();
  const Matrix3<double> sw = cross_product_matrix(w), s0 = cross_product_matrix(trim.body_rate);
  const Matrix3<double>& im = body.inertia();
  Vector6<double> dx;
  dx.head<3>() = -sw * s - s0 * s - sw * trim.velocity + force_moment.head<3>() / body.mass();
  dx.tail<3>() =
      body.inertia_inverse() * (-sw * im * w - sw * im * trim.body_rate - s0 * im * w + force_moment.tail<3>());
  return dx;
}
}  // namespace

TEST_CASE("OpenLoopMode: control 0, lyapunov NaN, performance Eq. (21) with the weights, drift Eq. (14)") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  DesignWeightsd w = test::paper_weights();
  w.rho_sigma = 0.3;  // distinct weights: each must multiply its own term
  w.rho_omega = 2.5;
  const Mode mode = Mode::create(body, trim, w).value();  // no gains
  test::Random rng(21);
  for (int i = 0; i < 1000; ++i) {
    Vector6<double> x;
    x << rng.vector3<double>(500) * rng.log_uniform(-4, 0), rng.vector3<double>(3) * rng.log_uniform(-4, 0);
    const V3 s = x.head<3>(), omega = x.tail<3>();
    CHECK(mode.control(x) == Vector6<double>::Zero());
    CHECK(std::isnan(mode.lyapunov(x)));
    // Eq. (21): h1ᵀh1 = ½ρσ m_s σᵀσ + ½ρω ωᵀI_M ω, all kinetic.
    const double h1_squared = 0.5 * 0.3 * body.mass() * s.squaredNorm() + 0.5 * 2.5 * omega.dot(body.inertia() * omega);
    CHECK(mode.performance(x).kinetic == Approx(h1_squared).epsilon(1e-14));
    CHECK(mode.performance(x).attitude == 0);
    CHECK(mode.performance(x).h1() == Approx(std::sqrt(h1_squared)).epsilon(1e-14));
    // Eq. (14), printed form; the rounding reference is that of the gyroscopic terms (the
    // library evaluates Eq. 14 regrouped: tests/core/rigid_body.test.cpp).
    const Vector6<double> f = printed_eq14(body, trim, x, Vector6<double>::Zero());
    const double rate = (trim.body_rate + omega).norm();
    const double scale =
        rate * (trim.velocity.norm() + s.norm()) + body.inertia_inverse().norm() * body.inertia().norm() * rate * rate;
    CHECK((mode.drift(x) - f).norm() <= 1e-14 * scale);
    const Vector6<double> u = rng.vector<double, 6>(1e5), d = rng.vector<double, 6>(1e5);
    const Vector6<double> forced = printed_eq14(body, trim, x, Vector6<double>(u + d));
    CHECK((mode.dynamics(x, u, d) - forced).norm() <= 1e-14 * (scale + forced.norm()));
  }
  CHECK(mode.input_matrix() == VelocityBodyRateModed::create(body, trim, w, {1, 1, 0}).value().input_matrix());
}

TEST_CASE("OpenLoopMode: the vehicle every closed loop is compared with (same drift as mode 1, no command)") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const auto w = test::paper_weights();
  const Mode open = Mode::create(body, trim, w).value();
  const auto closed =
      VelocityBodyRateModed::create(body, trim, w, scaled_gain_bounds<VelocityBodyRateModed>(body, trim, w, 1.1))
          .value();
  test::Random rng(14);
  for (int i = 0; i < 200; ++i) {
    const Vector6<double> x =
        rng.vector<double, 6>(1).cwiseProduct((Vector6<double>() << 500, 500, 500, 3, 3, 3).finished());
    CHECK(open.drift(x) == closed.drift(x));
    CHECK(open.dynamics(x, closed.control(x), Vector6<double>::Zero()) ==
          closed.dynamics(x, closed.control(x), Vector6<double>::Zero()));
    CHECK(open.performance(x).squared() == closed.performance(x).squared());
  }
}

TEST_CASE("OpenLoopMode: create() reads only the trim and rho_sigma, rho_omega") {
  const auto body = test::f16();
  DesignWeightsd w = test::paper_weights();
  w.gamma = 0.5;  // γ < ρu: no H∞ problem, but the open loop has none to solve
  w.rho_eta = -1;
  w.rho_u = std::nan("");
  CHECK(Mode::create(body, test::f16_trim(), w).ok());
  CHECK(Mode::create(body, test::f16_trim(), w, ControlGainsd{std::nan(""), -1, 0}).ok());  // gains not read
  w.rho_sigma = 0;
  CHECK(Mode::create(body, test::f16_trim(), w).status() == Status::non_positive_weight);
  w.rho_sigma = 1;
  w.rho_omega = HUGE_VAL;
  CHECK(Mode::create(body, test::f16_trim(), w).status() == Status::non_finite_input);
  w.rho_omega = 1;
  Trimd t = test::f16_trim();
  t.body_rate(0) = std::nan("");
  CHECK(Mode::create(body, t, w).status() == Status::non_finite_input);
  CHECK(Mode::create(test::lynx(), Trimd{}, w).ok());  // any trim, hover included
}
