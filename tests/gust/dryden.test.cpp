// gust/dryden.hpp: the realization is the six MIL-F-8785C forms (Eq. 54, Fig. 2, ERRATA 12), its
// variances are the analytic ones (Lyapunov and quadrature), step() is exact for held noise, the
// q/r sign convention, Eq. (55), and the refusals (V = 0 at hover, ERRATA 13).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <string>

#include "gust/gust_support.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using namespace nlhinf::gust_test;
using Filter = DrydenFilter<double>;

namespace {
Filter make(const DrydenParameters<double>& p, double dt = 0.01) {
  const Result<Filter> r = Filter::create(p, dt);
  REQUIRE(r.ok());
  return r.value();
}
constexpr double scale_lengths[3] = {100.0, 500.0, 1750.0};
const char* const channel_names[6] = {"u", "v", "w", "p", "q", "r"};
}  // namespace

TEST_CASE("Dryden create() refuses V = 0 (hover, ERRATA 13) and every other invalid parameter") {
  const DrydenParameters<double> good = f16_gust(1750);
  CHECK(Filter::create(good, 0.01).ok());
  auto with = [&](auto change) {
    DrydenParameters<double> p = good;
    change(p);
    return Filter::create(p, 0.01).status();
  };
  CHECK(with([](auto& p) { p.speed = 0; }) == Status::non_positive_speed);
  CHECK(with([](auto& p) { p.speed = -100; }) == Status::non_positive_speed);
  CHECK(with([](auto& p) { p.scale_length = 0; }) == Status::non_positive_scale_length);
  CHECK(with([](auto& p) { p.intensity = -1; }) == Status::negative_intensity);
  CHECK(with([](auto& p) { p.span = 0; }) == Status::non_positive_span);
  CHECK(with([](auto& p) { p.speed = std::numeric_limits<double>::quiet_NaN(); }) == Status::non_finite_input);
  CHECK(with([](auto& p) { p.intensity = thunderstorm_intensity(-5.0, UnitSystem::imperial); }) ==
        Status::non_finite_input);  // Eq. (55) at L < 0 is NaN
  CHECK(Filter::create(good, 0.0).status() == Status::non_positive_sample_time);
  CHECK(Filter::create(good, std::numeric_limits<double>::infinity()).status() == Status::non_finite_input);
  // σ_w = 0 is a valid, silent gust field.
  CHECK(with([](auto& p) { p.intensity = 0; }) == Status::ok);
  CHECK(std::string(describe(Status::non_positive_speed)).find("Gauss-Markov") != std::string::npos);
}

TEST_CASE("Eq. (55): thunderstorm intensity 21 ft/s at 1750 ft, scaled by sqrt(L/1750), the same law in SI") {
  CHECK(thunderstorm_intensity(1750.0, UnitSystem::imperial) == 21.0);
  CHECK(thunderstorm_intensity(100.0, UnitSystem::imperial) == Approx(21 * std::sqrt(100.0 / 1750)).epsilon(1e-15));
  CHECK(thunderstorm_intensity(500.0, UnitSystem::imperial) == Approx(11.224972160321824).epsilon(1e-14));
  CHECK(thunderstorm_intensity(533.4, UnitSystem::si) == Approx(6.4008).epsilon(1e-15));
  for (const double l : scale_lengths) {
    // The SI law at the same physical length is the imperial value in m/s (0.3048 m/ft exactly).
    CHECK(thunderstorm_intensity(l * 0.3048, UnitSystem::si) ==
          Approx(0.3048 * thunderstorm_intensity(l, UnitSystem::imperial)).epsilon(1e-14));
  }
  CHECK(thunderstorm_intensity(1750.0f, UnitSystem::imperial) == 21.0f);
}

TEST_CASE("The realization C(sI − A)⁻¹B is the six MIL-F-8785C Dryden forms (Eq. 54: q from w, r from v)") {
  // Independent evidence: the transfer functions written from the specification (gust_support.hpp)
  // against the state-space model, at frequencies from 1e-3 to 1e3 rad/s. Both are evaluated in
  // double; the resolvent of the 8×8 A (condition ≤ 1e4 here) costs ~1e-12 relative.
  for (const double l : scale_lengths) {
    const DrydenParameters<double> p = f16_gust(l);
    const Filter f = make(p);
    for (const double omega : {1e-3, 0.1, 0.7, 3.0, 20.0, 150.0, 1e3}) {
      const std::complex<double> s(0, omega);
      const Eigen::Matrix<std::complex<double>, 8, 8> resolvent =
          (s * Eigen::Matrix<std::complex<double>, 8, 8>::Identity() - f.a().cast<std::complex<double>>()).inverse();
      const Eigen::Matrix<std::complex<double>, 6, 4> h =
          f.c().cast<std::complex<double>>() * resolvent * f.b().cast<std::complex<double>>();
      for (int ch = 0; ch < 6; ++ch) {
        INFO("L = " << l << ", omega = " << omega << ", channel " << channel_names[ch]);
        const std::complex<double> expected = specification_transfer(p, ch, s);
        for (int k = 0; k < 4; ++k) {
          const std::complex<double> value = h(ch, k);
          if (k == noise_of_channel[ch]) {
            CHECK(std::abs(value - expected) <= 1e-11 * std::abs(expected));
          } else {
            CHECK(value == std::complex<double>(0, 0));  // driven by its own noise only
          }
        }
      }
    }
  }
}

TEST_CASE(
    "Dryden stationary variances: u, v, w exactly sigma_w^2, p in closed form, all six by Lyapunov = quadrature") {
  // Continuous Lyapunov A P + P Aᵀ + π B Bᵀ = 0 (exact up to the 64×64 solve, ~1e-13) against
  // π ∫|H(jω)|² dω/(2π) = ∫₀^∞ |H|² dω of the specification's forms by composite Simpson on
  // ω = w0 tan θ (4000 intervals: the integrand is smooth and the rule converges as h⁴, ~1e-9).
  for (const double l : scale_lengths) {
    const DrydenParameters<double> p = f16_gust(l);
    const Filter f = make(p);
    const Eigen::Matrix<double, 6, 6> cov = continuous_output_covariance(f);
    const double sigma2 = p.intensity * p.intensity;
    CHECK(cov(0, 0) == Approx(sigma2).epsilon(1e-12));  // ERRATA 12: unit intensity ⇒ σ_u² = σ_w²
    CHECK(cov(1, 1) == Approx(sigma2).epsilon(1e-12));
    CHECK(cov(2, 2) == Approx(sigma2).epsilon(1e-12));
    // p: first order K/(s + c_p) with K = c_p K_p: variance π K_p² c_p / 2.
    const double c_p = pi * p.speed / (4 * p.span);
    const double k_p2 = sigma2 * 0.8 / p.speed * std::pow(pi / (4 * p.span), 1.0 / 3) / std::pow(l, 2.0 / 3);
    CHECK(cov(3, 3) == Approx(pi * k_p2 * c_p / 2).epsilon(1e-12));
    for (int ch = 0; ch < 6; ++ch) {
      const double w0 = ch >= 3 ? c_p : p.speed / l;
      const double q = quadrature_variance(p, ch, w0, 4000);
      INFO("L = " << l << ", channel " << channel_names[ch] << ": Lyapunov " << cov(ch, ch) << ", quadrature " << q);
      CHECK(cov(ch, ch) == Approx(q).epsilon(1e-8));
    }
    // The 8-state covariance is positive definite: the realization is controllable from the four
    // noises (no state is wasted).
    const Eigen::Matrix<double, 8, 8> state_cov =
        continuous_lyapunov<8>(f.a(), (pi * f.b() * f.b().transpose()).eval());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>> eig(state_cov);
    CHECK(eig.eigenvalues().minCoeff() > 1e-9 * eig.eigenvalues().maxCoeff());
    // Only v–r and w–q are coupled (the two shared noises); every other pair is independent.
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < i; ++j) {
        const bool coupled = (i == 4 && j == 2) || (i == 5 && j == 1);
        if (!coupled) CHECK(cov(i, j) == Approx(0).margin(1e-12 * std::sqrt(cov(i, i) * cov(j, j))));
      }
  }
}

TEST_CASE("Sign convention: E(dq dw) < 0 and E(dr dv) > 0 (q = -(s/V) lag w, r = +(s/V) lag v)") {
  // MIL-F-8785C prints ∓ for q and ± for r; nlhinf takes the upper signs (q_g = −∂w_g/∂x,
  // r_g = +∂v_g/∂x with Taylor's frozen field). The zero-lag covariances carry the sign.
  std::printf("Dryden q-w, r-v correlation coefficients (continuous Lyapunov, F-16, V = 500 ft/s, b = 30 ft):\n");
  for (const double l : scale_lengths) {
    const Filter f = make(f16_gust(l));
    const Eigen::Matrix<double, 6, 6> cov = continuous_output_covariance(f);
    const double rho_qw = cov(4, 2) / std::sqrt(cov(4, 4) * cov(2, 2));
    const double rho_rv = cov(5, 1) / std::sqrt(cov(5, 5) * cov(1, 1));
    std::printf("  L = %6.0f ft: rho(q, w) = %+.4f, rho(r, v) = %+.4f\n", l, rho_qw, rho_rv);
    CHECK(rho_qw < -0.05);
    CHECK(rho_rv > 0.05);
  }
}

TEST_CASE("Held noise: the discrete stationary covariance differs from the continuous one by O((pole dt)^2)") {
  // P = Φ P Φᵀ + (π/Δt) Γ Γᵀ vs A P + P Aᵀ + π B Bᵀ = 0. For a first-order channel with pole a
  // the ratio is exactly tanh(aΔt/2)/(aΔt/2) = 1 − (aΔt)²/12 + …; every channel converges at
  // second order (ratio of the deviations at Δt and Δt/2 ≈ 4), and none deviates by more than
  // (c_r Δt)²/4 with c_r = πV/(3b) = 17.5 rad/s the fastest pole (measured: ≤ (c_r Δt)²/5, the r
  // channel at Lw = 100 ft, whose power sits near c_r).
  std::printf("Held-noise (discrete) vs continuous stationary variance, relative difference:\n");
  for (const double l : scale_lengths) {
    const DrydenParameters<double> p = f16_gust(l);
    const Eigen::Matrix<double, 6, 6> continuous = continuous_output_covariance(make(p));
    double previous[6] = {};
    for (const double dt : {0.02, 0.01, 0.005}) {
      const Filter f = make(p, dt);
      const Eigen::Matrix<double, 6, 6> discrete = discrete_output_covariance(f);
      std::printf("  L = %6.0f ft, dt = %.3f s:", l, dt);
      for (int ch = 0; ch < 6; ++ch) {
        const double rel = discrete(ch, ch) / continuous(ch, ch) - 1;
        std::printf(" %s %+.2e", channel_names[ch], rel);
        INFO("L = " << l << ", dt = " << dt << ", channel " << channel_names[ch]);
        CHECK(rel < 0);  // holding removes power above ~1/Δt
        const double c_r = pi * p.speed / (3 * p.span);
        CHECK(std::abs(rel) < c_r * dt * c_r * dt / 4);
        if (dt < 0.02) CHECK(previous[ch] / rel == Approx(4).epsilon(0.05));
        previous[ch] = rel;
      }
      std::printf("\n");
      const double x = p.speed / l * dt / 2;
      CHECK(discrete(0, 0) / continuous(0, 0) == Approx(std::tanh(x) / x).epsilon(1e-12));
      const double xp = pi * p.speed / (4 * p.span) * dt / 2;
      CHECK(discrete(3, 3) / continuous(3, 3) == Approx(std::tanh(xp) / xp).epsilon(1e-12));
    }
  }
}

TEST_CASE("step() is exact for held noise: it equals RK4 on derivative() at tiny steps over one hold") {
  // RK4 with 2000 substeps of Δt/2000 on a system whose fastest pole is 17.5 rad/s:
  // error ≈ (17.5·5e-6)⁴ ≈ 6e-17 per step: the comparison is limited by rounding, ~1e-13.
  for (const double l : scale_lengths) {
    const Filter f = make(f16_gust(l), 0.02);
    test::Random rng{std::uint64_t(l)};
    Filter::State x;
    Filter::Noise n;
    for (int i = 0; i < 8; ++i) x(i) = rng.uniform(-10, 10);
    for (int i = 0; i < 4; ++i) n(i) = rng.normal() * std::sqrt(f.noise_variance());
    Filter::State y = x;
    const int substeps = 2000;
    const double h = f.sample_time() / substeps;
    for (int k = 0; k < substeps; ++k) {
      const Filter::State k1 = f.derivative(y, n);
      const Filter::State k2 = f.derivative(y + 0.5 * h * k1, n);
      const Filter::State k3 = f.derivative(y + 0.5 * h * k2, n);
      const Filter::State k4 = f.derivative(y + h * k3, n);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Filter::State exact = f.step(x, n);
    INFO("L = " << l);
    CHECK((exact - y).norm() <= 1e-12 * y.norm());
    CHECK(f.output(exact) == f.c() * exact);
    CHECK(f.derivative(x, n) == f.a() * x + f.b() * n);
  }
}

TEST_CASE("Phi and Gamma of the first-order channels u and p are e^{-a dt} and K (1 - e^{-a dt}) / a") {
  for (const double l : scale_lengths) {
    for (const double dt : {0.005, 0.01, 0.02}) {
      const DrydenParameters<double> p = f16_gust(l);
      const Filter f = make(p, dt);
      const double a = p.speed / l;
      const double k_u = p.intensity * std::sqrt(2 * a / pi);  // Eq. (54)
      CHECK(f.phi()(0, 0) == Approx(std::exp(-a * dt)).epsilon(1e-14));
      CHECK(f.gamma()(0, 0) == Approx(-k_u * std::expm1(-a * dt) / a).epsilon(1e-13));
      const double c_p = pi * p.speed / (4 * p.span);
      const double k = f.b()(5, 3);  // c_p K_p
      CHECK(f.phi()(5, 5) == Approx(std::exp(-c_p * dt)).epsilon(1e-14));
      CHECK(f.gamma()(5, 3) == Approx(-k * std::expm1(-c_p * dt) / c_p).epsilon(1e-13));
      // The u row is decoupled from every other state and noise.
      CHECK(f.phi().row(0).tail<7>().isZero(0));
      CHECK(f.gamma().row(0).tail<3>().isZero(0));
      // v: the double lag, e^{−aΔt}[[1, 0], [aΔt, 1]] (a 2×2 Jordan block).
      CHECK(f.phi()(2, 1) == Approx(a * dt * std::exp(-a * dt)).epsilon(1e-13));
    }
  }
}

TEST_CASE("The p-channel formula is unit-consistent: the SI filter gives the imperial gusts in m/s (rates equal)") {
  // MIL-F-8785C's H_p has fractional powers of b and L_w; converting V, L_w, σ_w, b to SI must
  // scale Δu..Δw by 0.3048 and leave Δp, Δq, Δr (rad/s) unchanged, for the same noise sequence.
  const DrydenParameters<double> imperial = f16_gust(500);
  const DrydenParameters<double> si{imperial.speed * 0.3048, imperial.scale_length * 0.3048,
                                    thunderstorm_intensity(500 * 0.3048, UnitSystem::si), imperial.span * 0.3048};
  const Filter fi = make(imperial), fs = make(si);
  test::Random rng(55);
  Filter::State xi = Filter::State::Zero(), xs = Filter::State::Zero();
  for (int k = 0; k < 500; ++k) {
    Filter::Noise n;
    for (int i = 0; i < 4; ++i) n(i) = rng.normal() * std::sqrt(fi.noise_variance());
    xi = fi.step(xi, n);
    xs = fs.step(xs, n);
  }
  const Filter::Output yi = fi.output(xi), ys = fs.output(xs);
  for (int ch = 0; ch < 3; ++ch) CHECK(ys(ch) == Approx(0.3048 * yi(ch)).epsilon(1e-12));
  for (int ch = 3; ch < 6; ++ch) CHECK(ys(ch) == Approx(yi(ch)).epsilon(1e-12));
}

TEST_CASE("DrydenFilter<float> builds and steps like the double filter to float precision (smoke)") {
  const DrydenParameters<double> pd = f16_gust(1750);
  const DrydenParameters<float> pf{float(pd.speed), float(pd.scale_length), float(pd.intensity), float(pd.span)};
  const Result<DrydenFilter<float>> rf = DrydenFilter<float>::create(pf, 0.01f);
  REQUIRE(rf.ok());
  const Filter fd = make(pd);
  // Φ entries are ≤ 1 and Γ is computed by the same exponential: float ε·(s + 18) ≈ 3e-6 relative.
  CHECK((rf.value().phi().cast<double>() - fd.phi()).norm() < 1e-5 * fd.phi().norm());
  CHECK((rf.value().gamma().cast<double>() - fd.gamma()).norm() < 1e-5 * fd.gamma().norm());
  CHECK(DrydenFilter<float>::create(DrydenParameters<float>{0.0f, 1750.0f, 21.0f, 30.0f}, 0.01f).status() ==
        Status::non_positive_speed);
  DrydenFilter<float>::State x = DrydenFilter<float>::State::Zero();
  for (int k = 0; k < 100; ++k) x = rf.value().step(x, DrydenFilter<float>::Noise::Constant(1.0f));
  CHECK(rf.value().output(x).allFinite());
  CHECK(rf.value().derivative(x, DrydenFilter<float>::Noise::Zero()).allFinite());
}
