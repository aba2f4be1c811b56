// core/gains.hpp: ControlGains indexing, GainSet, validate(ControlGains, GainSet), Cη of Eq. (41).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "nlhinf/core/gains.hpp"

using namespace nlhinf;

TEST_CASE("ControlGains[i] is C_sigma, C_omega, C_omega_eps, GainSet uses(i) and count()") {
  constexpr ControlGainsd g{1.5, 2.5, 3.5};
  static_assert(g[0] == 1.5 && g[1] == 2.5 && g[2] == 3.5, "operator[] is constexpr");
  CHECK(g[0] == g.c_sigma);
  CHECK(g[1] == g.c_omega);
  CHECK(g[2] == g.c_omega_eps);
  constexpr GainSet none{}, sigma{true, false, false}, rate{true, true, false}, all{true, true, true};
  static_assert(none.count() == 0 && sigma.count() == 1 && rate.count() == 2 && all.count() == 3, "count");
  for (int i = 0; i < 3; ++i) {
    CHECK_FALSE(none.uses(i));
    CHECK(all.uses(i));
    CHECK(sigma.uses(i) == (i == 0));
    CHECK(rate.uses(i) == (i < 2));
  }
  CHECK_FALSE(all.uses(3));  // out of range: not a gain
  CHECK_FALSE(all.uses(-1));
  const GainSet attitude{false, true, true};
  CHECK(attitude.count() == 2);
  CHECK_FALSE(attitude.uses(0));
}

TEST_CASE("validate(ControlGains, GainSet): the gains a law uses are finite and positive, the others are not read") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const GainSet all{true, true, true}, sigma{true, false, false}, attitude{false, true, true};
  CHECK(validate(ControlGainsd{1, 2, 3}, all) == Status::ok);
  CHECK(validate(ControlGainsd{0, 2, 3}, all) == Status::non_positive_gain);
  CHECK(validate(ControlGainsd{1, -2, 3}, all) == Status::non_positive_gain);
  CHECK(validate(ControlGainsd{1, 2, -0.0}, all) == Status::non_positive_gain);
  CHECK(validate(ControlGainsd{nan, 2, 3}, all) == Status::non_finite_input);
  CHECK(validate(ControlGainsd{1, inf, 3}, all) == Status::non_finite_input);
  // A non-finite gain anywhere is reported before a non-positive one (both loops are scanned).
  CHECK(validate(ControlGainsd{-1, 2, nan}, all) == Status::non_finite_input);
  // Unused gains: any value, even NaN.
  CHECK(validate(ControlGainsd{1, nan, -5}, sigma) == Status::ok);
  CHECK(validate(ControlGainsd{0, 2, 3}, sigma) == Status::non_positive_gain);
  CHECK(validate(ControlGainsd{nan, 2, 3}, attitude) == Status::ok);
  CHECK(validate(ControlGainsd{1, 2, 0}, attitude) == Status::non_positive_gain);
  CHECK(validate(ControlGainsd{nan, nan, nan}, GainSet{}) == Status::ok);
  CHECK(validate(ControlGainsf{1, 2, 3}, all) == Status::ok);
  CHECK(validate(ControlGainsf{1, 2, std::numeric_limits<float>::quiet_NaN()}, all) == Status::non_finite_input);
}

TEST_CASE("Eq. (41): C_eta = C_omega C_omega_eps (1/rho_u^2 - 1/gamma^2), positive iff gamma > rho_u") {
  const ControlGainsd g{7, 3, 5};
  const DesignWeightsd w{2, 1, 1, 1, 1};
  CHECK(attitude_gain_eta(g, w) == Approx(3 * 5 * (1 - 0.25)).epsilon(1e-15));
  CHECK(attitude_gain_eta(g, DesignWeightsd{3, 1, 1, 1, 1.5}) == Approx(15 * (1 / 2.25 - 1 / 9.0)).epsilon(1e-15));
  CHECK(attitude_gain_eta(g, DesignWeightsd{1, 1, 1, 1, 1}) == 0);
  CHECK(attitude_gain_eta(g, DesignWeightsd{0.5, 1, 1, 1, 1}) < 0);
}
