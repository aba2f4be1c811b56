#pragma once
/// @file
/// The gust models a closed loop carries (the "Gust" of sim/closed_loop.hpp), over the Eigen-only
/// filters of include/nlhinf/gust/. Real-time grade: Eigen and nlhinf headers only, noexcept.
///
/// The gust concept — what ClosedLoop, the integrators and the noise sources use:
///   Scalar, State, Noise, state_size, noise_size   the filter's states and its white-noise inputs
///   derivative(x_g, n)           ẋ_g = A x_g + B n with the noise n held
///   disturbance(body, trim, Σ, Ω, x_g)   the body-axis [d_σ; d_ω] it exerts on the vehicle at its
///                                total velocity Σ and rate Ω
///   has_gust_velocities, gust_velocities(x_g)      [Δσ; Δω] where the model has them
///   NoiseSource, noise_source(seed, run)           the held noise of one run (gust/held_noise.hpp)
///
/// - NoGust: no states, d = 0.
/// - DrydenGust: the Dryden filters (Eq. 54, Fig. 2) produce the gust velocities [Δσ; Δω]; the
///   disturbance is Eq. (56) as printed (ERRATA 11, gust/disturbance.hpp).
/// - GaussMarkovGust: six first-order Gauss–Markov processes that ARE the body-axis disturbance
///   [d_x, d_y, d_z, d_l, d_m, d_n], for hover, where Dryden is singular (ERRATA 13).

#include <cstdint>

#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/gust/disturbance.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/gauss_markov.hpp"
#include "nlhinf/gust/held_noise.hpp"

namespace nlhinf::sim {

/// No gust: no states, no noise, d = 0.
template <class ScalarT>
class NoGust {
 public:
  using Scalar = ScalarT;
  static constexpr int state_size = 0;
  static constexpr int noise_size = 0;
  static constexpr bool has_gust_velocities = false;
  using State = Vector<Scalar, 0>;
  using Noise = Vector<Scalar, 0>;

  /// The (empty) noise of a run.
  struct NoiseSource {
    [[nodiscard]] Noise next() noexcept { return Noise(); }
  };
  [[nodiscard]] NoiseSource noise_source(std::uint64_t, std::uint32_t = 0) const noexcept { return {}; }

  [[nodiscard]] State derivative(const State&, const Noise&) const noexcept { return State(); }
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>&, const Trim<Scalar>&, const Vector3<Scalar>&,
                                            const Vector3<Scalar>&, const State&) const noexcept {
    return Vector6<Scalar>::Zero();
  }
  [[nodiscard]] Vector6<Scalar> gust_velocities(const State&) const noexcept { return Vector6<Scalar>::Zero(); }
};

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
  using NoiseSource = HeldNoiseSource<Filter>;

  explicit DrydenGust(const Filter& filter) noexcept : filter_(filter) {
    // C is sparse (each gust velocity reads one or two filter states, q and r three): keep its
    // non-zeros column by column, the order a dense product adds them in, so the sums are the same.
    for (int j = 0; j < state_size; ++j)
      for (int i = 0; i < 6; ++i)
        if (filter.c()(i, j) != Scalar(0)) output_terms_[output_term_count_++] = {i, j, filter.c()(i, j)};
  }

  [[nodiscard]] const Filter& filter() const noexcept { return filter_; }
  /// The held noise of `run` under `seed` (channels 0-3).
  [[nodiscard]] NoiseSource noise_source(std::uint64_t seed, std::uint32_t run = 0) const noexcept {
    return NoiseSource(seed, run, filter_);
  }

  /// The filters ẋ_g = A x_g + B n (the filter's own derivative(), as coefficient-wise products:
  /// for these sizes Eigen would otherwise call its general matrix-vector kernel, 3× slower).
  [[nodiscard]] State derivative(const State& xg, const Noise& n) const noexcept {
    return filter_.a().lazyProduct(xg) + filter_.b().lazyProduct(n);
  }
  /// Eq. (56) at the total velocity Σ and rate Ω (gust/disturbance.hpp).
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const Vector3<Scalar>& velocity, const Vector3<Scalar>& body_rate,
                                            const State& xg) const noexcept {
    return gust_disturbance(body, trim, velocity, body_rate, gust_velocities(xg));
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
  using NoiseSource = HeldNoiseSource<Filter>;

  explicit GaussMarkovGust(const Filter& filter) noexcept : filter_(filter) {}

  [[nodiscard]] const Filter& filter() const noexcept { return filter_; }
  /// The held noise of `run` under `seed` (channels 0-5).
  [[nodiscard]] NoiseSource noise_source(std::uint64_t seed, std::uint32_t run = 0) const noexcept {
    return NoiseSource(seed, run, filter_);
  }

  [[nodiscard]] State derivative(const State& xg, const Noise& n) const noexcept { return filter_.derivative(xg, n); }
  /// d = [d_σ; d_ω] = the filter output (the vehicle's motion does not enter).
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>&, const Trim<Scalar>&, const Vector3<Scalar>&,
                                            const Vector3<Scalar>&, const State& xg) const noexcept {
    return filter_.output(xg);
  }
  /// Not applicable (no gust velocities): zero.
  [[nodiscard]] Vector6<Scalar> gust_velocities(const State&) const noexcept { return Vector6<Scalar>::Zero(); }

 private:
  Filter filter_;
};

}  // namespace nlhinf::sim
