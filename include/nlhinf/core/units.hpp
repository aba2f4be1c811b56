#pragma once
/// @file
/// The two consistent unit systems nlhinf reads and writes. The equations are the same in both;
/// what differs is the unit of each dimensional input and output, and the constants of laws
/// written for one of them (Eq. 55).

namespace nlhinf {

/// Imperial (slug, ft, s, lbf) or SI (kg, m, s, N).
enum class UnitSystem { imperial, si };

/// The unit symbols of a unit system, as outputs print them.
struct UnitSymbols {
  const char* system;   ///< "imperial" or "si" (the scenario key `units`)
  const char* mass;     ///< slug | kg
  const char* length;   ///< ft | m
  const char* speed;    ///< ft/s | m/s
  const char* force;    ///< lbf | N
  const char* moment;   ///< ft*lbf | N*m
  const char* inertia;  ///< slug*ft^2 | kg*m^2
};

/// The symbols of `units`.
[[nodiscard]] constexpr UnitSymbols symbols(UnitSystem units) noexcept {
  return units == UnitSystem::si ? UnitSymbols{"si", "kg", "m", "m/s", "N", "N*m", "kg*m^2"}
                                 : UnitSymbols{"imperial", "slug", "ft", "ft/s", "lbf", "ft*lbf", "slug*ft^2"};
}

/// Standard gravity g0 = 9.80665 m/s² (CGPM 1901) in `units`: 9.80665 / 0.3048 ft/s² in imperial.
/// For load factors, ‖u_σ‖ / (m_s g0).
[[nodiscard]] constexpr double standard_gravity(UnitSystem units) noexcept {
  return units == UnitSystem::si ? 9.80665 : 9.80665 / 0.3048;
}

}  // namespace nlhinf
