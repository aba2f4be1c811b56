#pragma once
/// @file
/// No control, u = 0: the vehicle of Eq. (14) left to itself, with the performance output h1 of
/// Eq. (21) from the scenario's ρσ, ρω. The reference every closed loop is compared with.

#include <limits>

#include "nlhinf/control/mode.hpp"
#include "nlhinf/control/velocity_rate_state.hpp"

namespace nlhinf {

template <class Scalar>
class OpenLoopMode;

template <class Scalar>
struct ModeProperties<OpenLoopMode<Scalar>> {
  static constexpr const char* name = "open_loop";
  static constexpr const char* law = "u = 0";
  static constexpr const char* certificate_name = "";
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = false;
  static constexpr bool has_certificate = false;
  static constexpr GainSet gains{};
  static constexpr TrimRequirement trim = TrimRequirement::any;
  static constexpr int state_size = 6;
  static constexpr int certificate_size = 0;
};

/// u = 0 about any trim; state x = [σ; ω]. No gains, no Lyapunov function, no certificate.
template <class Scalar>
class OpenLoopMode : public ModeData<Scalar> {
 public:
  using Properties = ModeProperties<OpenLoopMode>;
  using State = Vector6<Scalar>;  ///< x = [σ; ω]
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix6<Scalar>;

  /// Validates ρσ, ρω > 0 (the weights h1 reads) and a finite trim; the gains are not read.
  [[nodiscard]] static Result<OpenLoopMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                   const DesignWeights<Scalar>& weights,
                                                   const ControlGains<Scalar>& gains = {}) noexcept {
    if (const Status s = validate_mode_inputs<OpenLoopMode>(trim, weights, gains); s != Status::ok) return s;
    return OpenLoopMode(body, trim, weights, gains);
  }

  [[nodiscard]] static State state(const Deviation<Scalar>& d) noexcept { return velocity_rate_state(d); }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return velocity_rate_deviation(x); }

  /// u = 0.
  [[nodiscard]] Control control(const State&) const noexcept { return Control::Zero(); }
  /// No Lyapunov function: NaN.
  [[nodiscard]] Scalar lyapunov(const State&) const noexcept { return std::numeric_limits<Scalar>::quiet_NaN(); }
  /// h1ᵀh1 of Eq. (21) with the scenario's ρσ, ρω.
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return {velocity_performance(body(), weights(), Vector3<Scalar>(x.template head<3>())) +
                rate_performance(body(), weights(), Vector3<Scalar>(x.template tail<3>())),
            Scalar(0)};
  }
  /// f(x): Eq. (14) at u = d = 0.
  [[nodiscard]] State drift(const State& x) const noexcept { return dynamics(x, Control::Zero(), Disturbance::Zero()); }
  /// diag(m_s⁻¹ I3, I_M⁻¹).
  [[nodiscard]] InputMatrix input_matrix() const noexcept { return velocity_rate_input_matrix(body()); }
  /// Eq. (14) with u + d.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    return velocity_rate_dynamics(body(), trim(), x, Vector6<Scalar>(u + d));
  }

  using ModeData<Scalar>::body;
  using ModeData<Scalar>::trim;
  using ModeData<Scalar>::weights;
  using ModeData<Scalar>::gains;

 private:
  using ModeData<Scalar>::ModeData;
};

using OpenLoopModed = OpenLoopMode<double>;
using OpenLoopModef = OpenLoopMode<float>;

}  // namespace nlhinf
