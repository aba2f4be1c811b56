#pragma once
/// @file
/// The analytic gain bounds that several modes share: the velocity gain of Eqs. (30a), (43b) and
/// (53), and the attitude gain of Eqs. (43a) and (49). Each mode's own bounds (its gain_bounds())
/// call these.

#include <cmath>
#include <limits>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// The bound of Eq. (43a) (and of Eq. 49, first part): Cωε > sqrt(ρη π² ρu² γ² / (γ² − ρu²)).
/// +∞ when γ ≤ ρu.
template <class Scalar>
[[nodiscard]] Scalar attitude_gain_bound(const DesignWeights<Scalar>& w) noexcept {
  using std::sqrt;
  if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
  const Scalar pi = Constants<Scalar>::pi();
  return sqrt(w.rho_eta * pi * pi * w.bound_factor());
}

/// The bound of Eqs. (30a), (43b), (53): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))). +∞ when γ ≤ ρu.
template <class Scalar>
[[nodiscard]] Scalar velocity_gain_bound(const MassProperties<Scalar>& body, const DesignWeights<Scalar>& w) noexcept {
  using std::sqrt;
  if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
  return sqrt(body.mass() * w.rho_sigma * w.bound_factor() / Scalar(2));
}

}  // namespace nlhinf
