#pragma once
/// @file
/// Body-axis first-order Gauss–Markov disturbance on each of the six channels Δu, Δv, Δw, Δp, Δq,
/// Δr: the gust model for hover, where the Dryden filters are singular (ERRATA 13). Same interface
/// and noise convention as DrydenFilter (unit-intensity white noise, two-sided PSD π, held over
/// the sample time with variance π/Δt), so a simulator can take either.

#include <cmath>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/matrix_exponential.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/gust/parameters.hpp"

namespace nlhinf {

/// Per-channel intensity and correlation time, in the order [Δu, Δv, Δw, Δp, Δq, Δr].
template <class Scalar>
struct GaussMarkovParameters {
  Vector6<Scalar> intensity = Vector6<Scalar>::Zero();         ///< σ_i ≥ 0 (ft/s or m/s; rad/s for p, q, r)
  Vector6<Scalar> correlation_time = Vector6<Scalar>::Ones();  ///< τ_i > 0 (s)
};

/// Six independent first-order Gauss–Markov processes (ERRATA 13), channel i:
///   H_i(s) = σ_i sqrt(2/(π τ_i)) / (s + 1/τ_i),   ẋ_i = −x_i/τ_i + σ_i sqrt(2/(π τ_i)) n_i,   y_i = x_i,
/// driven by white noise n_i of two-sided PSD π. Stationary variance π·(1/2π)∫|H_i|² dω =
/// σ_i² (2/(π τ_i))·(π τ_i/2) = σ_i², autocorrelation σ_i² e^{−|t|/τ_i}. A, B, Φ, Γ are diagonal;
/// Φ_ii = e^{−Δt/τ_i} and Γ_ii = σ_i sqrt(2/(πτ_i)) τ_i (1 − e^{−Δt/τ_i}), computed by the same
/// libm-free Van Loan exponential as the Dryden filters (2×2 per channel).
template <class Scalar>
class GaussMarkovFilter {
 public:
  static constexpr int state_size = 6;
  static constexpr int noise_size = 6;
  static constexpr int output_size = 6;
  using State = Vector6<Scalar>;
  using Noise = Vector6<Scalar>;   ///< white-noise inputs, one per channel
  using Output = Vector6<Scalar>;  ///< [Δu, Δv, Δw, Δp, Δq, Δr]
  using StateMatrix = Matrix6<Scalar>;
  using InputMatrix = Matrix6<Scalar>;
  using OutputMatrix = Matrix6<Scalar>;

  /// Validates σ_i ≥ 0, τ_i > 0 and Δt = `sample_time` > 0 (s). Statuses: non_finite_input,
  /// negative_intensity, non_positive_correlation_time, non_positive_sample_time.
  [[nodiscard]] static Result<GaussMarkovFilter> create(const GaussMarkovParameters<Scalar>& p,
                                                        Scalar sample_time) noexcept {
    using std::sqrt;
    for (int i = 0; i < 6; ++i) {
      if (const Status s = validate_intensity(p.intensity(i)); s != Status::ok) return s;
      if (const Status s = validate_correlation_time(p.correlation_time(i)); s != Status::ok) return s;
    }
    if (const Status s = validate_sample_time(sample_time); s != Status::ok) return s;

    const Scalar pi = Constants<Scalar>::pi();
    GaussMarkovFilter f;
    f.parameters_ = p;
    f.sample_time_ = sample_time;
    f.noise_variance_ = pi / sample_time;
    for (int i = 0; i < 6; ++i) {
      const Scalar tau = p.correlation_time(i);
      const Scalar a = Scalar(-1) / tau;                               // pole −1/τ
      const Scalar k = p.intensity(i) * sqrt(Scalar(2) / (pi * tau));  // σ sqrt(2/(πτ))
      const Matrix<Scalar, 1, 1> a1 = Matrix<Scalar, 1, 1>::Constant(a), k1 = Matrix<Scalar, 1, 1>::Constant(k);
      const HeldInputDiscretization<Scalar, 1, 1> d = discretize_held_input(a1, k1, sample_time);
      f.a_(i, i) = a;
      f.b_(i, i) = k;
      f.phi_(i, i) = d.phi(0, 0);
      f.gamma_(i, i) = d.gamma(0, 0);
    }
    return f;
  }

  /// ẋ = A x + B n.
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept {
    return a_.diagonal().cwiseProduct(x) + b_.diagonal().cwiseProduct(n);
  }
  /// y = x = [Δu, Δv, Δw, Δp, Δq, Δr].
  [[nodiscard]] Output output(const State& x) const noexcept { return x; }
  /// Φ x + Γ n: exact over one hold.
  [[nodiscard]] State step(const State& x, const Noise& n) const noexcept {
    return phi_.diagonal().cwiseProduct(x) + gamma_.diagonal().cwiseProduct(n);
  }
  /// Variance of each held noise sample, π/Δt.
  [[nodiscard]] Scalar noise_variance() const noexcept { return noise_variance_; }
  /// The hold interval Δt (s).
  [[nodiscard]] Scalar sample_time() const noexcept { return sample_time_; }
  /// The parameters the filter was built from.
  [[nodiscard]] const GaussMarkovParameters<Scalar>& parameters() const noexcept { return parameters_; }

  [[nodiscard]] const StateMatrix& a() const noexcept { return a_; }  ///< A = diag(−1/τ_i)
  [[nodiscard]] const InputMatrix& b() const noexcept { return b_; }  ///< B = diag(σ_i sqrt(2/(πτ_i)))
  [[nodiscard]] OutputMatrix c() const noexcept { return OutputMatrix::Identity(); }  ///< C = I
  [[nodiscard]] const StateMatrix& phi() const noexcept { return phi_; }              ///< Φ = e^{AΔt}
  [[nodiscard]] const InputMatrix& gamma() const noexcept { return gamma_; }          ///< Γ = ∫₀^Δt e^{Aτ}dτ B

 private:
  /// Zero matrices, filled by create() (a filter exists only as create() made it).
  GaussMarkovFilter() noexcept
      : a_(Matrix6<Scalar>::Zero()), b_(Matrix6<Scalar>::Zero()), phi_(Matrix6<Scalar>::Zero()),
        gamma_(Matrix6<Scalar>::Zero()) {}

  GaussMarkovParameters<Scalar> parameters_{};
  Scalar sample_time_ = Scalar(1);
  Scalar noise_variance_ = Constants<Scalar>::pi();
  StateMatrix a_;
  InputMatrix b_;
  StateMatrix phi_;
  InputMatrix gamma_;
};

using GaussMarkovParametersd = GaussMarkovParameters<double>;
using GaussMarkovParametersf = GaussMarkovParameters<float>;
using GaussMarkovFilterd = GaussMarkovFilter<double>;
using GaussMarkovFilterf = GaussMarkovFilter<float>;

}  // namespace nlhinf
