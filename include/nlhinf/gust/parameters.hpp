#pragma once
/// @file
/// The rules the gust models' parameters obey, written once: the filters' create() check them, and
/// so does every reader of those parameters (the scenario loader).

#include "nlhinf/core/status.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// A turbulence scale length L (ft or m): finite and > 0 (non_positive_scale_length).
template <class Scalar>
[[nodiscard]] Status validate_scale_length(Scalar length) noexcept {
  if (!detail::is_finite(length)) return Status::non_finite_input;
  return length > Scalar(0) ? Status::ok : Status::non_positive_scale_length;
}

/// A gust intensity σ (rms; ft/s, m/s, or a force or moment): finite and ≥ 0 (negative_intensity).
template <class Scalar>
[[nodiscard]] Status validate_intensity(Scalar intensity) noexcept {
  if (!detail::is_finite(intensity)) return Status::non_finite_input;
  return intensity >= Scalar(0) ? Status::ok : Status::negative_intensity;
}

/// A wing span b (ft or m): finite and > 0 (non_positive_span).
template <class Scalar>
[[nodiscard]] Status validate_span(Scalar span) noexcept {
  if (!detail::is_finite(span)) return Status::non_finite_input;
  return span > Scalar(0) ? Status::ok : Status::non_positive_span;
}

/// A noise hold interval Δt (s): finite and > 0 (non_positive_sample_time).
template <class Scalar>
[[nodiscard]] Status validate_sample_time(Scalar sample_time) noexcept {
  if (!detail::is_finite(sample_time)) return Status::non_finite_input;
  return sample_time > Scalar(0) ? Status::ok : Status::non_positive_sample_time;
}

/// A Gauss–Markov correlation time τ (s): finite and > 0 (non_positive_correlation_time).
template <class Scalar>
[[nodiscard]] Status validate_correlation_time(Scalar tau) noexcept {
  if (!detail::is_finite(tau)) return Status::non_finite_input;
  return tau > Scalar(0) ? Status::ok : Status::non_positive_correlation_time;
}

}  // namespace nlhinf
