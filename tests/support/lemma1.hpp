#pragma once
// Lemma 1's dissipation identity, for any mode exposing the paper's f, g, E, h1 and law.

#include <cmath>

#include "nlhinf/core/weights.hpp"

namespace nlhinf::test {

/// Both sides of the identity obtained by completing squares in the proof of Lemma 1:
///   ∂Eᵀ(f + g1 d + g2 u) + ½(h1ᵀh1 + ρu²|u|²) − ½γ²|d|²  =  HJPDI(x) − ½γ²|d − d*|²,
/// with u = −ρu⁻² g2ᵀ∂E (Eq. 6) and d* = γ⁻² g1ᵀ∂E, for every disturbance d; `scale` is the sum of
/// the magnitudes of the terms that cancel (the rounding reference).
struct DissipationIdentity {
  double lhs, rhs, scale;
};

template <class Mode>
DissipationIdentity dissipation_identity(const Mode& mode, const typename Mode::State& x,
                                         const typename Mode::Disturbance& d, const DesignWeights<double>& w) {
  const typename Mode::State grad = mode.lyapunov_gradient(x);
  const auto g = mode.input_matrix();
  const typename Mode::Control u = mode.control(x);
  const typename Mode::Disturbance d_star = g.transpose() * grad / (w.gamma * w.gamma);
  DissipationIdentity r;
  r.lhs = grad.dot(mode.dynamics(x, u, d)) +
          0.5 * (mode.performance(x).squared() + w.rho_u * w.rho_u * u.squaredNorm()) -
          0.5 * w.gamma * w.gamma * d.squaredNorm();
  r.rhs = mode.hjpdi(x) - 0.5 * w.gamma * w.gamma * (d - d_star).squaredNorm();
  r.scale = std::abs(grad.dot(mode.drift(x))) + std::abs(grad.dot(g * u)) + std::abs(grad.dot(g * d)) +
            mode.performance(x).squared() + w.rho_u * w.rho_u * u.squaredNorm() + w.gamma * w.gamma * d.squaredNorm();
  return r;
}

/// A disturbance of the same order as the worst one at x (so neither side is negligible).
template <class Mode, class Rng>
typename Mode::Disturbance disturbance_near_worst(const Mode& mode, const typename Mode::State& x, Rng& rng) {
  const double size = (mode.input_matrix().transpose() * mode.lyapunov_gradient(x)).norm() + 1e-300;
  return rng.template vector<double, Mode::Disturbance::RowsAtCompileTime>(1) * size;
}

}  // namespace nlhinf::test
