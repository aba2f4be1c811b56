// core/constants.hpp and core/units.hpp: the constants the equations use, against libm, and the unit
// symbols outputs print.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/units.hpp"

using namespace nlhinf;

TEST_CASE("Constants<double>: pi, pi/2, sqrt(3) and the degree factors equal their libm definitions") {
  // std::acos(−1) and std::sqrt(3) are correctly rounded in glibc (sqrt by IEEE 754; acos(−1) is
  // exact-case π): the literals must be the nearest doubles, so equality, not a tolerance. The
  // derived factors are one correctly rounded operation away: within 1 ulp.
  const double pi = std::acos(-1.0);
  CHECK(Constantsd::pi() == pi);
  CHECK(Constantsd::half_pi() == pi / 2);  // halving is exact
  CHECK(Constantsd::half_pi() == std::asin(1.0));
  CHECK(Constantsd::sqrt3() == std::sqrt(3.0));
  const double ulp = std::numeric_limits<double>::epsilon();
  CHECK(std::abs(Constantsd::degrees_per_radian() - 180 / pi) <= ulp * 180 / pi);
  CHECK(std::abs(Constantsd::radians_per_degree() - pi / 180) <= ulp * pi / 180);
  CHECK(std::abs(Constantsd::degrees_per_radian() * Constantsd::radians_per_degree() - 1) <= 2 * ulp);
  // Usable at compile time.
  static_assert(Constantsd::pi() > 3.14159 && Constantsd::pi() < 3.1416, "pi");
}

TEST_CASE("Constants<float> are the double constants rounded to float") {
  CHECK(Constantsf::pi() == float(std::acos(-1.0)));
  CHECK(Constantsf::half_pi() == float(std::acos(-1.0) / 2));
  CHECK(Constantsf::sqrt3() == float(std::sqrt(3.0)));
  CHECK(Constantsf::degrees_per_radian() == float(180 / std::acos(-1.0)));
  CHECK(Constantsf::radians_per_degree() == float(std::acos(-1.0) / 180));
  CHECK(Constants<long double>::pi() == static_cast<long double>(Constantsd::pi()));  // double literals
}

TEST_CASE("symbols(UnitSystem): imperial slug ft s lbf, SI kg m s N") {
  const UnitSymbols imperial = symbols(UnitSystem::imperial), si = symbols(UnitSystem::si);
  CHECK(std::string(imperial.system) == "imperial");
  CHECK(std::string(imperial.mass) == "slug");
  CHECK(std::string(imperial.length) == "ft");
  CHECK(std::string(imperial.speed) == "ft/s");
  CHECK(std::string(imperial.force) == "lbf");
  CHECK(std::string(imperial.moment) == "ft*lbf");
  CHECK(std::string(imperial.inertia) == "slug*ft^2");
  CHECK(std::string(si.system) == "si");
  CHECK(std::string(si.mass) == "kg");
  CHECK(std::string(si.length) == "m");
  CHECK(std::string(si.speed) == "m/s");
  CHECK(std::string(si.force) == "N");
  CHECK(std::string(si.moment) == "N*m");
  CHECK(std::string(si.inertia) == "kg*m^2");
}
