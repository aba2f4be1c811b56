#pragma once
/// @file
/// Feedback gains of the proportional laws, which of them a law uses, and the attitude gain Cη
/// tied to them by Eq. (41).

#include "nlhinf/core/status.hpp"
#include "nlhinf/core/weights.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// Gains of the proportional laws (Eqs. 31, 45, 48, 52). Units (physical): Cσ force/velocity,
/// Cω moment/rate, Cωε moment. A law reads only the gains of its GainSet.
template <class Scalar>
struct ControlGains {
  Scalar c_sigma{};      ///< Cσ
  Scalar c_omega{};      ///< Cω
  Scalar c_omega_eps{};  ///< Cωε (velocity + attitude and hover modes)

  /// Gain i: 0 = Cσ, 1 = Cω, 2 = Cωε.
  [[nodiscard]] constexpr Scalar operator[](int i) const noexcept {
    return i == 0 ? c_sigma : i == 1 ? c_omega : c_omega_eps;
  }
};

/// Which of Cσ, Cω, Cωε (gains 0, 1, 2) a law feeds back.
struct GainSet {
  bool c_sigma = false;
  bool c_omega = false;
  bool c_omega_eps = false;  ///< and so Cη of Eq. (41)

  /// Whether gain i (0 = Cσ, 1 = Cω, 2 = Cωε) is used.
  [[nodiscard]] constexpr bool uses(int i) const noexcept {
    return i == 0 ? c_sigma : i == 1 ? c_omega : i == 2 ? c_omega_eps : false;
  }
  /// How many gains are used: the size of a design's decision vector.
  [[nodiscard]] constexpr int count() const noexcept { return int(c_sigma) + int(c_omega) + int(c_omega_eps); }
};

/// ok when each gain of `used` is finite (non_finite_input) and > 0 (non_positive_gain): E > 0
/// needs every gain positive (Eqs. 25, 39, 47, 51). Unused gains are not read.
template <class Scalar>
[[nodiscard]] Status validate(const ControlGains<Scalar>& g, GainSet used) noexcept {
  for (int i = 0; i < 3; ++i)
    if (used.uses(i) && !detail::is_finite(g[i])) return Status::non_finite_input;
  for (int i = 0; i < 3; ++i)
    if (used.uses(i) && !(g[i] > Scalar(0))) return Status::non_positive_gain;
  return Status::ok;
}

/// Eq. (41): Cη = Cω Cωε (1/ρu² − 1/γ²), the choice that cancels the εᵀω coupling in Eq. (40).
template <class Scalar>
[[nodiscard]] Scalar attitude_gain_eta(const ControlGains<Scalar>& g, const DesignWeights<Scalar>& w) noexcept {
  return -g.c_omega * g.c_omega_eps * w.hjpdi_coefficient();
}

using ControlGainsd = ControlGains<double>;
using ControlGainsf = ControlGains<float>;

}  // namespace nlhinf
