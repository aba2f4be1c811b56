// Benchmarks of the closed-loop simulation (docs/simulation.md, "Measured figures"): the 60-s
// F-16 Dryden run of data/scenarios/f16_gust_L1750.toml end to end (`nlhinf run` without the file
// write: both integrations and the CSV in memory), its parts, and CVODE for comparison.
//   cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DNLHINF_BUILD_BENCHMARKS=ON -DNLHINF_BUILD_TESTS=OFF
//   build/bench/bench/sim --benchmark_min_time=2
//
// BM_F16DrydenRun60s* and BM_CsvRowFormatting go through the command-line tool's code
// (cli::compute_run, cli::append_number).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include <nlhinf/control/velocity_body_rate.hpp>
#include <nlhinf/gust/held_noise.hpp>
#include <nlhinf/sim/closed_loop.hpp>
#include <nlhinf/sim/gust_models.hpp>
#include <nlhinf/sim/simulate.hpp>

#include "cli/commands/run.hpp"
#include "cli/number_format.hpp"
#include "cli/scenario.hpp"

namespace {

using namespace nlhinf;
using Loop = sim::ClosedLoop<VelocityBodyRateModed, sim::DrydenGust<double>>;

/// The loop of f16_gust_L1750.toml: F-16 mode 1, gains 1.1 × bounds (normalized), Dryden 1750 ft.
Loop f16_loop() {
  const auto body = MassPropertiesd::create(636.6, InertiaComponents<double>{9496, 55814, 63100, 0, -982, 0}).value();
  const Trim<double> trim{{500, 20, 2}, {0.1, 0.1, 0.1}};
  const DesignWeightsd w{2, 1, 1, 1, 1};
  const auto n = Normalizationd::create(body, 500).value();
  const auto nb = n.normalize(body);
  const auto nt = n.normalize(trim);
  ControlGains<double> bar;
  bar.c_sigma = 1.1 * VelocityBodyRateModed::c_sigma_bound(nb, w);
  bar.c_omega = 1.1 * VelocityBodyRateModed::c_omega_bound(nb, nt, w, bar.c_sigma);
  const auto mode = VelocityBodyRateModed::create(body, trim, w, n.to_physical(bar)).value();
  const auto filter = DrydenFilterd::create({trim.velocity.norm(), 1750, 21, 30}, 0.01).value();
  return Loop(mode, n, sim::DrydenGust<double>(filter));
}

/// The shipped scenario, found from this file's path (CMake compiles it by its absolute path).
std::string scenario_path() {
  const std::string here = __FILE__;
  const auto slash = here.rfind("/bench/");
  return (slash == std::string::npos ? std::string(".") : here.substr(0, slash)) +
         "/data/scenarios/f16_gust_L1750.toml";
}
const std::string kScenario = scenario_path();

cli::Scenario scenario(const std::vector<cli::Override>& o = {}) { return cli::load_scenario(kScenario, o); }

void report(benchmark::State& state, const cli::RunResult& r) {
  state.counters["holds"] = double(r.statistics.segments);
  state.counters["rhs_per_hold"] = double(r.statistics.rhs_evaluations) / double(r.statistics.segments);
  state.counters["csv_ms"] = r.csv_seconds * 1e3;
  state.counters["csv_MB"] = double(r.csv.size()) / 1e6;
}

cli::RunRequest without_twin() {
  cli::RunRequest request;
  request.open_loop_twin = false;
  return request;
}

/// `nlhinf run f16_gust_L1750.toml --jobs N` in memory: the closed loop with its CSV rows, and
/// the open-loop twin, with the default gust integrator; N = state.range(0) threads (2: the twin
/// and half the CSV formatting on the second, what `nlhinf run` does on a 2-core machine). Wall
/// time (UseRealTime): the CPU time of the benchmark's thread would leave the second one out.
void BM_F16DrydenRun60s(benchmark::State& state) {
  const cli::Scenario s = scenario();
  cli::RunRequest request;
  request.jobs = static_cast<unsigned>(state.range(0));
  cli::RunResult r;
  for (auto _ : state) {
    r = cli::compute_run(s, {}, request);
    benchmark::DoNotOptimize(r.csv.data());
  }
  state.SetLabel(sim::name_of(r.integrator.method));
  report(state, r);
}
BENCHMARK(BM_F16DrydenRun60s)->ArgName("jobs")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

/// The same without the open-loop twin: the closed loop and its CSV only.
void BM_F16DrydenRun60sWithoutTwin(benchmark::State& state) {
  const cli::Scenario s = scenario();
  cli::RunResult r;
  for (auto _ : state) {
    r = cli::compute_run(s, {}, without_twin());
    benchmark::DoNotOptimize(r.csv.data());
  }
  report(state, r);
}
BENCHMARK(BM_F16DrydenRun60sWithoutTwin)->Unit(benchmark::kMillisecond);

/// The same run with the paper's printed gains (C̄σ = 0.0356, C̄ω = 0.0281: not certified, but not
/// stiff, so the default is 4 substeps per hold): the run the 60-s budget was first set on.
void BM_F16DrydenRun60sPrintedGains(benchmark::State& state) {
  const cli::Scenario s = scenario(
      {{"controller.design", "\"given\""}, {"controller.c_sigma", "0.0356"}, {"controller.c_omega", "0.0281"}});
  cli::RunResult r;
  for (auto _ : state) {
    r = cli::compute_run(s, {}, state.range(0) != 0 ? cli::RunRequest{} : without_twin());
    benchmark::DoNotOptimize(r.csv.data());
  }
  state.SetLabel(state.range(0) != 0 ? "with twin" : "without twin");
  report(state, r);
}
BENCHMARK(BM_F16DrydenRun60sPrintedGains)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

/// A fixed-step method with k = state.range(0) steps per hold, the closed loop alone (no CSV, no
/// twin; exponential_rk4's setup included).
void fixed_step_run(benchmark::State& state, sim::Method method) {
  const Loop loop = f16_loop();
  sim::SimulationOptions o;
  o.duration = 60;
  o.output_step = 0.01;
  o.hold = 0.01;
  o.method = method;
  o.substeps = int(state.range(0));
  sim::SimulationReport r;
  for (auto _ : state) {
    auto source = loop.gust().noise_source(1);
    auto x = loop.trim_state();
    r = sim::simulate(
        loop, x, o, [&] { return source.next(); },
        [](double, const Loop::State& y) { benchmark::DoNotOptimize(y.data()); });
  }
  state.counters["rhs_per_hold"] = double(r.statistics.rhs_evaluations) / double(r.statistics.segments);
}
void BM_F16DrydenRk4Hold(benchmark::State& state) { fixed_step_run(state, sim::Method::rk4_hold); }
BENCHMARK(BM_F16DrydenRk4Hold)->Arg(8)->Arg(18)->Unit(benchmark::kMillisecond);
void BM_F16DrydenExponentialRk4(benchmark::State& state) { fixed_step_run(state, sim::Method::exponential_rk4); }
BENCHMARK(BM_F16DrydenExponentialRk4)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
void BM_F16DrydenExponentialRk4Gust(benchmark::State& state) {
  fixed_step_run(state, sim::Method::exponential_rk4_gust);
}
BENCHMARK(BM_F16DrydenExponentialRk4Gust)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

/// `nlhinf run f16_gust_L1750.toml --set simulation.method="exponential_rk4"` in memory (closed
/// loop + CSV + twin, one ETDRK4 step per hold): the 20-ms budget at σ 1.7e-6, ω 5e-4 accuracy.
void BM_F16DrydenRun60sExponential(benchmark::State& state) {
  const cli::Scenario s = scenario({{"simulation.method", "\"exponential_rk4\""}});
  cli::RunResult r;
  for (auto _ : state) {
    r = cli::compute_run(s, {}, state.range(0) != 0 ? cli::RunRequest{} : without_twin());
    benchmark::DoNotOptimize(r.csv.data());
  }
  state.SetLabel(state.range(0) != 0 ? "with twin" : "without twin");
  report(state, r);
}
BENCHMARK(BM_F16DrydenRun60sExponential)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

/// CVODE (Adams or BDF) at rtol 1e-8, atol 1e-10, restarted at every hold.
void BM_F16DrydenCvode(benchmark::State& state) {
  const Loop loop = f16_loop();
  sim::SimulationOptions o;
  o.duration = 60;
  o.output_step = 0.01;
  o.hold = 0.01;
  o.method = state.range(0) == 0 ? sim::Method::adams : sim::Method::bdf;
  o.cvode.rtol = 1e-8;
  o.cvode.atol = 1e-10;
  sim::SimulationReport r;
  for (auto _ : state) {
    auto source = loop.gust().noise_source(1);
    auto x = loop.trim_state();
    r = sim::simulate(
        loop, x, o, [&] { return source.next(); },
        [](double, const Loop::State& y) { benchmark::DoNotOptimize(y.data()); });
  }
  state.SetLabel(state.range(0) == 0 ? "adams" : "bdf");
  state.counters["steps_per_hold"] = double(r.statistics.steps) / double(r.statistics.segments);
  state.counters["rhs_per_hold"] = double(r.statistics.rhs_evaluations) / double(r.statistics.segments);
}
BENCHMARK(BM_F16DrydenCvode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One hold of rk4_hold (18 substeps = 72 right-hand sides), the real-time call.
void BM_Rk4HoldOneHold(benchmark::State& state) {
  const Loop loop = f16_loop();
  auto source = loop.gust().noise_source(1);
  const auto x = loop.trim_state();
  const Loop::Noise n = source.next();
  for (auto _ : state) {
    auto y = x;
    const auto r = sim::rk4_hold(loop, y, n, 0.01, 18);
    benchmark::DoNotOptimize(y.data());
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_Rk4HoldOneHold)->Unit(benchmark::kMicrosecond);

/// The closed-loop right-hand side alone: Eq. (14) + Eq. (31) + the Dryden filters + Eq. (56)
/// + the attitude (Eq. 34) + the four metric integrands.
void BM_ClosedLoopRhs(benchmark::State& state) {
  const Loop loop = f16_loop();
  Loop::State x = Loop::State::Constant(0.01);
  const Loop::Noise n = Loop::Noise::Constant(3.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    const Loop::State dx = loop.derivative(x, n);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_ClosedLoopRhs)->Unit(benchmark::kNanosecond);

/// One `run` CSV row's numbers in shortest round-trip form (std::to_chars).
void BM_CsvRowFormatting(benchmark::State& state) {
  const Loop loop = f16_loop();
  Loop::State x = Loop::State::Constant(0.123456789);
  const auto s = loop.sample(x);
  std::string out;
  out.reserve(1 << 20);
  for (auto _ : state) {
    out.clear();
    for (int i = 0; i < 3; ++i) {
      cli::append_number(out, s.sigma(i));
      cli::append_number(out, s.omega(i));
      cli::append_number(out, 500 + s.sigma(i));
      cli::append_number(out, 0.1 + s.omega(i));
    }
    for (int i = 0; i < 6; ++i) {
      cli::append_number(out, s.control(i));
      cli::append_number(out, s.disturbance(i));
      cli::append_number(out, s.gust(i));
    }
    cli::append_number(out, s.h1);
    cli::append_number(out, s.lyapunov);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CsvRowFormatting)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
