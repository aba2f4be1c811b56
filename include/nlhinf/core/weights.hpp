#pragma once
/// @file
/// The design weights of the H∞ problem: the L2-gain bound γ and the weighting coefficients
/// ρσ, ρω, ρη (performance output h1, Eqs. 21, 37) and ρu (control effort, Eq. 4b).

#include <initializer_list>

#include "nlhinf/core/status.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// Weights of Eqs. (4b), (21), (37). Dimensionless in normalized units (Sec. VII.B).
template <class Scalar>
struct DesignWeights {
  Scalar gamma = Scalar(2);      ///< γ: required L2-gain bound, Eq. (22)
  Scalar rho_sigma = Scalar(1);  ///< ρσ: velocity-error weight in h1
  Scalar rho_omega = Scalar(1);  ///< ρω: body-rate-error weight in h1
  Scalar rho_eta = Scalar(1);    ///< ρη: attitude (geodesic distance) weight in h1, Eq. (37)
  Scalar rho_u = Scalar(1);      ///< ρu: control-effort weight, Eq. (4b)

  /// The coefficient (1/γ² − 1/ρu²) of every HJPDI of the paper; negative iff γ > ρu.
  [[nodiscard]] Scalar hjpdi_coefficient() const noexcept {
    return Scalar(1) / (gamma * gamma) - Scalar(1) / (rho_u * rho_u);
  }

  /// γ²ρu²/(γ² − ρu²) = 1/(1/ρu² − 1/γ²), the factor in front of every gain bound (Eqs. 30, 43, 49, 53).
  [[nodiscard]] Scalar bound_factor() const noexcept { return -Scalar(1) / hjpdi_coefficient(); }
};

/// The rule every weight obeys: finite (non_finite_input) and > 0 (non_positive_weight).
template <class Scalar>
[[nodiscard]] Status validate_weight(Scalar x) noexcept {
  if (!detail::is_finite(x)) return Status::non_finite_input;
  if (!(x > Scalar(0))) return Status::non_positive_weight;
  return Status::ok;
}

/// Checks every weight (validate_weight, in the order γ, ρσ, ρω, ρη, ρu), then γ > ρu
/// (gamma_not_above_rho_u): the paper's bounds need γ² − ρu² > 0 ("for a meaningful solution ...
/// γ needs to be greater than ρu", Sec. V).
template <class Scalar>
[[nodiscard]] Status validate(const DesignWeights<Scalar>& w) noexcept {
  for (const Scalar x : {w.gamma, w.rho_sigma, w.rho_omega, w.rho_eta, w.rho_u})
    if (const Status s = validate_weight(x); s != Status::ok) return s;
  if (!(w.gamma > w.rho_u)) return Status::gamma_not_above_rho_u;
  return Status::ok;
}

using DesignWeightsd = DesignWeights<double>;
using DesignWeightsf = DesignWeights<float>;

}  // namespace nlhinf
