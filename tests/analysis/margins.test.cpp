// Stability margins (include/nlhinf/analysis/margins.hpp), each against an independent closed form
// or an eigenvalue test of the closed loop. Tolerances: the crossings and peaks are refined to
// 1e-10 relative in ω (MarginOptions::tolerance), so a margin read at a refined crossing is off by
// about |d margin / d log ω| × 1e-10; 1e-8 relative leaves two orders of magnitude for that and the
// rounding of the LU / eigenvalue solvers, while any real error (a wrong sign, a missed crossing,
// a wrong wrap) is off by far more. Peaks (disk margins) are refined by golden section, whose value
// error is second order in the location error: 1e-9 relative.
//
// The program is built with the no-heap detector of tests/proofs (EIGEN_RUNTIME_NO_MALLOC and
// counting operator new/delete): the detector's header must come before any Eigen header.
#include "proofs/no_heap_catch.hpp"

#include <nlhinf/analysis/margins.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <random>

namespace {

using namespace nlhinf::analysis;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using Loop = LinearLoop<double>;
using C = std::complex<double>;

constexpr double pi = 3.14159265358979323846;
constexpr double deg = 180.0 / pi;
constexpr double inf = std::numeric_limits<double>::infinity();

double db(double g) { return 20.0 * std::log10(g); }

Loop empty_loop(int n) {
  Loop loop;
  loop.a.setZero(n, n);
  loop.b.setZero(n, loop_channels);
  loop.k.setZero(loop_channels, n);
  return loop;
}

// L(s) = k/(s + a) in channel `ch`, state `o`: ẋ = −a x + v, u = −k x.
void first_order(Loop& loop, int o, int ch, double k, double a) {
  loop.a(o, o) = -a;
  loop.b(o, ch) = 1;
  loop.k(ch, o) = -k;
}
// L(s) = ωn²/(s (s + 2ζωn)): ẋ1 = −2ζωn x1 + v, ẋ2 = x1, u = −ωn² x2.
void second_order(Loop& loop, int o, int ch, double wn, double zeta) {
  loop.a(o, o) = -2 * zeta * wn;
  loop.a(o + 1, o) = 1;
  loop.b(o, ch) = 1;
  loop.k(ch, o + 1) = -wn * wn;
}
// L(s) = k/(s + 1)³: three lags in a chain.
void third_order(Loop& loop, int o, int ch, double k) {
  for (int i = 0; i < 3; ++i) loop.a(o + i, o + i) = -1;
  loop.a(o + 1, o) = 1;
  loop.a(o + 2, o + 1) = 1;
  loop.b(o, ch) = 1;
  loop.k(ch, o + 2) = -k;
}
// L(s) = k (s + 1)/(s (s − 1)) = k (−1/s + 2/(s − 1)): open-loop unstable, an integrator.
void unstable_integrator(Loop& loop, int o, int ch, double k) {
  loop.a(o + 1, o + 1) = 1;
  loop.b(o, ch) = 1;
  loop.b(o + 1, ch) = 1;
  loop.k(ch, o) = k;
  loop.k(ch, o + 1) = -2 * k;
}
// Doyle's spinning body: L = C (sI − A)⁻¹ in channels 0, 1, A = [0 a; −a 0], C = [1 a; −a 1].
Loop spinning_body(double a) {
  Loop loop = empty_loop(2);
  loop.a(0, 1) = a;
  loop.a(1, 0) = -a;
  loop.b(0, 0) = loop.b(1, 1) = 1;
  loop.k(0, 0) = -1;
  loop.k(0, 1) = -a;
  loop.k(1, 0) = a;
  loop.k(1, 1) = -1;
  return loop;
}

// The loop with channel `ch`'s command scaled by g (v = G u): closed-loop matrix A + B G K.
double abscissa_with_gain(Loop loop, int ch, double g) {
  loop.k.row(ch) *= g;
  return spectral_abscissa(loop);
}

// The second-order loop's closed forms (x = ω/ωn at the crossover).
struct SecondOrder {
  double wn, zeta;
  [[nodiscard]] double x() const { return std::sqrt(std::sqrt(1 + 4 * std::pow(zeta, 4)) - 2 * zeta * zeta); }
  [[nodiscard]] double crossover() const { return wn * x(); }
  [[nodiscard]] double phase_margin_rad() const { return std::atan(2 * zeta / x()); }
  [[nodiscard]] double alpha() const { return 2 * zeta / std::sqrt(1 + zeta * zeta); }  // peak at ω = ωn
};

// 1/sup |1 - L| / (2 |1 + L|) of L = k/(s+1)^3 by brute force on a dense grid of the closed form
// (step 1e-4 rad/s over 0 ... 10 rad/s, around a smooth peak: value error < 1e-7 relative).
double third_order_alpha(double k) {
  double sup = 0.5;
  for (int i = 0; i <= 100000; ++i) {
    const double w = 1e-4 * i;
    const C l = k / std::pow(C(1, w), 3);
    sup = std::max(sup, std::abs(1.0 - l) / (2 * std::abs(1.0 + l)));
  }
  return 1 / sup;
}

}  // namespace

TEST_CASE("margins: frequency_response equals -K (jwI - A)^-1 B e^(-jw delay) by a dense LU", "[analysis][margins]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr int n = 9;
  Loop loop = empty_loop(n);
  Eigen::Matrix<double, n, n> a;
  Eigen::Matrix<double, n, 6> b;
  Eigen::Matrix<double, 6, n> k;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = u(rng) - (i == j ? 2.0 : 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 6; ++j) {
      b(i, j) = u(rng);
      k(j, i) = u(rng);
    }
  loop.a = a;
  loop.b = b;
  loop.k = k;
  loop.delay = 0.3;
  for (const double w : {0.0, 0.01, 0.7, 3.0, 40.0}) {
    Eigen::Matrix<C, n, n> m = C(0, w) * Eigen::Matrix<C, n, n>::Identity() - a.cast<C>();
    const Eigen::Matrix<C, 6, 6> expected =
        -(k.cast<C>() * m.partialPivLu().solve(b.cast<C>())) * std::polar(1.0, -w * loop.delay);
    const LoopResponse<double> l = frequency_response(loop, w);
    INFO("omega = " << w);
    CHECK((l - expected).norm() <= 1e-12 * expected.norm());  // two LUs of a well-conditioned 9x9
    // S by the closed-loop resolvent equals (I + L)^-1, and the loop-at-a-time loop is the Schur
    // complement l_ii - l_ir (I + L_rr)^-1 l_ri (here with Eigen's LU on the permuted 6x6).
    const Eigen::Matrix<C, 6, 6> s = (Eigen::Matrix<C, 6, 6>::Identity() + expected).inverse();
    CHECK((sensitivity(loop, w) - s).norm() <= 1e-12 * s.norm());
    for (int i = 0; i < 6; ++i) {
      Eigen::Matrix<C, 5, 5> rr;
      Eigen::Matrix<C, 5, 1> ri;
      Eigen::Matrix<C, 1, 5> ir;
      for (int p = 0, r = 0; p < 6; ++p) {
        if (p == i) continue;
        for (int q = 0, c = 0; q < 6; ++q) {
          if (q == i) continue;
          rr(r, c++) = (p == q ? 1.0 : 0.0) + expected(p, q);
        }
        ri(r) = expected(p, i);
        ir(r) = expected(i, p);
        ++r;
      }
      const C schur = expected(i, i) - (ir * rr.partialPivLu().solve(ri))(0);
      CHECK(std::abs(channel_response(loop, i, w) - schur) <= 1e-11 * (1 + std::abs(schur)));
      CHECK(std::abs(1.0 / (1.0 + schur) - s(i, i)) <= 1e-12);
    }
  }
  // Closed form of the third-order loop, k/(jw + 1)^3.
  Loop third = empty_loop(3);
  third_order(third, 0, 2, 5.0);
  for (const double w : {0.1, 1.0, std::sqrt(3.0), 10.0}) {
    const C expected = 5.0 / std::pow(C(1, w), 3);
    CHECK(std::abs(frequency_response(third, w)(2, 2) - expected) <= 1e-14 * std::abs(expected));
    CHECK(std::abs(frequency_response(third, w)(0, 2)) == 0.0);  // the other channels stay open-loop zero
  }
  // An integrator at w = 0: jwI - A is singular, reported as NaN rather than a huge number.
  Loop integrator = empty_loop(2);
  second_order(integrator, 0, 0, 1.0, 0.5);
  CHECK(std::isnan(frequency_response(integrator, 0.0)(0, 0).real()));
}

TEST_CASE("margins: the eigenvalue solver matches Eigen's on random real and complex matrices", "[analysis][margins]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (const int n : {1, 2, 5, 17, 32}) {
    Loop loop = empty_loop(n);
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = g(rng);
    loop.a = a;  // K = 0: A + B K = A
    const Eigen::VectorXcd expected = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
    double abscissa = -inf;
    for (int i = 0; i < n; ++i) abscissa = std::max(abscissa, expected(i).real());
    INFO("n = " << n);
    CHECK_THAT(spectral_abscissa(loop), WithinAbs(abscissa, 1e-10));  // backward stable: ~n eps ||A||
  }
  for (int trial = 0; trial < 20; ++trial) {
    LoopResponse<double> m;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) m(i, j) = C(g(rng), g(rng));
    if (trial % 4 == 0) m.row(trial % 6).setZero();  // zero eigenvalues, as a channel without feedback gives
    const Eigen::Matrix<C, 6, 1> expected = Eigen::ComplexEigenSolver<Eigen::Matrix<C, 6, 6>>(m, false).eigenvalues();
    const Eigen::Matrix<C, 6, 1> mine = detail::channel_eigenvalues(m);
    for (int i = 0; i < 6; ++i) {
      double nearest = inf;
      for (int j = 0; j < 6; ++j) nearest = std::min(nearest, std::abs(mine(j) - expected(i)));
      CHECK(nearest <= 1e-11);
    }
  }
}

TEST_CASE("margins: first-order loop k/(s+a) against its closed forms", "[analysis][margins]") {
  const double k = 4, a = 1;
  Loop loop = empty_loop(1);
  first_order(loop, 0, 0, k, a);
  const LoopMargins<double> m = channel_margins(loop, 0);
  const double wc = std::sqrt(k * k - a * a);  // |L| = k / sqrt(w^2 + a^2) = 1
  const double pm = pi - std::atan(wc / a);    // 180 deg + angle L, angle L = -atan(w/a)
  CHECK_THAT(m.crossover_rad_s, WithinRel(wc, 1e-8));
  CHECK_THAT(m.phase_margin_deg, WithinRel(pm * deg, 1e-8));
  CHECK(m.gain_margin_db == inf);       // the phase never reaches -180 deg
  CHECK(m.gain_margin_low_db == -inf);  // L(0) = k/a > 0: no DC crossing
  CHECK_THAT(m.delay_margin_s, WithinRel(pm / wc, 1e-8));
  // |S - 1/2|^2 = (w^2 + (a - k)^2) / (4 (w^2 + (a + k)^2)) increases to 1/4: the sup is the limit
  // w -> infinity, alpha = 2 exactly (disk gain margin infinite, disk phase margin 90 deg).
  CHECK_THAT(m.disk_alpha, WithinAbs(2.0, 1e-15));
  CHECK(m.disk_peak_rad_s == inf);
  CHECK(m.disk_gain_margin_db == inf);
  CHECK_THAT(m.disk_phase_margin_deg, WithinRel(90.0, 1e-14));
  CHECK(m.disk_phase_margin_deg <= m.phase_margin_deg);
  CHECK_THAT(spectral_abscissa(loop), WithinRel(-(a + k), 1e-14));
  // The other channels have no loop: no crossover anywhere.
  const LoopMargins<double> open = channel_margins(loop, 3);
  CHECK(open.phase_margin_deg == inf);
  CHECK(std::isnan(open.crossover_rad_s));
  CHECK(open.delay_margin_s == inf);
  CHECK(open.gain_margin_db == inf);
  CHECK(open.gain_margin_low_db == -inf);
  CHECK_THAT(open.disk_alpha, WithinAbs(2.0, 1e-15));  // S = 1: |S - 1/2| = 1/2
}

TEST_CASE("margins: second-order loop wn^2/(s(s+2 zeta wn)) against its closed forms", "[analysis][margins]") {
  for (const double zeta : {0.1, 0.3, 0.7, 1.5}) {
    const SecondOrder f{2.5, zeta};
    Loop loop = empty_loop(2);
    second_order(loop, 0, 4, f.wn, f.zeta);
    const LoopMargins<double> m = channel_margins(loop, 4);
    INFO("zeta = " << zeta);
    CHECK_THAT(m.crossover_rad_s, WithinRel(f.crossover(), 1e-8));
    CHECK_THAT(m.phase_margin_deg, WithinRel(f.phase_margin_rad() * deg, 1e-8));
    CHECK(m.gain_margin_db == inf);  // the phase tends to -180 deg without reaching it
    CHECK(m.gain_margin_low_db == -inf);
    CHECK_THAT(m.delay_margin_s, WithinRel(f.phase_margin_rad() / f.crossover(), 1e-8));
    // |S - 1/2|^2 = (1 + 4x^2/((1 - x^2)^2 + 4 zeta^2 x^2))/4, largest at x = 1:
    // sup = sqrt(1 + 1/zeta^2)/2, alpha = 2 zeta / sqrt(1 + zeta^2), at w = wn.
    CHECK_THAT(m.disk_alpha, WithinRel(f.alpha(), 1e-9));
    CHECK_THAT(m.disk_peak_rad_s, WithinRel(f.wn, 1e-5));  // a flat peak: location to ~sqrt(eps)
    const double alpha = f.alpha();
    CHECK_THAT(m.disk_gain_margin_db, WithinRel(db((2 + alpha) / (2 - alpha)), 1e-9));
    CHECK_THAT(m.disk_phase_margin_deg, WithinRel(2 * std::atan(alpha / 2) * deg, 1e-9));
    CHECK(m.disk_phase_margin_deg <= m.phase_margin_deg);  // the disk is inside the classical margins
    CHECK(m.disk_alpha <= 2.0);
    // Loop-at-a-time in a decoupled loop is the channel's own loop; the all-channel margins of a
    // one-channel loop are its own.
    const LoopMargins<double> all = all_channel_margins(loop);
    CHECK_THAT(all.disk_alpha, WithinRel(f.alpha(), 1e-9));
    CHECK_THAT(all.disk_alpha_upper, WithinRel(f.alpha(), 1e-9));
    CHECK_THAT(all.delay_margin_s, WithinRel(m.delay_margin_s, 1e-8));
    CHECK(std::isnan(all.phase_margin_deg));
    CHECK(std::isnan(all.gain_margin_db));
  }
}

TEST_CASE("margins: third-order loop k/(s+1)^3 has GM = 8/k at sqrt(3), confirmed by the closed-loop eigenvalues",
          "[analysis][margins]") {
  const double k = 4;
  Loop loop = empty_loop(3);
  third_order(loop, 0, 1, k);
  const LoopMargins<double> m = channel_margins(loop, 1);
  const double wc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1);  // (1 + w^2)^(3/2) = k
  const double pm = pi - 3 * std::atan(wc);
  CHECK_THAT(m.crossover_rad_s, WithinRel(wc, 1e-8));
  CHECK_THAT(m.phase_margin_deg, WithinRel(pm * deg, 1e-8));
  CHECK_THAT(m.gain_margin_db, WithinRel(db(8 / k), 1e-8));  // -3 atan(sqrt 3) = -180 deg, |L| = k/8
  CHECK(m.gain_margin_low_db == -inf);
  CHECK_THAT(m.delay_margin_s, WithinRel(pm / wc, 1e-8));
  // Independent: A + B G K crosses the imaginary axis exactly at the gain factor 8/k (at +-j sqrt 3).
  const double g = 8 / k;
  CHECK(abscissa_with_gain(loop, 1, g * (1 - 1e-6)) < 0);
  CHECK(abscissa_with_gain(loop, 1, g * (1 + 1e-6)) > 0);
  CHECK_THAT(abscissa_with_gain(loop, 1, g), WithinAbs(0.0, 1e-12));
  CHECK(abscissa_with_gain(loop, 1, 1.0) < 0);
  // Disk margin against a brute-force sup of |S - 1/2| on a dense grid of the closed form.
  const double alpha = third_order_alpha(k);
  CHECK_THAT(m.disk_alpha, WithinRel(alpha, 1e-7));
  CHECK(m.disk_alpha <= alpha);  // the library's sup is refined, the brute force's is not
  CHECK(m.disk_gain_margin_db <= m.gain_margin_db);
  CHECK(m.disk_phase_margin_deg <= m.phase_margin_deg);
}

TEST_CASE("margins: open-loop unstable loops have a lower gain margin, at DC and at a finite frequency",
          "[analysis][margins]") {
  SECTION("k/(s-1): the phase crossover is at w = 0, reducing the gain below 1/k destabilizes") {
    const double k = 2;
    Loop loop = empty_loop(1);
    first_order(loop, 0, 0, k, -1.0);
    const LoopMargins<double> m = channel_margins(loop, 0);
    CHECK_THAT(m.gain_margin_low_db, WithinRel(db(1 / k), 1e-12));  // L(0) = -k exactly
    CHECK(m.gain_margin_db == inf);
    const double wc = std::sqrt(k * k - 1);  // |L| = k / sqrt(1 + w^2)
    CHECK_THAT(m.crossover_rad_s, WithinRel(wc, 1e-8));
    const double pm = std::atan(wc);  // angle L = atan(w) - pi
    CHECK_THAT(m.phase_margin_deg, WithinRel(pm * deg, 1e-8));
    CHECK_THAT(m.delay_margin_s, WithinRel(pm / wc, 1e-8));
    CHECK(abscissa_with_gain(loop, 0, (1 / k) * (1 + 1e-6)) < 0);  // 1 - g k < 0
    CHECK(abscissa_with_gain(loop, 0, (1 / k) * (1 - 1e-6)) > 0);
    CHECK(closed_loop_stable(loop));
  }
  SECTION("k(s+1)/(s(s-1)): the phase crossover at w = 1 where L = -k") {
    const double k = 3;
    Loop loop = empty_loop(2);
    unstable_integrator(loop, 0, 5, k);
    const LoopMargins<double> m = channel_margins(loop, 5);
    // Closed loop s^2 + (g k - 1) s + g k: stable iff g k > 1, poles +-j at g = 1/k.
    CHECK_THAT(m.gain_margin_low_db, WithinRel(db(1 / k), 1e-8));
    CHECK(m.gain_margin_db == inf);
    CHECK(abscissa_with_gain(loop, 5, (1 / k) * (1 + 1e-6)) < 0);
    CHECK(abscissa_with_gain(loop, 5, (1 / k) * (1 - 1e-6)) > 0);
    // |L| = k/w: w_c = k; angle L = 2 atan(w) - 270 deg.
    CHECK_THAT(m.crossover_rad_s, WithinRel(k, 1e-8));
    const double pm = 2 * std::atan(k) - pi / 2;
    CHECK_THAT(m.phase_margin_deg, WithinRel(pm * deg, 1e-8));
    CHECK_THAT(m.delay_margin_s, WithinRel(pm / k, 1e-8));
    CHECK(m.disk_gain_margin_db <= -m.gain_margin_low_db);  // the disk's gain range is symmetric in dB
    CHECK(m.disk_phase_margin_deg <= m.phase_margin_deg);
    CHECK(closed_loop_stable(loop));
  }
}

TEST_CASE("margins: the delay margin is exact - stable at 0.99 of it, unstable at 1.01, and it shrinks by the delay",
          "[analysis][margins]") {
  const double k = 4, a = 1;
  Loop loop = empty_loop(1);
  first_order(loop, 0, 0, k, a);
  const double wc = std::sqrt(k * k - a * a);
  const double margin = (pi - std::atan(wc / a)) / wc;
  const DelayMargin<double> dm = all_channel_delay_margin(loop);
  CHECK_THAT(dm.seconds, WithinRel(margin, 1e-8));
  CHECK_THAT(dm.crossing_rad_s, WithinRel(wc, 1e-8));
  CHECK_THAT(std::abs(frequency_response(loop, dm.crossing_rad_s)(0, 0)), WithinRel(1.0, 1e-9));
  // At the margin, 1 + L(jw) e^(-jw tau) = 0 at the crossing: a closed-loop pole on the axis.
  loop.delay = dm.seconds;
  CHECK(std::abs(1.0 + frequency_response(loop, dm.crossing_rad_s)(0, 0)) <= 1e-8);
  loop.delay = 0.99 * margin;
  const LoopStability<double> stable = closed_loop_stability(loop);
  CHECK(stable.stable);
  CHECK_THAT(stable.delay_free_delay_margin_s, WithinRel(margin, 1e-8));
  loop.delay = 1.01 * margin;
  CHECK_FALSE(closed_loop_stable(loop));
  // With a delay tau in the loop the crossover does not move and its phase drops by w_c tau: the
  // remaining margin is margin - tau, and a finite gain margin appears.
  loop.delay = 0.5 * margin;
  const LoopMargins<double> m = channel_margins(loop, 0);
  CHECK_THAT(m.crossover_rad_s, WithinRel(wc, 1e-8));
  CHECK_THAT(m.delay_margin_s, WithinRel(0.5 * margin, 1e-8));
  CHECK_THAT(m.phase_margin_deg, WithinRel((pi - std::atan(wc / a) - wc * loop.delay) * deg, 1e-8));
  REQUIRE(m.gain_margin_db < inf);
  // Independent: the factor g = 10^(GM/20) puts 1 + g L(jw) through zero at the phase crossover
  // atan(w/a) + w tau = pi (solved here by bisection on the closed form).
  double lo = wc, hi = 100;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::atan(mid / a) + mid * loop.delay < pi ? lo : hi) = mid;
  }
  const double wp = 0.5 * (lo + hi);
  CHECK_THAT(m.gain_margin_db, WithinRel(db(std::sqrt(wp * wp + a * a) / k), 1e-8));
  CHECK(m.disk_alpha < 2.0);  // the delay brings the peak of |S - 1/2| above 1/2
  CHECK(m.disk_gain_margin_db <= m.gain_margin_db);
  CHECK(m.disk_phase_margin_deg <= m.phase_margin_deg);
  SECTION("the same for the second-order loop") {
    const SecondOrder f{1.2, 0.4};
    Loop second = empty_loop(2);
    second_order(second, 0, 3, f.wn, f.zeta);
    const double second_margin = f.phase_margin_rad() / f.crossover();
    second.delay = 0.99 * second_margin;
    CHECK(closed_loop_stable(second));
    second.delay = 1.01 * second_margin;
    CHECK_FALSE(closed_loop_stable(second));
  }
}

TEST_CASE("margins: a decoupled loop - all-channel disk and delay margins are the smallest channel's",
          "[analysis][margins]") {
  Loop loop = empty_loop(11);
  first_order(loop, 0, 0, 4.0, 1.0);
  second_order(loop, 1, 1, 2.0, 0.3);
  third_order(loop, 3, 2, 4.0);
  second_order(loop, 6, 3, 0.5, 0.8);
  first_order(loop, 8, 4, 30.0, 2.0);
  second_order(loop, 9, 5, 9.0, 0.45);
  // Each channel is its own SISO loop (the Schur complement of a diagonal L is l_ii): its closed forms.
  const double wc0 = std::sqrt(15.0), wc4 = std::sqrt(30.0 * 30.0 - 4.0), wc2 = std::sqrt(std::pow(4.0, 2.0 / 3.0) - 1);
  const SecondOrder f1{2.0, 0.3}, f3{0.5, 0.8}, f5{9.0, 0.45};
  const double expected_alpha[6] = {2.0, f1.alpha(), third_order_alpha(4.0), f3.alpha(), 2.0, f5.alpha()};
  const double expected_delay[6] = {(pi - std::atan(wc0)) / wc0,     f1.phase_margin_rad() / f1.crossover(),
                                    (pi - 3 * std::atan(wc2)) / wc2, f3.phase_margin_rad() / f3.crossover(),
                                    (pi - std::atan(wc4 / 2)) / wc4, f5.phase_margin_rad() / f5.crossover()};
  double alpha = inf, delay = inf, expected_min_alpha = inf, expected_min_delay = inf;
  for (int i = 0; i < loop_channels; ++i) {
    const LoopMargins<double> m = channel_margins(loop, i);
    INFO("channel " << i);
    CHECK_THAT(m.disk_alpha, WithinRel(expected_alpha[i], 1e-7));  // the third order's brute force: 1e-7
    CHECK_THAT(m.delay_margin_s, WithinRel(expected_delay[i], 1e-8));
    alpha = std::min(alpha, m.disk_alpha);
    delay = std::min(delay, m.delay_margin_s);
    expected_min_alpha = std::min(expected_min_alpha, expected_alpha[i]);
    expected_min_delay = std::min(expected_min_delay, expected_delay[i]);
  }
  CHECK_THAT(alpha, WithinRel(expected_min_alpha, 1e-7));
  CHECK_THAT(delay, WithinRel(expected_min_delay, 1e-8));
  const LoopMargins<double> all = all_channel_margins(loop);
  CHECK_THAT(all.disk_alpha, WithinRel(alpha, 1e-9));  // M diagonal: mu = max |m_ii| exactly
  CHECK_THAT(all.disk_alpha_upper, WithinRel(alpha, 1e-9));
  CHECK_THAT(all.delay_margin_s, WithinRel(delay, 1e-8));
  CHECK(closed_loop_stable(loop));
  SECTION("six identical channels: the SISO margins") {
    const SecondOrder f{2.0, 0.3};
    Loop same = empty_loop(12);
    for (int i = 0; i < loop_channels; ++i) second_order(same, 2 * i, i, f.wn, f.zeta);
    const LoopMargins<double> m = all_channel_margins(same);
    CHECK_THAT(m.disk_alpha, WithinRel(f.alpha(), 1e-9));
    CHECK_THAT(m.delay_margin_s, WithinRel(f.phase_margin_rad() / f.crossover(), 1e-8));
    CHECK_THAT(m.delay_crossover_rad_s, WithinRel(f.crossover(), 1e-8));
  }
}

TEST_CASE(
    "margins: Doyle's spinning body - good loop-at-a-time margins, a small multiloop disk margin, tight mu bounds",
    "[analysis][margins]") {
  const double a = 10;
  const Loop loop = spinning_body(a);
  CHECK_THAT(spectral_abscissa(loop), WithinRel(-1.0, 1e-12));  // A + B K = -I
  // Loop-at-a-time: L_i = p11 - p12 p21 / (1 + p22) = 1/s exactly.
  for (int i = 0; i < 2; ++i) {
    const LoopMargins<double> m = channel_margins(loop, i);
    CHECK_THAT(m.crossover_rad_s, WithinRel(1.0, 1e-8));
    CHECK_THAT(m.phase_margin_deg, WithinRel(90.0, 1e-8));
    CHECK(m.gain_margin_db == inf);
    CHECK_THAT(m.delay_margin_s, WithinRel(pi / 2, 1e-8));
    CHECK_THAT(m.disk_alpha, WithinRel(2.0, 1e-9));  // |S - 1/2| = |s - 1| / (2 |s + 1|) = 1/2
  }
  const LoopMargins<double> all = all_channel_margins(loop);
  // All-channel delay margin: A and C commute, the eigenvalues of L are (1 +- ja)/(s -+ ja); the one
  // with |lambda| = 1 at w = a + sqrt(1 + a^2) has angle -atan(1/a).
  const double w1 = a + std::sqrt(1 + a * a);
  CHECK_THAT(all.delay_margin_s, WithinRel((pi - std::atan(1 / a)) / w1, 1e-8));
  CHECK_THAT(all.delay_crossover_rad_s, WithinRel(w1, 1e-8));
  // mu of S - I/2: two coupled channels, so the D-scaling bound is mu itself and the bounds meet.
  CHECK(all.disk_alpha < 0.25);  // the example's point: far below the loop-at-a-time alpha = 2
  CHECK(all.disk_alpha <= all.disk_alpha_upper);
  CHECK((all.disk_alpha_upper - all.disk_alpha) <= 1e-3 * all.disk_alpha);
  // Independent mu at the peak: for two scalar blocks mu(M) = max over theta of rho(M diag(1, e^jtheta))
  // (Doyle 1982), scanned here on 20000 angles (with a parabolic step: error ~1e-8 relative).
  const LoopResponse<double> l = frequency_response(loop, all.disk_peak_rad_s);
  const Eigen::Matrix<C, 6, 6> m =
      (Eigen::Matrix<C, 6, 6>::Identity() + l).inverse() - 0.5 * Eigen::Matrix<C, 6, 6>::Identity();
  const Eigen::Matrix2cd m2 = m.topLeftCorner<2, 2>();
  double mu = 0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Matrix2cd x = m2;
    x.col(1) *= std::polar(1.0, 2 * pi * i / 20000);
    mu = std::max(mu, Eigen::ComplexEigenSolver<Eigen::Matrix2cd>(x, false).eigenvalues().cwiseAbs().maxCoeff());
  }
  CHECK_THAT(1 / all.disk_alpha, WithinRel(mu, 1e-6));
  // The disk is a guaranteed margin: every pair of real gains inside its gain range keeps A + B G K
  // stable (sampled, corners included).
  const double g_hi = (2 + all.disk_alpha) / (2 - all.disk_alpha), g_lo = 1 / g_hi;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      Loop perturbed = loop;
      perturbed.k.row(0) *= g_lo * std::pow(g_hi / g_lo, i / 8.0);
      perturbed.k.row(1) *= g_lo * std::pow(g_hi / g_lo, j / 8.0);
      CHECK(spectral_abscissa(perturbed) < 0);
    }
  // ... and the classical gain margins that ignore the coupling are beaten: gains (1.1, 0.9) destabilize.
  Loop skewed = loop;
  skewed.k.row(0) *= 1.1;
  skewed.k.row(1) *= 0.9;
  CHECK(spectral_abscissa(skewed) > 0);
}

TEST_CASE("margins: a fully coupled six-channel loop - mu bounds bracket tightly and alpha_all <= min alpha_i",
          "[analysis][margins]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr int n = 12;
  Loop loop = empty_loop(n);
  // A stable plant, a unit-ish gain, coupling between all channels.
  for (int i = 0; i < n; ++i) {
    loop.a(i, i) = -1.0 - 0.5 * i;
    for (int j = 0; j < n; ++j)
      if (i != j) loop.a(i, j) = 0.3 * u(rng);
    for (int c = 0; c < 6; ++c) {
      loop.b(i, c) = (i % 6 == c ? 1.0 : 0.0) + 0.2 * u(rng);
      loop.k(c, i) = -((i % 6 == c ? 2.0 : 0.0) + 0.4 * u(rng));
    }
  }
  REQUIRE(spectral_abscissa(loop) < 0);
  const LoopMargins<double> all = all_channel_margins(loop);
  double alpha = inf;
  for (int i = 0; i < loop_channels; ++i) alpha = std::min(alpha, channel_margins(loop, i).disk_alpha);
  CHECK(all.disk_alpha <= alpha * (1 + 1e-12));  // one channel perturbed is one of the multiloop perturbations
  CHECK(all.disk_alpha <= all.disk_alpha_upper);
  INFO("alpha = " << all.disk_alpha << ", upper " << all.disk_alpha_upper << ", loop-at-a-time " << alpha);
  CHECK((all.disk_alpha_upper - all.disk_alpha) <= 1e-3 * all.disk_alpha);
  // mu bounds at the peak: rho(M) <= lower <= upper <= sigma_max(M).
  const LoopResponse<double> l = frequency_response(loop, all.disk_peak_rad_s);
  const LoopResponse<double> m = detail::minus_half(sensitivity(loop, all.disk_peak_rad_s));
  const MuBounds<double> b = mu_bounds(m);
  CHECK(b.lower <= b.upper);
  CHECK(b.upper <= Eigen::JacobiSVD<Eigen::Matrix<C, 6, 6>>(m).singularValues()(0) * (1 + 1e-12));
  CHECK(b.lower >=
        Eigen::ComplexEigenSolver<Eigen::Matrix<C, 6, 6>>(m, false).eigenvalues().cwiseAbs().maxCoeff() * (1 - 1e-12));
  // The all-channel delay margin: at its crossing an eigenvalue of L has modulus 1 and L e^(-jw tau)
  // has the eigenvalue -1 (det(I + L e^(-jw tau)) = 0).
  REQUIRE(all.delay_margin_s < inf);
  Loop delayed = loop;
  delayed.delay = all.delay_margin_s;
  const LoopResponse<double> ld = frequency_response(delayed, all.delay_crossover_rad_s);
  CHECK(std::abs((Eigen::Matrix<C, 6, 6>::Identity() + ld).determinant()) <=
        1e-7 * (Eigen::Matrix<C, 6, 6>::Identity() + l).cwiseAbs().maxCoeff());
  delayed.delay = 0.99 * all.delay_margin_s;
  CHECK(closed_loop_stable(delayed));
}

TEST_CASE("margins: every computation is allocation-free", "[analysis][margins][no-heap]") {
  // The spinning body in channels 0, 1 and a third-order loop in channel 2, with a delay.
  const Loop loop = spinning_body(10);
  Loop three = empty_loop(5);
  three.a.topLeftCorner(2, 2) = loop.a.topLeftCorner(2, 2);
  three.b.topRows(2) = loop.b.topRows(2);
  three.k.leftCols(2) = loop.k.leftCols(2);
  third_order(three, 2, 2, 2.0);
  three.delay = 0.01;
  LoopMargins<double> channel, all;
  LoopStability<double> stability;
  LoopResponse<double> response;
  NLHINF_CHECK_NO_HEAP(response = frequency_response(three, 1.0); channel = channel_margins(three, 2);
                       all = all_channel_margins(three); stability = closed_loop_stability(three));
  CHECK(std::isfinite(channel.disk_alpha));
  CHECK(std::isfinite(all.disk_alpha));
  CHECK(stability.stable);
  CHECK(std::isfinite(response(0, 0).real()));
  // Negative control: the detector sees a dynamic Eigen matrix in this program.
  double sum = 0;
  const auto report = nlhinf_proofs::measure([&] {
    Eigen::MatrixXd x = Eigen::MatrixXd::Ones(4, 4);
    nlhinf_proofs::escape(x.data());
    sum = x.sum();
  });
  CHECK(report.eigen_heap_allocations >= 1);
  CHECK(sum == 16.0);
}

TEST_CASE("margins: float instantiation gives the first-order closed forms to float accuracy", "[analysis][margins]") {
  LinearLoop<float> loop;
  loop.a.setZero(1, 1);
  loop.b.setZero(1, loop_channels);
  loop.k.setZero(loop_channels, 1);
  loop.a(0, 0) = -1;
  loop.b(0, 0) = 1;
  loop.k(0, 0) = -4;
  const LoopMargins<float> m = channel_margins(loop, 0);
  const double wc = std::sqrt(15.0), pm = pi - std::atan(wc);
  CHECK_THAT(m.crossover_rad_s, WithinRel(wc, 1e-5));  // float: refinement floor 8 eps ~ 1e-6
  CHECK_THAT(m.phase_margin_deg, WithinRel(pm * deg, 1e-5));
  CHECK_THAT(m.delay_margin_s, WithinRel(pm / wc, 1e-5));
  CHECK(closed_loop_stable(loop));
}
