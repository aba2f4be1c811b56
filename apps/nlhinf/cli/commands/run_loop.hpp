#pragma once
/// @file
/// The machinery of `nlhinf run` shared by its translation units: the run's context, the CSV rows,
/// one integration with its metrics, the rule that chooses an integrator, and the templates that
/// build the loop (mode × gust model × continuous or sampled controller). run.cpp resolves the
/// scenario and calls run_registered_mode(); the loops of each mode are instantiated in one of
/// the kRunParts translation units generated from run_part.inc (apps/nlhinf/CMakeLists.txt), so
/// the instantiations of sim::simulate compile in parallel — and a new mode needs no file here.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/core/attitude.hpp>
#include <nlhinf/sim/closed_loop.hpp>
#include <nlhinf/sim/gust_models.hpp>
#include <nlhinf/sim/metrics.hpp>
#include <nlhinf/sim/plant_loop.hpp>
#include <nlhinf/sim/sampled_loop.hpp>
#include <nlhinf/sim/simulate.hpp>

#include "cli/commands/run.hpp"
#include "cli/commands/run_report.hpp"
#include "cli/errors.hpp"
#include "cli/number_format.hpp"
#include "cli/settings.hpp"

namespace nlhinf::cli::run_detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Clock = std::chrono::steady_clock;

/// The number of translation units the loops are instantiated in (run_part.inc).
inline constexpr std::size_t kRunParts = 4;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// ∂f/∂x at x with the noise zero, by central differences (steps 1e-6 max(1, |x_i|)).
template <class Loop>
Eigen::MatrixXd jacobian_at(const Loop& loop, const typename Loop::State& x) {
  using State = typename Loop::State;
  constexpr int n = Loop::size;
  const typename Loop::Noise zero = Loop::Noise::Zero();
  Eigen::MatrixXd jacobian(n, n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
    State plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    jacobian.col(i) = (loop.derivative(plus, zero) - loop.derivative(minus, zero)) / (2 * h);
  }
  return jacobian;
}

/// The spectral radius of a matrix; NaN when it is not finite or the eigensolver fails.
inline double spectral_radius(const Eigen::MatrixXd& m) {
  if (!m.allFinite()) return kNaN;
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(m, false);
  if (eigen.info() != Eigen::Success) return kNaN;
  return eigen.eigenvalues().cwiseAbs().maxCoeff();
}

// ---- the integrator rule (docs/simulation.md, "Integrators") ----------------------------------

/// rk4_hold's substeps from the loop's stiffness: k = max(4, ceil(Δt·ρ/0.7)), ρ the spectral
/// radius of the Jacobian at x(0). The certified gains make the rate loop fast (F-16 bounds
/// design: ρ ≈ 1.2e3 /s, so 18 substeps per 0.01 s hold); at least 4 keeps the RK4 error of the
/// Dryden filters themselves (poles up to πV/(3b) ≈ 17.5 /s) near 1e-9.
inline int rk4_substeps(double segment, double radius) {
  constexpr int minimum = 4;
  if (!(radius >= 0)) return minimum;
  const double k = std::ceil(segment * radius / 0.7);
  return k < minimum ? minimum : k > 100000 ? 100000 : static_cast<int>(k);
}
/// exponential_rk4_gust's default step: at most 0.005 s (2 steps per 0.01 s hold), which keeps the
/// 60-s F-16 run within 1e-6 of CVODE at rtol 1e-10 in every block of the state.
inline constexpr double kGustQuadratureStep = 0.005;
/// A run without noise whose stiffness ρ·T (ρ the spectral radius of the Jacobian at x(0)) exceeds
/// this is integrated with BDF, else with Adams: Adams' fixed-point iteration needs steps of about
/// 1/ρ, i.e. about ρ·T steps, where BDF's are set by accuracy alone (measured: the 1.5 kg
/// multirotor hover, ρ·T ≈ 1e5: 217 871 Adams steps, 523 BDF steps; the paper's printed F-16
/// gains, ρ·T ≈ 94, Adams 1.6× faster than BDF).
inline constexpr double kStiffnessLimit = 1000;

/// The integrator of a run of `loop` from x0: simulation.method and .substeps when given, else the
/// rules above (with a gust: exponential_rk4_gust from the trim with the continuous law, rk4_hold
/// otherwise; without one: adams or bdf by the stiffness). `twin`: the open-loop twin of a gust
/// run, rk4_hold when the closed loop's method was defaulted.
template <class Loop>
IntegratorChoice choose_integrator(const RunSettings& settings, const Loop& loop, const typename Loop::State& x0,
                                   bool twin) {
  const sim::SimulationOptions& o = settings.options;
  IntegratorChoice c;
  c.cvode = o.cvode;
  c.segment = o.hold > 0 ? o.hold : o.output_step;
  c.spectral_radius = kNaN;
  if constexpr (sim::detail::is_sampled_loop<Loop>::value) c.sample_rate = static_cast<double>(loop.sample_rate());
  const auto radius = [&] {
    if (std::isnan(c.spectral_radius)) c.spectral_radius = spectral_radius(jacobian_at(loop, x0));
    return c.spectral_radius;
  };
  if (settings.method_given) {
    c.method = o.method;
    c.reason = IntegratorReason::given;
  } else if (o.hold > 0) {
    // The exponential methods linearize at the trim: only from it (the linear part of x0 at the
    // trim state), with the continuous law, and not for the undamped twin.
    const bool at_trim = x0.template head<Loop::linear_size>() == loop.trim_state().template head<Loop::linear_size>();
    if (twin) {
      c.method = sim::Method::rk4_hold;
      c.reason = IntegratorReason::twin;
    } else if (c.sample_rate > 0) {
      c.method = sim::Method::rk4_hold;
      c.reason = IntegratorReason::sampled;
    } else if (sim::detail::is_plant_loop<Loop>::value) {
      c.method = sim::Method::rk4_hold;
      c.reason = IntegratorReason::plant;
    } else if (!at_trim) {
      c.method = sim::Method::rk4_hold;
      c.reason = IntegratorReason::away_from_trim;
    } else {
      c.method = sim::Method::exponential_rk4_gust;
      c.reason = IntegratorReason::gust_default;
    }
  } else {
    const bool stiff = radius() * o.duration > kStiffnessLimit;
    c.method = stiff ? sim::Method::bdf : sim::Method::adams;
    c.reason = stiff ? IntegratorReason::stiff : IntegratorReason::non_stiff;
  }
  if (settings.substeps_given) {
    c.substeps = o.substeps;
  } else if (c.method == sim::Method::rk4_hold) {
    c.substeps = rk4_substeps(c.segment, radius());
    c.substeps_chosen = true;
  } else if (c.method == sim::Method::exponential_rk4_gust && o.hold > 0) {
    c.substeps = static_cast<int>(std::min(1e6, std::max(1.0, std::ceil(o.hold / kGustQuadratureStep - 1e-9))));
  } else {
    c.substeps = 1;
  }
  return c;
}

/// The options of one integration: the run's, with the chosen integrator.
inline sim::SimulationOptions options_with(const RunSettings& settings, const IntegratorChoice& c) {
  sim::SimulationOptions o = settings.options;
  o.method = c.method;
  o.substeps = c.substeps;
  return o;
}

// ---- the CSV --------------------------------------------------------------------------------

/// What a row needs besides the sample: the trim (for the totals) and which columns apply.
struct RowFormat {
  Trim<double> trim;
  bool lyapunov = true;         ///< the mode has a Lyapunov function (else `E` is empty)
  bool gust_velocities = true;  ///< the gust model has gust velocities (else gu … gr are empty)
};

class RunCsv {
 public:
  /// Room for `rows` rows of ~720 characters (the F-16 gust run's average is 700) and the
  /// metadata, so that the buffer is not reallocated while rows are written.
  explicit RunCsv(std::size_t rows) { out_.reserve(rows * 768 + max_row_chars + 2048); }

  void comment(const std::string& text) {
    out_ += "# ";
    for (const char c : text) out_ += c == '\n' || c == '\r' ? ' ' : c;
    out_ += '\n';
  }
  void header() {
    const std::vector<std::string>& columns = run_columns();
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i != 0) out_ += ',';
      out_ += columns[i];
    }
    out_ += '\n';
  }
  void row(double t, const sim::LoopSample<double>& s, const RowFormat& f) {
    // Written in place: room for every field is made once per row, then cut to what was written.
    const std::size_t start = out_.size();
    out_.resize(start + max_row_chars);
    char* p = out_.data() + start;
    const Trim<double>& trim = f.trim;
    p = write_number(p, t);
    p = vector(p, s.sigma);
    p = vector(p, s.omega);
    p = vector(p, trim.velocity + s.sigma);
    p = vector(p, trim.body_rate + s.omega);
    p = vector(p, s.attitude);
    p = vector(p, s.control);
    p = vector(p, s.disturbance);
    if (f.gust_velocities) {
      p = vector(p, s.gust);
    } else {
      for (int i = 0; i < 6; ++i) *p++ = ',';
    }
    *p++ = ',';
    p = write_number(p, s.h1);
    *p++ = ',';
    if (f.lyapunov) p = write_number(p, s.lyapunov);
    *p++ = '\n';
    out_.resize(std::size_t(p - out_.data()));
    ++rows_;
  }
  /// Appends the rows of `other` (formatted apart, e.g. on another thread).
  void append(RunCsv&& other) {
    out_ += other.out_;
    rows_ += other.rows_;
  }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  [[nodiscard]] std::string take() { return std::move(out_); }

 private:
  /// A row's fields: t, 34 vector entries, h1, E (run_columns()), each with its comma and the newline.
  static constexpr std::size_t max_row_chars = 37 * (max_number_chars + 1) + 1;

  template <class V>
  static char* vector(char* p, const V& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      *p++ = ',';
      p = write_number(p, v(i));
    }
    return p;
  }
  std::string out_;
  std::size_t rows_ = 0;
};

// ---- one integration ------------------------------------------------------------------------

/// One output of the closed loop, kept to be formatted apart from the integration.
struct KeptOutput {
  double t = 0;
  sim::LoopSample<double> sample;
};

/// The closed loop's outputs handed to two threads that format them as CSV rows while the
/// integration still runs (parallel runs): the integrating thread publishes each output, and either
/// thread claims the next chunk of kChunk rows once all of its outputs are published. The chunks
/// are concatenated in order: the bytes do not depend on who formatted what.
class RowPipe {
 public:
  static constexpr std::size_t kChunk = 256;

  /// For `expected` outputs (more are kept in order and formatted at the end by the caller).
  RowPipe(std::size_t expected, const RowFormat& format) : rows_(expected), format_(format) {
    const std::size_t count = (expected + kChunk - 1) / kChunk;
    chunks_.reserve(count);
    for (std::size_t i = 0; i < count; ++i) chunks_.emplace_back(kChunk);
  }

  /// Called by the integrating thread for each output, in order.
  void publish(double t, const sim::LoopSample<double>& s) {
    const std::size_t i = published_.load(std::memory_order_relaxed);
    if (i < rows_.size()) {
      rows_[i] = {t, s};
      published_.store(i + 1, std::memory_order_release);
    } else {
      extra_.push_back({t, s});  // only this thread touches it, read after finish()
    }
  }
  /// No more outputs (the integration ended, normally or not): waiting formatters stop waiting.
  void finish() noexcept { finished_.store(true, std::memory_order_release); }

  /// Formats chunks until none is left; both threads call it, each chunk is formatted once.
  void format() {
    for (;;) {
      const std::size_t c = next_chunk_.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks_.size()) return;
      const std::size_t from = c * kChunk, to = std::min(rows_.size(), from + kChunk);
      std::size_t available = published_.load(std::memory_order_acquire);
      while (available < to && !finished_.load(std::memory_order_acquire)) {
        std::this_thread::yield();
        available = published_.load(std::memory_order_acquire);
      }
      available = published_.load(std::memory_order_acquire);
      for (std::size_t i = from; i < std::min(to, available); ++i) chunks_[c].row(rows_[i].t, rows_[i].sample, format_);
    }
  }

  /// Appends every formatted row, in order, to `csv` (after both formatters returned).
  void append_to(RunCsv& csv) {
    for (RunCsv& c : chunks_) csv.append(std::move(c));
    for (const KeptOutput& k : extra_) csv.row(k.t, k.sample, format_);
  }

 private:
  std::vector<KeptOutput> rows_;  // sized up front: never reallocated while another thread reads it
  std::vector<KeptOutput> extra_;
  std::vector<RunCsv> chunks_;
  RowFormat format_;
  std::atomic<std::size_t> published_{0};
  std::atomic<std::size_t> next_chunk_{0};
  std::atomic<bool> finished_{false};
};

/// The gust noise of one integration. The twin must see the closed loop's gusts. Run one after
/// the other, the closed loop records its samples into a tape (up to 2^22 holds, 128 MiB for
/// Dryden) and the twin replays it (cheaper than drawing again); beyond the limit, or when the two
/// run in parallel, the twin draws its own copy of the same stream from its start. One type for
/// both runs, so sim::simulate is instantiated once per loop type.
template <class Noise>
struct NoiseTape {
  static constexpr std::size_t limit = std::size_t(1) << 22;
  std::vector<Noise> samples;
  bool complete = true;  ///< false once the limit was passed (the tape is then dropped)
};
template <class Source, class Noise>
struct NoiseFeed {
  Source source;                     ///< the stream, from its start
  NoiseTape<Noise>* tape = nullptr;  ///< recorded (closed loop) or replayed (twin); none: live
  bool replay = false;
  std::size_t next = 0;
  Noise operator()() {
    if (tape != nullptr && replay) return next < tape->samples.size() ? tape->samples[next++] : source.next();
    const Noise n = source.next();
    if (tape != nullptr) {
      if (tape->samples.size() < NoiseTape<Noise>::limit) {
        tape->samples.push_back(n);
      } else {
        tape->complete = false;
        std::vector<Noise>().swap(tape->samples);
        tape = nullptr;
      }
    }
    return n;
  }
};

struct Outcome {
  sim::SimulationReport report;
  sim::Metrics metrics;
  RunStatistics statistics;
  double csv_seconds = 0;                    ///< of which formatting CSV rows
  std::optional<sim::SampleCounts> samples;  ///< a sampled loop's counts at T
};

/// Integrates `loop` from x0, writing every output to `csv` when given (or publishing its sample
/// to `pipe`, formatted by other threads), and computes its metrics (sim::MetricsRecorder).
template <class Loop, class NoiseSource>
Outcome integrate(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& options,
                  const RowFormat& format, NoiseSource&& noise, RunCsv* csv, RowPipe* pipe = nullptr) {
  using State = typename Loop::State;
  Outcome out;
  sim::MetricsRecorder<Loop> metrics(loop, x0);
  const auto start = Clock::now();
  State x = x0;
  const auto sink = [&](double t, const State& y) {
    if (csv == nullptr && pipe == nullptr) {  // metrics only (sweeps, the twin): h1 without the rest of a sample
      metrics.observe(y);
      return;
    }
    const sim::LoopSample<double> s = loop.sample(y);
    metrics.observe(s.h1, s.h1_bar, s.attitude.norm(), s.control.head<3>().norm(), s.control.tail<3>().norm());
    if (pipe != nullptr) {
      pipe->publish(t, s);
      return;
    }
    const auto row_start = Clock::now();
    csv->row(t, s, format);
    out.csv_seconds += seconds_since(row_start);
  };
  out.report = sim::simulate(loop, x, options, noise, sink);
  out.statistics.wall_seconds = seconds_since(start);
  const sim::SimulationStatistics& st = out.report.statistics;
  out.statistics.steps = st.steps;
  out.statistics.rhs_evaluations = st.rhs_evaluations;
  out.statistics.jacobian_rhs_evaluations = st.jacobian_rhs_evaluations;
  out.statistics.segments = st.segments;
  out.statistics.restarts = st.restarts;
  if constexpr (sim::detail::is_sampled_loop<Loop>::value) out.samples = Loop::counts(x);  // also when it failed
  if (out.report.ok()) out.metrics = metrics.finish(x, options.duration);
  return out;
}

/// Error(numerical_failure) naming the time reached (run.cpp).
[[noreturn]] void integrator_failed(const Scenario& s, const sim::SimulationReport& r, double duration,
                                    const char* which);

// ---- the loops ------------------------------------------------------------------------------

/// Everything the runs share.
struct Context {
  const Scenario& scenario;
  const std::vector<std::string>& overrides;
  RunSettings settings;
  Deviation<double> initial;  ///< σ(0), ω(0), q(0)
  bool twin = false;          ///< simulate the open-loop twin
  bool csv = true;            ///< format the time-series CSV (sweeps only need the metrics)
  RunResult& result;
  unsigned jobs = 1;  ///< > 1: the twin and half the CSV rows on a second thread (RunRequest::jobs)
};

/// Runs the loop (and its twin), formats the CSV into the context's result.
template <class Loop, class MakeNoise>
void run_loop(Context& c, const Loop& loop, MakeNoise make_noise) {
  using Properties = ModeProperties<typename Loop::ModeType>;
  const Scenario& s = c.scenario;
  RunResult& result = c.result;
  const typename Loop::State x0 = loop.initial_state(c.initial);
  result.integrator = choose_integrator(c.settings, loop, x0, false);
  // A continuous law with a delay steps at most τ_d at a time (sim::effective_options): say so.
  const sim::SimulationOptions options = sim::effective_options(loop, options_with(c.settings, result.integrator));
  result.integrator.substeps = options.substeps;
  result.integrator.cvode.max_step = options.cvode.max_step;
  const RowFormat format{loop.trim(), Properties::has_lyapunov, Loop::GustType::has_gust_velocities};

  const std::vector<double> times = sim::output_times(options.duration, options.output_step);
  RunCsv csv(c.csv ? times.size() + 1 : 0);
  for (const std::string& line : run_metadata(s, c.overrides, result)) csv.comment(line);
  csv.header();

  // The open-loop twin: the same gusts (NoiseFeed), its own integrator (without the controller it
  // is not stiff: F-16, 4 substeps instead of 18); only its metrics are used. With c.jobs > 1 it
  // runs on a second thread during the closed loop, and then that thread helps format the closed
  // loop's CSV rows as they come (RowPipe): the same bytes either way.
  using Noise = typename Loop::Noise;
  using Feed = NoiseFeed<decltype(make_noise()), Noise>;
  const bool parallel = c.twin && c.jobs > 1;
  const Loop open = loop.uncontrolled();
  std::optional<sim::SimulationOptions> twin_options;
  if (c.twin) {
    result.twin_integrator = choose_integrator(c.settings, open, x0, true);
    twin_options = options_with(c.settings, *result.twin_integrator);
  }
  NoiseTape<Noise> tape;
  Feed closed_feed{make_noise(), c.twin && !parallel ? &tape : nullptr};
  Feed twin_feed{make_noise()};
  const bool piped = parallel && c.csv;
  std::optional<RowPipe> pipe;
  if (piped) pipe.emplace(times.size() + 1, format);  // the outputs at 0 and at `times`
  /// Tells the pipe the closed loop is over however it ends, so no formatter waits forever.
  struct Finish {
    std::optional<RowPipe>& pipe;
    ~Finish() {
      if (pipe) pipe->finish();
    }
  };
  std::future<Outcome> twin_run;
  if (parallel) {
    twin_run = std::async(std::launch::async, [&] {
      Outcome twin = integrate(open, x0, *twin_options, format, twin_feed, nullptr);
      if (pipe) pipe->format();
      return twin;
    });
  }

  Outcome closed;
  {
    const Finish finish{pipe};
    closed =
        integrate(loop, x0, options, format, closed_feed, c.csv && !piped ? &csv : nullptr, piped ? &*pipe : nullptr);
  }
  if (closed.samples)
    result.sampled =
        SampledRunStatistics{static_cast<long>(closed.samples->samples), static_cast<long>(closed.samples->saturated),
                             static_cast<long>(closed.samples->rejected)};
  if (!closed.report.ok()) integrator_failed(s, closed.report, options.duration, "");
  std::optional<Outcome> twin_parallel;
  if (piped) {
    // What formatting adds after the integration: the rows the second thread has not done yet.
    const auto start = Clock::now();
    pipe->format();
    twin_parallel = twin_run.get();
    pipe->append_to(csv);
    closed.csv_seconds = seconds_since(start);
    closed.statistics.wall_seconds += closed.csv_seconds;
  } else if (parallel) {
    twin_parallel = twin_run.get();
  }
  result.metrics = closed.metrics;
  result.statistics = closed.statistics;
  result.rows = csv.rows();
  result.csv = csv.take();
  result.csv_seconds = closed.csv_seconds;

  if (c.twin) {
    Outcome twin;
    if (twin_parallel) {
      twin = std::move(*twin_parallel);
    } else {
      if (tape.complete) {
        twin_feed.tape = &tape;
        twin_feed.replay = true;
      }
      twin = integrate(open, x0, *twin_options, format, twin_feed, nullptr);
    }
    if (!twin.report.ok()) integrator_failed(s, twin.report, options.duration, " in the open-loop twin (u = 0)");
    result.open_loop = twin.metrics;
    result.open_loop_statistics = twin.statistics;
  }
}

/// Runs `loop`, or ([plant] with actuators or a delay, [sensor] errors) the loop flying them
/// (sim::PlantLoop).
template <class Loop, class MakeNoise>
void run_plant(Context& c, const Loop& loop, MakeNoise make_noise) {
  const PlantSpec& plant = c.scenario.plant;
  if (plant.dynamic()) {
    run_loop(c, sim::PlantLoop<Loop>(loop, plant.plant.actuators, plant.plant.delay, plant.plant.sensors), make_noise);
    return;
  }
  run_loop(c, loop, make_noise);
}

/// Runs the continuous loop, or (controller.sample_rate) the same loop with the sampled-data
/// controller of its mode in place of the continuous law.
template <class Mode, class Gust, class MakeNoise>
void run_controlled(Context& c, const sim::ClosedLoop<Mode, Gust>& model_loop, MakeNoise make_noise) {
  const ControllerSpec& spec = c.scenario.controller;
  // [plant]: the law flies the true vehicle (its m_s, I_M) instead of its model.
  const PlantSpec& plant = c.scenario.plant;
  const sim::ClosedLoop<Mode, Gust> loop = plant.model_error ? model_loop.with_plant(plant.plant.body) : model_loop;
  if constexpr (ModeProperties<Mode>::gains.count() > 0) {
    if (spec.sample_rate) {
      const auto controller = SampledController<Mode>::create(loop.mode(), spec.limits);
      if (!controller.ok())
        throw Error(ExitCode::failure, std::string("internal error: the sampled controller refused the limits: ") +
                                           describe(controller.status()));
      c.result.controller = ControllerSettings{true, *spec.sample_rate, spec.limits};
      run_plant(c, sim::SampledLoop<Mode, Gust>(loop, controller.value(), *spec.sample_rate), make_noise);
      return;
    }
  }
  c.result.controller = ControllerSettings{};
  run_plant(c, loop, make_noise);
}

/// The noise maker of a gust model: a fresh source of (seed, run 0) each call.
template <class Gust>
auto noise_of(const Gust& gust, std::uint64_t seed) {
  return [&gust, seed] { return gust.noise_source(seed, 0); };
}

/// Builds the gust model of the scenario for `mode` and runs its loops.
template <class Mode>
void run_mode(Context& c, const Mode& mode) {
  const Scenario& s = c.scenario;
  const Normalizationd& n = s.normalization;
  const std::uint64_t seed = c.settings.seed;
  const double dt = c.settings.sample_time;
  DisturbanceSettings& d = c.result.disturbance;
  d.model = s.gust.model;
  d.sample_time = dt;
  d.seed = seed;
  switch (s.gust.model) {
    case GustModel::none: {
      const sim::NoGust<double> gust;
      run_controlled(c, sim::ClosedLoop<Mode, sim::NoGust<double>>(mode, n, gust), noise_of(gust, seed));
      return;
    }
    case GustModel::dryden: {
      if constexpr (ModeProperties<Mode>::trim == TrimRequirement::hover) {
        break;  // the loader refuses Dryden at hover (ERRATA 13)
      } else {
        d.scale_length = *s.gust.scale_length;
        d.intensity_from_eq55 = !s.gust.intensity.has_value();
        d.intensity = d.intensity_from_eq55 ? thunderstorm_intensity(d.scale_length, s.units) : *s.gust.intensity;
        d.airspeed = mode.trim().velocity.norm();
        d.span = s.vehicle.span.value_or(0.0);
        const auto filter = DrydenFilterd::create({d.airspeed, d.scale_length, d.intensity, d.span}, dt);
        if (!filter.ok())
          throw ScenarioError(
              {Diagnostic{s.where("gust.model"), "gust.model",
                          std::string("the Dryden filters refuse these inputs: ") + describe(filter.status())}});
        const sim::DrydenGust<double> gust(filter.value());
        run_controlled(c, sim::ClosedLoop<Mode, sim::DrydenGust<double>>(mode, n, gust), noise_of(gust, seed));
        return;
      }
    }
    case GustModel::gauss_markov: {
      GaussMarkovParametersd p;
      p.intensity.head<3>() = s.gust.force_intensity;
      p.intensity.tail<3>() = s.gust.moment_intensity;
      p.correlation_time.setConstant(*s.gust.correlation_time);
      d.rms = p.intensity;
      d.correlation_time = *s.gust.correlation_time;
      const auto filter = GaussMarkovFilterd::create(p, dt);
      if (!filter.ok())
        throw ScenarioError(
            {Diagnostic{s.where("gust.model"), "gust.model",
                        std::string("the Gauss-Markov filters refuse these inputs: ") + describe(filter.status())}});
      const sim::GaussMarkovGust<double> gust(filter.value());
      run_controlled(c, sim::ClosedLoop<Mode, sim::GaussMarkovGust<double>>(mode, n, gust), noise_of(gust, seed));
      return;
    }
  }
  throw Error(ExitCode::failure, "internal error: unhandled gust model");
}

/// The physical mode of the scenario with the design's gains, and its run.
template <class Mode>
void run_scenario_mode(Context& c, const ControlGains<double>& gains) {
  const Scenario& s = c.scenario;
  const auto mode = Mode::create(s.vehicle.body, s.trim.trim, s.controller.weights, gains);
  if (!mode.ok())
    throw Error(ExitCode::failure,
                std::string("internal error: the core refused the run's mode: ") + describe(mode.status()));
  run_mode(c, mode.value());
}

/// The registered modes of translation unit `part` (index % kRunParts == part), run_part.inc.
template <std::size_t part>
void run_part(Context& c, const ControlGains<double>& gains);
static_assert(kRunParts == 4, "declare one specialization of run_part per part");
template <>
void run_part<0>(Context& c, const ControlGains<double>& gains);
template <>
void run_part<1>(Context& c, const ControlGains<double>& gains);
template <>
void run_part<2>(Context& c, const ControlGains<double>& gains);
template <>
void run_part<3>(Context& c, const ControlGains<double>& gains);

}  // namespace nlhinf::cli::run_detail
