#pragma once
/// @file
/// What the simulation driver asks of a loop type beyond the loop surface (sim/closed_loop.hpp):
/// whether it samples its commands (sim/sampled_loop.hpp), whether it has actuators and a delay
/// (sim/plant_loop.hpp), and that delay.

#include <type_traits>

namespace nlhinf::sim {

namespace detail {
/// True for sampled-data loops (sim/sampled_loop.hpp): hold(x) at every sample instant.
template <class Loop, class = void>
struct is_sampled_loop : std::false_type {};
template <class Loop>
struct is_sampled_loop<Loop, std::void_t<decltype(Loop::is_sampled)>> : std::bool_constant<Loop::is_sampled> {};
/// True for loops with actuators and a delay (sim/plant_loop.hpp).
template <class Loop, class = void>
struct is_plant_loop : std::false_type {};
template <class Loop>
struct is_plant_loop<Loop, std::void_t<decltype(Loop::is_plant_loop)>> : std::bool_constant<Loop::is_plant_loop> {};

/// The transport delay of a loop's commands (0 for loops without one).
template <class Loop>
[[nodiscard]] double delay_of(const Loop& loop) noexcept {
  if constexpr (is_plant_loop<Loop>::value) {
    return static_cast<double>(loop.delay());
  } else {
    (void)loop;
    return 0;
  }
}
/// The delay of a continuous law (its history is recorded step by step; 0 when there is none).
template <class Loop>
[[nodiscard]] double history_delay_of(const Loop& loop) noexcept {
  if constexpr (is_plant_loop<Loop>::value && !is_sampled_loop<Loop>::value) {
    return loop.history() != nullptr ? static_cast<double>(loop.delay()) : 0.0;
  } else {
    (void)loop;
    return 0;
  }
}
}  // namespace detail

}  // namespace nlhinf::sim
