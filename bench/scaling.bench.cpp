// How cost grows with simulated duration and with sweep size (target: linear, R² ≥ 0.99
// for cost = a + b·size). Two series, each through the same code as the command line:
//   - BM_RunDuration/<seconds>: `nlhinf run f16_gust_L1750.toml --set simulation.duration=<s>` in
//     memory (cli::compute_run: closed loop + CSV + the open-loop twin, default rk4_hold), the
//     60-s F-16 Dryden run of sim.bench.cpp at 10 … 1000 s.
//   - BM_SweepPoints/<points>/<jobs>: `nlhinf sweep paper_fig5.toml` (cli::compute_sweep, no file
//     write) with 10 values of L_w, design "bounds" and <points>/10 seeds: 10 … 1000 points of
//     120 s each (exponential_rk4, one step per hold, each point with its twin), at 1 and 2 threads.
//   - BM_SweepOverhead: the same 10-point sweep simulated for 0.1 s, what a sweep costs besides
//     simulating (the intercept a; also the ctest smoke run).
// Counter `size` (seconds or points) is what the fit uses as x.
// scripts/bench-scaling runs this program with --benchmark_format=json and prints a, b and R² of
// each series (medians of the repetitions):
//   cmake --workflow --preset bench && scripts/bench-scaling build/bench/bench/scaling
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "cli/commands/run.hpp"
#include "cli/commands/sweep.hpp"
#include "cli/scenario.hpp"

namespace {

using namespace nlhinf;

std::string scenario_path(const char* name) {
  const std::string here = __FILE__;
  const auto slash = here.rfind("/bench/");
  return (slash == std::string::npos ? std::string(".") : here.substr(0, slash)) + "/data/scenarios/" + name;
}
const std::string kRunScenario = scenario_path("f16_gust_L1750.toml");
const std::string kSweepScenario = scenario_path("paper_fig5.toml");

/// The 60-s F-16 Dryden run at state.range(0) seconds.
void BM_RunDuration(benchmark::State& state) {
  const std::string duration = std::to_string(state.range(0)) + ".0";
  const cli::Scenario s = cli::load_scenario(kRunScenario, {{"simulation.duration", duration}});
  cli::RunResult r;
  for (auto _ : state) {
    r = cli::compute_run(s, {});
    benchmark::DoNotOptimize(r.csv.data());
  }
  state.counters["size"] = double(state.range(0));
  state.counters["rows"] = double(r.rows);
  state.counters["csv_MB"] = double(r.csv.size()) / 1e6;
}
BENCHMARK(BM_RunDuration)
    ->ArgName("seconds")
    ->Arg(10)
    ->Arg(30)
    ->Arg(100)
    ->Arg(300)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// `nlhinf sweep paper_fig5.toml` with 10 L_w values × `points`/10 seeds, design "bounds", `jobs`
/// threads and `extra` overrides.
void sweep_points(benchmark::State& state, long points, unsigned jobs, const std::vector<cli::Override>& extra) {
  std::string seeds = "[";
  for (long k = 1; k <= points / 10; ++k) seeds += (k > 1 ? ", " : "") + std::to_string(k);
  seeds += "]";
  std::vector<cli::Override> overrides = {
      {"sweep.values", "[100.0, 300.0, 500.0, 700.0, 900.0, 1100.0, 1400.0, 1750.0, 2000.0, 2400.0]"},
      {"sweep.seeds", seeds},
      {"sweep.designs", "[\"bounds\"]"}};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  cli::SweepOptions options;
  options.jobs = jobs;
  std::size_t computed = 0;
  for (auto _ : state) {
    const cli::SweepResult r = cli::compute_sweep(kSweepScenario, overrides, options);
    computed = r.points;
    benchmark::DoNotOptimize(r.table.rows().data());
  }
  if (computed != static_cast<std::size_t>(points)) state.SkipWithError("the sweep did not have the requested points");
  state.counters["size"] = double(points);
}

/// The Fig. 5 sweep at state.range(0) points of 120 s, state.range(1) threads.
void BM_SweepPoints(benchmark::State& state) {
  sweep_points(state, long(state.range(0)), static_cast<unsigned>(state.range(1)), {});
}
BENCHMARK(BM_SweepPoints)
    ->ArgNames({"points", "jobs"})
    ->ArgsProduct({{10, 30, 100, 300, 1000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

/// The same 10 points simulated for 0.1 s only (10 holds), one thread: what a sweep costs besides
/// simulating (scenario parsing and validation of every point, the design, the thread pool, the
/// table), i.e. the intercept a of the fit. Cheap in any build, so also the ctest smoke run.
void BM_SweepOverhead(benchmark::State& state) {
  sweep_points(state, 10, 1, {{"simulation.duration", "0.1"}});
  state.counters.erase("size");  // not a point of the BM_SweepPoints series
}
BENCHMARK(BM_SweepOverhead)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
