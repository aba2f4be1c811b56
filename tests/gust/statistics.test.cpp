// Long simulated runs of the gust filters driven by HeldNoiseSource: variances, spectra,
// cross-correlation signs and sample-time independence against the analytic values. This TU is
// compiled with -O2 even in Debug builds (tests/gust/CMakeLists.txt): it needs 10⁶–10⁷ steps per
// case, ~2.5 µs each unoptimized and ~0.13 µs optimized.
//
// Standard errors come from batch means (100 batches, each ≥ 200 correlation times long), and
// the run lengths are chosen so that the 3 % bound of the variance tests is ≥ 3.5 standard errors
// (checked, not assumed). All seeds are fixed: a run is deterministic, so a pass is reproducible.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "gust/gust_support.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/gauss_markov.hpp"
#include "nlhinf/gust/held_noise.hpp"

using namespace nlhinf;
using namespace nlhinf::gust_test;
using Filter = DrydenFilter<double>;
using M6 = Eigen::Matrix<double, 6, 6>;
using V6 = Eigen::Matrix<double, 6, 1>;

namespace {

const char* const channel_names[6] = {"u", "v", "w", "p", "q", "r"};

/// Batch statistics of one run: per batch, the second moments E[y yᵀ] and the lagged products
/// E[y_i(t) y_i(t − lag)] of the output (the mean is zero by construction).
struct Run {
  std::vector<M6> covariance;
  std::vector<V6> lagged;
};

template <class F>
Run simulate(const F& filter, std::uint64_t seed, long steps, int batches, int lag, long burn_in) {
  HeldNoiseSource<F> noise(seed, 0, filter);
  typename F::State x = F::State::Zero();
  for (long k = 0; k < burn_in; ++k) x = filter.step(x, noise.next());
  Run run;
  const long per_batch = steps / batches;
  std::vector<V6> ring(std::size_t(lag + 1), V6::Zero());
  long t = 0;
  for (int b = 0; b < batches; ++b) {
    M6 cov = M6::Zero();
    V6 lagged = V6::Zero();
    for (long k = 0; k < per_batch; ++k, ++t) {
      x = filter.step(x, noise.next());
      const V6 y = filter.output(x);
      cov.selfadjointView<Eigen::Lower>().rankUpdate(y);
      ring[std::size_t(t % (lag + 1))] = y;
      lagged += y.cwiseProduct(ring[std::size_t((t + 1) % (lag + 1))]);  // y(t) ∘ y(t − lag)
    }
    cov = cov.selfadjointView<Eigen::Lower>();
    run.covariance.push_back(cov / double(per_batch));
    run.lagged.push_back(lagged / double(per_batch));
  }
  return run;
}

BatchEstimate covariance_entry(const Run& r, int i, int j) {
  std::vector<double> v;
  for (const M6& c : r.covariance) v.push_back(c(i, j));
  return batch_means(v);
}

BatchEstimate lagged_entry(const Run& r, int i) {
  std::vector<double> v;
  for (const V6& c : r.lagged) v.push_back(c(i));
  return batch_means(v);
}

Filter make(const DrydenParameters<double>& p, double dt) {
  const Result<Filter> r = Filter::create(p, dt);
  REQUIRE(r.ok());
  return r.value();
}

/// The simulated variance of every channel is within 3 % of the continuous Lyapunov value.
void check_variances(double scale_length, long steps) {
  const DrydenParameters<double> p = f16_gust(scale_length);
  const double dt = 0.01;
  const Filter f = make(p, dt);
  const M6 analytic = continuous_output_covariance(f);
  const M6 held = discrete_output_covariance(f);
  const Run run = simulate(f, 2000 + std::uint64_t(scale_length), steps, 100, 0, 20000);
  std::printf("Dryden, L = %.0f ft, sigma_w = %.4f ft/s, V = %.0f ft/s, b = %.0f ft, dt = %.3f s, %ld steps:\n",
              scale_length, p.intensity, p.speed, p.span, dt, steps);
  std::printf("  ch   continuous      held (discrete)  simulated        rel.err  std.err  z\n");
  for (int ch = 0; ch < 6; ++ch) {
    const BatchEstimate e = covariance_entry(run, ch, ch);
    const double rel = e.mean / analytic(ch, ch) - 1;
    const double rel_se = e.standard_error / analytic(ch, ch);
    std::printf("  %s    %-14.6g  %-15.6g  %-15.6g  %+.4f  %.4f  %+.2f\n", channel_names[ch], analytic(ch, ch),
                held(ch, ch), e.mean, rel, rel_se, (e.mean - held(ch, ch)) / e.standard_error);
    INFO("L = " << scale_length << ", channel " << channel_names[ch] << ": simulated " << e.mean << ", analytic "
                << analytic(ch, ch) << ", standard error " << e.standard_error);
    CHECK(std::abs(rel) < 0.03);
    CHECK(rel_se < 0.03 / 3.5);  // the run is long enough for the 3 % bound to mean something
  }
  // The coupled pairs: simulated covariances agree with Lyapunov within 4 standard errors.
  for (const auto& [i, j] : {std::pair<int, int>{4, 2}, std::pair<int, int>{5, 1}}) {
    const BatchEstimate e = covariance_entry(run, i, j);
    INFO("covariance " << channel_names[i] << channel_names[j] << ": simulated " << e.mean << " +- " << e.standard_error
                       << ", held-noise Lyapunov " << held(i, j));
    CHECK(std::abs(e.mean - held(i, j)) < 4 * e.standard_error);
  }
}

}  // namespace

TEST_CASE("Dryden simulated variance of every channel within 3 % of analytic, Lw = 100 ft") {
  check_variances(100, 2000000);
}

TEST_CASE("Dryden simulated variance of every channel within 3 % of analytic, Lw = 500 ft") {
  check_variances(500, 4000000);
}

TEST_CASE("Dryden simulated variance of every channel within 3 % of analytic, Lw = 1750 ft") {
  check_variances(1750, 14000000);
}

TEST_CASE("Dryden simulated correlations have the documented sign: E(dq dw) < 0, E(dr dv) > 0") {
  const Filter f = make(f16_gust(500), 0.01);
  const Run run = simulate(f, 17, 1000000, 100, 0, 20000);
  const BatchEstimate qw = covariance_entry(run, 4, 2), rv = covariance_entry(run, 5, 1);
  INFO("E[dq dw] = " << qw.mean << " +- " << qw.standard_error << ", E[dr dv] = " << rv.mean << " +- "
                     << rv.standard_error);
  CHECK(qw.mean < -5 * qw.standard_error);
  CHECK(rv.mean > 5 * rv.standard_error);
}

TEST_CASE("Dryden sample PSD (Welch) follows |H(jw)|^2 at several frequencies, every channel") {
  // Lw = 500 ft (a = V/Lw = 1 rad/s), Δt = 0.01 s, 2²² samples in 2047 Hann segments of 4096
  // samples (41 s) overlapping by half (Welch). One-sided PSD per rad/s,
  // Φ(ω) = (Δt/π) E|Σ w_n y_n e^{−jωnΔt}|² / Σ w_n², the convention in which Φ = |H(jω)|² and
  // ∫₀^∞ Φ dω is the variance (ERRATA 12). Relative standard error of the average of K = 2047
  // half-overlapping Hann periodograms: sqrt((1 + 2·0.167²)/K) = 2.3 % (Welch 1967; 0.167 is the
  // Hann window's 50 %-overlap correlation). Bound: 5 standard errors, 11.4 %, so that the 30
  // checks together have a false-alarm probability below 2e-5. Model error at these frequencies
  // (ω ≤ 31 rad/s ≪ π/Δt = 314): the hold (sinc², ≤ 0.8 %), aliasing (≤ 0.3 %) and Hann leakage
  // (≤ 0.3 %), all below 1.5 %.
  const DrydenParameters<double> p = f16_gust(500);
  const double dt = 0.01;
  const Filter f = make(p, dt);
  constexpr int segment = 4096, half = segment / 2, halves = 2048;  // 2048 halves = 2²² samples
  const int bins[5] = {3, 10, 30, 100, 200};                        // ω_k = 2πk/(MΔt) = 0.46, 1.5, 4.6, 15, 31 rad/s
  std::vector<double> window(segment), cosine(5 * segment), sine(5 * segment);
  double window_power = 0;
  for (int n = 0; n < segment; ++n) {
    window[std::size_t(n)] = 0.5 * (1 - std::cos(2 * pi * n / segment));
    window_power += window[std::size_t(n)] * window[std::size_t(n)];
    for (int b = 0; b < 5; ++b) {
      cosine[std::size_t(b * segment + n)] = std::cos(2 * pi * bins[b] * n / segment);
      sine[std::size_t(b * segment + n)] = std::sin(2 * pi * bins[b] * n / segment);
    }
  }
  HeldNoiseSource<Filter> noise(4242, 0, f);
  Filter::State x = Filter::State::Zero();
  for (int k = 0; k < 20000; ++k) x = f.step(x, noise.next());
  double estimate[6][5] = {};
  int segments = 0;
  std::vector<V6> buffer(segment);  // the last `segment` outputs, oldest first
  for (int h = 0; h < halves; ++h) {
    std::copy(buffer.begin() + half, buffer.end(), buffer.begin());
    for (int n = half; n < segment; ++n) {
      x = f.step(x, noise.next());
      buffer[std::size_t(n)] = f.output(x);
    }
    if (h == 0) continue;  // the first segment is complete after two halves
    ++segments;
    for (int b = 0; b < 5; ++b) {
      V6 re = V6::Zero(), im = V6::Zero();
      for (int n = 0; n < segment; ++n) {
        const V6 windowed = buffer[std::size_t(n)] * window[std::size_t(n)];
        re += windowed * cosine[std::size_t(b * segment + n)];
        im -= windowed * sine[std::size_t(b * segment + n)];
      }
      for (int ch = 0; ch < 6; ++ch) estimate[ch][b] += re(ch) * re(ch) + im(ch) * im(ch);
    }
  }
  REQUIRE(segments == 2047);
  const double standard_error = std::sqrt((1 + 2 * 0.167 * 0.167) / segments);
  std::printf(
      "Dryden one-sided PSD, L = 500 ft, Welch (2047 half-overlapping Hann segments of 4096 samples)"
      " vs |H(jw)|^2, relative difference (standard error %.3f):\n",
      standard_error);
  for (int ch = 0; ch < 6; ++ch) {
    std::printf("  %s:", channel_names[ch]);
    for (int b = 0; b < 5; ++b) {
      const double omega = 2 * pi * bins[b] / (segment * dt);
      const double welch = dt / pi * estimate[ch][b] / segments / window_power;
      const double h2 = std::norm(specification_transfer(p, ch, {0, omega}));
      std::printf("  w=%.2f %+.3f", omega, welch / h2 - 1);
      INFO("channel " << channel_names[ch] << ", omega = " << omega << ": Welch " << welch << ", |H|^2 " << h2);
      CHECK(std::abs(welch / h2 - 1) < 5 * standard_error);
    }
    std::printf("\n");
  }
}

TEST_CASE("Dryden statistics do not depend on the sample time: dt = 0.005 s vs 0.02 s") {
  // Lw = 100 ft (the fastest velocity poles, a = 5 rad/s), 10⁴ s of gusts at each Δt. Compared:
  // every variance, the q–w and r–v covariances, and every channel's autocovariance at a lag of
  // 0.1 s (20 and 5 samples). Bound: 4 combined standard errors plus the analytic held-noise
  // difference between the two Δt (from the discrete Lyapunov equations: ≤ 0.2 % for u, v, w,
  // 0.5 % for p, 1.5 % and 2.2 % for q and r, whose power sits near c = πV/(4b), πV/(3b)).
  const DrydenParameters<double> p = f16_gust(100);
  const Filter fine = make(p, 0.005), coarse = make(p, 0.02);
  const Run a = simulate(fine, 91, 2000000, 100, 20, 20000);
  const Run b = simulate(coarse, 92, 500000, 100, 5, 5000);
  const M6 held_fine = discrete_output_covariance(fine), held_coarse = discrete_output_covariance(coarse);
  const M6 continuous = continuous_output_covariance(fine);
  std::printf("Dryden, L = 100 ft, 1e4 s at dt = 0.005 s and 0.02 s (relative to the continuous value):\n");
  for (int ch = 0; ch < 6; ++ch) {
    const BatchEstimate ea = covariance_entry(a, ch, ch), eb = covariance_entry(b, ch, ch);
    const BatchEstimate la = lagged_entry(a, ch), lb = lagged_entry(b, ch);
    std::printf(
        "  %s: variance %+.4f (+-%.4f) vs %+.4f (+-%.4f); held-noise analytic %+.5f vs %+.5f; "
        "R(0.1 s)/R(0): %.4f vs %.4f\n",
        channel_names[ch], ea.mean / continuous(ch, ch) - 1, ea.standard_error / continuous(ch, ch),
        eb.mean / continuous(ch, ch) - 1, eb.standard_error / continuous(ch, ch),
        held_fine(ch, ch) / continuous(ch, ch) - 1, held_coarse(ch, ch) / continuous(ch, ch) - 1, la.mean / ea.mean,
        lb.mean / eb.mean);
    const double bias = std::abs(held_fine(ch, ch) - held_coarse(ch, ch));
    INFO("channel " << channel_names[ch]);
    CHECK(std::abs(ea.mean - eb.mean) < 4 * std::hypot(ea.standard_error, eb.standard_error) + bias);
    CHECK(std::abs(la.mean - lb.mean) < 4 * std::hypot(la.standard_error, lb.standard_error) + bias);
    // And each run matches its own held-noise variance (the deficit of p, q, r at 0.02 s is that
    // of holding white noise over Δt, predicted exactly, not an integration error).
    CHECK(std::abs(ea.mean - held_fine(ch, ch)) < 4 * ea.standard_error);
    CHECK(std::abs(eb.mean - held_coarse(ch, ch)) < 4 * eb.standard_error);
  }
  for (const auto& [i, j] : {std::pair<int, int>{4, 2}, std::pair<int, int>{5, 1}}) {
    const BatchEstimate ea = covariance_entry(a, i, j), eb = covariance_entry(b, i, j);
    CHECK(std::abs(ea.mean - eb.mean) <
          4 * std::hypot(ea.standard_error, eb.standard_error) + std::abs(held_fine(i, j) - held_coarse(i, j)));
  }
}

TEST_CASE("Gauss-Markov simulated variance is sigma^2 and autocorrelation exp(-|tau|/tau_c) per channel") {
  // Δt = 0.01 s, 2·10⁴ s: ≥ 10⁴ correlation times per channel, variance standard error ≤ 1.4 %.
  // The sampled held-noise process is exactly AR(1): R(kΔt)/R(0) = Φ^k = e^{−kΔt/τ}, and its
  // variance is σ² tanh(x)/x, x = Δt/(2τ), within 1e-4 of σ². Bounds: 4 standard errors.
  GaussMarkovParameters<double> p;
  p.intensity << 5.0, 4.0, 3.0, 0.05, 0.04, 0.03;
  p.correlation_time << 0.4, 0.3, 0.2, 0.1, 0.1, 0.05;
  const double dt = 0.01;
  const GaussMarkovFilter<double> f = GaussMarkovFilter<double>::create(p, dt).value();
  std::printf("Gauss-Markov, dt = 0.01 s, 2e6 steps: variance/sigma^2 and R(lag)/R(0) vs exp(-lag/tau):\n");
  for (const int lag : {5, 20, 40}) {
    const Run run = simulate(f, 606 + std::uint64_t(lag), 2000000, 100, lag, 2000);
    std::printf("  lag %2d samples:", lag);
    for (int ch = 0; ch < 6; ++ch) {
      const BatchEstimate v = covariance_entry(run, ch, ch), l = lagged_entry(run, ch);
      const double s2 = p.intensity(ch) * p.intensity(ch);
      const double expected_rho = std::exp(-lag * dt / p.correlation_time(ch));
      std::printf(" %s %.4f/%.4f(%.4f)", channel_names[ch], v.mean / s2, l.mean / v.mean, expected_rho);
      INFO("channel " << channel_names[ch] << ", lag " << lag);
      CHECK(std::abs(v.mean - s2) < 4 * v.standard_error + 1e-4 * s2);
      CHECK(std::abs(l.mean - expected_rho * s2) < 4 * l.standard_error + 1e-4 * s2);
    }
    std::printf("\n");
  }
}

TEST_CASE("Dryden gusts of a fixed seed have the same pinned bits in this -O2 TU as in the -O0 tests") {
  // Re-pinned with the φ1 form of Γ: see the -O0 test in held_noise.test.cpp.
  const std::uint64_t h = dryden_fingerprint();
  if (fma_target) {
    WARN("FMA target: the pinned bits hold only with -ffp-contract=off; got " << h);
  } else {
    CHECK(h == 0x1a3b6e90992d6c5cull);
  }
}
