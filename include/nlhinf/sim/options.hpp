#pragma once
/// @file
/// What a simulation is asked to do: its integrator and their settings (docs/simulation.md,
/// "Integrators"), and the checks those settings must pass.

#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>

#include "nlhinf/sim/cvode_options.hpp"

namespace nlhinf::sim {

/// The integrators (scenario key simulation.method).
enum class Method {
  adams,            ///< CVODE Adams–Moulton (variable step and order)
  bdf,              ///< CVODE BDF (variable step and order)
  rk4_hold,         ///< classical RK4, `substeps` equal steps per segment
  exponential_rk4,  ///< ETDRK4 on the trim linearization (sim/exponential_rk4.hpp), `substeps` per segment
  /// exponential_rk4 with the gust-only forcing (Eq. 56 with the vehicle at the trim) integrated by
  /// quadrature (ExponentialRk4::step_with_gust_quadrature), `substeps` per segment
  exponential_rk4_gust,
};

/// Every method, in the order their names are listed.
inline constexpr Method methods[] = {Method::adams, Method::bdf, Method::rk4_hold, Method::exponential_rk4,
                                     Method::exponential_rk4_gust};

/// The scenario-file spelling of a method.
[[nodiscard]] constexpr const char* name_of(Method m) noexcept {
  switch (m) {
    case Method::adams: return "adams";
    case Method::bdf: return "bdf";
    case Method::rk4_hold: return "rk4_hold";
    case Method::exponential_rk4: return "exponential_rk4";
    case Method::exponential_rk4_gust: return "exponential_rk4_gust";
  }
  return "?";
}

/// The method of that name, or none.
[[nodiscard]] inline std::optional<Method> method_named(std::string_view name) noexcept {
  for (const Method m : methods)
    if (name == name_of(m)) return m;
  return std::nullopt;
}

/// Whether the method takes fixed steps (`substeps` per segment) rather than CVODE's adaptive ones.
[[nodiscard]] constexpr bool is_fixed_step(Method m) noexcept {
  return m == Method::rk4_hold || m == Method::exponential_rk4 || m == Method::exponential_rk4_gust;
}
/// Whether the method is one of the exponential integrators (they linearize the loop at its trim).
[[nodiscard]] constexpr bool is_exponential(Method m) noexcept {
  return m == Method::exponential_rk4 || m == Method::exponential_rk4_gust;
}

/// How to integrate.
struct SimulationOptions {
  double duration = 1;       ///< T (s)
  double output_step = 0.1;  ///< output every output_step (s)
  double hold = 0;           ///< noise hold Δt (s); 0 = no gust noise
  Method method = Method::adams;
  int substeps = 4;    ///< fixed-step methods: steps per segment
  CvodeOptions cvode;  ///< CVODE tolerances and limits; cvode.max_steps bounds the fixed-step methods too
};

/// The largest number of points of a time grid (outputs, holds, samples) a simulation accepts:
/// past it the grid's indices lose exactness long before the run could finish.
inline constexpr double max_grid_points = 1e9;

/// What is wrong with a set of options (the first problem found), or none.
enum class OptionsProblem {
  none = 0,
  duration,      ///< not a finite number > 0
  output_step,   ///< not a finite number > 0, or above the duration, or more than max_grid_points outputs
  hold,          ///< negative or not finite, or more than max_grid_points holds (0: no noise)
  substeps,      ///< < 1
  tolerances,    ///< rtol or atol not a finite number > 0
  max_step,      ///< negative or not finite
  initial_step,  ///< negative or not finite
  max_steps,     ///< < 1
};

/// A time (duration, output step, hold, CVODE's largest or first step, s): finite and > 0.
[[nodiscard]] constexpr bool is_positive_time(double t) noexcept {
  return t > 0 && t < std::numeric_limits<double>::infinity();
}
/// A CVODE tolerance: finite and > 0.
[[nodiscard]] constexpr bool is_valid_tolerance(double tolerance) noexcept { return is_positive_time(tolerance); }
/// A count of steps (substeps per segment, the step budget): ≥ 1.
[[nodiscard]] constexpr bool is_valid_step_count(double count) noexcept {
  return count >= 1 && count < std::numeric_limits<double>::infinity();
}
/// A controller sample rate f_s (Hz): finite and > 0.
[[nodiscard]] constexpr bool is_valid_sample_rate(double rate) noexcept { return is_positive_time(rate); }
/// Whether `points` points of a time grid (duration / step) are within max_grid_points.
[[nodiscard]] constexpr bool is_valid_grid(double points) noexcept { return !(points > max_grid_points); }
/// Whether the method integrates a sampled-data loop (sim/sampled_loop.hpp): the exponential
/// methods linearize the continuous law and cannot.
[[nodiscard]] constexpr bool integrates_sampled_loops(Method m) noexcept { return !is_exponential(m); }

/// Checks the options with the rules above (simulate() runs them through this first).
[[nodiscard]] inline OptionsProblem validate(const SimulationOptions& o) noexcept {
  const auto positive_or_none = [](double t) { return t == 0 || is_positive_time(t); };
  if (!is_positive_time(o.duration)) return OptionsProblem::duration;
  if (!is_positive_time(o.output_step) || o.output_step > o.duration || !is_valid_grid(o.duration / o.output_step))
    return OptionsProblem::output_step;
  if (!positive_or_none(o.hold) || (o.hold > 0 && !is_valid_grid(o.duration / o.hold))) return OptionsProblem::hold;
  if (!is_valid_step_count(o.substeps)) return OptionsProblem::substeps;
  if (!is_valid_tolerance(o.cvode.rtol) || !is_valid_tolerance(o.cvode.atol)) return OptionsProblem::tolerances;
  if (!positive_or_none(o.cvode.max_step)) return OptionsProblem::max_step;
  if (!positive_or_none(o.cvode.initial_step)) return OptionsProblem::initial_step;
  if (!is_valid_step_count(double(o.cvode.max_steps))) return OptionsProblem::max_steps;
  return OptionsProblem::none;
}

}  // namespace nlhinf::sim
