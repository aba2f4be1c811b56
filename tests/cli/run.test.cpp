// `nlhinf run` as a library call (compute_run): the CSV's shape and numbers, the metrics, the
// defaults it resolves, and reproducibility.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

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

TEST_CASE("run: the CSV has the 37 columns of CONTRACT.md, one row per output time, numbers that read back") {
  const RunResult r = compute_run(gust_scenario());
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
  CHECK(r.statistics.holds == 50);
  CHECK(r.statistics.rhs_evaluations == 50 * 2 * 9);  // the default: 2 exponential_rk4_gust steps of 4 + 5 per hold
}

TEST_CASE("run: the same scenario and seed give the same CSV bytes, and the wall time is not in the CSV") {
  const Scenario s = gust_scenario();
  const RunResult a = compute_run(s), b = compute_run(s);
  CHECK(a.csv == b.csv);
  CHECK(a.csv.find("wall") == std::string::npos);
  const RunResult c = compute_run(gust_scenario({{"gust.seed", "2"}}));
  CHECK(c.csv != a.csv);
}

TEST_CASE(
    "run: defaults are exponential_rk4_gust with a gust (its twin rk4_hold) and CVODE Adams without, output_step "
    "0.01 s, seed 1") {
  const RunResult gust = compute_run(gust_scenario());
  CHECK(gust.integrator.rfind("exponential_rk4_gust, 2 steps per 0.01 s hold", 0) == 0);
  CHECK(gust.twin_integrator.rfind("rk4_hold, 4 substeps per 0.01 s hold", 0) == 0);
  // Where exponential_rk4_gust does not apply, rk4_hold with its stiffness-chosen substeps: a
  // sampled-data controller, and a start away from the trim (its accuracy falls with the distance).
  const RunResult sampled = compute_run(gust_scenario({{"controller.sample_rate", "1000"}}));
  CHECK(sampled.integrator.rfind("rk4_hold, ", 0) == 0);
  const RunResult away = compute_run(gust_scenario({{"initial.rate_error", "[0.001, 0.0, 0.0]"}}));
  CHECK(away.integrator.rfind("rk4_hold, 18 substeps", 0) == 0);
  const RunResult given = compute_run(gust_scenario({{"simulation.method", "\"exponential_rk4_gust\""}}));
  CHECK(given.twin_integrator.rfind("exponential_rk4_gust, 2 steps", 0) == 0);  // asked for: the twin too
  CHECK(gust.disturbance.find("seed 1") != std::string::npos);
  const RunResult calm = compute_run(gust_scenario({{"gust.model", "\"none\""}}));
  CHECK(calm.integrator.rfind("adams (CVODE), rtol = 1e-08, atol = 1e-10", 0) == 0);
  CHECK(std::isnan(calm.metrics.l2_gain));  // no disturbance: no L2 gain
  CHECK_FALSE(calm.open_loop);
  const auto rows = data_rows(calm.csv);
  CHECK(rows.size() == 51);
  CHECK(rows[3][29].empty());  // gu: no gust velocities without a gust
}

TEST_CASE("run: a failing integrator is Error(numerical_failure) naming the time reached") {
  try {
    (void)compute_run(gust_scenario({{"simulation.max_steps", "10"}}));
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
