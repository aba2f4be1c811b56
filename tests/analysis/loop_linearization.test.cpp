// The closed loop linearized at the trim for the margins (analysis/loop_linearization.hpp): the
// law's K against its closed form (Eqs. 31, 45), A + B K against central differences of the
// nonlinear closed loop the simulation integrates (sim::ClosedLoop), and the actuators' transfer.
#include <catch2/catch.hpp>

#include <complex>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <nlhinf/analysis/loop_linearization.hpp>
#include <nlhinf/control/hover.hpp>
#include <nlhinf/control/velocity_attitude.hpp>
#include <nlhinf/control/velocity_body_rate.hpp>
#include <nlhinf/sim/closed_loop.hpp>

#include "support/test_support.hpp"

using namespace nlhinf;
using nlhinf::analysis::linearize_loop;
using nlhinf::analysis::LinearLoop;

namespace {

using Dense = Eigen::MatrixXd;

Dense dense(const analysis::LoopStateMatrix<double>& m) { return Dense(m); }

/// q(ε) = [√(1 − |ε|²), ε], the chart of the linearization.
Quaternion<double> chart(const Vector3<double>& e) {
  Quaternion<double> q;
  q(0) = std::sqrt(1 - e.squaredNorm());
  q.tail<3>() = e;
  return q;
}

/// ∂f/∂[σ, ω(, ε)] of the simulation's closed loop (no gust) at the trim, by central differences in
/// the linearization's coordinates, rows σ̇, ω̇ (, ε̇). Step 1e-5: the loop is smooth (cubic at most),
/// truncation O(1e-10 |f'''|), rounding O(1e-11 |f| / 1e-5).
template <class Mode>
Dense closed_loop_jacobian(const Mode& mode, const MassProperties<double>& plant) {
  constexpr bool attitude = ModeProperties<Mode>::has_attitude;
  constexpr int n = attitude ? 9 : 6;
  using Loop = sim::ClosedLoop<Mode, sim::NoGust<double>>;
  const auto normalization = Normalizationd::create(mode.body(), mode.trim(), mode.trim().velocity.norm() + 1).value();
  const Loop loop = Loop(mode, normalization, sim::NoGust<double>()).with_plant(plant);
  const auto f = [&](const Eigen::Matrix<double, n, 1>& z) {
    Deviation<double> d;
    d.sigma = z.template head<3>();
    d.omega = z.template segment<3>(3);
    if constexpr (attitude) d.attitude = chart(z.template tail<3>());
    const typename Loop::State dx = loop.derivative(loop.initial_state(d), typename Loop::Noise());
    Eigen::Matrix<double, n, 1> out;
    out.template head<6>() = dx.template head<6>();
    if constexpr (attitude) out.template tail<3>() = dx.template segment<3>(Loop::attitude_index + 1);
    return out;
  };
  Dense j(n, n);
  const double h = 1e-5;
  for (int c = 0; c < n; ++c) {
    Eigen::Matrix<double, n, 1> p = Eigen::Matrix<double, n, 1>::Zero(), m = p;
    p(c) = h;
    m(c) = -h;
    j.col(c) = (f(p) - f(m)) / (2 * h);
  }
  return j;
}

double relative(const Dense& a, const Dense& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST_CASE("loop linearization: K of mode 1 is Eq. (31), -(1/rho_u^2) diag(C_sigma I, C_omega I)") {
  DesignWeightsd w = test::paper_weights();
  w.rho_u = 1.5;
  const auto mode = VelocityBodyRateModed::create(test::f16(), test::f16_trim(), w, {200, 3000, 0}).value();
  const LinearLoop<double> loop = linearize_loop(mode, Plantd::of(mode.body()));
  REQUIRE(loop.states() == 6);
  Dense k = Dense::Zero(6, 6);
  k.topLeftCorner(3, 3).diagonal().setConstant(-200 / (1.5 * 1.5));
  k.bottomRightCorner(3, 3).diagonal().setConstant(-3000 / (1.5 * 1.5));
  // Central differences of a linear law: exact but for rounding of u(±h)/2h, 1e-16 |K| h / h.
  CHECK(relative(Dense(loop.k), k) < 1e-12);
  CHECK(loop.delay == 0);
  // The σ, ω rows are Eq. (15).
  const Linearizationd lin = linearize(mode.body(), mode.trim());
  CHECK(Dense(loop.a) == Dense(lin.a));
  CHECK(Dense(loop.b) == Dense(lin.b2));
}

TEST_CASE("loop linearization: K of mode 2 is Eq. (45) in sigma, omega, eps and the eps rows are Eq. (34)") {
  const Trimd trim{Vector3<double>(500, 20, 2), Vector3<double>::Zero()};  // the mode needs Ω0 = 0
  const auto mode = VelocityAttitudeModed::create(test::f16(), trim, test::paper_weights(), {300, 4000, 900}).value();
  const LinearLoop<double> loop = linearize_loop(mode, Plantd::of(mode.body()));
  REQUIRE(loop.states() == 9);
  Dense k = Dense::Zero(6, 9);
  k.block(0, 0, 3, 3).diagonal().setConstant(-300);
  k.block(3, 3, 3, 3).diagonal().setConstant(-4000);
  k.block(3, 6, 3, 3).diagonal().setConstant(-900);
  // u(ε) is linear in ε, but q(ε) is not: η = √(1 − |ε|²) enters only at second order, so the
  // central difference is exact up to rounding and O(h²) = 1e-12 terms.
  CHECK(relative(Dense(loop.k), k) < 1e-9);
  // ε̇ = ½ (η Ω + ε × Ω) at Ω0 = 0: ∂ε̇/∂ω = ½ I, ∂ε̇/∂ε = 0.
  CHECK(relative(Dense(loop.a.block(6, 3, 3, 3)), 0.5 * Dense::Identity(3, 3)) < 1e-9);
  CHECK(Dense(loop.a.block(6, 6, 3, 3)).norm() < 1e-9);
}

TEST_CASE(
    "loop linearization: A + B K is the Jacobian of the simulated closed loop, also for a plant that is not the "
    "model") {
  const MassProperties<double> heavy =
      MassPropertiesd::create(1.2 * 636.6, InertiaComponentsd{9000, 60000, 61000, 0, -900, 0}).value();
  // Central differences at h = 1e-5 of a smooth loop against an exact linearization: 1e-7 relative.
  SECTION("mode 1 at the paper's trim (Omega0 != 0)") {
    const auto mode =
        VelocityBodyRateModed::create(test::f16(), test::f16_trim(), test::paper_weights(), {200, 3000, 0}).value();
    for (const MassProperties<double>& plant : {mode.body(), heavy}) {
      const LinearLoop<double> loop = linearize_loop(mode, Plantd::of(plant));
      const Dense acl = dense(loop.a) + Dense(loop.b) * Dense(loop.k);
      CHECK(relative(acl, closed_loop_jacobian(mode, plant)) < 1e-7);
    }
  }
  SECTION("mode 2 (attitude feedback): the eps coordinates of q") {
    const Trimd trim{Vector3<double>(500, 20, 2), Vector3<double>::Zero()};
    const auto mode = VelocityAttitudeModed::create(test::f16(), trim, test::paper_weights(), {300, 4000, 900}).value();
    const LinearLoop<double> loop = linearize_loop(mode, Plantd::of(heavy));
    const Dense acl = dense(loop.a) + Dense(loop.b) * Dense(loop.k);
    CHECK(relative(acl, closed_loop_jacobian(mode, heavy)) < 1e-7);
  }
  SECTION("hover (attitude feedback at Sigma0 = Omega0 = 0)") {
    const auto mode = HoverModed::create(test::lynx(), Trimd{}, test::paper_weights(), {50, 800, 300}).value();
    const LinearLoop<double> loop = linearize_loop(mode, Plantd::of(mode.body()));
    REQUIRE(loop.states() == 9);
    const Dense acl = dense(loop.a) + Dense(loop.b) * Dense(loop.k);
    CHECK(relative(acl, closed_loop_jacobian(mode, mode.body())) < 1e-7);
  }
}

TEST_CASE(
    "loop linearization: each actuator's applied force follows its command by 1/(tau s + 1) or w^2/(s^2 + 2 zeta w s + "
    "w^2)") {
  const auto mode =
      VelocityBodyRateModed::create(test::f16(), test::f16_trim(), test::paper_weights(), {200, 3000, 0}).value();
  Plantd plant = Plantd::of(mode.body());
  plant.actuators.time_constant << 0.05, 0, 0.02, 0, 0, 0;
  plant.actuators.natural_frequency << 0, 0, 0, 40, 0, 0;
  plant.actuators.damping << 0, 0, 0, 0.6, 0, 0;
  plant.delay = 0.015;
  const LinearLoop<double> loop = linearize_loop(mode, plant);
  REQUIRE(loop.states() == 6 + 1 + 1 + 2);
  CHECK(loop.delay == 0.015);
  CHECK(Dense(loop.k).rightCols(4).isZero(0));  // the law reads σ and ω only
  // Plant transfer from v to [σ̇; ω̇]'s forcing: (jωI − A)⁻¹ B, compared with the rigid body's
  // (jωI − A_rb)⁻¹ B_rb times the actuators' diagonal transfer.
  const Linearizationd lin = linearize(plant.body, mode.trim());
  for (const double w : {0.3, 7.0, 55.0}) {
    const std::complex<double> s(0, w);
    const Eigen::MatrixXcd full = (s * Eigen::MatrixXcd::Identity(10, 10) - dense(loop.a).cast<std::complex<double>>())
                                      .lu()
                                      .solve(Dense(loop.b).cast<std::complex<double>>())
                                      .topRows(6);
    Eigen::VectorXcd actuator = Eigen::VectorXcd::Ones(6);
    actuator(0) = 1.0 / (0.05 * s + 1.0);
    actuator(2) = 1.0 / (0.02 * s + 1.0);
    actuator(3) = 1600.0 / (s * s + 2 * 0.6 * 40 * s + 1600.0);
    const Eigen::MatrixXcd rigid = (s * Eigen::MatrixXcd::Identity(6, 6) - lin.a.cast<std::complex<double>>())
                                       .lu()
                                       .solve(lin.b2.cast<std::complex<double>>()) *
                                   actuator.asDiagonal();
    CHECK((full - rigid).norm() < 1e-12 * rigid.norm());
  }
}

TEST_CASE(
    "loop linearization: a badly scaled loop (hover gains, 10-microsecond actuators) is balanced before its poles and "
    "margins") {
  // Physical units: K up to 6e8 ft*lbf per unit eps, B up to 1e5 /s (1/tau). Unbalanced, the QR
  // iteration read this stable loop as unstable (+4.6e4 /s) and the grid missed its crossovers.
  const auto mode = HoverModed::create(test::lynx(), Trimd{}, test::paper_weights(),
                                       {60993.09598905561, 5366018.666110074, 592690665.9716278})
                        .value();
  for (const double tau : {1e-5, 1e-4}) {
    CAPTURE(tau);
    Plantd plant = Plantd::of(mode.body());
    plant.actuators.time_constant.setConstant(tau);
    const LinearLoop<double> loop = linearize_loop(mode, plant);
    const Dense acl = dense(loop.a) + Dense(loop.b) * Dense(loop.k);
    const Eigen::VectorXcd poles = Eigen::EigenSolver<Dense>(acl).eigenvalues();
    const double reference = poles.real().maxCoeff();  // −56.2 /s: the slow velocity loop
    // The slowest pole is 1e-3 of the fastest (1e5 /s): an absolute 1e-9 · 1e5 is 1e-6 relative.
    CHECK(analysis::spectral_abscissa(loop) == Approx(reference).epsilon(1e-6));
    CHECK(analysis::closed_loop_stable(loop));
    // The pitch loop still crosses over near its ideal-actuator crossover (526 rad/s), a lag of
    // tau moving it by less than 1 % (ω_c τ ≤ 0.05).
    const analysis::LoopMargins<double> m = analysis::channel_margins(loop, 4);
    CHECK(m.crossover_rad_s == Approx(526.06).epsilon(1e-2));
    CHECK(m.phase_margin_deg > 80);
    // Balancing is exact (powers of two) and leaves the loop transfer unchanged.
    const LinearLoop<double> b = analysis::balanced(loop);
    CHECK(analysis::balanced(b).a == b.a);           // balanced already: unchanged
    CHECK((Dense(b.a) - Dense(loop.a)).norm() > 0);  // but not the physical coordinates
    // |L_m| = 1 at the crossover found (the refinement is 1e-10 in ω; |L_m| varies like 1/ω there).
    CHECK(std::abs(analysis::channel_response(b, 4, m.crossover_rad_s)) == Approx(1.0).epsilon(1e-8));
  }
}
