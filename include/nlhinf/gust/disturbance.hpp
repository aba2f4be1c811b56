#pragma once
/// @file
/// The disturbance forces and moments of a wind gust, Eq. (56), as printed (ERRATA 11).

#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"

namespace nlhinf {

/// Eq. (56): [d_σ; d_ω] = [[−m_s S(Ω + Δω), m_s S(Σ)], [0, S(I_M Ω0) − S(Ω + Δω) I_M]] [Δσ; Δω],
/// implemented as printed (ERRATA 11): Σ = `velocity` and Ω = `body_rate` are the vehicle's TOTAL
/// velocity and body rate at that instant, Ω0 = trim.body_rate the trim rate (only in S(I_M Ω0));
/// gust = [Δσ; Δω] = [Δu, Δv, Δw, Δp, Δq, Δr] (e.g. DrydenFilter::output). Returns [d_σ; d_ω] in
/// lbf and ft·lbf (or N, N·m).
///
/// What it is: d_σ = −m_s(Ω + Δω) × Δσ + m_s Σ × Δω is exactly the change of the gyroscopic
/// force −m_s S(Ω)Σ of Eq. (12a) when Σ, Ω become Σ + Δσ, Ω + Δω. d_ω = (I_M Ω0) × Δω −
/// (Ω + Δω) × I_M Δω is the same change of −S(Ω) I_M Ω (Eq. 12b) only when Ω = Ω0; otherwise it
/// differs from it by Δω × I_M (Ω − Ω0). Not linear in [Δσ; Δω]: the terms −m_s Δω × Δσ and
/// −Δω × I_M Δω are quadratic (tests pin both facts).
/// The one home of Eq. (56): the simulator's right-hand side calls it (always inlined there).
template <class Scalar>
[[nodiscard]] EIGEN_ALWAYS_INLINE Vector6<Scalar> gust_disturbance(const MassProperties<Scalar>& body,
                                                                   const Trim<Scalar>& trim,
                                                                   const Vector3<Scalar>& velocity,
                                                                   const Vector3<Scalar>& body_rate,
                                                                   const Vector6<Scalar>& gust) noexcept {
  const Matrix3<Scalar>& im = body.inertia();
  const Vector3<Scalar> d_sigma = gust.template head<3>();  // Δσ
  const Vector3<Scalar> d_omega = gust.template tail<3>();  // Δω
  const Vector3<Scalar> rate = body_rate + d_omega;         // Ω + Δω
  const Vector3<Scalar> trim_momentum = im.lazyProduct(trim.body_rate);
  const Vector3<Scalar> gust_momentum = im.lazyProduct(d_omega);
  Vector6<Scalar> d;
  d.template head<3>() = body.mass() * (cross(velocity, d_omega) - cross(rate, d_sigma));  // Eq. (56), row 1
  d.template tail<3>() = cross(trim_momentum, d_omega) - cross(rate, gust_momentum);       // Eq. (56), row 2
  return d;
}

}  // namespace nlhinf
