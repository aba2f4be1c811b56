#pragma once
/// @file
/// The flight-software form of the control laws: a sampled-data controller for one mode. At each
/// sample instant t_k = k/f_s it takes the measured state (velocity Σ, body rate Ω, attitude q),
/// evaluates the mode's law (Eq. 31, 45, 48 and/or 52) on the deviations from the trim, clamps
/// each axis to its saturation limit, and returns the force and moment commands with a status
/// word. The command is meant to be held until the next sample (zero-order hold).
///
/// Real-time grade: Eigen only, fixed-size, noexcept, no heap, O(1) per sample (a handful of
/// 3-vector operations, one square root when the quaternion must be rescaled). The laws are
/// static (no controller state), so the sample rate does not enter the computation: it is the
/// caller's loop rate. The paper's stability and L2-gain claims are for the continuous law with
/// unbounded u; docs/simulation.md ("Sampled-data controller") shows what sampling and
/// saturation do to them.
///
/// Commands are the feedback u = [u_σ; u_ω] of Eq. (14) about the trim: the trim force and moment
/// (u_Ω0 = Ω0 × I_M Ω0 below Eq. 13, zero when Ω0 = 0) are the vehicle's, not the feedback's, and
/// the limits bound u.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// The rule one saturation limit obeys: > 0 (non_positive_limit), +∞ allowed (that axis is
/// unlimited), NaN and −∞ refused (non_finite_input).
template <class Scalar>
[[nodiscard]] Status validate_limit(Scalar limit) noexcept {
  if (limit != limit || limit == -std::numeric_limits<Scalar>::infinity()) return Status::non_finite_input;
  return limit > Scalar(0) ? Status::ok : Status::non_positive_limit;
}

/// Per-axis bounds on the feedback command: |u_σ,i| ≤ force(i), |u_ω,i| ≤ moment(i), physical
/// units (lbf or N, ft·lbf or N·m) in body axes. +∞ (the default) leaves an axis unlimited.
template <class Scalar>
struct SaturationLimits {
  Vector3<Scalar> force = Vector3<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());   ///< X, Y, Z
  Vector3<Scalar> moment = Vector3<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());  ///< L, M, N

  /// No limit on any axis.
  [[nodiscard]] static SaturationLimits unlimited() noexcept { return SaturationLimits{}; }
  /// True when no axis has a finite limit.
  [[nodiscard]] bool is_unlimited() const noexcept {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    return (force.array() == inf).all() && (moment.array() == inf).all();
  }
  /// validate_limit on every axis: ok, non_finite_input (a NaN or −∞; reported first) or
  /// non_positive_limit (a limit ≤ 0).
  [[nodiscard]] Status validate() const noexcept {
    Status s = Status::ok;
    for (int i = 0; i < 6; ++i) {
      const Status axis = validate_limit(i < 3 ? force(i) : moment(i - 3));
      if (axis == Status::non_finite_input) return axis;
      if (axis != Status::ok) s = axis;
    }
    return s;
  }
};

/// What the vehicle's sensors and estimator give the controller at a sample instant, total
/// (not deviation) quantities in body axes, physical units.
template <class Scalar>
struct Measurement {
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();   ///< Σ (ft/s or m/s)
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();  ///< Ω (rad/s)
  Quaternion<Scalar> attitude =
      Quaternion<Scalar>(Scalar(1), Scalar(0), Scalar(0), Scalar(0));  ///< q = [η, ε] (ERRATA 7)
};

/// The status word of one sample: a bit mask (0 = a clean sample).
///
///   bit   meaning
///   0-2   the force command was clamped on X, Y, Z
///   3-5   the moment command was clamped on L, M, N
///   6     input rejected: a measurement the mode uses was NaN/∞, its quaternion had zero norm,
///         or the law's command overflowed; the previous command is returned (zero before the
///         first accepted sample) and no saturation bit is set
///   7     the quaternion's norm was off by more than √ε (|‖q‖² − 1| > √ε): q was rescaled to
///         unit norm before use (the estimator is drifting)
///
/// Bits 0-5 follow the order of u = [u_σ; u_ω]: bit i is axis i of the command.
struct ControllerStatus {
  std::uint32_t bits = 0;

  static constexpr std::uint32_t saturated_force_x = 1u << 0;
  static constexpr std::uint32_t saturated_force_y = 1u << 1;
  static constexpr std::uint32_t saturated_force_z = 1u << 2;
  static constexpr std::uint32_t saturated_moment_l = 1u << 3;
  static constexpr std::uint32_t saturated_moment_m = 1u << 4;
  static constexpr std::uint32_t saturated_moment_n = 1u << 5;
  static constexpr std::uint32_t saturated_force = 0x07u;   ///< any force axis
  static constexpr std::uint32_t saturated_moment = 0x38u;  ///< any moment axis
  static constexpr std::uint32_t saturated_any = 0x3Fu;     ///< any axis
  static constexpr std::uint32_t input_rejected = 1u << 6;
  static constexpr std::uint32_t attitude_renormalized = 1u << 7;

  /// No bit set: the law's command, unclamped, from a clean measurement.
  [[nodiscard]] constexpr bool clean() const noexcept { return bits == 0; }
  /// Axis i (0-5, the order of u) was clamped.
  [[nodiscard]] constexpr bool saturated(int axis) const noexcept { return (bits >> axis) & 1u; }
  /// Some axis was clamped.
  [[nodiscard]] constexpr bool any_saturated() const noexcept { return (bits & saturated_any) != 0; }
  /// The measurement was rejected (the previous command was returned).
  [[nodiscard]] constexpr bool rejected() const noexcept { return (bits & input_rejected) != 0; }
  /// The quaternion was rescaled.
  [[nodiscard]] constexpr bool renormalized() const noexcept { return (bits & attitude_renormalized) != 0; }
};

/// Force and moment commands of one sample, physical units, body axes, always finite.
template <class Scalar>
struct Command {
  Vector3<Scalar> force = Vector3<Scalar>::Zero();   ///< u_σ (lbf or N)
  Vector3<Scalar> moment = Vector3<Scalar>::Zero();  ///< u_ω (ft·lbf or N·m)
  ControllerStatus status;

  /// u = [u_σ; u_ω].
  [[nodiscard]] Vector6<Scalar> stacked() const noexcept {
    Vector6<Scalar> u;
    u.template head<3>() = force;
    u.template tail<3>() = moment;
    return u;
  }
};

/// The sampled-data controller of one mode (any mode of control/modes.hpp: it evaluates the mode's
/// control() on Mode::state of the measured deviation), with optional per-axis saturation.
///
/// Typical use, at a fixed rate (examples/sampled_controller/main.cpp):
/// @code
///   auto c = SampledVelocityAttitudeControllerd::create(mode, limits);  // once, off the loop
///   for (;;) {                                                          // every 1/f_s seconds
///     const Command<double> u = c.value().update(read_sensors());
///     write_actuators(u.force, u.moment);  // held until the next sample
///   }
/// @endcode
template <class Mode>
class SampledController {
 public:
  using Scalar = typename Mode::State::Scalar;
  using ModeType = Mode;
  /// The law reads the attitude: q is checked (and rescaled) before use.
  static constexpr bool uses_attitude = ModeProperties<Mode>::has_attitude;

  /// `mode` from its own create() (gains, weights, trim validated there); `limits` each > 0
  /// (+∞ = unlimited). Refuses non-positive (non_positive_limit) or NaN (non_finite_input) limits.
  [[nodiscard]] static Result<SampledController> create(const Mode& mode,
                                                        const SaturationLimits<Scalar>& limits = {}) noexcept {
    if (const Status s = limits.validate(); s != Status::ok) return s;
    return SampledController(mode, limits);
  }

  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return mode_.trim(); }
  [[nodiscard]] const SaturationLimits<Scalar>& limits() const noexcept { return limits_; }

  /// One sample: the command for measurement m, which becomes last(). On a rejected measurement
  /// the previous command is returned again (status: input_rejected only).
  Command<Scalar> update(const Measurement<Scalar>& m) noexcept {
    Command<Scalar> c = compute(m, last_);  // not const: returned by (automatic) move
    last_ = c;
    rejections_ = c.status.rejected() ? rejections_ + 1 : 0;
    return c;
  }

  /// The command for measurement m without changing the controller: `previous` is what a
  /// rejected measurement returns (with status input_rejected).
  [[nodiscard]] Command<Scalar> compute(const Measurement<Scalar>& m, const Command<Scalar>& previous) const noexcept {
    Command<Scalar> reject;
    reject.force = previous.force;
    reject.moment = previous.moment;
    reject.status.bits = ControllerStatus::input_rejected;
    if (!detail::all_finite(m.velocity) || !detail::all_finite(m.body_rate)) return reject;

    std::uint32_t bits = 0;
    Quaternion<Scalar> q = m.attitude;
    if constexpr (uses_attitude) {
      if (!detail::all_finite(q)) return reject;
      using std::abs;
      using std::sqrt;
      const Scalar n2 = q.squaredNorm();
      if (!(n2 > Scalar(0))) return reject;
      if (abs(n2 - Scalar(1)) > sqrt(std::numeric_limits<Scalar>::epsilon())) {
        q /= sqrt(n2);
        bits |= ControllerStatus::attitude_renormalized;
      }
    }
    // Deviations from the trim (Sec. III): σ = Σ − Σ0, ω = Ω − Ω0.
    const Deviation<Scalar> d{m.velocity - trim().velocity, m.body_rate - trim().body_rate, q};
    Vector6<Scalar> u = mode_.control(Mode::state(d));
    if (!detail::all_finite(u)) return reject;  // overflow: never hand on ∞
    for (int i = 0; i < 6; ++i) {
      const Scalar limit = i < 3 ? limits_.force(i) : limits_.moment(i - 3);
      if (u(i) > limit) {
        u(i) = limit;
        bits |= 1u << i;
      } else if (u(i) < -limit) {
        u(i) = -limit;
        bits |= 1u << i;
      }
    }
    Command<Scalar> c;
    c.force = u.template head<3>();
    c.moment = u.template tail<3>();
    c.status.bits = bits;
    return c;
  }

  /// The command of the last update() (zero, status clean, before the first).
  [[nodiscard]] const Command<Scalar>& last() const noexcept { return last_; }
  /// Consecutive rejected samples up to now (0 after an accepted one): a supervisor's trigger.
  [[nodiscard]] std::uint32_t consecutive_rejections() const noexcept { return rejections_; }
  /// Forgets the last command (back to zero) and the rejection count.
  void reset() noexcept {
    last_ = Command<Scalar>{};
    rejections_ = 0;
  }

 private:
  SampledController(const Mode& mode, const SaturationLimits<Scalar>& limits) noexcept : mode_(mode), limits_(limits) {}

  Mode mode_;
  SaturationLimits<Scalar> limits_;
  Command<Scalar> last_;
  std::uint32_t rejections_ = 0;
};

template <class Scalar>
using SampledVelocityBodyRateController = SampledController<VelocityBodyRateMode<Scalar>>;
template <class Scalar>
using SampledVelocityAttitudeController = SampledController<VelocityAttitudeMode<Scalar>>;
template <class Scalar>
using SampledHoverController = SampledController<HoverMode<Scalar>>;
template <class Scalar>
using SampledHoverVelocityController = SampledController<HoverVelocityOnlyMode<Scalar>>;

using SampledVelocityBodyRateControllerd = SampledVelocityBodyRateController<double>;
using SampledVelocityBodyRateControllerf = SampledVelocityBodyRateController<float>;
using SampledVelocityAttitudeControllerd = SampledVelocityAttitudeController<double>;
using SampledVelocityAttitudeControllerf = SampledVelocityAttitudeController<float>;
using SampledHoverControllerd = SampledHoverController<double>;
using SampledHoverControllerf = SampledHoverController<float>;
using SampledHoverVelocityControllerd = SampledHoverVelocityController<double>;
using SampledHoverVelocityControllerf = SampledHoverVelocityController<float>;
using SaturationLimitsd = SaturationLimits<double>;
using SaturationLimitsf = SaturationLimits<float>;
using Measurementd = Measurement<double>;
using Measurementf = Measurement<float>;
using Commandd = Command<double>;
using Commandf = Command<float>;

}  // namespace nlhinf
