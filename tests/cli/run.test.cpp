// `nlhinf run` as a library call (compute_run): the CSV's shape and numbers, the metrics, the
// defaults it resolves, and reproducibility.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlhinf/core/constants.hpp>

#include "cli/commands/run.hpp"
#include "cli/errors.hpp"
#include "cli/scenario.hpp"

using namespace nlhinf::cli;

namespace {

const std::string kScenarios = std::string(NLHINF_SOURCE_DIR) + "/data/scenarios/";

Scenario gust_scenario(const std::vector<Override>& extra = {}) {
  std::vector<Override> o{{"simulation.duration", "0.5"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return load_scenario(kScenarios + "f16_gust_L1750.toml", o);
}

/// The data rows (without metadata and header) split into fields.
std::vector<std::vector<std::string>> data_rows(const std::string& csv, std::string* header = nullptr) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  bool seen_header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!seen_header) {
      seen_header = true;
      if (header != nullptr) *header = line;
      continue;
    }
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace

TEST_CASE("run: the CSV has the 37 columns of docs/csv-format.md, one row per output time, numbers that read back") {
  const RunResult r = compute_run(gust_scenario(), {});
  std::string header;
  const auto rows = data_rows(r.csv, &header);
  CHECK(header ==
        "t,u,v,w,p,q,r,U,V,W,P,Q,R,eta,eps1,eps2,eps3,fx,fy,fz,l,m,n,dx,dy,dz,dl,dm,dn,gu,gv,gw,gp,gq,gr,h1,E");
  REQUIRE(rows.size() == 51);
  CHECK(r.rows == 51);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(rows[i].size() == 37);
    CHECK(std::strtod(rows[i][0].c_str(), nullptr) == double(i) / 100);  // decimal times: 0.35, not 35 * 0.01
    for (const std::string& f : rows[i]) CHECK_FALSE(f.empty());         // Dryden mode 1: every column applies
    // Totals are trim + deviation: U = 500 + u (Sec. III).
    CHECK(std::strtod(rows[i][7].c_str(), nullptr) == 500 + std::strtod(rows[i][1].c_str(), nullptr));
  }
  CHECK(rows.back()[0] == "0.5");
  CHECK(r.metrics.l2_gain > 0);
  CHECK(r.metrics.l2_gain < 2);  // certified gains: the L2 gain is below gamma (Theorem 1)
  REQUIRE(r.open_loop);
  CHECK(r.open_loop->l2_gain > 2 * r.metrics.l2_gain);  // the controller attenuates (Figs. 4, 5)
  CHECK(r.statistics.segments == 50);
  CHECK(r.statistics.rhs_evaluations == 50 * 2 * 9);  // the default: 2 exponential_rk4_gust steps of 4 + 5 per hold
}

TEST_CASE("run: the same scenario and seed give the same CSV bytes, and the wall time is not in the CSV") {
  const Scenario s = gust_scenario();
  const RunResult a = compute_run(s, {}), b = compute_run(s, {});
  CHECK(a.csv == b.csv);
  CHECK(a.csv.find("wall") == std::string::npos);
  const RunResult c = compute_run(gust_scenario({{"gust.seed", "2"}}), {});
  CHECK(c.csv != a.csv);
}

TEST_CASE(
    "run: defaults are exponential_rk4_gust with a gust (its twin rk4_hold) and CVODE Adams without, output_step "
    "0.01 s, seed 1") {
  const RunResult gust = compute_run(gust_scenario(), {});
  CHECK(gust.integrator.method == nlhinf::sim::Method::exponential_rk4_gust);
  CHECK(gust.integrator.reason == IntegratorReason::gust_default);
  CHECK(gust.integrator.substeps == 2);
  CHECK(gust.integrator.segment == 0.01);
  REQUIRE(gust.twin_integrator);
  CHECK(gust.twin_integrator->method == nlhinf::sim::Method::rk4_hold);
  CHECK(gust.twin_integrator->reason == IntegratorReason::twin);
  CHECK(gust.twin_integrator->substeps == 4);
  CHECK(gust.twin_integrator->substeps_chosen);
  // Where exponential_rk4_gust does not apply, rk4_hold with its stiffness-chosen substeps: a
  // sampled-data controller, and a start away from the trim (its accuracy falls with the distance).
  const RunResult sampled = compute_run(gust_scenario({{"controller.sample_rate", "1000"}}), {});
  CHECK(sampled.integrator.method == nlhinf::sim::Method::rk4_hold);
  CHECK(sampled.integrator.reason == IntegratorReason::sampled);
  const RunResult away = compute_run(gust_scenario({{"initial.rate_error", "[0.001, 0.0, 0.0]"}}), {});
  CHECK(away.integrator.method == nlhinf::sim::Method::rk4_hold);
  CHECK(away.integrator.reason == IntegratorReason::away_from_trim);
  CHECK(away.integrator.substeps == 18);
  // The attitude alone does not feed back in mode 1: a start at the trim with another attitude
  // is still at the trim for the exponential methods.
  const RunResult turned = compute_run(gust_scenario({{"initial.attitude_deg", "[10.0, 0.0, 0.0]"}}), {});
  CHECK(turned.integrator.method == nlhinf::sim::Method::exponential_rk4_gust);
  const RunResult given = compute_run(gust_scenario({{"simulation.method", "\"exponential_rk4_gust\""}}), {});
  REQUIRE(given.twin_integrator);
  CHECK(given.twin_integrator->method == nlhinf::sim::Method::exponential_rk4_gust);  // asked for: the twin too
  CHECK(given.twin_integrator->reason == IntegratorReason::given);
  CHECK(gust.disturbance.model == GustModel::dryden);
  CHECK(gust.disturbance.seed == 1);
  CHECK(gust.disturbance.sample_time == 0.01);
  CHECK(gust.disturbance.intensity_from_eq55);
  CHECK(gust.output_step == 0.01);
  const RunResult calm = compute_run(gust_scenario({{"gust.model", "\"none\""}}), {});
  CHECK(calm.integrator.method == nlhinf::sim::Method::adams);
  CHECK(calm.integrator.reason == IntegratorReason::non_stiff);
  CHECK(calm.integrator.cvode.rtol == 1e-8);
  CHECK(calm.integrator.cvode.atol == 1e-10);
  CHECK(std::isnan(calm.metrics.l2_gain));  // no disturbance: no L2 gain
  CHECK_FALSE(calm.open_loop);
  const auto rows = data_rows(calm.csv);
  CHECK(rows.size() == 51);
  CHECK(rows[3][29].empty());  // gu: no gust velocities without a gust
}

TEST_CASE(
    "run: without a gust the default integrator follows the loop's stiffness: BDF for the certified 1.5 kg "
    "multirotor hover (rho*T > 1000), Adams for the paper's printed F-16 gains") {
  const RunResult stiff = compute_run(load_scenario(kScenarios + "multirotor_hover.toml"), {});
  CHECK(stiff.integrator.method == nlhinf::sim::Method::bdf);
  CHECK(stiff.integrator.reason == IntegratorReason::stiff);
  CHECK(stiff.integrator.spectral_radius * stiff.duration > 1000);
  // BDF takes steps set by accuracy: a few hundred (Adams, stability-limited, takes ~5e5).
  CHECK(stiff.statistics.steps < 2000);
  const RunResult adams =
      compute_run(load_scenario(kScenarios + "multirotor_hover.toml",
                                {{"simulation.method", "\"adams\""}, {"simulation.duration", "0.5"}}),
                  {});
  CHECK(adams.statistics.steps > stiff.statistics.steps);  // 0.5 s already costs Adams more steps than BDF's 10 s
  const RunResult printed =
      compute_run(load_scenario(kScenarios + "f16_velocity_body_rate.toml", {{"simulation.duration", "5.0"}}), {});
  CHECK(printed.integrator.method == nlhinf::sim::Method::adams);
  CHECK(printed.integrator.spectral_radius * printed.duration <= 1000);
}

TEST_CASE("run: the CSV states its unit system, and the summary gives units") {
  const RunResult r = compute_run(gust_scenario(), {});
  CHECK_THAT(r.csv, Catch::Contains("# units: imperial (slug, ft, s, lbf, angles in rad)\n"));
  const std::string summary = run_summary(r);
  CHECK_THAT(summary, Catch::Contains("sqrt(ft*lbf)"));
  CHECK_THAT(summary, Catch::Contains("ft/s"));
  const RunResult si =
      compute_run(load_scenario(kScenarios + "multirotor_hover.toml", {{"simulation.duration", "0.1"}}), {});
  CHECK_THAT(si.csv, Catch::Contains("# units: si (kg, m, s, N, angles in rad)\n"));
  CHECK_THAT(run_summary(si), Catch::Contains("sqrt(N*m)"));
}

TEST_CASE(
    "run: the open loop integrates the attitude: the spinning F-16 trim turns the body, from initial.attitude_deg") {
  const Scenario s = load_scenario(std::string(NLHINF_SOURCE_DIR) + "/tests/golden/scenarios/f16_open_loop.toml",
                                   {{"initial.attitude_deg", "[0.0, 0.0, 30.0]"}, {"simulation.duration", "2.0"}});
  const RunResult r = compute_run(s, {});
  const auto rows = data_rows(r.csv);
  REQUIRE(rows.size() > 2);
  // q(0) = the 3-2-1 quaternion of a 30° yaw: η = cos 15°, ε3 = sin 15°.
  CHECK(std::strtod(rows[0][13].c_str(), nullptr) ==
        Approx(std::cos(15 * nlhinf::Constantsd::pi() / 180)).epsilon(1e-15));
  CHECK(std::strtod(rows[0][16].c_str(), nullptr) ==
        Approx(std::sin(15 * nlhinf::Constantsd::pi() / 180)).epsilon(1e-15));
  // The trim spins at |Ω0| = 0.173 rad/s: after 2 s the attitude has moved, and stays a unit quaternion.
  const auto& last = rows.back();
  const double eta = std::strtod(last[13].c_str(), nullptr), e1 = std::strtod(last[14].c_str(), nullptr),
               e2 = std::strtod(last[15].c_str(), nullptr), e3 = std::strtod(last[16].c_str(), nullptr);
  CHECK(std::abs(eta - std::cos(15 * nlhinf::Constantsd::pi() / 180)) > 1e-3);
  CHECK(std::sqrt(eta * eta + e1 * e1 + e2 * e2 + e3 * e3) == Approx(1).margin(1e-9));
  CHECK(r.metrics.final_attitude_deg > 0);
}

TEST_CASE("run: a failing integrator is Error(numerical_failure) naming the time reached") {
  try {
    (void)compute_run(gust_scenario({{"simulation.max_steps", "10"}}), {});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::numerical_failure);
    CHECK_THAT(e.what(), Catch::Contains("the integrator failed at t = "));
  }
}

TEST_CASE(
    "run: two threads (the twin on the second, the CSV rows formatted in two halves) give the bytes and metrics of "
    "one") {
  const auto same = [](const Scenario& s, const char* what) {
    INFO(what);
    RunRequest one, two;
    one.jobs = 1;
    two.jobs = 2;
    const RunResult a = compute_run(s, {}, one), b = compute_run(s, {}, two);
    CHECK(a.csv == b.csv);
    CHECK(a.rows == b.rows);
    REQUIRE(a.open_loop);
    REQUIRE(b.open_loop);
    // Bitwise: the same operations on the same noise, whichever thread runs them.
    CHECK(a.metrics.rms_h1 == b.metrics.rms_h1);
    CHECK(a.metrics.l2_gain == b.metrics.l2_gain);
    CHECK(a.open_loop->rms_h1 == b.open_loop->rms_h1);
    CHECK(a.open_loop->l2_gain == b.open_loop->l2_gain);
    CHECK(a.open_loop->peak_h1 == b.open_loop->peak_h1);
  };
  same(gust_scenario(), "Dryden, rk4_hold, 51 rows");
  same(gust_scenario({{"simulation.duration", "0.37"}}), "an odd number of rows (38)");
  same(gust_scenario({{"simulation.method", "\"exponential_rk4_gust\""}, {"simulation.substeps", "2"}}),
       "exponential_rk4_gust");
  same(load_scenario(kScenarios + "lynx_hover_gauss_markov.toml", {{"simulation.duration", "0.5"}}),
       "hover, Gauss-Markov");
  same(gust_scenario({{"controller.sample_rate", "1000"}}), "the sampled-data controller at 1 kHz");
}
