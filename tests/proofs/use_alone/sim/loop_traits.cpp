#include <nlhinf/sim/loop_traits.hpp>

namespace {
struct Plain {};
struct Sampled {
  static constexpr bool is_sampled = true;
};
static_assert(!nlhinf::sim::detail::is_sampled_loop<Plain>::value);
static_assert(nlhinf::sim::detail::is_sampled_loop<Sampled>::value);
static_assert(!nlhinf::sim::detail::is_plant_loop<Sampled>::value);
}  // namespace

[[maybe_unused]] static double use_loop_traits() {
  return nlhinf::sim::detail::delay_of(Plain{}) + nlhinf::sim::detail::history_delay_of(Sampled{});
}
