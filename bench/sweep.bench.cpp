// The Fig. 5 sweep of data/scenarios/paper_fig5.toml (3 designs x 25 L_w x 8 seeds x 120 s, each
// point with its open-loop twin; exponential_rk4, one step per hold) end to end as `nlhinf sweep`
// computes it (without the file write), at 1 and 2 threads (targets: <= 4 s at
// --jobs 2, parallel efficiency >= 85 %). Also a 10-point slice for quick runs.
//   cmake --workflow --preset bench && build/bench/bench/sweep
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "cli/commands/sweep.hpp"
#include "cli/scenario.hpp"

namespace {

using namespace nlhinf;

std::string scenario_path() {
  const std::string here = __FILE__;
  const auto slash = here.rfind("/bench/");
  return (slash == std::string::npos ? std::string(".") : here.substr(0, slash)) + "/data/scenarios/paper_fig5.toml";
}
const std::string kScenario = scenario_path();

void run_sweep(benchmark::State& state, const std::vector<cli::Override>& overrides) {
  cli::SweepOptions options;
  options.jobs = static_cast<unsigned>(state.range(0));
  std::size_t points = 0;
  for (auto _ : state) {
    const cli::SweepResult r = cli::compute_sweep(kScenario, overrides, options);
    points = r.points;
    benchmark::DoNotOptimize(r.table.rows().data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
}

void Fig5Sweep(benchmark::State& state) { run_sweep(state, {}); }
BENCHMARK(Fig5Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(3);

void Fig5SweepTenPoints(benchmark::State& state) {
  run_sweep(state, {{"sweep.values", "[100.0, 500.0, 1000.0, 1750.0, 2400.0]"},
                    {"sweep.seeds", "[1, 2]"},
                    {"sweep.designs", "[\"bounds\"]"}});
}
BENCHMARK(Fig5SweepTenPoints)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
