#pragma once
// Shared evidence for the gust tests: the F-16 gust parameters of Sec. VII, Lyapunov solvers (by
// Kronecker products and Eigen's dense LU: independent of the filter code), the six MIL-F-8785C
// transfer functions written directly from the specification (not from the realization), and
// batch-means statistics for correlated samples.

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <vector>

#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/held_noise.hpp"

namespace nlhinf::gust_test {

constexpr double pi = 3.14159265358979323846;
constexpr double f16_speed = 500.0;  // ft/s: the paper's U0 ≈ |Σ0| = 500.4 ft/s
constexpr double f16_span = 30.0;    // ft: F-16 wing span (30 ft, without missiles)

/// F-16 gusts at scale length L (ft) with the thunderstorm intensity of Eq. (55).
inline DrydenParameters<double> f16_gust(double scale_length) {
  return DrydenParameters<double>{f16_speed, scale_length, thunderstorm_intensity(scale_length, UnitSystem::imperial),
                                  f16_span};
}

/// Solves A P + P Aᵀ + Q = 0 (continuous Lyapunov) by (I ⊗ A + A ⊗ I) vec P = −vec Q.
template <int N>
Eigen::Matrix<double, N, N> continuous_lyapunov(const Eigen::Matrix<double, N, N>& a,
                                                const Eigen::Matrix<double, N, N>& q) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(N * N, N * N);
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) k.block(i * N, j * N, N, N) += a(i, j) * id;  // A ⊗ I (column-major vec)
  for (int i = 0; i < N; ++i) k.block(i * N, i * N, N, N) += a;               // I ⊗ A
  const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), N * N);
  const Eigen::VectorXd vp = k.partialPivLu().solve(-vq);
  Eigen::Matrix<double, N, N> p = Eigen::Map<const Eigen::Matrix<double, N, N>>(vp.data());
  return 0.5 * (p + p.transpose());
}

/// Solves P = Φ P Φᵀ + W (discrete Lyapunov) by (I − Φ ⊗ Φ) vec P = vec W.
template <int N>
Eigen::Matrix<double, N, N> discrete_lyapunov(const Eigen::Matrix<double, N, N>& phi,
                                              const Eigen::Matrix<double, N, N>& w) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Identity(N * N, N * N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) k.block(i * N, j * N, N, N) -= phi(i, j) * Eigen::Matrix<double, N, N>(phi);
  const Eigen::VectorXd vw = Eigen::Map<const Eigen::VectorXd>(w.data(), N * N);
  const Eigen::VectorXd vp = k.partialPivLu().solve(vw);
  Eigen::Matrix<double, N, N> p = Eigen::Map<const Eigen::Matrix<double, N, N>>(vp.data());
  return 0.5 * (p + p.transpose());
}

/// Stationary output covariance C P Cᵀ of the continuous filters under PSD-π noise:
/// A P + P Aᵀ + π B Bᵀ = 0.
inline Eigen::Matrix<double, 6, 6> continuous_output_covariance(const DrydenFilter<double>& f) {
  const Eigen::Matrix<double, 8, 8> q = pi * f.b() * f.b().transpose();
  const Eigen::Matrix<double, 8, 8> p = continuous_lyapunov<8>(f.a(), q);
  return f.c() * p * f.c().transpose();
}

/// Stationary output covariance of the held-noise recursion x_{k+1} = Φ x_k + Γ n_k,
/// n_k ~ N(0, π/Δt): P = Φ P Φᵀ + (π/Δt) Γ Γᵀ.
inline Eigen::Matrix<double, 6, 6> discrete_output_covariance(const DrydenFilter<double>& f) {
  const Eigen::Matrix<double, 8, 8> w = f.noise_variance() * f.gamma() * f.gamma().transpose();
  const Eigen::Matrix<double, 8, 8> p = discrete_lyapunov<8>(f.phi(), w);
  return f.c() * p * f.c().transpose();
}

/// The MIL-F-8785C Dryden forms at s, written from the specification (one σ, L on all axes, the
/// upper signs of ∓/± for q/r: docs/gust-model.md). Index: 0 u, 1 v, 2 w, 3 p, 4 q (per unit n_w),
/// 5 r (per unit n_v).
inline std::complex<double> specification_transfer(const DrydenParameters<double>& p, int channel,
                                                   std::complex<double> s) {
  const double v = p.speed, l = p.scale_length, sigma = p.intensity, b = p.span;
  const double sqrt3 = std::sqrt(3.0);
  const auto h_u = sigma * std::sqrt(2 * v / (pi * l)) / (s + v / l);  // Eq. (54)
  const auto h_vw =
      sigma * std::sqrt(l / (pi * v)) * (1.0 + sqrt3 * l * s / v) / ((1.0 + l * s / v) * (1.0 + l * s / v));
  const auto h_p =
      sigma * std::sqrt(0.8 / v) * std::pow(pi / (4 * b), 1.0 / 6) / (std::cbrt(l) * (1.0 + 4 * b * s / (pi * v)));
  switch (channel) {
    case 0: return h_u;
    case 1:
    case 2: return h_vw;
    case 3: return h_p;
    case 4: return -(s / v) / (1.0 + 4 * b * s / (pi * v)) * h_vw;
    default: return (s / v) / (1.0 + 3 * b * s / (pi * v)) * h_vw;
  }
}

/// The noise input each output channel responds to (q to n_w, r to n_v).
constexpr int noise_of_channel[6] = {0, 1, 2, 3, 2, 1};

/// ∫₀^∞ |H(jω)|² dω (= π·∫|H|² dω/(2π), the variance under PSD-π noise) by composite Simpson on
/// ω = w0 tan θ, θ ∈ [0, π/2): the integrand |H|² w0 sec²θ is smooth and finite at π/2 for the
/// strictly proper forms (|H|² ~ ω⁻²).
inline double quadrature_variance(const DrydenParameters<double>& p, int channel, double w0, int intervals) {
  const double top = pi / 2;
  const double h = top / intervals;
  auto f = [&](double theta) {
    if (theta >= top) {
      // Limit θ → π/2: |H|² ω² → lim |s H(s)|² as s → ∞, times w0⁻¹ (sec²θ = 1 + ω²/w0²).
      const std::complex<double> big(0, 1e9 * w0);
      const double g = std::norm(big * specification_transfer(p, channel, big));
      return g / w0;
    }
    const double t = std::tan(theta);
    const double omega = w0 * t;
    return std::norm(specification_transfer(p, channel, {0, omega})) * w0 * (1 + t * t);
  };
  double sum = f(0) + f(top);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3;
}

/// Mean and standard error of the mean of a correlated series from B batch means (the batches
/// must be much longer than the correlation time; the tests use ≥ 100 correlation times).
struct BatchEstimate {
  double mean = 0;
  double standard_error = 0;
};

inline BatchEstimate batch_means(const std::vector<double>& batches) {
  BatchEstimate e;
  const double n = double(batches.size());
  for (const double b : batches) e.mean += b;
  e.mean /= n;
  double ss = 0;
  for (const double b : batches) ss += (b - e.mean) * (b - e.mean);
  e.standard_error = std::sqrt(ss / (n - 1) / n);
  return e;
}

/// Whether this build may contract a·b + c into a fused multiply-add (an FMA target): results
/// are then still deterministic for one binary, but not bit-identical to a non-FMA build unless
/// compiled with -ffp-contract=off, so the pinned bit patterns are not checked there.
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA) || defined(__FP_FAST_FMA)
constexpr bool fma_target = true;
#else
constexpr bool fma_target = false;
#endif

/// FNV-1a 64 over the bit patterns of doubles.
class Fingerprint {
 public:
  void add(double x) {
    std::uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    for (int byte = 0; byte < 8; ++byte) {
      hash_ ^= (b >> (8 * byte)) & 0xffu;
      hash_ *= 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

/// The bits of 1000 held-noise steps of the F-16 Dryden gusts (Lw = 1750 ft, Δt = 0.01 s,
/// seed 1, run 0): the whole chain Philox → Box–Muller → Van Loan Φ, Γ → step → output.
inline std::uint64_t dryden_fingerprint() {
  const DrydenFilter<double> f = DrydenFilter<double>::create(f16_gust(1750), 0.01).value();
  HeldNoiseSource<DrydenFilter<double>> noise(1, 0, f);
  DrydenFilter<double>::State x = DrydenFilter<double>::State::Zero();
  Fingerprint h;
  for (int k = 0; k < 1000; ++k) {
    x = f.step(x, noise.next());
    const auto y = f.output(x);
    for (int i = 0; i < 6; ++i) h.add(y(i));
  }
  return h.value();
}

}  // namespace nlhinf::gust_test
