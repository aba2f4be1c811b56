#pragma once
/// @file
/// The machinery of `nlhinf run` shared by its translation units: the run's settings, the CSV rows,
/// one integration with its metrics, and the templates that pick the loop type (law × gust model ×
/// continuous or sampled controller) at run time. run.cpp resolves the scenario and calls
/// run_mode(); each law's run_mode() lives in its own run_mode_*.cpp, so the 23 instantiations of
/// sim::simulate compile in parallel instead of in one translation unit (it took 220 s in the
/// ASan build, the longest step of CI).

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

#include <nlhinf/core/attitude.hpp>
#include <nlhinf/gust/held_noise.hpp>
#include <nlhinf/sim/closed_loop.hpp>
#include <nlhinf/sim/gust_models.hpp>
#include <nlhinf/sim/sampled_loop.hpp>
#include <nlhinf/sim/simulate.hpp>
#include <nlhinf/version.hpp>

#include "cli/commands/run.hpp"
#include "cli/errors.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli::run_detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The run's settings with every default applied (docs/simulation.md, "Scenario keys").
struct Settings {
  sim::SimulationOptions options;
  double sample_time = 0.01;      ///< gust.sample_time
  std::uint64_t seed = 1;         ///< gust.seed
  bool substeps_given = false;    ///< else chosen from the closed loop's stiffness (auto_substeps)
  bool method_defaulted = false;  ///< the gust default (simulation.method not given): see run_loop
};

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

/// rk4_hold's default substeps: k = max(4, ceil(Δt·ρ/0.7)), ρ the spectral radius of the closed
/// loop's Jacobian at x(0) (central differences). The certified gains make the rate loop fast
/// (F-16 bounds design: ρ ≈ 1.2e3 /s, so 18 substeps per 0.01 s hold); at least 4 keeps the RK4
/// error of the Dryden filters themselves (poles up to πV/(3b) ≈ 17.5 /s) near 1e-9. Measured
/// state error vs CVODE at rtol 1e-10: ≤ 1e-6 relative on σ and on ω (docs/simulation.md).
template <class Loop>
int auto_substeps(const Loop& loop, const typename Loop::State& x0, double hold) {
  constexpr int minimum = 4;
  const double radius = spectral_radius(jacobian_at(loop, x0));
  if (!(radius >= 0)) return minimum;
  const double k = std::ceil(hold * radius / 0.7);
  return k < minimum ? minimum : k > 100000 ? 100000 : static_cast<int>(k);
}

/// Whether the default exponential_rk4_gust suits a run from x0: it linearizes about the trim, and
/// its accuracy falls with the distance from it (measured, 10-s F-16 Dryden run vs CVODE at rtol
/// 1e-10: σ within 2.2e-8 from the trim, 1.0e-5 from ω(0) = [0.3, −0.3, 0.3] rad/s, 7.8e-4 from 5
/// rad/s, where rk4_hold stays within 7e-7). So it is the default only for runs that start at the
/// trim, as the paper's gust scenarios do; any other start gets rk4_hold.
template <class Loop>
bool exponential_suits(const Loop& loop, const typename Loop::State& x0) {
  const typename Loop::State reference =
      loop.initial_state(Vector3<double>::Zero(), Vector3<double>::Zero(), identity_quaternion<double>());
  return x0 == reference;
}

// ---- the CSV --------------------------------------------------------------------------------

class RunCsv {
 public:
  explicit RunCsv(std::size_t rows) { out_.reserve(rows * 640 + 2048); }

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
  void row(double t, const sim::LoopSample<double>& s, const Trim<double>& trim, bool lyapunov, bool gust) {
    append_number(out_, t);
    vector(s.sigma);
    vector(s.omega);
    vector(trim.velocity + s.sigma);
    vector(trim.body_rate + s.omega);
    vector(s.attitude);
    vector(s.control);
    vector(s.disturbance);
    if (gust) {
      vector(s.gust);
    } else {
      out_ += ",,,,,,";
    }
    out_ += ',';
    append_number(out_, s.h1);
    out_ += ',';
    if (lyapunov) append_number(out_, s.lyapunov);
    out_ += '\n';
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
  template <class V>
  void vector(const V& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      out_ += ',';
      append_number(out_, v(i));
    }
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
  explicit RowPipe(std::size_t expected) : rows_(expected) {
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
  template <class Loop>
  void format(const Loop& loop) {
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
      for (std::size_t i = from; i < std::min(to, available); ++i) row(chunks_[c], rows_[i], loop);
    }
  }

  /// Appends every formatted row, in order, to `csv` (after both formatters returned).
  template <class Loop>
  void append_to(RunCsv& csv, const Loop& loop) {
    for (RunCsv& c : chunks_) csv.append(std::move(c));
    for (const KeptOutput& k : extra_) row(csv, k, loop);
  }

 private:
  template <class Loop>
  static void row(RunCsv& csv, const KeptOutput& k, const Loop& loop) {
    csv.row(k.t, k.sample, loop.trim(), Loop::LawType::has_lyapunov, Loop::GustType::has_gust_velocities);
  }
  std::vector<KeptOutput> rows_;  // sized up front: never reallocated while another thread reads it
  std::vector<KeptOutput> extra_;
  std::vector<RunCsv> chunks_;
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
    if (tape != nullptr && replay) return next < tape->samples.size() ? tape->samples[next++] : source();
    const Noise n = source();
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
  RunMetrics metrics;
  RunStatistics statistics;
  double csv_seconds = 0;                    ///< of which formatting CSV rows
  std::optional<sim::SampleCounts> samples;  ///< a sampled loop's counts at T
};

/// True for sim::SampledLoop.
template <class Loop, class = void>
struct is_sampled : std::false_type {};
template <class Loop>
struct is_sampled<Loop, std::void_t<decltype(Loop::is_sampled)>> : std::bool_constant<Loop::is_sampled> {};

/// Integrates `loop` from x0, writing every output to `csv` when given (or publishing its sample
/// to `pipe`, formatted by other threads), and computes its metrics.
template <class Loop, class NoiseSource>
Outcome integrate(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& options,
                  NoiseSource&& noise, RunCsv* csv, RowPipe* pipe = nullptr) {
  using State = typename Loop::State;
  Outcome out;
  RunMetrics& m = out.metrics;
  const auto start = Clock::now();
  State x = x0;
  const auto sink = [&](double t, const State& y) {
    if (csv == nullptr && pipe == nullptr) {  // metrics only (sweeps, the twin): h1 without the rest of a sample
      const sim::PerformanceSample<double> p = loop.performance(y);
      m.peak_h1 = std::max(m.peak_h1, p.h1);
      m.peak_h1_bar = std::max(m.peak_h1_bar, p.h1_bar);
      if constexpr (Loop::attitude_size > 0)
        m.max_quaternion_drift = std::max(m.max_quaternion_drift, std::abs(Loop::attitude(y).norm() - 1));
      return;
    }
    const sim::LoopSample<double> s = loop.sample(y);
    m.peak_h1 = std::max(m.peak_h1, s.h1);
    m.peak_h1_bar = std::max(m.peak_h1_bar, s.h1_bar);
    if constexpr (Loop::attitude_size > 0)
      m.max_quaternion_drift = std::max(m.max_quaternion_drift, std::abs(s.attitude.norm() - 1));
    if (pipe != nullptr) {
      pipe->publish(t, s);
      return;
    }
    const auto row_start = Clock::now();
    csv->row(t, s, loop.trim(), Loop::LawType::has_lyapunov, Loop::GustType::has_gust_velocities);
    out.csv_seconds += seconds_since(row_start);
  };
  out.report = sim::simulate(loop, x, options, noise, sink);
  out.statistics.wall_seconds = seconds_since(start);
  const sim::SimulationStatistics& st = out.report.statistics;
  out.statistics.steps = st.steps;
  out.statistics.rhs_evaluations = st.rhs_evaluations;
  out.statistics.jacobian_rhs_evaluations = st.jacobian_rhs_evaluations;
  out.statistics.holds = st.holds;
  out.statistics.restarts = st.restarts;
  if constexpr (is_sampled<Loop>::value) out.samples = Loop::counts(x);  // also when the run failed
  if (!out.report.ok()) return out;

  const sim::LoopSample<double> end = loop.sample(x);
  const double duration = options.duration;
  const double duration_bar = duration / loop.normalization().time();
  m.rms_h1 = std::sqrt(std::max(0.0, end.integrals(0)) / duration);
  m.rms_h1_bar = std::sqrt(std::max(0.0, end.integrals(1)) / duration_bar);
  m.z_energy = end.integrals(2);
  m.d_energy = end.integrals(3);
  m.l2_gain = m.d_energy > 0 ? std::sqrt(std::max(0.0, m.z_energy) / m.d_energy) : kNaN;
  m.final_sigma = end.sigma.norm();
  m.final_omega = end.omega.norm();
  m.final_attitude_deg = Loop::attitude_size > 0 ? geodesic_distance(end.attitude) * 180 / kPi : kNaN;
  m.final_lyapunov = end.lyapunov;
  return out;
}

/// Error(numerical_failure) naming the time reached (run.cpp).
[[noreturn]] void integrator_failed(const Scenario& s, const sim::SimulationReport& r, double duration,
                                    const char* which);

// ---- laws and gust models -------------------------------------------------------------------

/// Everything the runs share.
struct Context {
  const Scenario& scenario;
  const std::vector<std::string>& overrides;
  Settings settings;
  Quaternion<double> q0 = identity_quaternion<double>();
  std::string gains_text;  ///< "# gains: ..." metadata
  bool twin = false;       ///< simulate the open-loop twin
  bool csv = true;         ///< format the time-series CSV (sweeps only need the metrics)
  RunResult& result;
  unsigned jobs = 1;  ///< > 1: the twin and half the CSV rows on a second thread (RunRequest::jobs)
};

/// "sampled-data controller at f Hz (zero-order hold), ..." for the CSV metadata and the summary (run.cpp).
std::string sampled_text(const Scenario& s);

/// The integrator line of the CSV metadata and the summary (run.cpp). `sample_period` > 0: a
/// sampled-data controller cuts the holds at its samples (sim::simulate).
std::string integrator_text(const sim::SimulationOptions& o, bool substeps_given, double sample_period = 0);

/// Runs the loop (and its twin), formats the CSV into the context's result.
template <class Loop, class MakeNoise>
void run_loop(Context& c, const Loop& loop, MakeNoise make_noise) {
  const Scenario& s = c.scenario;
  RunResult& result = c.result;
  sim::SimulationOptions options = c.settings.options;
  const typename Loop::State x0 = loop.initial_state(s.initial.velocity_error, s.initial.rate_error, c.q0);
  const double hold = options.hold > 0 ? options.hold : options.output_step;
  // The gust default, exponential_rk4_gust, where it suits the run (else rk4_hold); its twin is
  // rk4_hold: without the controller the loop is not stiff, and the undamped twin of a long run
  // drifts away from the trim the exponential methods linearize about.
  if (c.settings.method_defaulted && options.method == sim::Method::exponential_rk4_gust &&
      !exponential_suits(loop, x0))
    options.method = sim::Method::rk4_hold;
  if (options.method == sim::Method::rk4_hold && !c.settings.substeps_given)
    options.substeps = auto_substeps(loop, x0, hold);
  double sample_period = 0;
  if constexpr (is_sampled<Loop>::value) sample_period = 1 / loop.sample_rate();
  result.integrator = integrator_text(options, c.settings.substeps_given, sample_period);
  result.duration = options.duration;

  const std::vector<double> times = sim::output_times(options.duration, options.output_step);
  RunCsv csv(c.csv ? times.size() + 1 : 0);
  csv.comment("nlhinf " NLHINF_VERSION_STRING);
  csv.comment("scenario: " + s.path);
  for (const std::string& o : c.overrides) csv.comment("set: " + o);
  csv.comment("mode: " + std::string(name_of(s.controller.mode)) + c.gains_text);
  csv.comment("disturbance: " + result.disturbance);
  csv.comment("integrator: " + result.integrator);
  csv.comment("duration: " + format_number(options.duration) +
              " s, output_step: " + format_number(options.output_step) + " s, units: " + std::string(name_of(s.units)));
  if (s.controller.sample_rate) csv.comment("controller: " + result.controller);
  csv.header();

  // The open-loop twin: the same gusts (NoiseFeed), its substeps from its own stiffness (without
  // the controller it is not stiff: F-16, 4 substeps instead of 18); only its metrics are used.
  // With c.jobs > 1 it runs on a second thread during the closed loop, and then that thread helps
  // format the closed loop's CSV rows as they come (RowPipe): the same bytes either way.
  using Noise = typename Loop::Noise;
  using Feed = NoiseFeed<decltype(make_noise()), Noise>;
  const bool parallel = c.twin && c.jobs > 1;
  const Loop open = loop.uncontrolled();
  sim::SimulationOptions twin_options = options;
  if (c.settings.method_defaulted) twin_options.method = sim::Method::rk4_hold;
  if (c.twin && twin_options.method == sim::Method::rk4_hold && !c.settings.substeps_given)
    twin_options.substeps = auto_substeps(open, x0, hold);
  NoiseTape<Noise> tape;
  Feed closed_feed{make_noise(), c.twin && !parallel ? &tape : nullptr};
  Feed twin_feed{make_noise()};
  const bool piped = parallel && c.csv;
  std::optional<RowPipe> pipe;
  if (piped) pipe.emplace(times.size() + 1);  // the outputs at 0 and at `times`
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
      Outcome twin = integrate(open, x0, twin_options, twin_feed, nullptr);
      if (pipe) pipe->format(loop);
      return twin;
    });
  }

  Outcome closed;
  {
    const Finish finish{pipe};
    closed = integrate(loop, x0, options, closed_feed, c.csv && !piped ? &csv : nullptr, piped ? &*pipe : nullptr);
  }
  if (closed.samples) {
    SampledRunStatistics st;
    st.sample_rate = *s.controller.sample_rate;
    st.samples = static_cast<long>(closed.samples->samples);
    st.saturated = static_cast<long>(closed.samples->saturated);
    st.rejected = static_cast<long>(closed.samples->rejected);
    result.sampled = st;
  }
  if (!closed.report.ok()) integrator_failed(s, closed.report, options.duration, "");
  std::optional<Outcome> twin_parallel;
  if (piped) {
    // What formatting adds after the integration: the rows the second thread has not done yet.
    const auto start = Clock::now();
    pipe->format(loop);
    twin_parallel = twin_run.get();
    pipe->append_to(csv, loop);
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
    result.twin_integrator = integrator_text(twin_options, c.settings.substeps_given, sample_period);
    Outcome twin;
    if (twin_parallel) {
      twin = std::move(*twin_parallel);
    } else {
      if (tape.complete) {
        twin_feed.tape = &tape;
        twin_feed.replay = true;
      }
      twin = integrate(open, x0, twin_options, twin_feed, nullptr);
    }
    if (!twin.report.ok()) integrator_failed(s, twin.report, options.duration, " in the open-loop twin (u = 0)");
    result.open_loop = twin.metrics;
    result.open_loop_statistics = twin.statistics;
  }
}

/// True for the mode laws (they have a Mode a SampledController can take), not OpenLoopLaw.
template <class Law, class = void>
struct has_mode : std::false_type {};
template <class Law>
struct has_mode<Law, std::void_t<typename Law::Mode>> : std::true_type {};

/// Runs the continuous loop, or (controller.sample_rate) the same loop with the sampled-data
/// controller of its mode in place of the continuous law.
template <class Law, class Gust, class MakeNoise>
void run_controlled(Context& c, const sim::ClosedLoop<Law, Gust>& loop, MakeNoise make_noise) {
  const ControllerSpec& spec = c.scenario.controller;
  if constexpr (has_mode<Law>::value) {
    if (spec.sample_rate) {
      SaturationLimits<double> limits;
      limits.force = spec.force_limit;
      limits.moment = spec.moment_limit;
      const auto controller = SampledController<typename Law::Mode>::create(loop.law().mode(), limits);
      if (!controller.ok())
        throw Error(ExitCode::failure, std::string("internal error: the sampled controller refused the limits: ") +
                                           describe(controller.status));
      c.result.controller = sampled_text(c.scenario);
      run_loop(c, sim::SampledLoop<Law, Gust>(loop, controller.value, *spec.sample_rate), make_noise);
      return;
    }
  }
  c.result.controller = "continuous law";
  run_loop(c, loop, make_noise);
}

/// Picks the gust model for the law.
template <class Law>
void run_law(Context& c, const Law& law, const Law& normalized_law) {
  const Scenario& s = c.scenario;
  const MassPropertiesd& body = s.vehicle.body;
  const Trim<double>& trim = s.trim.trim;
  const Normalizationd& n = s.normalization;
  const std::uint64_t seed = c.settings.seed;
  const double dt = c.settings.sample_time;
  const std::string length_unit = s.units == Units::si ? "m" : "ft";
  const std::string speed_unit = length_unit + "/s";
  switch (s.gust.model) {
    case GustModel::none: {
      c.result.disturbance = "none (d = 0)";
      const sim::ClosedLoop<Law, sim::NoGust<double>> loop(body, trim, law, normalized_law, n, {});
      run_controlled(c, loop, [] { return [] { return sim::NoGust<double>::Noise(); }; });
      return;
    }
    case GustModel::dryden: {
      if constexpr (std::is_same_v<Law, sim::HoverLaw<double>> ||
                    std::is_same_v<Law, sim::HoverVelocityOnlyLaw<double>>) {
        break;  // unreachable (not instantiated): the loader refuses Dryden at hover (ERRATA 13)
      } else {
        const double length = *s.gust.scale_length;
        const bool given = s.gust.intensity.has_value();
        const double sigma_w =
            given ? *s.gust.intensity
                  : thunderstorm_intensity(length, s.units == Units::si ? UnitSystem::si : UnitSystem::imperial);
        const DrydenParametersd p{trim.velocity.norm(), length, sigma_w, s.vehicle.span.value_or(0.0)};
        const auto filter = DrydenFilterd::create(p, dt);
        if (!filter.ok())
          throw ScenarioError(
              {Diagnostic{s.where("gust.model"), "gust.model",
                          std::string("the Dryden filters refuse these inputs: ") + describe(filter.status)}});
        c.result.disturbance =
            "dryden (Eq. 56 of the Eq. 54 gust velocities), L_w = " + format_number(length) + " " + length_unit +
            ", sigma_w = " + format_number(sigma_w) + " " + speed_unit + (given ? " (gust.intensity)" : " (Eq. 55)") +
            ", V_t = |Sigma0| = " + format_number(p.speed) + " " + speed_unit + ", b = " + format_number(p.span) + " " +
            length_unit + ", noise held " + format_number(dt) + " s, seed " + std::to_string(seed);
        const sim::DrydenGust<double> gust(filter.value);
        const sim::ClosedLoop<Law, sim::DrydenGust<double>> loop(body, trim, law, normalized_law, n, gust);
        run_controlled(c, loop, [&] {
          return [source = HeldNoiseSource<DrydenFilterd>(seed, 0, filter.value)]() mutable { return source.next(); };
        });
        return;
      }
    }
    case GustModel::gauss_markov: {
      GaussMarkovParametersd p;
      p.intensity.head<3>() = s.gust.force_intensity;
      p.intensity.tail<3>() = s.gust.moment_intensity;
      p.correlation_time.setConstant(*s.gust.correlation_time);
      const auto filter = GaussMarkovFilterd::create(p, dt);
      if (!filter.ok())
        throw ScenarioError(
            {Diagnostic{s.where("gust.model"), "gust.model",
                        std::string("the Gauss-Markov filters refuse these inputs: ") + describe(filter.status)}});
      const std::string force = s.units == Units::si ? "N" : "lbf";
      const std::string moment = s.units == Units::si ? "N*m" : "ft*lbf";
      c.result.disturbance = "gauss_markov (body-axis force and moment), rms force [" + format_number(p.intensity(0)) +
                             ", " + format_number(p.intensity(1)) + ", " + format_number(p.intensity(2)) + "] " +
                             force + ", rms moment [" + format_number(p.intensity(3)) + ", " +
                             format_number(p.intensity(4)) + ", " + format_number(p.intensity(5)) + "] " + moment +
                             ", correlation time " + format_number(p.correlation_time(0)) + " s, noise held " +
                             format_number(dt) + " s, seed " + std::to_string(seed);
      const sim::GaussMarkovGust<double> gust(filter.value);
      const sim::ClosedLoop<Law, sim::GaussMarkovGust<double>> loop(body, trim, law, normalized_law, n, gust);
      run_controlled(c, loop, [&] {
        return
            [source = HeldNoiseSource<GaussMarkovFilterd>(seed, 0, filter.value)]() mutable { return source.next(); };
      });
      return;
    }
  }
  throw Error(ExitCode::failure, "internal error: unhandled gust model");
}

/// Runs the scenario with this law (and its normalized twin), one definition per law in its own
/// translation unit (run_mode_*.cpp).
void run_mode(Context& c, const sim::OpenLoopLaw<double>& law, const sim::OpenLoopLaw<double>& normalized_law);
void run_mode(Context& c, const sim::VelocityBodyRateLaw<double>& law,
              const sim::VelocityBodyRateLaw<double>& normalized_law);
void run_mode(Context& c, const sim::VelocityAttitudeLaw<double>& law,
              const sim::VelocityAttitudeLaw<double>& normalized_law);
void run_mode(Context& c, const sim::HoverLaw<double>& law, const sim::HoverLaw<double>& normalized_law);
void run_mode(Context& c, const sim::HoverVelocityOnlyLaw<double>& law,
              const sim::HoverVelocityOnlyLaw<double>& normalized_law);

}  // namespace nlhinf::cli::run_detail
