#include <nlhinf/core/units.hpp>

static_assert(nlhinf::symbols(nlhinf::UnitSystem::si).mass[0] == 'k', "symbols() is constexpr");
static_assert(nlhinf::symbols(nlhinf::UnitSystem::imperial).force[0] == 'l', "imperial force: lbf");
[[maybe_unused]] static const nlhinf::UnitSymbols imperial_symbols = nlhinf::symbols(nlhinf::UnitSystem::imperial);
static_assert(nlhinf::standard_gravity(nlhinf::UnitSystem::si) == 9.80665, "g0 in m/s^2, constexpr");
