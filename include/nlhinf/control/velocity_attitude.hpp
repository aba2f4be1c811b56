#pragma once
/// @file
/// Mode 2, nonlinear H∞ velocity and attitude control (Sec. V): track Σ0 with Ω0 = 0 and bring
/// the body axes onto the inertial (desired) axes.
///
/// State x = [σ; ε; η; ω] ∈ R¹⁰ in the order of Eq. (35) (control/attitude_state.hpp), with
/// q = [η; ε] a unit quaternion; control u = [u_σ; u_ω]; disturbance d = [d_σ; d_ω]. The
/// certificate of Eq. (42) acts on [σ; ε; ω] ∈ R⁹.

#include <cmath>
#include <limits>

#include "nlhinf/control/attitude_state.hpp"
#include "nlhinf/control/gain_bounds.hpp"
#include "nlhinf/control/mode.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/hjpdi.hpp"

namespace nlhinf {

template <class Scalar>
class VelocityAttitudeMode;

template <class Scalar>
struct ModeProperties<VelocityAttitudeMode<Scalar>> {
  static constexpr const char* name = "velocity_attitude";
  static constexpr const char* law = "Eq. (45)";
  static constexpr const char* certificate_name = "A of Eq. (42)";
  static constexpr bool has_attitude = true;
  static constexpr bool has_lyapunov = true;
  static constexpr bool has_certificate = true;
  static constexpr GainSet gains{true, true, true};
  static constexpr TrimRequirement trim = TrimRequirement::zero_body_rate;
  static constexpr int state_size = 10;
  static constexpr int certificate_size = 9;
};

/// The velocity + attitude controller of Sec. V with its Lyapunov function, HJPDI and certificate.
template <class Scalar>
class VelocityAttitudeMode : public ModeData<Scalar> {
 public:
  using Properties = ModeProperties<VelocityAttitudeMode>;
  using State = Vector<Scalar, 10>;  ///< x = [σ; ε; η; ω]
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix<Scalar, 10, 6>;
  using CertificateMatrix = Matrix<Scalar, 9, 9>;

  /// Validates the weights, Ω0 = 0 (this mode's premise, Sec. III.B: trim_body_rate_not_zero) and
  /// Cσ, Cω, Cωε > 0.
  [[nodiscard]] static Result<VelocityAttitudeMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                           const DesignWeights<Scalar>& weights,
                                                           const ControlGains<Scalar>& gains) noexcept {
    if (const Status s = validate_mode_inputs<VelocityAttitudeMode>(trim, weights, gains); s != Status::ok) return s;
    return VelocityAttitudeMode(body, trim, weights, gains);
  }

  [[nodiscard]] static State state(const Deviation<Scalar>& d) noexcept { return attitude_state(d); }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return attitude_state_deviation(x); }
  /// [σ; ε; ω]: the vector A of Eq. (42) acts on.
  [[nodiscard]] static Vector<Scalar, 9> certificate_coordinates(const State& x) noexcept {
    return attitude_certificate_coordinates(x);
  }

  /// Cη of Eq. (41).
  [[nodiscard]] Scalar c_eta() const noexcept { return attitude_gain_eta(gains(), weights()); }

  /// Eq. (39) corrected (ERRATA 1): E = ½ Cσ m_s σᵀσ + ½ Cω ωᵀI_M ω + Cωε ωᵀI_M ε + 2Cη(1 − η).
  /// The paper prints ½ Cσ σᵀσ; only with m_s does Eq. (6) give the law of Eq. (45).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template segment<3>(0), e = x.template segment<3>(3), w = x.template segment<3>(7);
    const Vector3<Scalar> iw = body().inertia() * w;
    return Scalar(0.5) * gains().c_sigma * body().mass() * s.squaredNorm() + Scalar(0.5) * gains().c_omega * w.dot(iw) +
           gains().c_omega_eps * iw.dot(e) + Scalar(2) * c_eta() * (Scalar(1) - x(6));
  }

  /// ∂E/∂x = [Cσ m_s σ; Cωε I_M ω; −2Cη; Cω I_M ω + Cωε I_M ε].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    const Matrix3<Scalar>& im = body().inertia();
    const Vector3<Scalar> e = x.template segment<3>(3), w = x.template segment<3>(7);
    State g;
    g.template segment<3>(0) = gains().c_sigma * body().mass() * x.template segment<3>(0);
    g.template segment<3>(3) = gains().c_omega_eps * (im * w);
    g(6) = -Scalar(2) * c_eta();
    g.template segment<3>(7) = im * (gains().c_omega * w + gains().c_omega_eps * e);
    return g;
  }

  /// Eq. (45): u_σ = −(1/ρu²) Cσ σ, u_ω = −(1/ρu²)(Cω ω + Cωε ε).
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& x) const noexcept {
    const Scalar k = this->inverse_rho_u_squared();
    Control u;
    u.template head<3>() = -k * gains().c_sigma * x.template segment<3>(0);
    u.template tail<3>() =
        -k * (gains().c_omega * x.template segment<3>(7) + gains().c_omega_eps * x.template segment<3>(3));
    return u;
  }

  /// h1ᵀh1 of Eq. (37): ½ m_s ρσ σᵀσ + ½ ρω ωᵀI_M ω (kinetic) + ρη D², D = 2 arccos|η| (Eq. 36).
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return {velocity_performance(body(), weights(), Vector3<Scalar>(x.template segment<3>(0))) +
                rate_performance(body(), weights(), Vector3<Scalar>(x.template segment<3>(7))),
            attitude_performance(weights(), attitude_of(x))};
  }

  /// f(x) of Eq. (35): [−S(ω)σ + S(Σ0)ω; ½ηω + ½S(ε)ω; −½εᵀω; −I_M⁻¹S(ω)I_M ω] (Eq. 14 with Ω0 = 0
  /// and Eq. 34).
  [[nodiscard]] State drift(const State& x) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(Vector6<Scalar>::Zero()));
  }

  /// g1 = g2 of Eq. (35): [[m_s⁻¹ I3, 0]; [0, 0]; [0, 0]; [0, I_M⁻¹]].
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template block<3, 3>(0, 0) = Matrix3<Scalar>::Identity() / body().mass();
    g.template block<3, 3>(7, 3) = body().inertia_inverse();
    return g;
  }

  /// Eq. (35): dx/dt = f(x) + g1 d + g2 u.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(u + d));
  }

  /// Left-hand side of the HJPDI, Eq. (38) (= Eq. 5 with Eqs. 35, 37, 39), at state x.
  /// Bounded above by [σ; ε; ω]ᵀ A [σ; ε; ω] with A of Eq. (42).
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 10, 6>(lyapunov_gradient(x), drift(x), g, g, performance(x).squared(),
                                               weights());
  }

  /// The central matrix A of Eq. (42), on [σ; ε; ω]:
  ///   A11 = [½Cσ²(γ⁻² − ρu⁻²) + ¼ m_s ρσ] I3,  A13 = ½ Cσ m_s S(Σ0),
  ///   A22 = [½Cωε²(γ⁻² − ρu⁻²) + ½ ρη π²] I3,  A33 = [½Cω²(γ⁻² − ρu⁻²) + (3/2 Cωε + ¼ρω)‖I_M‖] I3.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights().hjpdi_coefficient();
    const Scalar pi = Constants<Scalar>::pi();
    const Matrix3<Scalar> id = Matrix3<Scalar>::Identity();
    const ControlGains<Scalar>& g = gains();
    CertificateMatrix a = CertificateMatrix::Zero();
    a.template block<3, 3>(0, 0) =
        (Scalar(0.5) * g.c_sigma * g.c_sigma * kappa + Scalar(0.25) * body().mass() * weights().rho_sigma) * id;
    a.template block<3, 3>(0, 6) = Scalar(0.5) * g.c_sigma * body().mass() * cross_product_matrix(trim().velocity);
    a.template block<3, 3>(6, 0) = a.template block<3, 3>(0, 6).transpose();
    a.template block<3, 3>(3, 3) =
        (Scalar(0.5) * g.c_omega_eps * g.c_omega_eps * kappa + Scalar(0.5) * weights().rho_eta * pi * pi) * id;
    a.template block<3, 3>(6, 6) =
        (Scalar(0.5) * g.c_omega * g.c_omega * kappa +
         (Scalar(1.5) * g.c_omega_eps + Scalar(0.25) * weights().rho_omega) * body().inertia_norm()) *
        id;
    return a;
  }

  /// A of Eq. (42) with λmax(A): negative ⇒ the HJPDI (38) holds at every state with (σ, ε, ω) ≠ 0.
  /// ε decouples from (σ, ω) in Eq. (42), so λmax(A) = max(A22, λmax of the [σ; ω] block): taken
  /// apart, the tiny A22 is not drowned by the rounding of A33 (≈ Cω², 10¹² in physical units).
  [[nodiscard]] Certificate<Scalar, 9> certificate() const noexcept {
    const CertificateMatrix a = certificate_matrix();
    Matrix6<Scalar> velocity_rate;
    velocity_rate.template topLeftCorner<3, 3>() = a.template block<3, 3>(0, 0);
    velocity_rate.template topRightCorner<3, 3>() = a.template block<3, 3>(0, 6);
    velocity_rate.template bottomLeftCorner<3, 3>() = a.template block<3, 3>(6, 0);
    velocity_rate.template bottomRightCorner<3, 3>() = a.template block<3, 3>(6, 6);
    const Scalar lambda = detail::largest_eigenvalue(velocity_rate);
    const Scalar a22 = a(3, 3);
    return Certificate<Scalar, 9>{a, (lambda > a22 || lambda != lambda) ? lambda : a22};
  }

  /// λmax(A) as its smooth groups, with gradients in (Cσ, Cω, Cωε) (for the designs). With
  /// k = ½(ρu⁻² − γ⁻²), s = ‖Σ0‖, n = ‖I_M‖: ε decouples with eigenvalue e = ½ ρη π² − k Cωε² (A22),
  /// and the [σ; ω] block [[a I3, ½Cσ m_s S(Σ0)], [·, c I3]], a = ¼ m_s ρσ − k Cσ²,
  /// c = (3/2 Cωε + ¼ ρω) n − k Cω², has the eigenvalues a, c and, twice each,
  /// h± = (a + c)/2 ± sqrt(((a − c)/2)² + b²), b = ½ Cσ m_s s (the singular values of S(Σ̂0) are
  /// 1, 1, 0). So λmax(A) = max(e, h+) in closed form; with Σ0 = 0, max(e, a, c).
  [[nodiscard]] CertificateGroups<Scalar> certificate_groups() const noexcept {
    using std::hypot;
    CertificateGroups<Scalar> g;
    const Scalar k = Scalar(-0.5) * weights().hjpdi_coefficient();
    const Scalar pi = Constants<Scalar>::pi();
    const Scalar n = body().inertia_norm(), s = trim().velocity.norm(), m = body().mass();
    const Scalar cs = gains().c_sigma, cw = gains().c_omega, ce = gains().c_omega_eps;
    const Scalar a = Scalar(0.25) * m * weights().rho_sigma - k * cs * cs;
    const Scalar c = (Scalar(1.5) * ce + Scalar(0.25) * weights().rho_omega) * n - k * cw * cw;
    g.add(Scalar(0.5) * weights().rho_eta * pi * pi - k * ce * ce, Scalar(0), Scalar(0), Scalar(-2) * k * ce);  // A22
    if (s > Scalar(0)) {
      const Scalar b = Scalar(0.5) * cs * m * s;
      const Scalar half = Scalar(0.5) * (a - c);
      const Scalar r = hypot(half, b);                                  // > 0 for Cσ > 0
      const Scalar da = Scalar(-2) * k * cs, db = Scalar(0.5) * m * s;  // ∂a/∂Cσ, ∂b/∂Cσ
      const Scalar dc_w = Scalar(-2) * k * cw, dc_e = Scalar(1.5) * n;  // ∂c/∂Cω, ∂c/∂Cωε
      g.add(Scalar(0.5) * (a + c) + r,                                  //
            Scalar(0.5) * da + (half * Scalar(0.5) * da + b * db) / r,  //
            Scalar(0.5) * dc_w - half * Scalar(0.5) * dc_w / r,         //
            Scalar(0.5) * dc_e - half * Scalar(0.5) * dc_e / r);
    } else {
      g.add(a, Scalar(-2) * k * cs, Scalar(0), Scalar(0));
      g.add(c, Scalar(0), Scalar(-2) * k * cw, Scalar(1.5) * n);
    }
    return g;
  }

  /// Eq. (10) on A with the [σ; ε] block leading (A22 and A11 decouple, so this is Eqs. 43a-c).
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<6>(certificate_matrix());
  }

  /// Eq. (44) margin: Cη Cω − ½ Cωε² ‖I_M‖. With Cη, Cω > 0, positive ⇔ Cη Cω I3 ≻ ½ Cωε² I_M,
  /// which makes E > 0 for every state other than the trim (E ≥ ½[ε; ω]ᵀ[[2Cη I3, Cωε I_M],
  /// [Cωε I_M, Cω I_M]][ε; ω] + ½ Cσ m_s σᵀσ, Sec. V).
  [[nodiscard]] Scalar lyapunov_positivity_margin() const noexcept {
    return c_eta() * gains().c_omega - Scalar(0.5) * gains().c_omega_eps * gains().c_omega_eps * body().inertia_norm();
  }

  /// Eq. (43a): Cωε > sqrt(ρη π² ρu² γ² / (γ² − ρu²)). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_omega_eps_bound(const DesignWeights<Scalar>& w) noexcept {
    return attitude_gain_bound(w);
  }

  /// Eq. (43b) (ERRATA 2: ρ_s is ρu): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    return velocity_gain_bound(body, w);
  }

  /// Eq. (43c) corrected (ERRATA 3, the whole bracket under the root):
  ///   Cω > sqrt( γ²ρu²/(γ² − ρu²) · [(3Cωε + ρω/2)‖I_M‖ − 2 m_s² Σ0ᵀΣ0 Cσ² / (2(γ⁻² − ρu⁻²)Cσ² + m_s ρσ)] ).
  /// This is exactly the Schur condition of A in Eq. (42); +∞ when Cσ fails Eq. (43b).
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const DesignWeights<Scalar>& w, Scalar c_sigma,
                                            Scalar c_omega_eps) noexcept {
    using std::sqrt;
    const Scalar kappa = w.hjpdi_coefficient();
    const Scalar m = body.mass();
    const Scalar denominator = Scalar(2) * kappa * c_sigma * c_sigma + m * w.rho_sigma;
    if (!(w.gamma > w.rho_u) || !(denominator < Scalar(0))) return std::numeric_limits<Scalar>::infinity();
    const Scalar bracket = (Scalar(3) * c_omega_eps + w.rho_omega / Scalar(2)) * body.inertia_norm() -
                           Scalar(2) * m * m * trim.velocity.squaredNorm() * c_sigma * c_sigma / denominator;
    return sqrt(w.bound_factor() * bracket);
  }

  /// The least rate gain of any certified design at these γ and ρu: the infimum of Cω over every
  /// Cσ, Cωε > 0 and every ρσ, ρω, ρη > 0 with A ≺ 0 (docs/gain-design.md#the-price-of-the-certificate).
  /// The [σ; ω] block of Eq. (42) is ≺ 0 ⇔ a < 0, c < 0 and ac > b², with k = ½(ρu⁻² − γ⁻²),
  /// a = ¼ m_s ρσ − kCσ², b = ½ Cσ m_s |Σ0|, c = (3/2 Cωε + ¼ρω)‖I_M‖ − kCω². As ρσ, ρω, Cωε → 0 this
  /// is kCω² > m_s²|Σ0|²/(4k), and each of them only adds: C* = m_s |Σ0| / (2k). NaN when γ ≤ ρu.
  [[nodiscard]] static Scalar rate_gain_infimum(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                const DesignWeights<Scalar>& w) noexcept {
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::quiet_NaN();
    const Scalar k = Scalar(-0.5) * w.hjpdi_coefficient();
    return body.mass() * trim.velocity.norm() / (Scalar(2) * k);
  }

  /// The analytic bounds: Eq. (43b), Eq. (43a), and Eq. (43c) at `at` (its Cσ and Cωε).
  [[nodiscard]] static ControlGains<Scalar> gain_bounds(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                        const DesignWeights<Scalar>& w,
                                                        const ControlGains<Scalar>& at) noexcept {
    return {c_sigma_bound(body, w), c_omega_bound(body, trim, w, at.c_sigma, at.c_omega_eps), c_omega_eps_bound(w)};
  }

  using ModeData<Scalar>::body;
  using ModeData<Scalar>::trim;
  using ModeData<Scalar>::weights;
  using ModeData<Scalar>::gains;

 private:
  using ModeData<Scalar>::ModeData;
};

using VelocityAttitudeModed = VelocityAttitudeMode<double>;
using VelocityAttitudeModef = VelocityAttitudeMode<float>;

}  // namespace nlhinf
