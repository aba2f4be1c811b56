#pragma once
/// @file
/// HeldNoiseSource: the held white-noise samples a gust filter (DrydenFilter, GaussMarkovFilter)
/// needs, one NormalStream per noise channel.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "nlhinf/gust/philox.hpp"

namespace nlhinf {

/// Draws n_k ~ N(0, filter.noise_variance()) per channel, i.e. N(0, π/Δt): the value held over
/// one sample interval. Channel k uses NormalStream(seed, run, first_channel + k), so a channel's
/// samples do not depend on how many channels the filter has (the Dryden u, v, w, p noises are
/// the Gauss–Markov u, v, w, p noises, scaled by the same sqrt(π/Δt) when Δt is the same).
/// `Filter` provides `Noise` (a fixed-size Eigen vector), `noise_size` and `noise_variance()`.
template <class Filter>
class HeldNoiseSource {
 public:
  using Noise = typename Filter::Noise;
  using Scalar = typename Noise::Scalar;
  static constexpr int noise_size = Filter::noise_size;

  /// The source of `run` under `seed` for `filter`'s channels (first_channel, first_channel + 1, …).
  HeldNoiseSource(std::uint64_t seed, std::uint32_t run, const Filter& filter, std::uint32_t first_channel = 0) noexcept
      : streams_(make_streams(seed, run, first_channel, std::make_index_sequence<std::size_t(noise_size)>{})),
        scale_(std::sqrt(double(filter.noise_variance()))) {}

  /// The next held sample, one value per channel (each channel's stream advances by one draw).
  [[nodiscard]] Noise next() noexcept {
    Noise n;
    for (int k = 0; k < noise_size; ++k) n(k) = Scalar(scale_ * streams_[std::size_t(k)].next());
    return n;
  }

  /// Samples drawn so far (per channel).
  [[nodiscard]] std::uint64_t samples() const noexcept { return streams_[0].draws(); }

  /// The standard deviation sqrt(π/Δt) each standard-normal draw is scaled by.
  [[nodiscard]] double scale() const noexcept { return scale_; }

 private:
  template <std::size_t... k>
  static std::array<NormalStream, sizeof...(k)> make_streams(std::uint64_t seed, std::uint32_t run, std::uint32_t first,
                                                             std::index_sequence<k...>) noexcept {
    return {NormalStream(seed, run, first + std::uint32_t(k))...};
  }

  std::array<NormalStream, std::size_t(noise_size)> streams_;
  double scale_;
};

}  // namespace nlhinf
