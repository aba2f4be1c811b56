// Cost of the gust model per noise hold (Google Benchmark): DrydenFilter::step + output with a
// fresh HeldNoiseSource sample (what a simulator does once per hold), its parts (Philox,
// NormalStream, the filter step alone), the Gauss–Markov equivalent, Eq. (56), and create()
// (the Van Loan exponential, paid once). double and float.
#include <benchmark/benchmark.h>

#include <nlhinf/gust/disturbance.hpp>
#include <nlhinf/gust/dryden.hpp>
#include <nlhinf/gust/gauss_markov.hpp>
#include <nlhinf/gust/held_noise.hpp>
#include <nlhinf/gust/philox.hpp>

namespace {

using namespace nlhinf;

/// F-16 thunderstorm gusts: V = 500 ft/s, Lw = 1750 ft, σw = 21 ft/s (Eq. 55), b = 30 ft, Δt = 0.01 s.
template <class S>
DrydenFilter<S> f16_filter() {
  return DrydenFilter<S>::create(DrydenParameters<S>{S(500), S(1750), S(21), S(30)}, S(0.01)).value();
}

void philox_block(benchmark::State& state) {
  Philox4x32::Counter ctr = {0, 0, 7, 1};
  for (auto _ : state) {
    const Philox4x32::Counter out = Philox4x32::generate(ctr, {1, 2});
    benchmark::DoNotOptimize(out);
    ++ctr[0];
  }
}
BENCHMARK(philox_block);

void normal_stream_next(benchmark::State& state) {
  NormalStream s(1, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(s.next());
}
BENCHMARK(normal_stream_next);

template <class S>
void held_noise_next(benchmark::State& state) {
  const DrydenFilter<S> f = f16_filter<S>();
  HeldNoiseSource<DrydenFilter<S>> noise(1, 0, f);
  for (auto _ : state) benchmark::DoNotOptimize(noise.next());
}
BENCHMARK_TEMPLATE(held_noise_next, double);
BENCHMARK_TEMPLATE(held_noise_next, float);

template <class S>
void dryden_step_only(benchmark::State& state) {
  const DrydenFilter<S> f = f16_filter<S>();
  typename DrydenFilter<S>::State x = DrydenFilter<S>::State::Constant(S(1));
  typename DrydenFilter<S>::Noise n = DrydenFilter<S>::Noise::Constant(S(10));
  for (auto _ : state) {
    x = f.step(x, n);
    n = -n;  // keeps x of order 1 (no denormals), defeats hoisting
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK_TEMPLATE(dryden_step_only, double);
BENCHMARK_TEMPLATE(dryden_step_only, float);

/// One hold as a simulator runs it: draw the held noise, advance the filters exactly, read the
/// six gust velocities.
template <class S>
void dryden_hold(benchmark::State& state) {
  const DrydenFilter<S> f = f16_filter<S>();
  HeldNoiseSource<DrydenFilter<S>> noise(1, 0, f);
  typename DrydenFilter<S>::State x = DrydenFilter<S>::State::Zero();
  for (auto _ : state) {
    x = f.step(x, noise.next());
    benchmark::DoNotOptimize(f.output(x));
  }
  state.counters["holds/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(dryden_hold, double);
BENCHMARK_TEMPLATE(dryden_hold, float);

template <class S>
void gauss_markov_hold(benchmark::State& state) {
  GaussMarkovParameters<S> p;
  p.intensity.setConstant(S(1));
  p.correlation_time.setConstant(S(1));
  const GaussMarkovFilter<S> f = GaussMarkovFilter<S>::create(p, S(0.01)).value();
  HeldNoiseSource<GaussMarkovFilter<S>> noise(1, 0, f);
  typename GaussMarkovFilter<S>::State x = GaussMarkovFilter<S>::State::Zero();
  for (auto _ : state) {
    x = f.step(x, noise.next());
    benchmark::DoNotOptimize(f.output(x));
  }
}
BENCHMARK_TEMPLATE(gauss_markov_hold, double);
BENCHMARK_TEMPLATE(gauss_markov_hold, float);

/// Eq. (56) at the F-16 trim with a thunderstorm-sized gust.
template <class S>
void eq56_disturbance(benchmark::State& state) {
  const MassProperties<S> body =
      MassProperties<S>::create(S(636.6), InertiaComponents<S>{S(9496), S(55814), S(63100), S(0), S(-982), S(0)})
          .value();
  const Trim<S> trim{Vector3<S>(S(500), S(20), S(2)), Vector3<S>(S(0.1), S(0.1), S(0.1))};
  Vector6<S> gust;
  gust << S(10), S(-5), S(3), S(0.01), S(-0.02), S(0.03);
  Vector3<S> velocity = trim.velocity;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gust_disturbance(body, trim, velocity, trim.body_rate, gust));
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(eq56_disturbance, double);
BENCHMARK_TEMPLATE(eq56_disturbance, float);

/// create(): validation, the 8 + 4 Van Loan block exponential (paid once per scenario).
template <class S>
void dryden_create(benchmark::State& state) {
  const DrydenParameters<S> p{S(500), S(1750), S(21), S(30)};
  for (auto _ : state) benchmark::DoNotOptimize(DrydenFilter<S>::create(p, S(0.01)));
}
BENCHMARK_TEMPLATE(dryden_create, double);
BENCHMARK_TEMPLATE(dryden_create, float);

}  // namespace

BENCHMARK_MAIN();
