#pragma once
/// @file
/// λmax of each mode's certificate as the maximum of a few smooth pieces ("groups"), with their
/// gradients in the decision variables: what makes a gradient-based design well posed.
///
/// λmax is not differentiable where two eigenvalues cross, and the paper's certificates have
/// repeated eigenvalues by construction (M11 = a I3, A22 = e I3, A33 = c I3). Each mode's structure
/// separates them exactly; with k = ½(ρu⁻² − γ⁻²) > 0, s = ‖Σ0‖, n = ‖I_M‖:
///
///   a = ¼ m_s ρσ − k Cσ²                       (M11 of Eq. 28, A11 of Eq. 42, Eq. 53's loop)
///   e = ½ ρη π² − k Cωε²                       (A22 of Eq. 42)
///   c = (3/2 Cωε + ¼ ρω) n − k Cω²             (A33 of Eq. 42)
///
/// - velocity_body_rate (Eq. 28): [Σ̂0; 0] is an eigenvector of M with eigenvalue a (since
///   S(Σ0)ᵀΣ0 = 0); on its 5-dimensional complement M is a 5×5 matrix M_c, so
///   λmax(M) = max(a, λmax(M_c)). The gradient of λmax(M_c) is vᵀ(∂M/∂p)v (v the top eigenvector);
///   where M_c's top eigenvalue is itself numerically multiple (never seen for the shipped
///   vehicles), the gradient of the mean of that cluster is used and the group is flagged.
///   With Σ0 = 0, M = diag(a I3, M22) and the groups are a and λmax(M22).
/// - velocity_attitude (Eq. 42): ε decouples (eigenvalue e), and the [σ; ω] block
///   [[a I3, ½Cσ m_s S(Σ0)], [·, c I3]] has the eigenvalues a, c and, twice each,
///   h± = (a + c)/2 ± sqrt(((a − c)/2)² + b²), b = ½ Cσ m_s s (the singular values of S(Σ̂0) are
///   1, 1, 0). So λmax(A) = max(e, h+) in closed form; with Σ0 = 0, max(e, a, c).
/// - hover (Eq. 42 with Σ0 = 0, both loops): max(a, e, c) — the velocity loop's a, the attitude
///   loop's e and c; the loops share no gain.
/// - hover_velocity_only: a.
///
/// Each group's value is an eigenvalue of the certificate, and the largest group is λmax; tests
/// check both against the mode classes' own certificate().

#include <cmath>
#include <limits>

#include "nlhinf/control/velocity_body_rate.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/detail/symmetric_eigenvectors.hpp"

namespace nlhinf {

/// The smooth pieces of λmax(certificate) at one decision vector, and their gradients.
struct CertificateGroups {
  static constexpr int capacity = 3;
  int count = 0;                               ///< number of groups (1 to 3)
  double value[capacity] = {};                 ///< each group's eigenvalue
  double gradient[capacity][3] = {};           ///< ∂value[i]/∂p[j], p = (Cσ, Cω, Cωε) truncated
  bool simple[capacity] = {true, true, true};  ///< false: numerically multiple top eigenvalue (cluster-mean gradient)

  /// λmax of the certificate = the largest group (NaN if any group is NaN).
  [[nodiscard]] double lambda_max() const noexcept {
    double m = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      if (value[i] != value[i]) return value[i];
      if (value[i] > m) m = value[i];
    }
    return m;
  }
};

namespace detail {

/// The constants of the closed-form groups (file comment).
struct GroupConstants {
  double k;   ///< ½(ρu⁻² − γ⁻²) = −½ × hjpdi_coefficient()
  double a0;  ///< ¼ m_s ρσ
  double e0;  ///< ½ ρη π²
  double n;   ///< ‖I_M‖
  double s;   ///< ‖Σ0‖
};

inline GroupConstants group_constants(const DesignProblem& pr) noexcept {
  const double pi = 3.14159265358979323846;
  return GroupConstants{-0.5 * pr.weights.hjpdi_coefficient(), 0.25 * pr.body.mass() * pr.weights.rho_sigma,
                        0.5 * pr.weights.rho_eta * pi * pi, pr.body.inertia_norm(), pr.trim.velocity.norm()};
}

inline void add_group(CertificateGroups& g, double value, double d0, double d1, double d2,
                      bool simple = true) noexcept {
  const int i = g.count++;
  g.value[i] = value;
  g.gradient[i][0] = d0;
  g.gradient[i][1] = d1;
  g.gradient[i][2] = d2;
  g.simple[i] = simple;
}

/// λmax(M_c) and its gradient for velocity_body_rate; see the file comment.
template <int N>
void add_top_eigen_group(CertificateGroups& g, const Matrix<double, N, N>& mc, const Matrix<double, 6, N>& basis,
                         const DesignProblem& pr, double c_sigma, double c_omega) noexcept {
  const SymmetricEigenSystem<double, N> es = symmetric_eigen_system(mc);
  const double top = es.values(N - 1);
  if (top != top) {
    add_group(g, top, top, top, top);
    return;
  }
  const double k = -0.5 * pr.weights.hjpdi_coefficient();
  const double m = pr.body.mass();
  const Matrix3<double> s_velocity = cross_product_matrix(pr.trim.velocity);
  const Matrix3<double> s_rate_inertia = cross_product_matrix(pr.trim.body_rate) * pr.body.inertia();
  // Cluster of eigenvalues within a relative 1e-9 of the top: average their gradients.
  const double tolerance = 1e-9 * (1.0 + std::abs(top));
  double d_sigma = 0, d_omega = 0;
  int members = 0;
  for (int j = N - 1; j >= 0 && top - es.values(j) <= tolerance; --j) {
    const Vector6<double> w = basis * es.vectors.col(j);  // the eigenvector in [σ; ω] coordinates
    const Vector3<double> w1 = w.head<3>(), w2 = w.tail<3>();
    // ∂M/∂Cσ = [[−2kCσ I3, ½ m_s S(Σ0)], [·, 0]],  ∂M/∂Cω = [[0, 0], [0, −½(S(Ω0)I_M + I_M Sᵀ(Ω0)) − 2kCω I3]].
    d_sigma += -2.0 * k * c_sigma * w1.squaredNorm() + m * w1.dot(s_velocity * w2);
    d_omega += -w2.dot(s_rate_inertia * w2) - 2.0 * k * c_omega * w2.squaredNorm();
    ++members;
  }
  add_group(g, top, d_sigma / members, d_omega / members, 0.0, members == 1);
}

inline CertificateGroups velocity_body_rate_groups(const DesignProblem& pr, const double* p) noexcept {
  CertificateGroups g;
  const GroupConstants c = group_constants(pr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto mode = VelocityBodyRateModed::create(pr.body, pr.trim, pr.weights, ControlGains<double>{p[0], p[1], 0});
  if (!mode.ok()) {
    add_group(g, nan, nan, nan, nan);
    return g;
  }
  const Matrix6<double> m = mode.value.certificate_matrix();            // M of Eq. (28)
  add_group(g, c.a0 - c.k * p[0] * p[0], -2.0 * c.k * p[0], 0.0, 0.0);  // the eigenvalue a along [Σ̂0; 0]
  if (c.s > 0) {
    // Householder reflector H (symmetric, orthogonal) with H Σ̂0 = ∓e1; T = diag(H, I3). The
    // complement of [Σ̂0; 0] is spanned by the columns 1..5 of T.
    const Vector3<double> unit = pr.trim.velocity / c.s;
    Vector3<double> v = unit;
    v(0) += unit(0) >= 0 ? 1.0 : -1.0;
    Matrix6<double> t = Matrix6<double>::Identity();
    t.topLeftCorner<3, 3>() -= 2.0 * v * v.transpose() / v.squaredNorm();
    const Matrix<double, 6, 5> basis = t.rightCols<5>();
    const Matrix<double, 5, 5> mc = basis.transpose() * m * basis;
    add_top_eigen_group<5>(g, mc, basis, pr, p[0], p[1]);
  } else {
    Matrix<double, 6, 3> basis = Matrix<double, 6, 3>::Zero();
    basis.bottomRows<3>().setIdentity();
    const Matrix3<double> m22 = m.bottomRightCorner<3, 3>();
    add_top_eigen_group<3>(g, m22, basis, pr, p[0], p[1]);
  }
  return g;
}

inline CertificateGroups velocity_attitude_groups(const DesignProblem& pr, const double* p) noexcept {
  CertificateGroups g;
  const GroupConstants c = group_constants(pr);
  const double cs = p[0], cw = p[1], ce = p[2];
  const double a = c.a0 - c.k * cs * cs;
  const double cc = (1.5 * ce + 0.25 * pr.weights.rho_omega) * c.n - c.k * cw * cw;
  const double e = c.e0 - c.k * ce * ce;
  add_group(g, e, 0.0, 0.0, -2.0 * c.k * ce);  // A22 of Eq. (42)
  const double b = 0.5 * cs * pr.body.mass() * c.s;
  if (c.s > 0) {
    // h+ = (a + c)/2 + r, r = sqrt(((a − c)/2)² + b²) > 0 for Cσ > 0.
    const double half = 0.5 * (a - cc);
    const double r = std::hypot(half, b);
    const double da = -2.0 * c.k * cs, db = 0.5 * pr.body.mass() * c.s;  // ∂a/∂Cσ, ∂b/∂Cσ
    const double dc_w = -2.0 * c.k * cw, dc_e = 1.5 * c.n;               // ∂c/∂Cω, ∂c/∂Cωε
    add_group(g, 0.5 * (a + cc) + r,                                     //
              0.5 * da + (half * 0.5 * da + b * db) / r,                 //
              0.5 * dc_w - half * 0.5 * dc_w / r,                        //
              0.5 * dc_e - half * 0.5 * dc_e / r);
  } else {
    add_group(g, a, -2.0 * c.k * cs, 0.0, 0.0);
    add_group(g, cc, 0.0, -2.0 * c.k * cw, 1.5 * c.n);
  }
  return g;
}

inline CertificateGroups hover_groups(const DesignProblem& pr, const double* p, bool attitude_loop) noexcept {
  CertificateGroups g;
  const GroupConstants c = group_constants(pr);
  add_group(g, c.a0 - c.k * p[0] * p[0], -2.0 * c.k * p[0], 0.0, 0.0);  // velocity loop (Eq. 53)
  if (attitude_loop) {  // attitude loop (Eq. 49): A22 and A33 of Eq. (42)
    const double cw = p[1], ce = p[2];
    add_group(g, c.e0 - c.k * ce * ce, 0.0, 0.0, -2.0 * c.k * ce);
    add_group(g, (1.5 * ce + 0.25 * pr.weights.rho_omega) * c.n - c.k * cw * cw, 0.0, -2.0 * c.k * cw, 1.5 * c.n);
  }
  return g;
}

}  // namespace detail

/// The groups of the problem's certificate at the decision vector p (decision_size(mode) entries,
/// each > 0); see the file comment. NaN values when the mode class refuses the problem.
[[nodiscard]] inline CertificateGroups certificate_groups(const DesignProblem& problem, const double* p) noexcept {
  switch (problem.mode) {
    case DesignMode::velocity_body_rate: return detail::velocity_body_rate_groups(problem, p);
    case DesignMode::velocity_attitude: return detail::velocity_attitude_groups(problem, p);
    case DesignMode::hover: return detail::hover_groups(problem, p, true);
    case DesignMode::hover_velocity_only: return detail::hover_groups(problem, p, false);
  }
  return CertificateGroups{};
}

}  // namespace nlhinf
