#pragma once
/// @file
/// The gust models a ClosedLoop can carry (the "Gust" of sim/closed_loop.hpp), over the Eigen-only
/// filters of include/nlhinf/gust/. Real-time grade: Eigen and nlhinf headers only, noexcept.
///
/// - DrydenGust: the Dryden filters (Eq. 54, Fig. 2) produce the gust velocities [Δσ; Δω]; the
///   disturbance is Eq. (56) as printed (ERRATA 11), with the vehicle's total Σ = Σ0 + σ and
///   Ω = Ω0 + ω at that instant.
/// - GaussMarkovGust: six first-order Gauss–Markov processes that ARE the body-axis disturbance
///   [d_x, d_y, d_z, d_l, d_m, d_n] (force and moment, lbf and ft·lbf or N and N·m), for hover,
///   where Dryden is singular and Eq. (56) needs a moving vehicle (ERRATA 13). No gust velocities.

#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/gust/disturbance.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/gauss_markov.hpp"
#include "nlhinf/sim/closed_loop.hpp"

namespace nlhinf::sim {

/// Dryden gust velocities → Eq. (56) disturbance.
template <class ScalarT>
class DrydenGust {
 public:
  using Scalar = ScalarT;
  using Filter = DrydenFilter<Scalar>;
  static constexpr int state_size = Filter::state_size;
  static constexpr int noise_size = Filter::noise_size;
  static constexpr bool has_gust_velocities = true;
  using State = typename Filter::State;
  using Noise = typename Filter::Noise;

  DrydenGust() noexcept = default;
  explicit DrydenGust(const Filter& filter) noexcept : filter_(filter) {
    // C is sparse (each gust velocity reads one or two filter states, q and r three): keep its
    // non-zeros column by column, the order a dense product adds them in, so the sums are the same.
    for (int j = 0; j < state_size; ++j)
      for (int i = 0; i < 6; ++i)
        if (filter.c()(i, j) != Scalar(0)) output_terms_[output_term_count_++] = {i, j, filter.c()(i, j)};
  }

  [[nodiscard]] const Filter& filter() const noexcept { return filter_; }

  /// The filters ẋ_g = A x_g + B n (the filter's own derivative(), as coefficient-wise products:
  /// for these sizes Eigen would otherwise call its general matrix-vector kernel, 3× slower).
  [[nodiscard]] State derivative(const State& xg, const Noise& n) const noexcept {
    return filter_.a().lazyProduct(xg) + filter_.b().lazyProduct(n);
  }
  /// Eq. (56) at the total velocity Σ and rate Ω, as printed (ERRATA 11): gust/disturbance.hpp's
  /// gust_disturbance, written out with inlined cross products for the right-hand side (the test
  /// "ClosedLoop: the plant is Eq. (14) ..." pins it to gust_disturbance, to rounding):
  ///   d_σ = m_s [Σ × Δω − (Ω + Δω) × Δσ],  d_ω = (I_M Ω0) × Δω − (Ω + Δω) × I_M Δω.
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const Vector3<Scalar>& velocity, const Vector3<Scalar>& body_rate,
                                            const State& xg) const noexcept {
    const Vector6<Scalar> g = gust_velocities(xg);
    const Vector3<Scalar> d_sigma = g.template head<3>(), d_omega = g.template tail<3>();
    const Vector3<Scalar> rate = body_rate + d_omega;
    const Matrix3<Scalar>& im = body.inertia();
    const Vector3<Scalar> trim_momentum = im.lazyProduct(trim.body_rate);
    const Vector3<Scalar> gust_momentum = im.lazyProduct(d_omega);
    Vector6<Scalar> d;
    d.template head<3>() = body.mass() * (detail::cross3(velocity, d_omega) - detail::cross3(rate, d_sigma));
    d.template tail<3>() = detail::cross3(trim_momentum, d_omega) - detail::cross3(rate, gust_momentum);
    return d;
  }
  /// [Δu, Δv, Δw, Δp, Δq, Δr] = C x_g (the filter's output(), over C's non-zeros only).
  [[nodiscard]] Vector6<Scalar> gust_velocities(const State& xg) const noexcept {
    Vector6<Scalar> g = Vector6<Scalar>::Zero();
    for (int k = 0; k < output_term_count_; ++k) {
      const OutputTerm& t = output_terms_[k];
      g(t.row) += t.value * xg(t.column);
    }
    return g;
  }
  /// π/Δt.
  [[nodiscard]] Scalar noise_variance() const noexcept { return filter_.noise_variance(); }

 private:
  struct OutputTerm {
    int row = 0, column = 0;
    Scalar value{};
  };
  Filter filter_;
  OutputTerm output_terms_[6 * state_size] = {};
  int output_term_count_ = 0;
};

/// Gauss–Markov processes that are the disturbance force and moment themselves.
template <class ScalarT>
class GaussMarkovGust {
 public:
  using Scalar = ScalarT;
  using Filter = GaussMarkovFilter<Scalar>;
  static constexpr int state_size = Filter::state_size;
  static constexpr int noise_size = Filter::noise_size;
  static constexpr bool has_gust_velocities = false;
  using State = typename Filter::State;
  using Noise = typename Filter::Noise;

  GaussMarkovGust() noexcept = default;
  explicit GaussMarkovGust(const Filter& filter) noexcept : filter_(filter) {}

  [[nodiscard]] const Filter& filter() const noexcept { return filter_; }

  [[nodiscard]] State derivative(const State& xg, const Noise& n) const noexcept { return filter_.derivative(xg, n); }
  /// d = [d_σ; d_ω] = the filter output (the vehicle's motion does not enter).
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>&, const Trim<Scalar>&, const Vector3<Scalar>&,
                                            const Vector3<Scalar>&, const State& xg) const noexcept {
    return filter_.output(xg);
  }
  /// Not applicable (no gust velocities): zero.
  [[nodiscard]] Vector6<Scalar> gust_velocities(const State&) const noexcept { return Vector6<Scalar>::Zero(); }
  [[nodiscard]] Scalar noise_variance() const noexcept { return filter_.noise_variance(); }

 private:
  Filter filter_;
};

}  // namespace nlhinf::sim
