#pragma once
/// @file
/// Mode 1, nonlinear H∞ velocity and body-rate control (Sec. IV): track Σ0 and Ω0.
///
/// State x = [σ; ω] (deviations from trim), control u = [u_σ; u_ω], disturbance d = [d_σ; d_ω].

#include <cmath>
#include <limits>

#include "nlhinf/control/gain_bounds.hpp"
#include "nlhinf/control/mode.hpp"
#include "nlhinf/control/velocity_rate_state.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/hjpdi.hpp"

namespace nlhinf {

template <class Scalar>
class VelocityBodyRateMode;

template <class Scalar>
struct ModeProperties<VelocityBodyRateMode<Scalar>> {
  static constexpr const char* name = "velocity_body_rate";
  static constexpr const char* law = "Eq. (31)";
  static constexpr const char* certificate_name = "M of Eq. (28)";
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = true;
  static constexpr bool has_certificate = true;
  static constexpr GainSet gains{true, true, false};
  static constexpr TrimRequirement trim = TrimRequirement::any;
  static constexpr int state_size = 6;
  static constexpr int certificate_size = 6;
};

/// The velocity + body-rate controller of Sec. IV with its Lyapunov function, HJPDI and
/// certificate, for one vehicle, trim, set of weights and gains (Cσ, Cω; Cωε is not used).
template <class Scalar>
class VelocityBodyRateMode : public ModeData<Scalar> {
 public:
  using Properties = ModeProperties<VelocityBodyRateMode>;
  using State = Vector6<Scalar>;        ///< x = [σ; ω]
  using Control = Vector6<Scalar>;      ///< u = [u_σ; u_ω]
  using Disturbance = Vector6<Scalar>;  ///< d = [d_σ; d_ω]
  using InputMatrix = Matrix6<Scalar>;  ///< g1 = g2
  using CertificateMatrix = Matrix6<Scalar>;

  /// Validates the weights (γ > ρu > 0), a finite trim and Cσ, Cω > 0 (E > 0, Eq. 25).
  [[nodiscard]] static Result<VelocityBodyRateMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                           const DesignWeights<Scalar>& weights,
                                                           const ControlGains<Scalar>& gains) noexcept {
    if (const Status s = validate_mode_inputs<VelocityBodyRateMode>(trim, weights, gains); s != Status::ok) return s;
    return VelocityBodyRateMode(body, trim, weights, gains);
  }

  /// x = [σ; ω] (the attitude is not part of this mode).
  [[nodiscard]] static State state(const Deviation<Scalar>& d) noexcept { return velocity_rate_state(d); }
  /// σ, ω of x (attitude: identity).
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return velocity_rate_deviation(x); }
  /// The vector the certificate acts on: x itself.
  [[nodiscard]] static State certificate_coordinates(const State& x) noexcept { return x; }

  /// Eq. (25): E = ½ Cσ m_s σᵀσ + ½ Cω ωᵀ I_M ω.
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template head<3>(), w = x.template tail<3>();
    return Scalar(0.5) * gains().c_sigma * body().mass() * s.squaredNorm() +
           Scalar(0.5) * gains().c_omega * w.dot(body().inertia() * w);
  }

  /// ∂E/∂x = [Cσ m_s σ; Cω I_M ω].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    State g;
    g.template head<3>() = gains().c_sigma * body().mass() * x.template head<3>();
    g.template tail<3>() = gains().c_omega * (body().inertia() * x.template tail<3>());
    return g;
  }

  /// Eq. (31): u_σ = −(1/ρu²) Cσ σ (31a), u_ω = −(1/ρu²) Cω ω (31b).
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& x) const noexcept {
    const Scalar k = this->inverse_rho_u_squared();
    Control u;
    u.template head<3>() = -k * gains().c_sigma * x.template head<3>();
    u.template tail<3>() = -k * gains().c_omega * x.template tail<3>();
    return u;
  }

  /// h1ᵀh1 of Eq. (21): (ρσ/2) m_s σᵀσ + (ρω/2) ωᵀ I_M ω, all of it kinetic.
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return {velocity_performance(body(), weights(), Vector3<Scalar>(x.template head<3>())) +
                rate_performance(body(), weights(), Vector3<Scalar>(x.template tail<3>())),
            Scalar(0)};
  }

  /// f(x) of Eq. (19a): Eq. (14) at u = d = 0.
  [[nodiscard]] State drift(const State& x) const noexcept { return dynamics(x, Control::Zero(), Disturbance::Zero()); }

  /// g1 = g2 of Eq. (19b): diag(m_s⁻¹ I3, I_M⁻¹).
  [[nodiscard]] InputMatrix input_matrix() const noexcept { return velocity_rate_input_matrix(body()); }

  /// Eq. (16): dx/dt = f(x) + g1 d + g2 u, the exact nonlinear Eq. (14) about the trim.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    return velocity_rate_dynamics(body(), trim(), x, Vector6<Scalar>(u + d));
  }

  /// Left-hand side of the HJPDI, Eq. (23) (= Eq. 5 with Eqs. 19, 21, 25), at state x.
  /// For this mode it equals xᵀ M x, with M of Eq. (28).
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 6, 6>(lyapunov_gradient(x), drift(x), g, g, performance(x).squared(),
                                              weights());
  }

  /// The certificate matrix M of Eq. (28):
  ///   M11 = [½(γ⁻² − ρu⁻²)Cσ² + ¼ m_s ρσ] I3,   M12 = ½ Cσ m_s S(Σ0),
  ///   M22 = −½ Cω [S(Ω0) I_M + I_M Sᵀ(Ω0)] + ½(γ⁻² − ρu⁻²)Cω² I3 + ¼ ρω I_M.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights().hjpdi_coefficient();
    const Scalar m = body().mass();
    const Matrix3<Scalar>& im = body().inertia();
    const Matrix3<Scalar> s_rate = cross_product_matrix(trim().body_rate);
    const Matrix3<Scalar> id = Matrix3<Scalar>::Identity();
    const ControlGains<Scalar>& g = gains();
    CertificateMatrix mat;
    mat.template topLeftCorner<3, 3>() =
        (Scalar(0.5) * kappa * g.c_sigma * g.c_sigma + Scalar(0.25) * m * weights().rho_sigma) * id;
    mat.template topRightCorner<3, 3>() = Scalar(0.5) * g.c_sigma * m * cross_product_matrix(trim().velocity);
    mat.template bottomLeftCorner<3, 3>() = mat.template topRightCorner<3, 3>().transpose();
    mat.template bottomRightCorner<3, 3>() = -Scalar(0.5) * g.c_omega * (s_rate * im + im * s_rate.transpose()) +
                                             Scalar(0.5) * kappa * g.c_omega * g.c_omega * id +
                                             Scalar(0.25) * weights().rho_omega * im;
    return mat;
  }

  /// M of Eq. (28) with λmax(M): negative ⇒ the HJPDI (23) holds at every x ≠ 0.
  [[nodiscard]] Certificate<Scalar, 6> certificate() const noexcept { return make_certificate(certificate_matrix()); }

  /// λmax(M) as its smooth groups, with gradients in (Cσ, Cω) (for the designs). With
  /// k = ½(ρu⁻² − γ⁻²): [Σ̂0; 0] is an eigenvector of M with eigenvalue a = ¼ m_s ρσ − k Cσ² (since
  /// S(Σ0)ᵀΣ0 = 0); on its 5-dimensional complement M is a 5×5 matrix M_c, so λmax(M) =
  /// max(a, λmax(M_c)). The gradient of λmax(M_c) is vᵀ(∂M/∂p)v (v the top eigenvector); where the
  /// top eigenvalue of M_c is numerically multiple (never seen for the shipped vehicles) the mean
  /// over that cluster is used and the group is flagged not simple. With Σ0 = 0, M = diag(a I3, M22).
  [[nodiscard]] CertificateGroups<Scalar> certificate_groups() const noexcept {
    CertificateGroups<Scalar> g;
    const Scalar k = Scalar(-0.5) * weights().hjpdi_coefficient();
    const Scalar cs = gains().c_sigma;
    g.add(Scalar(0.25) * body().mass() * weights().rho_sigma - k * cs * cs, Scalar(-2) * k * cs, Scalar(0), Scalar(0));
    const CertificateMatrix m = certificate_matrix();
    const Scalar speed = trim().velocity.norm();
    if (speed > Scalar(0)) {
      // Householder reflector H (symmetric, orthogonal) with H Σ̂0 = ∓e1; T = diag(H, I3). The
      // complement of [Σ̂0; 0] is spanned by the columns 1..5 of T.
      const Vector3<Scalar> unit = trim().velocity / speed;
      Vector3<Scalar> v = unit;
      v(0) += unit(0) >= Scalar(0) ? Scalar(1) : Scalar(-1);
      Matrix6<Scalar> t = Matrix6<Scalar>::Identity();
      t.template topLeftCorner<3, 3>() -= Scalar(2) * v * v.transpose() / v.squaredNorm();
      const Matrix<Scalar, 6, 5> basis = t.template rightCols<5>();
      add_top_eigen_group<5>(g, Matrix<Scalar, 5, 5>(basis.transpose() * m * basis), basis);
    } else {
      Matrix<Scalar, 6, 3> basis = Matrix<Scalar, 6, 3>::Zero();
      basis.template bottomRows<3>().setIdentity();
      add_top_eigen_group<3>(g, Matrix3<Scalar>(m.template bottomRightCorner<3, 3>()), basis);
    }
    return g;
  }

  /// Eq. (29) via Eq. (10): M11 ≺ 0 (29a) and the Schur complement ≺ 0 (29b).
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<3>(certificate_matrix());
  }

  /// Eq. (30a): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    return velocity_gain_bound(body, w);
  }

  /// Eq. (30b): Cω > γ²ρu²/(γ² − ρu²) [‖Ω0‖‖I_M‖ + sqrt(Ω0ᵀΩ0 ‖I_M‖² + α(Cσ))], with
  ///   α(Cσ) = ½(ρu⁻² − γ⁻²)[ρω‖I_M‖ − 4Cσ² m_s² Σ0ᵀΣ0 / (2(γ⁻² − ρu⁻²)Cσ² + m_s ρσ)].
  /// A sufficient condition (norms of each term of Eq. 29b). +∞ when Cσ does not satisfy Eq. (30a):
  /// then M11 is not negative definite and no Cω makes M ≺ 0.
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const DesignWeights<Scalar>& w, Scalar c_sigma) noexcept {
    using std::sqrt;
    const Scalar kappa = w.hjpdi_coefficient();
    const Scalar m = body.mass();
    const Scalar denominator = Scalar(2) * kappa * c_sigma * c_sigma + m * w.rho_sigma;  // = 4 M11 (scalar)
    if (!(w.gamma > w.rho_u) || !(denominator < Scalar(0))) return std::numeric_limits<Scalar>::infinity();
    const Scalar norm_i = body.inertia_norm();
    const Scalar rate = trim.body_rate.norm();
    const Scalar alpha =
        Scalar(-0.5) * kappa *
        (w.rho_omega * norm_i - Scalar(4) * c_sigma * c_sigma * m * m * trim.velocity.squaredNorm() / denominator);
    return w.bound_factor() * (rate * norm_i + sqrt(rate * rate * norm_i * norm_i + alpha));
  }

  /// The least rate gain of any certified design at these γ and ρu: the infimum of Cω over every
  /// Cσ > 0 and every ρσ, ρω > 0 with M ≺ 0 (docs/gain-design.md#the-price-of-the-certificate).
  /// M ≺ 0 ⇔ a < 0 and M22 + M12ᵀM12/|a| ≺ 0 (Eq. 29). With k = ½(ρu⁻² − γ⁻²),
  /// M12ᵀM12/|a| = ¼Cσ² m_s² S(Σ0)ᵀS(Σ0) / (kCσ² − ¼ m_s ρσ) ⪰ (m_s²/4k) S(Σ0)ᵀS(Σ0), with equality in
  /// the limit ρσ → 0 whatever Cσ; ¼ρω I_M ≻ 0 only adds. So the certified Cω are those with
  ///   Q(Cω) = kCω² I3 + ½Cω N − (m_s²/4k) S(Σ0)ᵀS(Σ0) ≻ 0,   N = S(Ω0)I_M + I_M Sᵀ(Ω0),
  /// an interval (C*, ∞): for each unit w, wᵀQ(C)w is a convex parabola in C that is ≤ 0 at C = 0,
  /// so it is positive exactly beyond one root. C* by bisection on λmin(Q); with Ω0 = 0 it is
  /// m_s |Σ0| / (2k) = m_s |Σ0| γ²ρu² / (γ² − ρu²). NaN when γ ≤ ρu.
  [[nodiscard]] static Scalar rate_gain_infimum(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                const DesignWeights<Scalar>& w) noexcept {
    using std::abs;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::quiet_NaN();
    const Scalar k = Scalar(-0.5) * w.hjpdi_coefficient();
    const Scalar m = body.mass();
    const Matrix3<Scalar> s_velocity = cross_product_matrix(trim.velocity);
    const Matrix3<Scalar> s_rate = cross_product_matrix(trim.body_rate);
    const Matrix3<Scalar> n = s_rate * body.inertia() + body.inertia() * s_rate.transpose();
    const Matrix3<Scalar> coupling = (m * m / (Scalar(4) * k)) * (s_velocity.transpose() * s_velocity);
    const auto least = [&](Scalar c) {
      const Matrix3<Scalar> q = k * c * c * Matrix3<Scalar>::Identity() + Scalar(0.5) * c * n - coupling;
      return detail::symmetric_eigen_system(q).values(0);
    };
    const Scalar scale = (m * trim.velocity.norm() + n.norm()) / k;  // C* ≤ this (wᵀQw > 0 beyond it)
    if (!(scale > Scalar(0))) return Scalar(0);                      // Σ0 = 0 and Ω0 = 0: any Cω > 0
    Scalar lo(0), hi = scale;
    while (!(least(hi) > Scalar(0)) && hi < std::numeric_limits<Scalar>::max() / Scalar(4)) hi *= Scalar(2);
    for (int i = 0; i < 200 && hi - lo > Scalar(4) * std::numeric_limits<Scalar>::epsilon() * hi; ++i) {
      const Scalar mid = Scalar(0.5) * (lo + hi);
      (least(mid) > Scalar(0) ? hi : lo) = mid;
    }
    return hi;
  }

  /// The analytic bounds: Eq. (30a) for Cσ, Eq. (30b) for Cω at `at.c_sigma`; Cωε unused (0).
  [[nodiscard]] static ControlGains<Scalar> gain_bounds(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                        const DesignWeights<Scalar>& w,
                                                        const ControlGains<Scalar>& at) noexcept {
    return {c_sigma_bound(body, w), c_omega_bound(body, trim, w, at.c_sigma), Scalar(0)};
  }

  using ModeData<Scalar>::body;
  using ModeData<Scalar>::trim;
  using ModeData<Scalar>::weights;
  using ModeData<Scalar>::gains;

 private:
  using ModeData<Scalar>::ModeData;

  /// λmax of the block `mc` of M (M in the coordinates `basis`) and its gradient.
  template <int N>
  void add_top_eigen_group(CertificateGroups<Scalar>& g, const Matrix<Scalar, N, N>& mc,
                           const Matrix<Scalar, 6, N>& basis) const noexcept {
    using std::abs;
    const detail::SymmetricEigenSystem<Scalar, N> es = detail::symmetric_eigen_system(mc);
    const Scalar top = es.values(N - 1);
    if (top != top) {
      g.add(top, top, top, top);
      return;
    }
    const Scalar k = Scalar(-0.5) * weights().hjpdi_coefficient();
    const Matrix3<Scalar> s_velocity = cross_product_matrix(trim().velocity);
    const Matrix3<Scalar> s_rate_inertia = cross_product_matrix(trim().body_rate) * body().inertia();
    // The cluster of eigenvalues within a relative 1e-9 of the top: their gradients averaged.
    const Scalar tolerance = Scalar(1e-9) * (Scalar(1) + abs(top));
    Scalar d_sigma(0), d_omega(0);
    int members = 0;
    for (int j = N - 1; j >= 0 && top - es.values(j) <= tolerance; --j) {
      const Vector6<Scalar> w = basis * es.vectors.col(j);  // the eigenvector in [σ; ω] coordinates
      const Vector3<Scalar> w1 = w.template head<3>(), w2 = w.template tail<3>();
      // ∂M/∂Cσ = [[−2kCσ I3, ½ m_s S(Σ0)], [·, 0]],  ∂M/∂Cω = [[0, 0], [0, −½(S(Ω0)I_M + I_M Sᵀ(Ω0)) − 2kCω I3]].
      d_sigma += Scalar(-2) * k * gains().c_sigma * w1.squaredNorm() + body().mass() * w1.dot(s_velocity * w2);
      d_omega += -w2.dot(s_rate_inertia * w2) - Scalar(2) * k * gains().c_omega * w2.squaredNorm();
      ++members;
    }
    g.add(top, d_sigma / Scalar(members), d_omega / Scalar(members), Scalar(0), members == 1);
  }
};

using VelocityBodyRateModed = VelocityBodyRateMode<double>;
using VelocityBodyRateModef = VelocityBodyRateMode<float>;

}  // namespace nlhinf
