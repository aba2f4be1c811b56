#pragma once
/// @file
/// Normalization of Sec. VII.B (Eqs. 57-58, ERRATA 10): reference mass m_s, length
/// r_g = sqrt(‖I_M‖/m_s), speed U0 and time r_g/U0. Barred quantities are dimensionless.

#include <cmath>
#include <limits>

#include "nlhinf/core/assert.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"

namespace nlhinf {

/// The rule a reference speed U0 obeys: finite (non_finite_input) and > 0 (non_positive_speed).
template <class Scalar>
[[nodiscard]] Status validate_speed(Scalar speed) noexcept {
  if (!detail::is_finite(speed)) return Status::non_finite_input;
  if (!(speed > Scalar(0))) return Status::non_positive_speed;
  return Status::ok;
}

/// Scale factors between physical and normalized quantities: physical = scale × normalized.
template <class Scalar>
class Normalization {
 public:
  /// Unit scales: physical = normalized.
  Normalization() noexcept : mass_(1), length_(1), speed_(1) {}

  /// From the vehicle and the reference speed U0 (the trim U0, or the rotor tip speed in hover).
  /// Statuses: non_finite_input, non_positive_speed, and scale_not_representable when a scale of
  /// Sec. VII.B (r_g, r_g/U0, the force, moment and gain scales) or the normalized vehicle is not
  /// a finite, normal number of `Scalar` (m_s = 1e-308 makes r_g overflow).
  [[nodiscard]] static Result<Normalization> create(const MassProperties<Scalar>& body,
                                                    Scalar reference_speed) noexcept {
    if (const Status s = validate_speed(reference_speed); s != Status::ok) return s;
    Normalization n;
    n.mass_ = body.mass();
    n.length_ = body.radius_of_gyration();
    n.speed_ = reference_speed;
    const auto usable = [](Scalar x) {
      using std::abs;
      return detail::is_finite(x) && abs(x) >= std::numeric_limits<Scalar>::min();
    };
    for (const Scalar x : {n.length(), n.time(), n.rate(), n.force(), n.moment(), n.inertia(), n.gain_sigma(),
                           n.gain_omega(), n.gain_omega_eps(), n.gain_eta()})
      if (!usable(x)) return Status::scale_not_representable;
    if (!MassProperties<Scalar>::create(body.mass() / n.mass(), Matrix3<Scalar>(body.inertia() / n.inertia())).ok())
      return Status::scale_not_representable;
    return n;
  }

  /// The same, and the normalized trim (Σ̄0, Ω̄0) must be finite too (scale_not_representable).
  [[nodiscard]] static Result<Normalization> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                    Scalar reference_speed) noexcept {
    Result<Normalization> n = create(body, reference_speed);
    if (!n.ok() || !trim.finite()) return n.ok() ? Status::non_finite_input : n.status();
    const Trim<Scalar> bar = n.value().normalize(trim);
    if (!bar.finite()) return Status::scale_not_representable;
    return n;
  }

  [[nodiscard]] Scalar mass() const noexcept { return mass_; }      ///< m_s
  [[nodiscard]] Scalar length() const noexcept { return length_; }  ///< r_g
  [[nodiscard]] Scalar speed() const noexcept { return speed_; }    ///< U0

  /// t = (r_g/U0) t̄.
  [[nodiscard]] Scalar time() const noexcept { return length_ / speed_; }
  /// σ = U0 σ̄, Σ0 = U0 Σ̄0.
  [[nodiscard]] Scalar velocity() const noexcept { return speed_; }
  /// ω = (U0/r_g) ω̄, Ω0 = (U0/r_g) Ω̄0.
  [[nodiscard]] Scalar rate() const noexcept { return speed_ / length_; }
  /// u_σ = (m_s U0²/r_g) ū_σ (also the disturbance force d_σ).
  [[nodiscard]] Scalar force() const noexcept { return mass_ * speed_ * speed_ / length_; }
  /// u_ω = m_s U0² ū_ω (also the disturbance moment d_ω).
  [[nodiscard]] Scalar moment() const noexcept { return mass_ * speed_ * speed_; }
  /// I_M = ‖I_M‖ Ī_M = m_s r_g² Ī_M.
  [[nodiscard]] Scalar inertia() const noexcept { return mass_ * length_ * length_; }
  /// Eq. (58): Cσ = (m_s U0/r_g) C̄σ.
  [[nodiscard]] Scalar gain_sigma() const noexcept { return mass_ * speed_ / length_; }
  /// Eq. (58): Cω = m_s U0 r_g C̄ω.
  [[nodiscard]] Scalar gain_omega() const noexcept { return mass_ * speed_ * length_; }
  /// Cωε = m_s U0² C̄ωε (ERRATA 10: from ū_ω = u_ω/(m_s U0²) in Eq. 45).
  [[nodiscard]] Scalar gain_omega_eps() const noexcept { return moment(); }
  /// Cη = Cω Cωε (…) by Eq. (41), so its scale is that of Cω times that of Cωε.
  [[nodiscard]] Scalar gain_eta() const noexcept { return gain_omega() * gain_omega_eps(); }

  /// The normalized vehicle: m̄ = 1, Ī_M = I_M/‖I_M‖ (so ‖Ī_M‖ = 1). Cannot fail for the vehicle
  /// this normalization was made from: a valid I_M divided by its own positive norm stays symmetric
  /// positive definite with the same condition number.
  [[nodiscard]] MassProperties<Scalar> normalize(const MassProperties<Scalar>& body) const noexcept {
    return MassProperties<Scalar>::create(body.mass() / mass_, Matrix3<Scalar>(body.inertia() / inertia())).value();
  }
  /// Σ̄0 = Σ0/U0, Ω̄0 = Ω0 r_g/U0.
  [[nodiscard]] Trim<Scalar> normalize(const Trim<Scalar>& trim) const noexcept {
    return Trim<Scalar>{trim.velocity / velocity(), trim.body_rate / rate()};
  }
  /// Physical gains → barred gains.
  [[nodiscard]] ControlGains<Scalar> normalize(const ControlGains<Scalar>& g) const noexcept {
    return ControlGains<Scalar>{g.c_sigma / gain_sigma(), g.c_omega / gain_omega(), g.c_omega_eps / gain_omega_eps()};
  }
  /// Barred gains → physical gains (Eq. 58).
  [[nodiscard]] ControlGains<Scalar> to_physical(const ControlGains<Scalar>& g) const noexcept {
    return ControlGains<Scalar>{g.c_sigma * gain_sigma(), g.c_omega * gain_omega(), g.c_omega_eps * gain_omega_eps()};
  }

 private:
  Scalar mass_;
  Scalar length_;
  Scalar speed_;
};

using Normalizationd = Normalization<double>;
using Normalizationf = Normalization<float>;

}  // namespace nlhinf
