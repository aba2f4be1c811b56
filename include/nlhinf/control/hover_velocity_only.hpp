#pragma once
/// @file
/// The hover velocity loop alone (Sec. VI.B; the paper's Fig. 7, "Verification of Decoupling
/// Control in Hovering Mode"): u_σ of Eq. (52), u_ω = 0 — the attitude controller disconnected —
/// on the full 6-DOF state x = [σ; ε; η; ω] (layout of Eq. 35, Σ0 = Ω0 = 0), whose attitude and rate
/// then move freely (torque-free, Eq. 14 and Eq. 34).

#include <limits>

#include "nlhinf/control/attitude_state.hpp"
#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/mode.hpp"

namespace nlhinf {

template <class Scalar>
class HoverVelocityOnlyMode;

template <class Scalar>
struct ModeProperties<HoverVelocityOnlyMode<Scalar>> {
  static constexpr const char* name = "hover_velocity_only";
  static constexpr const char* law = "Eq. (52) with u_omega = 0";
  static constexpr const char* certificate_name = "A11 of Eq. (42)";
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = true;
  static constexpr bool has_certificate = true;
  static constexpr GainSet gains{true, false, false};
  static constexpr TrimRequirement trim = TrimRequirement::hover;
  static constexpr int state_size = 10;
  static constexpr int certificate_size = 3;
};

/// The hover velocity loop closed, the attitude loop open. Its Lyapunov function (Eq. 51),
/// performance output (Eq. 50b) and certificate (A11 of Eq. 42) are the velocity loop's: ∂E/∂x is
/// zero outside σ, so Eq. (5) on the full state equals the velocity loop's HJPDI.
template <class Scalar>
class HoverVelocityOnlyMode {
 public:
  using Properties = ModeProperties<HoverVelocityOnlyMode>;
  using State = Vector<Scalar, 10>;
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix<Scalar, 10, 6>;
  using CertificateMatrix = Matrix3<Scalar>;  ///< on σ

  /// Validates Σ0 = Ω0 = 0 (trim_not_hover), the weights and Cσ > 0.
  [[nodiscard]] static Result<HoverVelocityOnlyMode> create(const MassProperties<Scalar>& body,
                                                            const Trim<Scalar>& trim,
                                                            const DesignWeights<Scalar>& weights,
                                                            const ControlGains<Scalar>& gains) noexcept {
    if (const Status s = validate_mode_inputs<HoverVelocityOnlyMode>(trim, weights, gains); s != Status::ok) return s;
    return HoverVelocityOnlyMode(HoverVelocityLoop<Scalar>::create(body, weights, gains).value());
  }

  [[nodiscard]] static State state(const Deviation<Scalar>& d) noexcept { return attitude_state(d); }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return attitude_state_deviation(x); }
  /// σ: the vector A11 acts on.
  [[nodiscard]] static Vector3<Scalar> certificate_coordinates(const State& x) noexcept { return x.template head<3>(); }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return velocity_.body(); }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return velocity_.trim(); }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return velocity_.weights(); }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return velocity_.gains(); }
  [[nodiscard]] const HoverVelocityLoop<Scalar>& velocity_loop() const noexcept { return velocity_; }

  /// Eq. (51).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept { return velocity_.lyapunov(x.template head<3>()); }
  /// ∂E/∂x = [Cσ m_s σ; 0].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    State g = State::Zero();
    g.template head<3>() = velocity_.lyapunov_gradient(x.template head<3>());
    return g;
  }
  /// [Eq. (52); 0]: no moment command.
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& x) const noexcept {
    Control u;
    u.template head<3>() = velocity_.control(x.template head<3>());
    u.template tail<3>().setZero();
    return u;
  }
  /// h1ᵀh1 of Eq. (50b) (ERRATA 5).
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return velocity_.performance(x.template head<3>());
  }
  /// f(x) of Eq. (35) with Σ0 = 0: Eq. (50a) for σ, the torque-free attitude and rate.
  [[nodiscard]] State drift(const State& x) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(Vector6<Scalar>::Zero()));
  }
  /// g1 = g2 of Eq. (35).
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template block<3, 3>(0, 0) = velocity_.input_matrix();
    g.template block<3, 3>(7, 3) = body().inertia_inverse();
    return g;
  }
  /// Eq. (35) with Σ0 = 0: dx/dt = f(x) + g1 d + g2 u.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(u + d));
  }
  /// The velocity loop's HJPDI at (σ, ω) (Eq. 5 with Eqs. 50, 51).
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    return velocity_.hjpdi(x.template head<3>(), x.template tail<3>());
  }
  /// A11 of Eq. (42).
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept { return velocity_.certificate_matrix(); }
  [[nodiscard]] Certificate<Scalar, 3> certificate() const noexcept { return velocity_.certificate(); }
  /// λmax as its one group (the velocity loop's).
  [[nodiscard]] CertificateGroups<Scalar> certificate_groups() const noexcept { return velocity_.certificate_groups(); }

  /// The least rate gain of any certified design: 0, there is no rate loop. NaN when γ ≤ ρu.
  [[nodiscard]] static Scalar rate_gain_infimum(const MassProperties<Scalar>&, const Trim<Scalar>&,
                                                const DesignWeights<Scalar>& w) noexcept {
    return w.gamma > w.rho_u ? Scalar(0) : std::numeric_limits<Scalar>::quiet_NaN();
  }

  /// The analytic bound: Eq. (53) for Cσ (the others are unused: 0).
  [[nodiscard]] static ControlGains<Scalar> gain_bounds(const MassProperties<Scalar>& body, const Trim<Scalar>&,
                                                        const DesignWeights<Scalar>& w,
                                                        const ControlGains<Scalar>&) noexcept {
    return {HoverVelocityLoop<Scalar>::c_sigma_bound(body, w), Scalar(0), Scalar(0)};
  }

 private:
  explicit HoverVelocityOnlyMode(const HoverVelocityLoop<Scalar>& velocity) noexcept : velocity_(velocity) {}

  HoverVelocityLoop<Scalar> velocity_;
};

using HoverVelocityOnlyModed = HoverVelocityOnlyMode<double>;
using HoverVelocityOnlyModef = HoverVelocityOnlyMode<float>;

}  // namespace nlhinf
