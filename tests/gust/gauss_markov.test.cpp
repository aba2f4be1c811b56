// gust/gauss_markov.hpp: the hover gust model of ERRATA 13 — its refusals, its closed-form Φ, Γ,
// and its stationary variance σ² per channel under the unit-intensity held-noise convention.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "gust/gust_support.hpp"
#include "nlhinf/gust/gauss_markov.hpp"

using namespace nlhinf;
using namespace nlhinf::gust_test;
using Filter = GaussMarkovFilter<double>;

namespace {
GaussMarkovParameters<double> hover_parameters() {
  GaussMarkovParameters<double> p;
  p.intensity << 5.0, 4.0, 3.0, 0.05, 0.04, 0.03;      // ft/s and rad/s
  p.correlation_time << 2.0, 1.5, 1.0, 0.5, 0.4, 0.3;  // s
  return p;
}
}  // namespace

TEST_CASE("Gauss-Markov create() refuses negative intensities, non-positive correlation times and sample times") {
  const GaussMarkovParameters<double> good = hover_parameters();
  CHECK(Filter::create(good, 0.01).ok());
  GaussMarkovParameters<double> p = good;
  p.intensity(4) = -1e-3;
  CHECK(Filter::create(p, 0.01).status() == Status::negative_intensity);
  p = good;
  p.correlation_time(2) = 0;
  CHECK(Filter::create(p, 0.01).status() == Status::non_positive_correlation_time);
  p = good;
  p.correlation_time(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(Filter::create(p, 0.01).status() == Status::non_finite_input);
  CHECK(Filter::create(good, -0.01).status() == Status::non_positive_sample_time);
  p = good;
  p.intensity.setZero();
  CHECK(Filter::create(p, 0.01).ok());  // a silent channel is valid
}

TEST_CASE("Gauss-Markov: Phi = e^{-dt/tau}, Gamma = K tau (1 - e^{-dt/tau}), K = sigma sqrt(2/(pi tau))") {
  const GaussMarkovParameters<double> p = hover_parameters();
  for (const double dt : {0.005, 0.01, 0.02, 1.0}) {
    const Filter f = Filter::create(p, dt).value();
    CHECK(f.noise_variance() == Approx(pi / dt).epsilon(1e-15));
    CHECK(f.sample_time() == dt);
    for (int i = 0; i < 6; ++i) {
      const double tau = p.correlation_time(i);
      const double k = p.intensity(i) * std::sqrt(2 / (pi * tau));
      CHECK(f.b()(i, i) == Approx(k).epsilon(1e-15));
      CHECK(f.a()(i, i) == Approx(-1 / tau).epsilon(1e-15));
      CHECK(f.phi()(i, i) == Approx(std::exp(-dt / tau)).epsilon(1e-14));
      CHECK(f.gamma()(i, i) == Approx(-k * tau * std::expm1(-dt / tau)).epsilon(1e-13));
    }
    CHECK((f.phi() - Matrix6<double>(f.phi().diagonal().asDiagonal())).isZero(0));
    CHECK(f.c() == Matrix6<double>::Identity());
  }
}

TEST_CASE("Gauss-Markov stationary variance is sigma^2 (continuous) and sigma^2 tanh(x)/x, x = dt/(2 tau), held") {
  // Continuous: A P + P Aᵀ + π B Bᵀ = 0 ⇒ P_ii = π K²τ/2 = σ_i². Held: AR(1) with
  // P = Γ²(π/Δt)/(1 − Φ²) = σ² tanh(x)/x, 1 − (Δt/τ)²/12 + …: 8e-6 at Δt = 0.01 s, τ = 1 s.
  const GaussMarkovParameters<double> p = hover_parameters();
  const Filter f = Filter::create(p, 0.01).value();
  const Matrix6<double> q = pi * f.b() * f.b().transpose();
  const Matrix6<double> pc = continuous_lyapunov<6>(f.a(), q);
  const Matrix6<double> pd =
      discrete_lyapunov<6>(f.phi(), (f.noise_variance() * f.gamma() * f.gamma().transpose()).eval());
  for (int i = 0; i < 6; ++i) {
    const double s2 = p.intensity(i) * p.intensity(i);
    const double x = 0.01 / (2 * p.correlation_time(i));
    CHECK(pc(i, i) == Approx(s2).epsilon(1e-12));
    CHECK(pd(i, i) == Approx(s2 * std::tanh(x) / x).epsilon(1e-12));
  }
}

TEST_CASE("Gauss-Markov: derivative, output and step are the diagonal system, float instantiation smoke") {
  const Filter f = Filter::create(hover_parameters(), 0.01).value();
  Filter::State x;
  x << 1, -2, 3, -0.1, 0.2, -0.3;
  const Filter::Noise n = Filter::Noise::Constant(0.5);
  CHECK((f.derivative(x, n) - (f.a() * x + f.b() * n)).norm() < 1e-15);
  CHECK((f.step(x, n) - (f.phi() * x + f.gamma() * n)).norm() < 1e-15);
  CHECK(f.output(x) == x);
  GaussMarkovParameters<float> pf;
  pf.intensity = hover_parameters().intensity.cast<float>();
  pf.correlation_time = hover_parameters().correlation_time.cast<float>();
  const Result<GaussMarkovFilter<float>> ff = GaussMarkovFilter<float>::create(pf, 0.01f);
  REQUIRE(ff.ok());
  CHECK((ff.value().phi().cast<double>() - f.phi()).norm() < 1e-6);
  CHECK(ff.value().step(x.cast<float>(), n.cast<float>()).allFinite());
}
