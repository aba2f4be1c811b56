// Design weights: γ > ρu > 0 and every ρ > 0, else no H∞ solution (Sec. V).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "nlhinf/core/weights.hpp"

using namespace nlhinf;

TEST_CASE("Weights validation: gamma must exceed rho_u, every weight positive and finite") {
  DesignWeightsd w{2, 1, 1, 1, 1};
  CHECK(validate(w) == Status::ok);
  w.gamma = 1.0;  // γ = ρu: the bounds' γ² − ρu² vanishes
  CHECK(validate(w) == Status::gamma_not_above_rho_u);
  w.gamma = 0.5;
  CHECK(validate(w) == Status::gamma_not_above_rho_u);
  w = {2, 0, 1, 1, 1};
  CHECK(validate(w) == Status::non_positive_weight);
  w = {2, 1, -1, 1, 1};
  CHECK(validate(w) == Status::non_positive_weight);
  w = {2, 1, 1, 0, 1};
  CHECK(validate(w) == Status::non_positive_weight);
  w = {2, 1, 1, 1, 0};
  CHECK(validate(w) == Status::non_positive_weight);
  w = {std::nan(""), 1, 1, 1, 1};
  CHECK(validate(w) == Status::non_finite_input);
  w = {HUGE_VAL, 1, 1, 1, 1};
  CHECK(validate(w) == Status::non_finite_input);
  CHECK(std::string(describe(Status::gamma_not_above_rho_u)).find("no solution") != std::string::npos);
}

TEST_CASE("HJPDI coefficient (1/gamma^2 - 1/rho_u^2) and bound factor gamma^2 rho_u^2 / (gamma^2 - rho_u^2)") {
  const DesignWeightsd w{2, 1, 1, 1, 1};
  CHECK(w.hjpdi_coefficient() == Approx(-0.75).epsilon(1e-15));
  CHECK(w.bound_factor() == Approx(4.0 / 3.0).epsilon(1e-15));
  const DesignWeightsd v{3, 1, 1, 1, 1.5};
  CHECK(v.bound_factor() == Approx(9 * 2.25 / (9 - 2.25)).epsilon(1e-14));
}

TEST_CASE(
    "validate_weight: every weight finite and positive, validate checks gamma, rho_sigma, rho_omega, rho_eta, rho_u in "
    "order") {
  CHECK(validate_weight(1.0) == Status::ok);
  CHECK(validate_weight(1e-300) == Status::ok);
  CHECK(validate_weight(0.0) == Status::non_positive_weight);
  CHECK(validate_weight(-0.0) == Status::non_positive_weight);
  CHECK(validate_weight(-2.0) == Status::non_positive_weight);
  CHECK(validate_weight(std::nan("")) == Status::non_finite_input);
  CHECK(validate_weight(HUGE_VAL) == Status::non_finite_input);
  CHECK(validate_weight(-HUGE_VAL) == Status::non_finite_input);
  CHECK(validate_weight(0.5f) == Status::ok);
  CHECK(validate_weight(std::numeric_limits<float>::infinity()) == Status::non_finite_input);
  // Order: the first bad weight decides, a NaN found before a non-positive one is reported first.
  CHECK(validate(DesignWeightsd{2, std::nan(""), 0, 1, 1}) == Status::non_finite_input);
  CHECK(validate(DesignWeightsd{2, 0, std::nan(""), 1, 1}) == Status::non_positive_weight);
  CHECK(validate(DesignWeightsd{2, 1, 1, -1, std::nan("")}) == Status::non_positive_weight);
  CHECK(validate(DesignWeightsd{2, 1, 1, 1, std::nan("")}) == Status::non_finite_input);
  // γ > ρu is checked only once every weight is valid.
  CHECK(validate(DesignWeightsd{0.5, 1, 1, 1, -1}) == Status::non_positive_weight);
  CHECK(validate(DesignWeightsd{0.5, 1, 1, 1, 1}) == Status::gamma_not_above_rho_u);
  CHECK(validate(DesignWeightsd{1.0000001, 1, 1, 1, 1}) == Status::ok);
  CHECK(validate(DesignWeightsf{2, 1, 1, 1, 1}) == Status::ok);
}
