#include <nlhinf/sim/options.hpp>

static_assert(nlhinf::sim::is_fixed_step(nlhinf::sim::Method::rk4_hold), "is_fixed_step() is constexpr");
static_assert(nlhinf::sim::is_exponential(nlhinf::sim::Method::exponential_rk4_gust), "is_exponential() is constexpr");
static_assert(nlhinf::sim::name_of(nlhinf::sim::Method::bdf)[0] == 'b', "name_of() is constexpr");

[[maybe_unused]] static int use_options() {
  int found = 0;
  for (const nlhinf::sim::Method m : nlhinf::sim::methods)
    found += nlhinf::sim::method_named(nlhinf::sim::name_of(m)) ? 1 : 0;
  const nlhinf::sim::SimulationOptions o;
  return found + static_cast<int>(nlhinf::sim::validate(o));
}
