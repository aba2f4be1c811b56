#pragma once
/// @file
/// The plant: the vehicle the controller actually flies, as opposed to the model its law was
/// designed for (Sec. III). The paper's certificate assumes the plant is the model, with ideal
/// force and moment actuators, no delay and exact measurements; a Plant states how the true
/// vehicle differs — its own m_s and I_M, a lag per control channel between the commanded and the
/// applied force or moment, a pure transport delay of the whole command, and sensor biases and
/// noise (docs/robustness.md).
///
/// Actuator of channel j (fx, fy, fz, l, m, n), applied a_j for commanded v_j:
///   ideal          a_j = v_j                                   (τ_j = 0 and ω_j = 0)
///   first order    τ_j ȧ_j = v_j − a_j                         (τ_j > 0)
///   second order   ä_j = ω_j² (v_j − a_j) − 2 ζ_j ω_j ȧ_j       (ω_j > 0)
/// each with unit static gain, and optionally a rate limit R_j: |ȧ_j| ≤ R_j (first order: the rate
/// clamped, ȧ = clamp((v − a)/τ, ±R); second order: the rate state braked to a stop at ±R over the
/// last 1 % of R, continuously, without winding up; sim/plant_loop.hpp). The delay τ_d shifts the
/// command: v(t) = u(t − τ_d).

#include <cstdint>
#include <limits>

#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// A factor on the model's mass or inertia (plant.mass_scale, plant.inertia_scale): finite, > 0.
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_plant_scale(Scalar x) noexcept {
  return detail::is_finite(x) && x > Scalar(0);
}
/// An actuator time constant or a delay (s): finite, ≥ 0 (0: none).
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_lag(Scalar x) noexcept {
  return detail::is_finite(x) && x >= Scalar(0);
}
/// A second-order actuator's natural frequency ω (rad/s): finite, > 0.
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_actuator_frequency(Scalar x) noexcept {
  return detail::is_finite(x) && x > Scalar(0);
}
/// A second-order actuator's damping ratio ζ: finite, > 0 (ζ = 0 would never settle).
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_actuator_damping(Scalar x) noexcept {
  return detail::is_finite(x) && x > Scalar(0);
}

/// An actuator rate limit (force or moment per second): > 0 (+∞: none).
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_rate_limit(Scalar x) noexcept {
  return !(x != x) && x > Scalar(0);  // NaN refused, +∞ accepted
}

/// The name of control channel j (0–5) as the CSV files and messages spell it: fx, fy, fz, l, m, n.
[[nodiscard]] constexpr const char* control_channel_name(int j) noexcept {
  constexpr const char* names[6] = {"fx", "fy", "fz", "l", "m", "n"};
  return j >= 0 && j < 6 ? names[j] : "?";
}

/// The order of one channel's actuator.
enum class ActuatorOrder { ideal, first, second };

/// The six actuators, one per control channel [fx, fy, fz, l, m, n] (see the file comment).
template <class Scalar>
struct Actuators {
  Vector6<Scalar> time_constant = Vector6<Scalar>::Zero();      ///< τ_j (s), first order when > 0
  Vector6<Scalar> natural_frequency = Vector6<Scalar>::Zero();  ///< ω_j (rad/s), second order when > 0
  Vector6<Scalar> damping = Vector6<Scalar>::Zero();            ///< ζ_j of a second-order channel
  Vector6<Scalar> rate_limit = Vector6<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());  ///< R_j

  /// The order of channel j: second when ω_j > 0, else first when τ_j > 0, else ideal.
  [[nodiscard]] ActuatorOrder order(int j) const noexcept {
    if (natural_frequency(j) > Scalar(0)) return ActuatorOrder::second;
    if (time_constant(j) > Scalar(0)) return ActuatorOrder::first;
    return ActuatorOrder::ideal;
  }
  /// The number of actuator states: 1 per first-order channel, 2 per second-order one.
  [[nodiscard]] int state_count() const noexcept {
    int n = 0;
    for (int j = 0; j < 6; ++j) n += order(j) == ActuatorOrder::second ? 2 : order(j) == ActuatorOrder::first ? 1 : 0;
    return n;
  }
  /// Whether every channel applies its command at once.
  [[nodiscard]] bool ideal() const noexcept { return state_count() == 0; }
  /// Whether channel j has a finite rate limit.
  [[nodiscard]] bool rate_limited(int j) const noexcept {
    return rate_limit(j) < std::numeric_limits<Scalar>::infinity();
  }
  /// Whether every parameter obeys its rule (τ ≥ 0; ω > 0 with ζ > 0, or both 0; R > 0, finite
  /// only on a channel with an actuator).
  [[nodiscard]] bool valid() const noexcept {
    for (int j = 0; j < 6; ++j) {
      if (!is_valid_lag(time_constant(j))) return false;
      if (!is_valid_rate_limit(rate_limit(j)) || (rate_limited(j) && order(j) == ActuatorOrder::ideal)) return false;
      const bool second = natural_frequency(j) != Scalar(0) || damping(j) != Scalar(0);
      if (second && !(is_valid_actuator_frequency(natural_frequency(j)) && is_valid_actuator_damping(damping(j))))
        return false;
    }
    return true;
  }
};

using Actuatorsd = Actuators<double>;
using Actuatorsf = Actuators<float>;

/// A sensor noise level (rms of one axis): finite, ≥ 0.
template <class Scalar>
[[nodiscard]] constexpr bool is_valid_sensor_noise(Scalar x) noexcept {
  return detail::is_finite(x) && x >= Scalar(0);
}

/// What the law measures instead of the truth: Σ̃ = Σ + b_Σ + n_Σ, Ω̃ = Ω + b_Ω + n_Ω and
/// q̃ = q ⊗ q(b_q + n_q) (core/attitude.hpp: body axes turned by the rotation vector b_q + n_q).
/// The biases b are constant; the noises n are white, drawn once per sample of the sampled-data
/// controller (an independent standard normal per axis, scaled by its rms), from a stream of their
/// own (sim/plant_loop.hpp).
template <class Scalar>
struct Sensors {
  Vector3<Scalar> velocity_bias = Vector3<Scalar>::Zero();   ///< b_Σ (ft/s or m/s)
  Vector3<Scalar> rate_bias = Vector3<Scalar>::Zero();       ///< b_Ω (rad/s)
  Vector3<Scalar> attitude_bias = Vector3<Scalar>::Zero();   ///< b_q, a rotation vector (rad)
  Vector3<Scalar> velocity_noise = Vector3<Scalar>::Zero();  ///< rms of n_Σ per axis
  Vector3<Scalar> rate_noise = Vector3<Scalar>::Zero();      ///< rms of n_Ω per axis
  Vector3<Scalar> attitude_noise = Vector3<Scalar>::Zero();  ///< rms of n_q per axis (rad)
  std::uint64_t seed = 1;                                    ///< the noise stream's seed

  [[nodiscard]] bool has_bias() const noexcept {
    return !velocity_bias.isZero(Scalar(0)) || !rate_bias.isZero(Scalar(0)) || !attitude_bias.isZero(Scalar(0));
  }
  [[nodiscard]] bool has_noise() const noexcept {
    return !velocity_noise.isZero(Scalar(0)) || !rate_noise.isZero(Scalar(0)) || !attitude_noise.isZero(Scalar(0));
  }
  /// Whether the law measures the truth.
  [[nodiscard]] bool ideal() const noexcept { return !has_bias() && !has_noise(); }
  /// Whether every value is finite and every noise level ≥ 0.
  [[nodiscard]] bool valid() const noexcept {
    for (int i = 0; i < 3; ++i)
      if (!is_valid_sensor_noise(velocity_noise(i)) || !is_valid_sensor_noise(rate_noise(i)) ||
          !is_valid_sensor_noise(attitude_noise(i)))
        return false;
    return detail::all_finite(velocity_bias) && detail::all_finite(rate_bias) && detail::all_finite(attitude_bias);
  }
};

using Sensorsd = Sensors<double>;
using Sensorsf = Sensors<float>;

/// The true vehicle: its mass properties, actuators, transport delay and sensors.
template <class Scalar>
struct Plant {
  MassProperties<Scalar> body;  ///< the true m_s and I_M
  Actuators<Scalar> actuators;  ///< ideal unless given
  Scalar delay = Scalar(0);     ///< τ_d (s) of every channel's command
  Sensors<Scalar> sensors;      ///< exact unless given

  /// The model itself: `body`, ideal actuators, no delay.
  [[nodiscard]] static Plant of(const MassProperties<Scalar>& model) noexcept {
    return Plant{model, {}, Scalar(0), {}};
  }
};

using Plantd = Plant<double>;
using Plantf = Plant<float>;

}  // namespace nlhinf
