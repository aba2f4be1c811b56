// Gain design (nlhinf::design, Sec. VII.D): the time of one complete design — start scan, SLSQP
// (COBYLA when needed), polishing and the certification with 1000 sampled HJPDI states — for
// every mode. Target: ≤ 10 ms each. Also the designs under implementation limits (min_gamma,
// max_performance) and the price of the certificate, whose cost is that of the loop margins they
// evaluate (counter `loop_evals`). Counters: `lambda_evals`, the certificate eigenvalue
// evaluations per design; `certify_only` isolates the certification's share. The label names the
// mode and the method that produced the gains (analytic_bounds, closed_form, slsqp, cobyla).
//
//   cmake -S . -B build/bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DNLHINF_BUILD_BENCHMARKS=ON -DNLHINF_BUILD_TESTS=OFF
//   cmake --build build/bench --target bench_design && build/bench/bench/design
#include <benchmark/benchmark.h>

#include <cstddef>
#include <string>

#include <nlhinf/design.hpp>

namespace {

using namespace nlhinf;

MassPropertiesd f16() {  // paper Sec. VII.C
  return MassPropertiesd::create(636.6, InertiaComponents<double>{9496.0, 55814.0, 63100.0, 0.0, -982.0, 0.0}).value();
}
MassPropertiesd lynx() {  // paper Sec. VII, Fig. 7 text
  return MassPropertiesd::create(295.6, InertiaComponents<double>{2041.1, 10256.42, 9005.61, 0.0, -1500.9, 0.0})
      .value();
}

/// The shipped scenarios' problem of a mode (its index among the registered modes, the argument of
/// the benchmarks: 0 velocity_body_rate, 1 velocity_attitude, 2 hover, 3 hover_velocity_only).
DesignProblem problem_for(ModeId mode) {
  Trim<double> trim;
  if (mode == ModeId::of<VelocityBodyRateMode>() || mode == ModeId::of<VelocityAttitudeMode>()) {
    trim.velocity << 500, 20, 2;
    if (mode == ModeId::of<VelocityBodyRateMode>()) trim.body_rate << 0.1, 0.1, 0.1;
    return normalized_design_problem(mode, f16(), trim, DesignWeightsd{}, 500).value();
  }
  return normalized_design_problem(mode, lynx(), trim, DesignWeightsd{}, 715).value();
}
DesignProblem problem_for(const benchmark::State& state) {
  return problem_for(ModeId::at(static_cast<std::size_t>(state.range(0))));
}

void report(benchmark::State& state, const DesignResult& r) {
  state.SetLabel(std::string(name_of(r.solver)));  // which method produced the gains (slsqp, cobyla, ...)
  state.counters["lambda_evals"] = r.lambda_evaluations;
  state.counters["lambda_max_bar"] = r.lambda_max_bar;
  state.counters["J"] = r.J;
  state.counters["feasible"] = r.feasible ? 1 : 0;
}

/// Argument: the mode; the paper's β = −11.78.
void BM_min_energy(benchmark::State& state) {
  const DesignProblem p = problem_for(state);
  DesignResult r;
  for (auto _ : state) {
    r = design_min_energy(p, -11.78);
    benchmark::DoNotOptimize(r);
  }
  report(state, r);
  state.SetLabel(std::string(p.mode.name()) + "/" + name_of(r.solver));
}

/// Argument: the mode; J = 9 (feasible for every mode; the paper's 0.0454 is not).
void BM_max_convergence(benchmark::State& state) {
  const DesignProblem p = problem_for(state);
  DesignResult r;
  for (auto _ : state) {
    r = design_max_convergence(p, 9.0);
    benchmark::DoNotOptimize(r);
  }
  report(state, r);
  state.SetLabel(std::string(p.mode.name()) + "/" + name_of(r.solver));
}

/// The paper's J = 0.0454 for the F-16 (mode 1): infeasible, the boundary infimum λ̄max → 0.25.
void BM_max_convergence_paper_energy(benchmark::State& state) {
  const DesignProblem p = problem_for(ModeId::of<VelocityBodyRateMode>());
  DesignResult r;
  for (auto _ : state) {
    r = design_max_convergence(p, 0.0454);
    benchmark::DoNotOptimize(r);
  }
  report(state, r);
}

/// Design "bounds" (margin 1.1 × the analytic bounds, then certified): no NLopt, the baseline.
void BM_bounds(benchmark::State& state) {
  const DesignProblem p = problem_for(state);
  DesignResult r;
  for (auto _ : state) {
    r = design_bounds(p, 1.1);
    benchmark::DoNotOptimize(r);
  }
  report(state, r);
  state.SetLabel(std::string(p.mode.name()) + "/" + name_of(r.solver));
}

/// The certification alone (λmax + 1000 HJPDI samples) at the bounds solution.
void BM_certify_only(benchmark::State& state) {
  const DesignProblem p = problem_for(state);
  const ControlGains<double> g = design_bounds(p, 1.1).gains_bar;
  for (auto _ : state) benchmark::DoNotOptimize(certify(p, g, 1000, 1));
  state.SetLabel(p.mode.name());
}

/// The physical loop and limits of a limited design for the shipped problem of a mode: F-16 modes
/// 1 and 2 with 2 ms of delay margin; the Lynx hover at 100 Hz with 60 ms.
LimitedProblem limited_for(ModeId mode) {
  const DesignProblem p = problem_for(mode);
  const bool hover = !(mode == ModeId::of<VelocityBodyRateMode>() || mode == ModeId::of<VelocityAttitudeMode>());
  const MassPropertiesd body = hover ? lynx() : f16();
  Trim<double> trim;
  if (!hover) {
    trim.velocity << 500, 20, 2;
    if (mode == ModeId::of<VelocityBodyRateMode>()) trim.body_rate << 0.1, 0.1, 0.1;
  }
  const Normalizationd n = Normalizationd::create(body, trim, hover ? 715.0 : 500.0).value();
  ImplementationLimits limits;
  limits.min_delay_margin_s = hover ? 0.06 : 0.002;
  limits.sample_rate_hz = hover ? 100.0 : 0.0;
  return LimitedProblem{p, ControlGains<double>{n.gain_sigma(), n.gain_omega(), n.gain_omega_eps()},
                        LoopModel{mode, body, trim, p.weights, Plantd::of(body)}, limits};
}

void report(benchmark::State& state, const LimitedDesignResult& r, ModeId mode) {
  state.counters["loop_evals"] = r.loop_evaluations;
  state.counters["gamma"] = r.weights.gamma;
  state.counters["weight_scale"] = r.weight_scale;
  state.counters["ok"] = r.status == DesignStatus::ok ? 1 : 0;
  state.SetLabel(mode.name());
}

/// design_min_gamma / design_max_performance (design/within_limits.hpp); argument: the mode.
template <LimitedDesignResult (*Design)(const LimitedProblem&, const LimitedDesignOptions&)>
void BM_limited(benchmark::State& state) {
  const ModeId mode = ModeId::at(static_cast<std::size_t>(state.range(0)));
  const LimitedProblem p = limited_for(mode);
  LimitedDesignResult r;
  for (auto _ : state) {
    r = Design(p, LimitedDesignOptions{});
    benchmark::DoNotOptimize(r);
  }
  report(state, r, mode);
}
void BM_min_gamma(benchmark::State& state) { BM_limited<design_min_gamma>(state); }
void BM_max_performance(benchmark::State& state) { BM_limited<design_max_performance>(state); }

/// The price of the certificate of a design row (certified_bandwidth_limit); argument: the mode.
void BM_bandwidth_limit(benchmark::State& state) {
  const ModeId mode = ModeId::at(static_cast<std::size_t>(state.range(0)));
  const LimitedProblem p = limited_for(mode);
  CertifiedBandwidthLimit l;
  for (auto _ : state) {
    l = certified_bandwidth_limit(p.problem, p.to_physical, p.model);
    benchmark::DoNotOptimize(l);
  }
  state.counters["max_delay_margin_ms"] = l.max_delay_margin_s * 1e3;
  state.SetLabel(mode.name());
}

/// The modes the limited designs apply to (a rate gain): velocity_body_rate, velocity_attitude, hover.
void rate_modes(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < ModeId::count(); ++i)
    if (has_certificate(ModeId::at(i)) && gains_used_by(ModeId::at(i)).c_omega) b->Arg(static_cast<int>(i));
  b->Unit(benchmark::kMillisecond);
}

/// Every registered mode with a certificate (open_loop has nothing to design), by index: the same
/// arguments 0-3 as before the registry.
void modes(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < ModeId::count(); ++i)
    if (has_certificate(ModeId::at(i))) b->Arg(static_cast<int>(i));
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_bounds)->Apply(modes);
BENCHMARK(BM_min_energy)->Apply(modes);
BENCHMARK(BM_max_convergence)->Apply(modes);
BENCHMARK(BM_max_convergence_paper_energy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_certify_only)->Apply(modes);
BENCHMARK(BM_bandwidth_limit)->Apply(rate_modes);
BENCHMARK(BM_min_gamma)->Apply(rate_modes);
BENCHMARK(BM_max_performance)->Apply(rate_modes);

BENCHMARK_MAIN();
