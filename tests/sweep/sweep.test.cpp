// The sweep's semantics (apps/nlhinf/cli/commands/sweep.hpp): contiguous shards, each point equal
// to the `run` of the same scenario with the point's overrides, designs shared across gust values,
// failures reported per row.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "cli/commands/run.hpp"
#include "cli/commands/sweep.hpp"
#include "cli/errors.hpp"
#include "cli/number_format.hpp"
#include "cli/scenario.hpp"

namespace {

using namespace nlhinf::cli;

const std::string kScenario = std::string(NLHINF_SWEEP_TEST_DIR) + "/data/f16_sweep.toml";

std::size_t column(const CsvTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns().size(); ++i)
    if (t.columns()[i] == name) return i;
  FAIL("no column " << name);
  return 0;
}

}  // namespace

TEST_CASE("sweep: shards are contiguous, cover every point once and differ in size by at most one") {
  for (std::size_t points : {0u, 1u, 7u, 12u, 600u, 601u}) {
    for (std::size_t count : {1u, 2u, 3u, 8u, 13u}) {
      std::size_t next = 0, smallest = points, largest = 0;
      for (std::size_t k = 1; k <= count; ++k) {
        const PointRange r = shard_range(points, Shard{k, count});
        REQUIRE(r.first == next);
        REQUIRE(r.last >= r.first);
        smallest = std::min(smallest, r.last - r.first);
        largest = std::max(largest, r.last - r.first);
        next = r.last;
      }
      REQUIRE(next == points);
      REQUIRE(largest - smallest <= 1);
    }
  }
}

TEST_CASE("sweep: --shard accepts K/N with 1 <= K <= N and refuses anything else as a usage error") {
  const Shard s = parse_shard("2/8");
  REQUIRE(s.index == 2);
  REQUIRE(s.count == 8);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/3/4", "", "/", "1 /3"}) {
    INFO(bad);
    try {
      (void)parse_shard(bad);
      FAIL("accepted");
    } catch (const Error& e) {
      REQUIRE(e.code() == ExitCode::usage);
    }
  }
}

TEST_CASE(
    "sweep: every point is the run of the scenario with that value, seed and design, and designs are computed once") {
  const std::vector<Override> shorter{{"simulation.duration", "1.0"}};
  SweepOptions options;
  options.jobs = 2;
  const SweepResult r = compute_sweep(kScenario, shorter, options);
  REQUIRE(r.points == 12);
  REQUIRE(r.table.rows().size() == 12);
  REQUIRE(r.integrator_failures == 0);
  REQUIRE(r.uncertified == 6);  // the paper's printed gains violate Eq. (30)

  // Point 7 (0-based 6): scale length 500, seed 2, design bounds.
  const std::vector<std::string>& row = r.table.rows()[6];
  REQUIRE(row[0] == "500");
  REQUIRE(row[1] == "2");
  REQUIRE(row[2] == "bounds");
  const Scenario s = load_scenario(kScenario, {{"simulation.duration", "1.0"},
                                               {"gust.scale_length", "500.0"},
                                               {"gust.seed", "2"},
                                               {"controller.design", "\"bounds\""}});
  const RunResult run = compute_run(s, {});
  REQUIRE(row[column(r.table, "rms_h1")] == format_number(run.metrics.rms_h1));
  REQUIRE(row[column(r.table, "rms_h1_bar")] == format_number(run.metrics.rms_h1_bar));
  REQUIRE(row[column(r.table, "l2_gain")] == format_number(run.metrics.l2_gain));
  REQUIRE(row[column(r.table, "rms_h1_open")] == format_number(run.open_loop->rms_h1));
  REQUIRE(row[column(r.table, "l2_gain_open")] == format_number(run.open_loop->l2_gain));
  REQUIRE(row[column(r.table, "max_h1")] == format_number(run.metrics.peak_h1));
  REQUIRE(row[column(r.table, "c_sigma_bar")] == format_number(*run.design->c_sigma_bar));
  REQUIRE(row[column(r.table, "status")] == "ok");

  // The gust scale length cannot change the gains: every bounds row carries the same ones.
  for (const auto& other : r.table.rows()) {
    if (other[2] != "bounds") continue;
    REQUIRE(other[column(r.table, "c_sigma_bar")] == row[column(r.table, "c_sigma_bar")]);
    REQUIRE(other[column(r.table, "c_omega_bar")] == row[column(r.table, "c_omega_bar")]);
  }
  // Same seed and value, different design: the same gusts, so the same open loop.
  REQUIRE(r.table.rows()[6][column(r.table, "rms_h1_open")] == r.table.rows()[7][column(r.table, "rms_h1_open")]);
  // Different seeds: different gusts.
  REQUIRE(r.table.rows()[4][column(r.table, "rms_h1_open")] != r.table.rows()[6][column(r.table, "rms_h1_open")]);
}

TEST_CASE("sweep: a point whose integration fails is a row with status integrator_failure and empty numbers") {
  SweepOptions options;
  options.jobs = 2;
  const SweepResult r =
      compute_sweep(kScenario, {{"simulation.duration", "1.0"}, {"simulation.max_steps", "10"}}, options);
  REQUIRE(r.integrator_failures == 12);
  REQUIRE(r.messages.size() == 12);
  REQUIRE(r.messages[0].find("t = ") != std::string::npos);
  for (const auto& row : r.table.rows()) {
    REQUIRE(row.size() == r.table.columns().size());
    REQUIRE(row[column(r.table, "status")] == "integrator_failure");
    REQUIRE(row[column(r.table, "rms_h1")].empty());
    REQUIRE(row[column(r.table, "peak_force")].empty());
    REQUIRE(row[column(r.table, "peak_moment")].empty());
    REQUIRE(row[column(r.table, "bounded")] == "0");  // the integration did not reach T
    REQUIRE(row.back().empty());                      // dissipation_margin: no run to measure
  }
}

TEST_CASE("sweep: a scenario without [sweep] or without simulation.duration is an invalid scenario") {
  const std::string no_sweep = std::string(NLHINF_SOURCE_DIR) + "/data/scenarios/f16_gust_L1750.toml";
  try {
    (void)compute_sweep(no_sweep, {}, SweepOptions{});
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    REQUIRE(e.code() == ExitCode::invalid_scenario);
    REQUIRE_THAT(std::string(e.what()), Catch::Matchers::Contains("sweep"));
  }
}

TEST_CASE(
    "sweep: over plant.mass_scale each point flies another vehicle with the model's gains, and each is the run of that "
    "plant") {
  SweepOptions options;
  options.jobs = 2;
  const std::vector<Override> over{{"sweep.parameter", "\"plant.mass_scale\""},
                                   {"sweep.values", "[0.8, 1.0, 1.25]"},
                                   {"sweep.seeds", "[1]"},
                                   {"sweep.designs", "[\"bounds\"]"}};
  const SweepResult r = compute_sweep(kScenario, over, options);
  REQUIRE(r.table.rows().size() == 3);
  const auto& rows = r.table.rows();
  // The gains are the model's: the same design at every point.
  for (const auto& row : rows) REQUIRE(row[column(r.table, "c_sigma_bar")] == rows[0][column(r.table, "c_sigma_bar")]);
  // The plant differs: so do the runs, and the load factor is the true vehicle's (same law, so the
  // peak force barely moves while the weight scales).
  REQUIRE(rows[0][column(r.table, "l2_gain")] != rows[2][column(r.table, "l2_gain")]);
  const double lf_light = std::stod(rows[0][column(r.table, "peak_load_factor")]);
  const double lf_heavy = std::stod(rows[2][column(r.table, "peak_load_factor")]);
  REQUIRE(lf_light > lf_heavy);
  // Each row is `run` of the scenario with that plant.
  std::vector<Override> point = over;
  point.push_back({"plant.mass_scale", "1.25"});
  RunRequest request;
  request.csv = false;
  const RunResult run = compute_run(load_scenario(kScenario, point), {}, request);
  REQUIRE(rows[2][column(r.table, "l2_gain")] == format_number(run.metrics.l2_gain));
  REQUIRE(rows[2][column(r.table, "peak_force")] == format_number(run.metrics.peak_force));
}

namespace {

const std::string kMonteCarlo = std::string(NLHINF_SWEEP_TEST_DIR) + "/data/f16_monte_carlo.toml";

/// The Monte Carlo sweep of f16_monte_carlo.toml with `samples` samples and that random_seed.
std::vector<Override> monte_carlo(int samples, const std::string& random_seed = "7") {
  return {{"sweep.samples", std::to_string(samples)}, {"sweep.random_seed", random_seed}};
}

}  // namespace

TEST_CASE("sweep: Monte Carlo draws each key from its distribution, one row per sample, each the run of its draws") {
  SweepOptions options;
  options.jobs = 2;
  const SweepResult r = compute_sweep(kMonteCarlo, monte_carlo(48), options);
  REQUIRE(r.points == 48);
  // Columns: the drawn keys (sorted), the sample, then the usual ones.
  REQUIRE(r.table.columns()[0] == "plant.inertia_scale");
  REQUIRE(r.table.columns()[1] == "plant.mass_scale");
  REQUIRE(r.table.columns()[2] == "sample");
  REQUIRE(r.table.columns()[3] == "seed");
  REQUIRE(r.table.columns().back() == "dissipation_margin");
  double sum_i = 0, sum_m = 0, sum_m2 = 0;
  for (std::size_t i = 0; i < r.table.rows().size(); ++i) {
    const auto& row = r.table.rows()[i];
    REQUIRE(row[2] == std::to_string(i + 1));
    REQUIRE(row[column(r.table, "status")] == "ok");
    REQUIRE(row[column(r.table, "bounded")] == "1");
    REQUIRE(std::stod(row.back()) > 0);  // the dissipation inequality held despite the model error
    const double inertia = std::stod(row[0]), mass = std::stod(row[1]);
    REQUIRE(inertia > 0.9);
    REQUIRE(inertia <= 1.1);
    sum_i += inertia;
    sum_m += mass;
    sum_m2 += mass * mass;
  }
  // 48 draws: the sample mean within 4 standard errors (normal: 0.1/sqrt(48) = 0.0144; uniform:
  // 0.2/sqrt(12 * 48) = 0.0083), the sample sd of the normal within 35 % of 0.1 (chi-square, 4 sigma).
  const double n = 48, mean_m = sum_m / n;
  CHECK(std::abs(mean_m - 1.0) < 4 * 0.1 / std::sqrt(n));
  CHECK(std::abs(sum_i / n - 1.0) < 4 * 0.2 / std::sqrt(12 * n));
  const double sd_m = std::sqrt((sum_m2 - n * mean_m * mean_m) / (n - 1));
  CHECK(std::abs(sd_m - 0.1) < 0.035);
  // Row 5 is the run of its drawn plant.
  const auto& row = r.table.rows()[4];
  std::vector<Override> point = monte_carlo(48);
  point.push_back({"plant.inertia_scale", row[0]});
  point.push_back({"plant.mass_scale", row[1]});
  RunRequest request;
  request.csv = false;
  const RunResult run = compute_run(load_scenario(kMonteCarlo, point), {}, request);
  REQUIRE(row[column(r.table, "l2_gain")] == format_number(run.metrics.l2_gain));
  REQUIRE(row[column(r.table, "peak_force")] == format_number(run.metrics.peak_force));
}

TEST_CASE("sweep: Monte Carlo draws do not depend on --jobs, --shard or gust.seed, and follow random_seed") {
  SweepOptions one;
  one.jobs = 1;
  const SweepResult whole = compute_sweep(kMonteCarlo, monte_carlo(6), one);
  SweepOptions first, second;
  first.jobs = 2;
  first.shard = {1, 2};
  second.jobs = 2;
  second.shard = {2, 2};
  const SweepResult a = compute_sweep(kMonteCarlo, monte_carlo(6), first);
  const SweepResult b = compute_sweep(kMonteCarlo, monte_carlo(6), second);
  std::vector<std::vector<std::string>> joined = a.table.rows();
  joined.insert(joined.end(), b.table.rows().begin(), b.table.rows().end());
  REQUIRE(joined == whole.table.rows());
  // Another gust seed: other gusts, the same draws.
  std::vector<Override> other_gusts = monte_carlo(6);
  other_gusts.push_back({"sweep.seeds", "[5]"});
  const SweepResult c = compute_sweep(kMonteCarlo, other_gusts, one);
  for (std::size_t i = 0; i < 6; ++i) {
    REQUIRE(c.table.rows()[i][0] == whole.table.rows()[i][0]);
    REQUIRE(c.table.rows()[i][1] == whole.table.rows()[i][1]);
  }
  // Another random_seed: other draws.
  const SweepResult d = compute_sweep(kMonteCarlo, monte_carlo(6, "8"), one);
  REQUIRE(d.table.rows()[0][1] != whole.table.rows()[0][1]);
}

TEST_CASE("sweep: Monte Carlo keys and distributions are validated, naming the key") {
  const auto problems = [](const std::vector<Override>& o) {
    try {
      (void)compute_sweep(o.empty() ? kScenario : kMonteCarlo, o, SweepOptions{});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto o = monte_carlo(4);
  o.push_back({"sweep.random", "{ \"plant.mass_scale\" = { normal = [1.0, -0.1] } }"});
  CHECK_THAT(problems(o), Catch::Matchers::Contains("sweep.random.\"plant.mass_scale\".normal") &&
                              Catch::Matchers::Contains("standard deviation >= 0"));
  o.back() = {"sweep.random", "{ \"vehicle.mass\" = { normal = [1.0, 0.1] } }"};
  CHECK_THAT(problems(o), Catch::Matchers::Contains("must not change the design"));
  o.back() = {"sweep.random", "{ \"plant.mass_scal\" = { normal = [1.0, 0.1] } }"};
  CHECK_THAT(problems(o), Catch::Matchers::Contains("unknown key"));
  o.back() = {"sweep.random", "{ \"plant.mass_scale\" = { gauss = [1.0, 0.1] } }"};
  CHECK_THAT(problems(o), Catch::Matchers::Contains("expected { normal = [mean, sd] } or { uniform = [low, high] }"));
  o.back() = {"sweep.random", "{ \"plant.mass_scale\" = { uniform = [1.1, 0.9] } }"};
  CHECK_THAT(problems(o), Catch::Matchers::Contains("low <= high"));
  // A draw the key refuses (a negative mass scale) names the sample.
  o.back() = {"sweep.random", "{ \"plant.mass_scale\" = { normal = [0.0, 1.0] } }"};
  CHECK_THAT(problems(o), Catch::Matchers::Contains("plant.mass_scale") && Catch::Matchers::Contains("sample "));
  // samples without random.
  try {
    (void)compute_sweep(kScenario, {{"sweep.samples", "4"}}, SweepOptions{});
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Matchers::Contains("needs sweep.random"));
  }
}
