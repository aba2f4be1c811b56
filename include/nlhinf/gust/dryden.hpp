#pragma once
/// @file
/// The Dryden wind-gust shaping filters of Sec. VII.A (Eq. 54, Fig. 2): MIL-F-8785C's six forms
/// for Δσ = [Δu, Δv, Δw] and Δω = [Δp, Δq, Δr], with one σ_w and L_w on every axis as in the paper
/// (ERRATA 12), driven by unit-intensity white noise (two-sided PSD π, i.e. one-sided PSD 1 per
/// rad/s, so that the u-channel variance is exactly σ_w²), and their exact discretization for
/// noise held over a sample time. σ_w from the thunderstorm law of Eq. (55). docs/gust-model.md
/// derives every matrix.

#include <cmath>
#include <initializer_list>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/matrix_exponential.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/core/units.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/gust/parameters.hpp"
#include "nlhinf/gust/portable_math.hpp"

namespace nlhinf {

/// Eq. (55), the thunderstorm law: σ_w = σ_w1750 · sqrt(L / 1750 ft) with σ_w1750 = 21 ft/s;
/// in SI the same law, σ_w = 6.4008 m/s · sqrt(L / 533.4 m) (21 ft/s and 1750 ft times 0.3048
/// exactly). `scale_length` in ft or m; the result in ft/s or m/s. L < 0 gives NaN, which
/// DrydenFilter::create refuses (non_finite_input).
template <class Scalar>
[[nodiscard]] Scalar thunderstorm_intensity(Scalar scale_length, UnitSystem units) noexcept {
  using std::sqrt;
  const bool si = units == UnitSystem::si;
  const Scalar reference_intensity = si ? Scalar(6.4008) : Scalar(21);  // σ_w1750 (Eq. 55)
  const Scalar reference_length = si ? Scalar(533.4) : Scalar(1750);    // 1750 ft
  return reference_intensity * sqrt(scale_length / reference_length);   // Eq. (55)
}

/// What the Dryden filters need (any consistent units: ft and ft/s, or m and m/s).
template <class Scalar>
struct DrydenParameters {
  Scalar speed{};         ///< V_t > 0: the vehicle's true airspeed (the simulator passes |Σ0|)
  Scalar scale_length{};  ///< L_w > 0: turbulence scale length, on every axis (ERRATA 12)
  Scalar intensity{};     ///< σ_w ≥ 0: rms gust velocity, on every axis (e.g. Eq. 55)
  Scalar span{};          ///< b > 0: the wing span (MIL-F-8785C's b; Fig. 2's "semispan" is ERRATA 12)
};

/// The six MIL-F-8785C Dryden filters as one linear system ẋ = A x + B n, y = C x, with
/// n = [n_u, n_v, n_w, n_p] four independent white noises of two-sided PSD π (unit intensity) and
/// y = [Δu, Δv, Δw, Δp, Δq, Δr]. With a = V/L_w, c_p = πV/(4b), c_q = πV/(4b), c_r = πV/(3b):
///
///   H_u(s) = σ_w sqrt(2V/(πL_w)) / (s + V/L_w)                                   Eq. (54); 8785C
///   H_v(s) = σ_w sqrt(L_w/(πV)) (1 + √3 L_w s/V) / (1 + L_w s/V)²                MIL-F-8785C
///   H_w(s) = σ_w sqrt(L_w/(πV)) (1 + √3 L_w s/V) / (1 + L_w s/V)²  (own noise)  MIL-F-8785C
///   H_p(s) = σ_w sqrt(0.8/V) (π/(4b))^{1/6} / (L_w^{1/3} (1 + 4bs/(πV)))          MIL-F-8785C
///   Δq     = −(s/V) / (1 + 4bs/(πV)) · Δw      (driven by the w channel)         MIL-F-8785C
///   Δr     = +(s/V) / (1 + 3bs/(πV)) · Δv      (driven by the v channel)         MIL-F-8785C
///
/// Sign convention (MIL-F-8785C prints ∓ for q and ± for r; we take the upper signs): the gust
/// rates are p_g = ∂w_g/∂y, q_g = −∂w_g/∂x, r_g = ∂v_g/∂x (Etkin; MIL-HDBK-1797), so that with
/// Taylor's frozen field, ∂/∂x = (1/V) ∂/∂t, the q channel is −(s/V)·lag of w and r is +(s/V)·lag
/// of v. Consequence, pinned by a test: E[Δq Δw] < 0 and E[Δr Δv] > 0.
///
/// State (8, every form realized minimally, gains in B so that states carry physical units):
///   x0        Δu                       ẋ0 = −a x0 + σ_w sqrt(2a/π) n_u
///   x1, x2    v: lag and double lag    ẋ1 = −a x1 + σ_w sqrt(a/π) n_v,  ẋ2 = a (x1 − x2)
///                                      Δv = √3 x1 + (1 − √3) x2
///   x3, x4    w: the same with n_w      Δw = √3 x3 + (1 − √3) x4
///   x5        Δp                       ẋ5 = −c_p x5 + c_p K_p n_p,  K_p = σ_w sqrt(0.8/V) (π/(4b L_w²))^{1/6}
///   x6        lagged Δw                ẋ6 = c_q (Δw − x6),  Δq = −(c_q/V) (Δw − x6)
///   x7        lagged Δv                ẋ7 = c_r (Δv − x7),  Δr = +(c_r/V) (Δv − x7)
/// (s/V)/(1 + s/c) = (c/V)(1 − c/(s + c)), and Δw, Δv have no feedthrough, so all six outputs are
/// strictly proper: y = C x.
///
/// Held noise: n_k ~ N(0, π/Δt) per channel, constant on [kΔt, (k+1)Δt) — the sampled-and-held
/// version of PSD-π white noise; step() is exact for it: x_{k+1} = Φ x_k + Γ n_k (Van Loan).
/// V → 0 is singular (a = V/L_w → 0 while c_q/V stays): create() refuses it (non_positive_speed);
/// hover needs the Gauss–Markov model (gust/gauss_markov.hpp, ERRATA 13).
template <class Scalar>
class DrydenFilter {
 public:
  static constexpr int state_size = 8;
  static constexpr int noise_size = 4;
  static constexpr int output_size = 6;
  using State = Vector<Scalar, state_size>;
  using Noise = Vector<Scalar, noise_size>;  ///< white-noise inputs [n_u, n_v, n_w, n_p]
  using Output = Vector6<Scalar>;            ///< [Δu, Δv, Δw, Δp, Δq, Δr]
  using StateMatrix = Matrix<Scalar, state_size, state_size>;
  using InputMatrix = Matrix<Scalar, state_size, noise_size>;
  using OutputMatrix = Matrix<Scalar, output_size, state_size>;

  /// Validates the parameters and the hold interval Δt = `sample_time` (> 0, in s) and builds
  /// A, B, C, Φ, Γ. Statuses: non_finite_input, non_positive_speed (hover: use Gauss–Markov),
  /// non_positive_scale_length, negative_intensity, non_positive_span, non_positive_sample_time.
  [[nodiscard]] static Result<DrydenFilter> create(const DrydenParameters<Scalar>& p, Scalar sample_time) noexcept {
    using std::sqrt;
    for (const Status s : {validate_speed(p.speed), validate_scale_length(p.scale_length),
                           validate_intensity(p.intensity), validate_span(p.span), validate_sample_time(sample_time)})
      if (s != Status::ok) return s;

    const Scalar pi = Constants<Scalar>::pi();
    const Scalar sqrt3 = Constants<Scalar>::sqrt3();
    const Scalar v = p.speed, l = p.scale_length, sigma = p.intensity, b = p.span;
    const Scalar a = v / l;                               // u, v, w pole V/L_w (Eq. 54)
    const Scalar c_p = pi * v / (Scalar(4) * b);          // p pole: 1 + 4bs/(πV)
    const Scalar c_q = pi * v / (Scalar(4) * b);          // q lag:  1 + 4bs/(πV)
    const Scalar c_r = pi * v / (Scalar(3) * b);          // r lag:  1 + 3bs/(πV)
    const Scalar k_u = sigma * sqrt(Scalar(2) * a / pi);  // Eq. (54): σ_w sqrt(2V/(πL_w))
    const Scalar k_v = sigma * sqrt(a / pi);              // σ_w sqrt(L_w/(πV))·(V/L_w)
    const Scalar k_p =                                    // σ_w sqrt(0.8/V)(π/(4b))^{1/6}/L_w^{1/3}
        sigma * sqrt(Scalar(0.8) / v * detail::portable_cbrt(pi / (Scalar(4) * b * l * l)));

    DrydenFilter f;
    f.parameters_ = p;
    f.sample_time_ = sample_time;
    f.noise_variance_ = pi / sample_time;

    StateMatrix& am = f.a_;
    am.setZero();
    am(0, 0) = -a;  // u
    am(1, 1) = -a;  // v: first lag
    am(2, 1) = a;   //    second lag
    am(2, 2) = -a;
    am(3, 3) = -a;  // w: first lag
    am(4, 3) = a;   //    second lag
    am(4, 4) = -a;
    am(5, 5) = -c_p;         // p
    am(6, 3) = c_q * sqrt3;  // q lag of Δw = √3 x3 + (1 − √3) x4
    am(6, 4) = c_q * (Scalar(1) - sqrt3);
    am(6, 6) = -c_q;
    am(7, 1) = c_r * sqrt3;  // r lag of Δv = √3 x1 + (1 − √3) x2
    am(7, 2) = c_r * (Scalar(1) - sqrt3);
    am(7, 7) = -c_r;

    InputMatrix& bm = f.b_;
    bm.setZero();
    bm(0, 0) = k_u;
    bm(1, 1) = k_v;
    bm(3, 2) = k_v;
    bm(5, 3) = c_p * k_p;

    OutputMatrix& cm = f.c_;
    cm.setZero();
    cm(0, 0) = Scalar(1);  // Δu
    cm(1, 1) = sqrt3;      // Δv: (√3 s + a)/(s + a)² numerator
    cm(1, 2) = Scalar(1) - sqrt3;
    cm(2, 3) = sqrt3;  // Δw
    cm(2, 4) = Scalar(1) - sqrt3;
    cm(3, 5) = Scalar(1);        // Δp
    const Scalar gq = -c_q / v;  // Δq = −(c_q/V)(Δw − x6)  (upper sign)
    cm(4, 3) = gq * sqrt3;
    cm(4, 4) = gq * (Scalar(1) - sqrt3);
    cm(4, 6) = -gq;
    const Scalar gr = c_r / v;  // Δr = +(c_r/V)(Δv − x7)  (upper sign)
    cm(5, 1) = gr * sqrt3;
    cm(5, 2) = gr * (Scalar(1) - sqrt3);
    cm(5, 7) = -gr;

    const HeldInputDiscretization<Scalar, state_size, noise_size> d = discretize_held_input(am, bm, sample_time);
    f.phi_ = d.phi;
    f.gamma_ = d.gamma;
    return f;
  }

  /// ẋ = A x + B n: the continuous filters for a noise value n (e.g. held over the current sample).
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept { return a_ * x + b_ * n; }

  /// y = C x = [Δu, Δv, Δw, Δp, Δq, Δr] (ft/s or m/s, and rad/s).
  [[nodiscard]] Output output(const State& x) const noexcept { return c_ * x; }

  /// The state one sample time later with n held over it: Φ x + Γ n, exact.
  [[nodiscard]] State step(const State& x, const Noise& n) const noexcept { return phi_ * x + gamma_ * n; }

  /// Variance of each held noise sample, π/Δt: the hold of two-sided-PSD-π white noise.
  [[nodiscard]] Scalar noise_variance() const noexcept { return noise_variance_; }
  /// The hold interval Δt (s).
  [[nodiscard]] Scalar sample_time() const noexcept { return sample_time_; }
  /// The parameters the filter was built from.
  [[nodiscard]] const DrydenParameters<Scalar>& parameters() const noexcept { return parameters_; }

  [[nodiscard]] const StateMatrix& a() const noexcept { return a_; }          ///< A
  [[nodiscard]] const InputMatrix& b() const noexcept { return b_; }          ///< B
  [[nodiscard]] const OutputMatrix& c() const noexcept { return c_; }         ///< C
  [[nodiscard]] const StateMatrix& phi() const noexcept { return phi_; }      ///< Φ = e^{AΔt}
  [[nodiscard]] const InputMatrix& gamma() const noexcept { return gamma_; }  ///< Γ = ∫₀^Δt e^{Aτ}dτ B

 private:
  /// Zero matrices, filled by create() (a filter exists only as create() made it).
  DrydenFilter() noexcept
      : a_(StateMatrix::Zero()), b_(InputMatrix::Zero()), c_(OutputMatrix::Zero()), phi_(StateMatrix::Zero()),
        gamma_(InputMatrix::Zero()) {}

  DrydenParameters<Scalar> parameters_{};
  Scalar sample_time_ = Scalar(1);
  Scalar noise_variance_ = Constants<Scalar>::pi();
  StateMatrix a_;
  InputMatrix b_;
  OutputMatrix c_;
  StateMatrix phi_;
  InputMatrix gamma_;
};

using DrydenParametersd = DrydenParameters<double>;
using DrydenParametersf = DrydenParameters<float>;
using DrydenFilterd = DrydenFilter<double>;
using DrydenFilterf = DrydenFilter<float>;

}  // namespace nlhinf
