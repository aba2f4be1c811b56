// The control laws and certificates of every mode, double and float:
//   - BM_Law<Mode>: one evaluation of the law as the closed loop calls it,
//     mode.control(Mode::state(deviation)) (ClosedLoop::control, include/nlhinf/sim/closed_loop.hpp):
//     Eq. (31) mode 1, Eq. (45) mode 2, Eqs. (52) + (48) hover, Eq. (52) with u_ω = 0
//     hover_velocity_only. Target: mode 2 double ≤ 20 ns, 0 allocations.
//   - BM_ModeControl<…>: Mode::control(x) on the mode's own state, prebuilt (hover_velocity_only:
//     its velocity loop, HoverVelocityLoop, on σ).
//   - BM_Certificate<…>: certificate() of each mode: M of Eq. (28) (mode 1), A of Eq. (42) (mode 2,
//     hover) or A11 of Eq. (42) (hover velocity loop) and its largest eigenvalue.
//
// Measurement rules: the states come from a precomputed ring of 64 (σ, ω, q) and the
// certificates from a ring of 16 modes with different gains, so nothing can be hoisted out of the
// loop; the law's address is laundered through DoNotOptimize at every iteration, so its gains are
// reloaded and 1/ρu² recomputed as in a real call; the result goes through DoNotOptimize.
//
// Allocations: this program replaces the global operator new (every overload) and, with glibc,
// malloc/calloc/realloc (which catch Eigen's own heap, which does not use operator new). Counter
// `allocations` = operator new calls per iteration, `mallocs` = malloc-family calls per iteration,
// both inside the timed loop; BM_AllocationCounterSelfTest shows the counters see 1 per iteration.
//
//   cmake --workflow --preset bench && build/bench/bench/control --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <vector>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/design.hpp>

// ---- the allocation counters ------------------------------------------------------------------
namespace {
std::atomic<long> g_new_calls{0};
std::atomic<long> g_malloc_calls{0};

void* counted_new(std::size_t size, std::size_t alignment) noexcept {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (alignment <= alignof(std::max_align_t)) return std::malloc(size);
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}
void* counted_new_or_throw(std::size_t size, std::size_t alignment) {
  void* p = counted_new(size, alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
constexpr std::size_t kPlain = alignof(std::max_align_t);
}  // namespace

void* operator new(std::size_t n) { return counted_new_or_throw(n, kPlain); }
void* operator new[](std::size_t n) { return counted_new_or_throw(n, kPlain); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n, kPlain); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n, kPlain); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_or_throw(n, std::size_t(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_or_throw(n, std::size_t(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new(n, std::size_t(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new(n, std::size_t(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define NLHINF_BENCH_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define NLHINF_BENCH_SANITIZED 1
#endif

#if defined(__GLIBC__) && !defined(NLHINF_BENCH_SANITIZED)  // sanitizers intercept malloc themselves
// glibc lets a program replace malloc (glibc manual, "Replacing malloc"); these forward to its own
// allocator, so memory from memalign/aligned_alloc (not replaced) is still freed correctly.
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void __libc_free(void*) noexcept;
void* malloc(std::size_t n) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
}
constexpr bool kCountsMalloc = true;
#else
constexpr bool kCountsMalloc = false;
#endif

namespace {

using namespace nlhinf;

/// Counts the allocations of the timed loop: construct just before `for (auto _ : state)`,
/// call report() just after.
class AllocationWatch {
 public:
  AllocationWatch() noexcept
      : new0_(g_new_calls.load(std::memory_order_relaxed)), malloc0_(g_malloc_calls.load(std::memory_order_relaxed)) {}
  void report(benchmark::State& state) const {
    const long news = g_new_calls.load(std::memory_order_relaxed) - new0_;
    const long mallocs = g_malloc_calls.load(std::memory_order_relaxed) - malloc0_;
    state.counters["allocations"] = benchmark::Counter(double(news), benchmark::Counter::kAvgIterations);
    if (kCountsMalloc)
      state.counters["mallocs"] = benchmark::Counter(double(mallocs), benchmark::Counter::kAvgIterations);
  }

 private:
  long new0_;
  long malloc0_;
};

// ---- the vehicles, trims and gains of the scenarios (physical units) ----------------------------

/// One mode's data in double: vehicle, trim, weights, physical gains (1.1 × the analytic bounds in
/// normalized units, design "bounds" of the shipped scenarios).
struct ModeData {
  MassPropertiesd body;
  Trim<double> trim;
  DesignWeightsd weights;
  ControlGains<double> gains;
};

ModeData mode_data(ModeId mode) {
  ModeData d;
  double reference_speed = 500;
  if (mode == ModeId::of<VelocityBodyRateMode>() || mode == ModeId::of<VelocityAttitudeMode>()) {
    // F-16, paper Sec. VII.C (data/vehicles/f16.toml).
    d.body =
        MassPropertiesd::create(636.6, InertiaComponents<double>{9496.0, 55814.0, 63100.0, 0.0, -982.0, 0.0}).value();
    d.trim.velocity << 500, 20, 2;
    if (mode == ModeId::of<VelocityBodyRateMode>()) d.trim.body_rate << 0.1, 0.1, 0.1;
  } else {
    // Lynx, paper Fig. 7 text (data/vehicles/lynx.toml), hover trim.
    d.body =
        MassPropertiesd::create(295.6, InertiaComponents<double>{2041.1, 10256.42, 9005.61, 0.0, -1500.9, 0.0}).value();
    reference_speed = 715;
  }
  const DesignProblem p = normalized_design_problem(mode, d.body, d.trim, d.weights, reference_speed).value();
  const Normalizationd n = Normalizationd::create(d.body, reference_speed).value();
  d.gains = n.to_physical(design_bounds(p, 1.1).gains_bar);
  return d;
}

template <class S>
MassProperties<S> cast_body(const MassPropertiesd& b) {
  return MassProperties<S>::create(S(b.mass()), Matrix3<S>(b.inertia().cast<S>())).value();
}
template <class S>
Trim<S> cast_trim(const Trim<double>& t) {
  return Trim<S>{t.velocity.cast<S>(), t.body_rate.cast<S>()};
}
template <class S>
DesignWeights<S> cast_weights(const DesignWeightsd& w) {
  return DesignWeights<S>{S(w.gamma), S(w.rho_sigma), S(w.rho_omega), S(w.rho_eta), S(w.rho_u)};
}
template <class S>
ControlGains<S> cast_gains(const ControlGains<double>& g, double scale = 1) {
  return ControlGains<S>{S(scale * g.c_sigma), S(scale * g.c_omega), S(scale * g.c_omega_eps)};
}

/// The mode classes, built from ModeData (gains × scale): every registered mode by its create(), and
/// the hover velocity loop (HoverVelocityLoop, the velocity loop of hover_velocity_only) by its own.
template <class Mode>
struct ModeFactory {
  using S = typename Mode::State::Scalar;
  static ModeId mode() { return ModeId::find(ModeProperties<Mode>::name).value(); }
  static Mode make(const ModeData& d, double scale) {
    return Mode::create(cast_body<S>(d.body), cast_trim<S>(d.trim), cast_weights<S>(d.weights),
                        cast_gains<S>(d.gains, scale))
        .value();
  }
};
template <class S>
struct ModeFactory<HoverVelocityLoop<S>> {
  static ModeId mode() { return ModeId::of<HoverVelocityOnlyMode>(); }
  static HoverVelocityLoop<S> make(const ModeData& d, double scale) {
    return HoverVelocityLoop<S>::create(cast_body<S>(d.body), cast_weights<S>(d.weights), cast_gains<S>(d.gains, scale))
        .value();
  }
};

template <class Mode>
Mode make_mode(double scale = 1) {
  return ModeFactory<Mode>::make(mode_data(ModeFactory<Mode>::mode()), scale);
}

// ---- the ring of states ----------------------------------------------------------------------

constexpr std::size_t kRing = 64;  // a power of two: index & (kRing − 1)

/// 64 deviations of the size a gusty flight sees: |σ| ≲ 50 ft/s, |ω| ≲ 0.2 rad/s, random unit q
/// (a fixed LCG, so every run measures the same inputs).
template <class S>
std::array<Deviation<S>, kRing> state_ring() {
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto uniform = [&seed] {  // in [−1, 1)
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) * 0x1.0p-52 - 1.0;
  };
  std::array<Deviation<S>, kRing> ring;
  for (auto& s : ring) {
    for (int i = 0; i < 3; ++i) s.sigma(i) = S(50 * uniform());
    for (int i = 0; i < 3; ++i) s.omega(i) = S(0.2 * uniform());
    Vector<double, 4> q(uniform(), uniform(), uniform(), uniform());
    q /= q.norm();
    s.attitude = q.cast<S>();
  }
  return ring;
}

/// The mode's own state vector of a deviation (the hover velocity loop: σ).
template <class Mode, class S>
typename Mode::State mode_state(const Deviation<S>& d) {
  if constexpr (std::is_same_v<Mode, HoverVelocityLoop<S>>) {
    return d.sigma;
  } else {
    return Mode::state(d);
  }
}

// ---- the benchmarks --------------------------------------------------------------------------

/// The law as ClosedLoop calls it: mode.control(Mode::state(deviation)), the deviation (σ, ω, q)
/// as the loop's state holds it.
template <class Mode>
void BM_Law(benchmark::State& state) {
  using S = typename Mode::State::Scalar;
  const Mode mode = make_mode<Mode>();
  const auto ring = state_ring<S>();
  std::size_t i = 0;
  AllocationWatch watch;
  for (auto _ : state) {
    const Mode* m = &mode;
    benchmark::DoNotOptimize(m);  // opaque: the gains are reloaded every iteration
    const Deviation<S>& d = ring[i++ & (kRing - 1)];
    const Vector6<S> u = m->control(Mode::state(d));
    benchmark::DoNotOptimize(u);
  }
  watch.report(state);
}

/// The mode class: Mode::control(x) on the mode's state (prebuilt ring of states).
template <class Mode>
void BM_ModeControl(benchmark::State& state) {
  using S = typename Mode::State::Scalar;
  const Mode mode = make_mode<Mode>();
  const auto loop_states = state_ring<S>();
  std::array<typename Mode::State, kRing> ring;
  for (std::size_t k = 0; k < kRing; ++k) ring[k] = mode_state<Mode>(loop_states[k]);
  std::size_t i = 0;
  AllocationWatch watch;
  for (auto _ : state) {
    const Mode* m = &mode;
    benchmark::DoNotOptimize(m);
    const auto u = m->control(ring[i++ & (kRing - 1)]);
    benchmark::DoNotOptimize(u);
  }
  watch.report(state);
}

/// certificate(): builds the certificate matrix and takes λmax, on a ring of 16 modes whose gains
/// run from 1.0 to 1.6 × the scenario's (all certified: λmax < 0).
template <class Mode>
void BM_Certificate(benchmark::State& state) {
  constexpr std::size_t kModes = 16;
  std::vector<Mode> modes;  // no default constructor: made one by one
  modes.reserve(kModes);
  for (std::size_t k = 0; k < kModes; ++k) modes.push_back(make_mode<Mode>(1.0 + 0.04 * double(k)));
  std::size_t i = 0;
  AllocationWatch watch;
  for (auto _ : state) {
    const Mode* m = &modes[i++ & (kModes - 1)];
    benchmark::DoNotOptimize(m);
    const auto c = m->certificate();
    benchmark::DoNotOptimize(c.lambda_max);
  }
  watch.report(state);
  state.counters["lambda_max"] = double(modes[0].certificate().lambda_max);  // the scenario's gains, physical units
}

/// Shows that the counters work: one operator new (and so one malloc) per iteration.
void BM_AllocationCounterSelfTest(benchmark::State& state) {
  AllocationWatch watch;
  for (auto _ : state) {
    int* p = new int(1);
    benchmark::DoNotOptimize(p);
    delete p;
  }
  watch.report(state);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Law, VelocityBodyRateMode<double>);
BENCHMARK_TEMPLATE(BM_Law, VelocityBodyRateMode<float>);
BENCHMARK_TEMPLATE(BM_Law, VelocityAttitudeMode<double>);
BENCHMARK_TEMPLATE(BM_Law, VelocityAttitudeMode<float>);
BENCHMARK_TEMPLATE(BM_Law, HoverMode<double>);
BENCHMARK_TEMPLATE(BM_Law, HoverMode<float>);
BENCHMARK_TEMPLATE(BM_Law, HoverVelocityOnlyMode<double>);
BENCHMARK_TEMPLATE(BM_Law, HoverVelocityOnlyMode<float>);

BENCHMARK_TEMPLATE(BM_ModeControl, VelocityBodyRateMode<double>);
BENCHMARK_TEMPLATE(BM_ModeControl, VelocityBodyRateMode<float>);
BENCHMARK_TEMPLATE(BM_ModeControl, VelocityAttitudeMode<double>);
BENCHMARK_TEMPLATE(BM_ModeControl, VelocityAttitudeMode<float>);
BENCHMARK_TEMPLATE(BM_ModeControl, HoverMode<double>);
BENCHMARK_TEMPLATE(BM_ModeControl, HoverMode<float>);
BENCHMARK_TEMPLATE(BM_ModeControl, HoverVelocityLoop<double>);
BENCHMARK_TEMPLATE(BM_ModeControl, HoverVelocityLoop<float>);

BENCHMARK_TEMPLATE(BM_Certificate, VelocityBodyRateMode<double>);
BENCHMARK_TEMPLATE(BM_Certificate, VelocityBodyRateMode<float>);
BENCHMARK_TEMPLATE(BM_Certificate, VelocityAttitudeMode<double>);
BENCHMARK_TEMPLATE(BM_Certificate, VelocityAttitudeMode<float>);
BENCHMARK_TEMPLATE(BM_Certificate, HoverMode<double>);
BENCHMARK_TEMPLATE(BM_Certificate, HoverMode<float>);
BENCHMARK_TEMPLATE(BM_Certificate, HoverVelocityLoop<double>);
BENCHMARK_TEMPLATE(BM_Certificate, HoverVelocityLoop<float>);

BENCHMARK(BM_AllocationCounterSelfTest);

BENCHMARK_MAIN();
