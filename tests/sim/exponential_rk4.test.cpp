// exponential_rk4 (ETDRK4 on the trim linearization): exact where the paper's loop is linear,
// fourth order where it is not, stable at one step per hold on the stiff certified F-16 loop; what
// limits its accuracy over the 60-s Dryden run (the gust-by-gust terms of Eq. 56).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include <Eigen/Geometry>  // Vector3::cross, for formulas written out independently of core

#include "nlhinf/sim/exponential_rk4.hpp"
#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

using Mode1Dryden = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;

template <class Loop>
typename Loop::State zero_state(const Loop& loop) {
  return loop.trim_state();
}

/// Dryden with Eq. (56) altered, to find what limits exponential_rk4's accuracy: 1 drops the
/// gust-by-gust terms −m_s Δω × Δσ and −Δω × I_M Δω (what stays is linear in the gust), 2 also
/// takes Σ, Ω at the trim (Eq. 56 linear in the gust alone, no product with the vehicle state).
template <int variant>
struct AlteredDryden : sim::DrydenGust<double> {
  using sim::DrydenGust<double>::DrydenGust;
  [[nodiscard]] Vector6<double> disturbance(const MassProperties<double>& body, const Trim<double>& trim,
                                            const V3& velocity, const V3& body_rate, const State& xg) const noexcept {
    const Vector6<double> g = gust_velocities(xg);
    const V3 d_sigma = g.head<3>(), d_omega = g.tail<3>();
    const V3 sigma_total = variant == 1 ? velocity : trim.velocity;
    const V3 rate_total = variant == 1 ? body_rate : trim.body_rate;
    const Matrix3<double>& im = body.inertia();
    Vector6<double> d;
    d.head<3>() = body.mass() * (cross(sigma_total, d_omega) - cross(rate_total, d_sigma));
    d.tail<3>() = cross(V3(im * trim.body_rate), d_omega) - cross(rate_total, V3(im * d_omega));
    return d;
  }
};

/// The 60-s F-16 Dryden run at CVODE Adams rtol 1e-10 (atol 1e-15), computed once.
const Trajectory<Mode1Dryden>& reference_60s(const Mode1Dryden& loop) {
  static const Trajectory<Mode1Dryden> tr =
      cvode(loop, loop.trim_state(), cvode_options(sim::Method::adams, 60, 0.01, 0.01, 1e-10, 1e-15));
  return tr;
}

template <class Gust>
std::pair<double, double> etd_error_2s(const Design& d, const Gust& gust) {
  const auto loop = make_loop<Mode1>(d, gust);
  const auto x0 = zero_state(loop);
  const auto reference = cvode(loop, x0, cvode_options(sim::Method::adams, 2, 0.01, 0.01, 1e-10, 1e-15));
  const auto tr = exponential(loop, x0, etd_options(1, 2, 0.01, 0.01));
  REQUIRE(reference.report.ok());
  REQUIRE(tr.report.ok());
  return {block_error(tr, reference, 0, 3), block_error(tr, reference, 3, 3)};
}

}  // namespace

TEST_CASE("ExponentialBlock: e^M, phi-functions and the ETDRK4 weights of a scalar block match their closed forms") {
  // For L = [λ] the coefficients are the scalar formulas of Cox & Matthews (2002), Eq. (26)-(29).
  for (const double lambda : {-1200.0, -3.0, -1e-3, 0.5}) {
    const double h = 0.01, z = lambda * h;
    Matrix<double, 1, 1> l;
    l << lambda;
    const auto c = sim::ExponentialBlock<double, 1>::compute(l, h);
    const double e = std::exp(z), e2 = std::exp(z / 2);
    // The series for |x| < 1 (30 terms: remainder < 1/30!) avoids the cancellation of the closed
    // forms (which lose ~|log10 x| digits per level there); the closed forms beyond.
    const auto phi = [](int k, double x) {
      if (std::abs(x) < 1) {
        double term = 1, sum = 0, fact = 1;
        for (int i = 1; i <= k; ++i) fact *= i;
        term = 1 / fact;
        for (int j = 0; j < 30; ++j) {
          sum += term;
          term *= x / (j + k + 1);
        }
        return sum;
      }
      double p = std::exp(x), f = 1;
      for (int i = 0; i < k; ++i) {
        p = (p - 1 / f) / x;
        f *= i + 1;
      }
      return p;
    };
    INFO("lambda = " << lambda);
    const double tol = 1e-13;  // a few ulps of each O(1) (or O(h)) coefficient, from the exponential's 2.5e-17
    CHECK(c.e(0, 0) == Approx(e).epsilon(tol));
    CHECK(c.e_half(0, 0) == Approx(e2).epsilon(tol));
    CHECK(c.q(0, 0) == Approx(h / 2 * phi(1, z / 2)).epsilon(tol));
    CHECK(c.f1(0, 0) == Approx(h * (phi(1, z) - 3 * phi(2, z) + 4 * phi(3, z))).epsilon(1e-11));
    CHECK(c.f2(0, 0) == Approx(h * (phi(2, z) - 2 * phi(3, z))).epsilon(1e-11));
    CHECK(c.f3(0, 0) == Approx(h * (4 * phi(3, z) - phi(2, z))).epsilon(1e-11));
  }
}

TEST_CASE(
    "exponential_rk4: the gust filters (linear, input held) come out exact: equal to their held-input discretization") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto etd = sim::ExponentialRk4<Mode1Dryden>::create(loop, 0.01);
  REQUIRE(etd.ok());
  const auto& filter = loop.gust().filter();
  HeldNoiseSource<DrydenFilterd> source(7, 0, filter);
  auto x = zero_state(loop);
  DrydenFilterd::State xg = DrydenFilterd::State::Zero();
  double worst = 0, scale = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto n = source.next();
    x = etd.value().step(x, n);
    xg = filter.step(xg, n);
    worst = std::max(worst, (Mode1Dryden::gust_state(x) - xg).cwiseAbs().maxCoeff());
    scale = std::max(scale, xg.cwiseAbs().maxCoeff());
  }
  WARN("exponential_rk4 gust states vs the exact held-input discretization over 20 s: " << worst / scale
                                                                                        << " relative");
  CHECK(worst <= 1e-12 * scale);  // rounding of 2000 steps (each ~1e-16 relative), with margin
}

TEST_CASE(
    "exponential_rk4: one step per 0.01 s hold is stable on the stiff certified F-16 loop, where RK4 with one step is "
    "not") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto x0 = zero_state(loop);
  const auto etd = exponential(loop, x0, etd_options(1, 10, 0.01, 0.01));
  REQUIRE(etd.report.ok());
  const auto by_rk4 = rk4(loop, x0, rk4_options(1, 10, 0.01, 0.01));
  // RK4's stability interval on the negative real axis is 2.785; h ρ = 0.01 × 1.2e3 = 12.
  CHECK(!by_rk4.report.ok());
}

TEST_CASE(
    "exponential_rk4 converges to CVODE (rtol 1e-10) at fourth order as the steps per hold double (F-16, Dryden)") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto x0 = zero_state(loop);
  const auto reference = cvode(loop, x0, cvode_options(sim::Method::adams, 2, 0.01, 0.01, 1e-10, 1e-15));
  REQUIRE(reference.report.ok());
  double previous[3] = {0, 0, 0};
  for (const int k : {1, 2, 4}) {
    const auto tr = exponential(loop, x0, etd_options(k, 2, 0.01, 0.01));
    REQUIRE(tr.report.ok());
    const double error[3] = {block_error(tr, reference, 0, 3), block_error(tr, reference, 3, 3),
                             block_error(tr, reference, Mode1Dryden::quadrature_index, 4)};
    // The attitude, in the RK4 tail of a law that does not read it: RK4's weights on ETDRK4's stage
    // rates, as for the quadratures, but q's rate depends on q itself, and the mixed scheme is
    // not fourth order in it (measured error ratios 6.5 and 6.4: order ≈ 2.7); small all the same
    // (2.3e-8, 3.5e-9, 5.4e-10 relative).
    const double attitude = block_error(tr, reference, Mode1Dryden::attitude_index, 4);
    WARN("exponential_rk4, " << k << " steps per hold: relative error sigma " << error[0] << ", omega " << error[1]
                             << ", quadratures " << error[2] << ", attitude " << attitude);
    CHECK(attitude < 1e-7 / double(k * k));
    for (int b = 0; b < 3; ++b) {
      if (previous[b] > 0) {
        CHECK(previous[b] / error[b] > 12);  // 2^4 = 16 for a fourth-order method
        CHECK(previous[b] / error[b] < 24);
      }
      previous[b] = error[b];
    }
  }
}

TEST_CASE(
    "exponential_rk4, one step per hold, 60-s F-16 Dryden run: sigma within 3e-6 and the metric integrals within 3e-4 "
    "of CVODE at rtol 1e-10") {
  // The accuracy the sweep statistics get (docs/simulation.md, "Integrators"): rms h1 and the L2
  // gain are square roots of these integrals, so within half their relative error (≤ 1.5e-4),
  // two orders below the seed-to-seed scatter of a 120-s run (≈ 1 %). omega, kept tiny by the
  // stiff rate loop (|omega| ≤ 4e-4 rad/s), is the least accurate block: within 1e-3 relative.
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto x0 = zero_state(loop);
  const auto& reference = reference_60s(loop);
  REQUIRE(reference.report.ok());
  const auto tr = exponential(loop, x0, etd_options(1, 60, 0.01, 0.01));
  REQUIRE(tr.report.ok());
  const double sigma = block_error(tr, reference, 0, 3), omega = block_error(tr, reference, 3, 3);
  const double quadratures = block_error(tr, reference, Mode1Dryden::quadrature_index, 4);
  const auto& end = tr.x.back();
  const auto& end_ref = reference.x.back();
  double final_integrals = 0;
  for (int i = 0; i < 4; ++i)
    final_integrals =
        std::max(final_integrals,
                 std::abs(end(Mode1Dryden::quadrature_index + i) / end_ref(Mode1Dryden::quadrature_index + i) - 1));
  WARN("exponential_rk4, 1 step per hold, 60 s: relative error sigma "
       << sigma << ", omega " << omega << ", quadratures " << quadratures << ", integrals at 60 s " << final_integrals);
  CHECK(sigma < 3e-6);
  CHECK(omega < 1e-3);
  CHECK(quadratures < 3e-4);
  CHECK(final_integrals < 3e-4);
}

TEST_CASE(
    "exponential_rk4 in the attitude modes under disturbance from the trim: mode 2 (F-16, Dryden) and hover (Lynx, "
    "Gauss-Markov), one step per hold") {
  // The linearization is at the trim, so the method is accurate near it (gust runs from x(0) = 0);
  // far from it (Fig. 6) the remainder is large and stiff: deterministic runs use CVODE.
  const auto check = [](const auto& loop, const char* name, double sigma_bound, double omega_bound, double q_bound,
                        double quadrature_bound) {
    using Loop = std::decay_t<decltype(loop)>;
    const auto x0 = zero_state(loop);
    const auto reference = cvode(loop, x0, cvode_options(sim::Method::adams, 20, 0.01, 0.01, 1e-10, 1e-15));
    const auto tr = exponential(loop, x0, etd_options(1, 20, 0.01, 0.01));
    REQUIRE(reference.report.ok());
    REQUIRE(tr.report.ok());
    const double sigma = block_error(tr, reference, 0, 3), omega = block_error(tr, reference, 3, 3),
                 attitude = block_error(tr, reference, Loop::attitude_index, 4),
                 quadratures = block_error(tr, reference, Loop::quadrature_index, 4);
    WARN("exponential_rk4, " << name << ", 1 step per hold, 20 s from the trim: relative error sigma " << sigma
                             << ", omega " << omega << ", q " << attitude << ", quadratures " << quadratures);
    CHECK(sigma < sigma_bound);
    CHECK(omega < omega_bound);
    CHECK(attitude < q_bound);
    CHECK(quadratures < quadrature_bound);
  };
  const Design f16 = f16_design(Gains::bounds, true);
  // Bounds: the measured errors (1.4e-6, 1.0e-3, 4.4e-10, 1.1e-4) with a factor 2-3 of margin.
  check(make_loop<Mode2>(f16, f16_dryden(f16, 1750)), "mode 2 (F-16, Dryden)", 3e-6, 2e-3, 1e-9, 3e-4);
  const Design lynx = lynx_design();
  // Measured 6.3e-10, 5.7e-9, 1.1e-14, 1.6e-5: hover has no trim motion, so N is only the tiny
  // Coriolis and attitude terms (the quadratures still see the held noise through d).
  check(make_loop<Hover>(lynx, hover_gauss_markov()), "hover (Lynx, Gauss-Markov)", 2e-9, 2e-8, 1e-13, 5e-5);
}

TEST_CASE(
    "exponential_rk4_gust, the gust default, in the attitude modes from the trim: mode 2 (F-16, Dryden) and hover "
    "(Lynx, Gauss-Markov), two steps per hold, within 1e-6 of CVODE") {
  const auto check = [](const auto& loop, const char* name) {
    using Loop = std::decay_t<decltype(loop)>;
    const auto x0 = zero_state(loop);
    const auto reference = cvode(loop, x0, cvode_options(sim::Method::adams, 20, 0.01, 0.01, 1e-10, 1e-15));
    const auto tr = exponential(loop, x0, etd_options(2, 20, 0.01, 0.01, true));
    REQUIRE(reference.report.ok());
    REQUIRE(tr.report.ok());
    const double sigma = block_error(tr, reference, 0, 3), omega = block_error(tr, reference, 3, 3),
                 attitude = block_error(tr, reference, Loop::attitude_index, 4);
    WARN("exponential_rk4_gust, " << name << ", 2 steps per hold, 20 s from the trim: relative error sigma " << sigma
                                  << ", omega " << omega << ", q " << attitude);
    // The 1e-6 of the default's accuracy target itself. Measured: mode 2 σ 2.5e-8, ω 8.4e-7,
    // q 4.2e-13; hover 2.3e-10, 1.5e-9, 1.1e-14 (its gust forcing is linear in the gust state).
    CHECK(sigma < 1e-6);
    CHECK(omega < 1e-6);
    CHECK(attitude < 1e-6);
  };
  const Design f16 = f16_design(Gains::bounds, true);
  check(make_loop<Mode2>(f16, f16_dryden(f16, 1750)), "mode 2 (F-16, Dryden)");
  check(make_loop<Hover>(lynx_design(), hover_gauss_markov()), "hover (Lynx, Gauss-Markov)");
}

TEST_CASE(
    "exponential_rk4: the gust-by-gust terms of Eq. (56) make nearly all of its omega error (F-16, Dryden, 1 step per "
    "hold)") {
  // docs/dev/performance.md ("60-s run"): why one step per hold leaves omega at 7.5e-4 relative
  // error. The same run with Eq. (56) altered (AlteredDryden) against CVODE at rtol 1e-10.
  const Design d = f16_design();
  const auto dryden = f16_dryden(d, 1750);
  const auto [sigma0, omega0] = etd_error_2s(d, dryden);
  const auto [sigma1, omega1] = etd_error_2s(d, AlteredDryden<1>(dryden.filter()));
  const auto [sigma2, omega2] = etd_error_2s(d, AlteredDryden<2>(dryden.filter()));
  WARN("relative error at 1 step per hold over 2 s: Eq. (56) as printed sigma "
       << sigma0 << ", omega " << omega0 << "; without the gust-by-gust terms sigma " << sigma1 << ", omega " << omega1
       << "; linear in the gust at the trim sigma " << sigma2 << ", omega " << omega2);
  CHECK(omega0 > 1e-4);         // measured 7.5e-4
  CHECK(omega1 < omega0 / 50);  // measured 6.1e-6: 124 times smaller
  CHECK(sigma1 < sigma0 / 2);   // measured 4.6e-7 vs 1.7e-6
  CHECK(omega2 < 1e-8);         // measured 6.8e-10: exact but for the vehicle's own nonlinearity
  CHECK(sigma2 < 1e-8);
}

namespace {
/// A vehicle forced only by its gust: v' = −50 v + g², g' = −g + n (ClosedLoop's layout, no
/// attitude, no quadrature: the whole state is the linear block). N's vehicle row, g², does not
/// depend on v, so exponential_rk4_gust integrates it by its quadrature alone; closed form with n
/// held, c = g(0) − n:
///   v(t) = v0 e^{−50t} + n²(1 − e^{−50t})/50 + 2nc (e^{−t} − e^{−50t})/49 + c² (e^{−2t} − e^{−50t})/48.
struct GustForced {
  using Scalar = double;
  using State = Eigen::Matrix<double, 2, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static constexpr int size = 2;
  static constexpr int gust_index = 1;
  static constexpr int gust_size = 1;
  static constexpr int linear_size = 2;
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept {
    return State(-50 * x(0) + x(1) * x(1), -x(1) + n(0));
  }
  [[nodiscard]] State derivative_without_gust_rows(const State& x, const Noise&) const noexcept {
    return State(-50 * x(0) + x(1) * x(1), 0);
  }
  [[nodiscard]] State trim_state() const noexcept { return State::Zero(); }
  static double exact(double v0, double g0, double n, double t) {
    const double c = g0 - n, e50 = std::exp(-50 * t);
    return v0 * e50 + n * n * (1 - e50) / 50 + 2 * n * c * (std::exp(-t) - e50) / 49 +
           c * c * (std::exp(-2 * t) - e50) / 48;
  }
};
}  // namespace

TEST_CASE("phi_functions: phi_0 to phi_5 of a scalar block, and of half of it, match their closed forms") {
  // φ0 = e^z, φ_{k+1}(z) = (φ_k(z) − 1/k!)/z: exact arithmetic in the closed form for |z| ≥ 1,
  // the series below (the closed form cancels there).
  const auto phi = [](int k, double x) {
    double fact = 1;
    for (int i = 1; i <= k; ++i) fact *= i;
    if (std::abs(x) < 1) {
      double term = 1 / fact, sum = 0;
      for (int j = 0; j < 40; ++j) {
        sum += term;
        term *= x / (j + k + 1);
      }
      return sum;
    }
    double p = std::exp(x), f = 1;
    for (int i = 0; i < k; ++i) {
      p = (p - 1 / f) / x;
      f *= i + 1;
    }
    return p;
  };
  for (const double z : {-12.0, -3.0, -0.01, 0.7, 2.5}) {
    Matrix<double, 1, 1> m;
    m << z;
    const PhiFunctions<double, 1, 5> computed = phi_functions<5>(m);  // core/matrix_exponential.hpp
    REQUIRE(computed.finite);
    const auto& full = computed.at_full;
    const auto& half = computed.at_half;
    for (int k = 0; k <= 5; ++k) {
      INFO("z = " << z << ", k = " << k);
      // 1e-12 (~5e3 ulps): the reference's own recursion divides differences of O(1/k!) terms by
      // z five times; the scaling and squaring is accurate to ~1e-15 (ExponentialBlock's test).
      CHECK(full[k](0, 0) == Approx(phi(k, z)).epsilon(1e-12));
      CHECK(half[k](0, 0) == Approx(phi(k, z / 2)).epsilon(1e-12));
    }
  }
  Matrix<double, 1, 1> bad;
  bad << std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(phi_functions<5>(bad).finite);
}

TEST_CASE(
    "exponential_rk4_gust: a vehicle forced only by its gust state is integrated to the closed form, where "
    "exponential_rk4 is not") {
  const double h = 0.05, n = 0.8, g0 = -0.6, v0 = 0.3;
  const auto plain = sim::ExponentialRk4<GustForced>::create(GustForced{}, h);
  const auto gust = sim::ExponentialRk4<GustForced>::create(GustForced{}, h, true);
  REQUIRE(plain.ok());
  REQUIRE(gust.ok());
  CHECK(gust.value().rhs_per_step() == 4 + sim::ExponentialRk4<GustForced>::gust_nodes);
  CHECK(plain.value().rhs_per_step() == 4);
  GustForced::State xp(v0, g0), xg(v0, g0);
  double error_plain = 0, error_gust = 0;
  for (int k = 1; k <= 40; ++k) {  // 2 s, the noise held throughout
    xp = plain.value().step(xp, GustForced::Noise(n));
    xg = gust.value().step(xg, GustForced::Noise(n));
    const double exact = GustForced::exact(v0, g0, n, k * h);
    error_plain = std::max(error_plain, std::abs(xp(0) - exact));
    error_gust = std::max(error_gust, std::abs(xg(0) - exact));
    CHECK(xg(1) == Approx(n + (g0 - n) * std::exp(-k * h)).epsilon(1e-13));  // the gust row: exact
  }
  WARN("vehicle forced by g^2, h = 0.05 s, 2 s: max error exponential_rk4 " << error_plain << ", exponential_rk4_gust "
                                                                            << error_gust);
  // g² is a sum of e^{0}, e^{−t}, e^{−2t}: the degree-4 interpolation over h = 0.05 s leaves
  // (2h)^5/5!/4^4 ≈ 3e-10 of g², here ≤ 0.4 and filtered by 1/50: a few 1e-12.
  CHECK(error_gust < 1e-10);
  CHECK(error_gust * 100 < error_plain);
}

TEST_CASE(
    "exponential_rk4_gust, two steps per hold, 60-s F-16 Dryden run: sigma, omega and the gust states within 1e-6 "
    "of CVODE at rtol 1e-10, the metric integrals within 2e-5") {
  // The accuracy target of the 60-s run (docs/dev/performance.md): state error ≤ 1e-6 of each block's
  // own scale against CVODE Adams at rtol 1e-10 (itself within 3e-11 of rtol 1e-11 here). Measured:
  // σ 2.6e-8, ω 8.4e-7, gust 9.5e-12 (1 step per hold: 4.3e-7, 1.0e-5: exponential_rk4 has 1.7e-6,
  // 7.5e-4). The four integrals (L = 0 rows, RK4 weights on ETDRK4's stages) are less accurate,
  // 7.5e-6 (rms h1 3.8e-6), and move by < 4 % when Simpson's weights, stage a or b, or the final
  // state replace them: the stage values at h/2 limit it, not the weights (rk4_hold, 18 substeps:
  // 1e-8). Bound 2e-5: the measured value with a factor 2.6.
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto x0 = zero_state(loop);
  const auto& reference = reference_60s(loop);
  REQUIRE(reference.report.ok());
  for (const int k : {1, 2}) {
    const auto tr = exponential(loop, x0, etd_options(k, 60, 0.01, 0.01, true));
    REQUIRE(tr.report.ok());
    const double sigma = block_error(tr, reference, 0, 3), omega = block_error(tr, reference, 3, 3);
    const double quadratures = block_error(tr, reference, Mode1Dryden::quadrature_index, 4);
    const double gust = block_error(tr, reference, Mode1Dryden::gust_index, Mode1Dryden::gust_size);
    WARN("exponential_rk4_gust, " << k << " steps per hold, 60 s: relative error sigma " << sigma << ", omega " << omega
                                  << ", gust " << gust << ", quadratures " << quadratures);
    if (k == 2) {
      CHECK(sigma < 1e-6);
      CHECK(omega < 1e-6);
      CHECK(gust < 1e-6);
      CHECK(quadratures < 2e-5);
    } else {
      CHECK(omega < 3e-5);  // measured 1.0e-5: 50 times better than exponential_rk4's 5.2e-4 (test above)
    }
  }
}

TEST_CASE(
    "exponential_rk4: for a law that does not read q the linear block is sigma, omega and the gust (Eq. 15 with the "
    "law, Eq. 54, the linear part of Eq. 56), the attitude is integrated in the RK4 tail") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  using Etd = sim::ExponentialRk4<Mode1Dryden>;
  STATIC_REQUIRE(Etd::linear_size == 14);  // σ, ω, the 8 Dryden states; q (14-17) and the integrals after
  STATIC_REQUIRE(Etd::Jacobian::RowsAtCompileTime == 14);
  const auto etd = Etd::create(loop, 0.01);
  REQUIRE(etd.ok());
  const Etd::Jacobian& l = etd.value().jacobian();
  // The vehicle block: ∂/∂[σ; ω] of the mode's own closed loop Eq. (16) with u = u(x), d = 0, by
  // central differences of mode.dynamics (not of the loop), step 1e-4 (it is quadratic in x).
  const auto& mode = loop.mode();
  const auto closed = [&](const Vector6<double>& x) {
    return mode.dynamics(x, mode.control(x), Vector6<double>::Zero());
  };
  Matrix6<double> a;
  for (int j = 0; j < 6; ++j) {
    Vector6<double> xp = Vector6<double>::Zero(), xm = Vector6<double>::Zero();
    xp(j) = 1e-4;
    xm(j) = -1e-4;
    a.col(j) = (closed(xp) - closed(xm)) / 2e-4;
  }
  CHECK((l.topLeftCorner<6, 6>() - a).cwiseAbs().maxCoeff() <= 1e-6 * a.cwiseAbs().maxCoeff());
  // The gust block is the filter's A; the gust does not see the vehicle; the vehicle sees the gust.
  const auto& filter = loop.gust().filter();
  CHECK((l.bottomRightCorner<8, 8>() - filter.a()).cwiseAbs().maxCoeff() <= 1e-6 * filter.a().cwiseAbs().maxCoeff());
  CHECK(l.bottomLeftCorner<8, 6>().isZero(0));
  CHECK_FALSE(l.topRightCorner<6, 8>().isZero(0));
  // The attitude in the tail: from the trim with ω = 0 (no gust noise), Ω = Ω0 and the tail's RK4
  // on Eq. (34) leaves (h|Ω0|)^5/120 ≈ 1e-16 per step: q(t) = q0 exp(Ω0 t/2).
  const Quaternion<double> q0 = quaternion_from_euler(Euler321<double>{1.0, -0.4, -2.5});
  auto x = initial(loop, V3::Zero(), V3::Zero(), q0);
  const Mode1Dryden::Noise n = Mode1Dryden::Noise::Zero();
  double worst = 0;
  for (int k = 1; k <= 2000; ++k) {
    x = etd.value().step(x, n);
    const double angle = d.trim.body_rate.norm() * 0.01 * k / 2;
    const V3 axis = d.trim.body_rate.normalized();
    Quaternion<double> exact;
    exact(0) = q0(0) * std::cos(angle) - std::sin(angle) * q0.tail<3>().dot(axis);
    exact.tail<3>() = q0(0) * std::sin(angle) * axis + std::cos(angle) * q0.tail<3>() +
                      std::sin(angle) * V3(q0.tail<3>()).cross(axis);
    worst = std::max(worst, (Mode1Dryden::attitude(x) - exact).norm());
  }
  WARN("exponential_rk4, mode 1 at the trim, 20 s: max |q - q0 exp(Omega0 t/2)| " << worst);
  CHECK(worst < 1e-12);
  CHECK(x.head<14>().isZero(0));  // the linear block stays at the trim exactly
}

TEST_CASE(
    "simulate: options.method picks its stepper (each method gives that stepper's trajectory bit for bit), invalid "
    "options are refused as a setup failure") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto x0 = initial(loop, V3(5, -2, 1), V3(0.01, 0, -0.01));
  for (const sim::Method m : sim::methods) {
    INFO(sim::name_of(m));
    sim::SimulationOptions o = cvode_options(m, 0.5, 0.01, 0.01, 1e-8, 1e-10);
    o.substeps = sim::is_exponential(m) ? 2 : 18;
    const auto by_simulate = simulate(loop, x0, o, 3);
    const auto direct = sim::is_exponential(m)       ? exponential(loop, x0, o, 3)
                        : m == sim::Method::rk4_hold ? rk4(loop, x0, o, 3)
                                                     : cvode(loop, x0, o, 3);
    REQUIRE(by_simulate.report.ok());
    REQUIRE(direct.report.ok());
    CHECK(by_simulate.t == direct.t);
    CHECK(by_simulate.x == direct.x);
    CHECK(by_simulate.report.statistics.steps == direct.report.statistics.steps);
    CHECK(by_simulate.report.statistics.segments == 50);
    CHECK(sim::method_named(sim::name_of(m)) == m);
  }
  CHECK_FALSE(sim::method_named("rk4").has_value());
  sim::SimulationOptions bad = cvode_options(sim::Method::rk4_hold, 0.5, 0.01, 0.01, 1e-8, 1e-10);
  bad.substeps = 0;
  auto x = x0;
  bool sink_called = false;
  const auto r = sim::simulate(
      loop, x, bad, [] { return Mode1Dryden::Noise::Zero().eval(); },
      [&](double, const Mode1Dryden::State&) { sink_called = true; });
  CHECK(r.status == sim::IntegrationStatus::setup_failure);
  CHECK(r.message.find("sim::validate") != std::string::npos);
  CHECK_FALSE(sink_called);
  CHECK(x == x0);
}
