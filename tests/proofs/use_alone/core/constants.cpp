#include <nlhinf/core/constants.hpp>

template struct nlhinf::Constants<double>;

static_assert(nlhinf::Constantsd::pi() > 3.14159265 && nlhinf::Constantsd::pi() < 3.14159266, "pi");
static_assert(nlhinf::Constantsd::half_pi() * 2 == nlhinf::Constantsd::pi(), "pi/2");
static_assert(nlhinf::Constantsd::sqrt3() * nlhinf::Constantsd::sqrt3() > 2.9999999, "sqrt(3)");
static_assert(nlhinf::Constantsd::degrees_per_radian() * nlhinf::Constantsd::radians_per_degree() > 0.9999999,
              "degrees and radians");
static_assert(nlhinf::Constantsf::pi() == 3.14159265358979323846f, "float pi, constexpr");
