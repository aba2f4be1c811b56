// `nlhinf run`: resolve the run's settings, pick the law and gust model (compile-time types,
// chosen here at run time), simulate the closed loop and its open-loop twin, format the CSV.
#include "cli/commands/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

#include <Eigen/Eigenvalues>

#include <nlhinf/core/attitude.hpp>
#include <nlhinf/gust/held_noise.hpp>
#include <nlhinf/sim/closed_loop.hpp>
#include <nlhinf/sim/gust_models.hpp>
#include <nlhinf/sim/sampled_loop.hpp>
#include <nlhinf/sim/simulate.hpp>
#include <nlhinf/version.hpp>

#include "cli/commands/design.hpp"
#include "cli/csv.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// ---- settings ---------------------------------------------------------------------------------

/// The run's settings with every default applied (docs/simulation.md, "Scenario keys").
struct Settings {
  sim::SimulationOptions options;
  double sample_time = 0.01;    ///< gust.sample_time
  std::uint64_t seed = 1;       ///< gust.seed
  bool substeps_given = false;  ///< else chosen from the closed loop's stiffness (auto_substeps)
};

/// Default integrator for a gust scenario when simulation.method is not given (docs/simulation.md,
/// "Integrators": rk4_hold is an order of magnitude faster than CVODE re-initialized per hold).
constexpr sim::Method kGustDefault = sim::Method::rk4_hold;

Settings resolve(const Scenario& s) {
  const SimulationSpec& sim = s.simulation;
  if (!sim.duration)
    throw ScenarioError({Diagnostic{s.where("simulation"), "simulation.duration",
                                    "required key is missing (expected a number > 0: the simulated time in s, "
                                    "which `run` needs)"}});
  Settings r;
  sim::SimulationOptions& o = r.options;
  o.duration = *sim.duration;
  o.output_step = sim.output_step ? *sim.output_step : std::min(0.01, o.duration);
  r.sample_time = s.gust.sample_time.value_or(0.01);
  r.seed = static_cast<std::uint64_t>(s.gust.seed.value_or(1));
  o.hold = s.gust.model == GustModel::none ? 0.0 : r.sample_time;
  if (sim.method) {
    o.method = *sim.method == IntegrationMethod::bdf               ? sim::Method::bdf
               : *sim.method == IntegrationMethod::rk4_hold        ? sim::Method::rk4_hold
               : *sim.method == IntegrationMethod::exponential_rk4 ? sim::Method::exponential_rk4
                                                                   : sim::Method::adams;
  } else {
    o.method = s.gust.model == GustModel::none ? sim::Method::adams : kGustDefault;
  }
  r.substeps_given = sim.substeps.has_value();
  o.substeps = sim.substeps ? static_cast<int>(std::min<std::int64_t>(*sim.substeps, 1000000)) : 1;
  o.cvode.rtol = sim.rtol.value_or(1e-8);
  o.cvode.atol = sim.atol.value_or(1e-10);
  o.cvode.max_step = sim.max_step.value_or(0.0);
  o.cvode.initial_step = sim.initial_step.value_or(0.0);
  o.cvode.max_steps = static_cast<long>(sim.max_steps.value_or(10000000));
  return r;
}

/// rk4_hold's default substeps: k = max(4, ceil(Δt·ρ/0.7)), ρ the spectral radius of the closed
/// loop's Jacobian at x(0) (central differences). The certified gains make the rate loop fast
/// (F-16 bounds design: ρ ≈ 1.2e3 /s, so 18 substeps per 0.01 s hold); at least 4 keeps the RK4
/// error of the Dryden filters themselves (poles up to πV/(3b) ≈ 17.5 /s) near 1e-9. Measured
/// state error vs CVODE at rtol 1e-10: ≤ 1e-6 relative on σ and on ω (docs/simulation.md).
template <class Loop>
int auto_substeps(const Loop& loop, const typename Loop::State& x0, double hold) {
  using State = typename Loop::State;
  constexpr int n = Loop::size;
  const typename Loop::Noise zero = Loop::Noise::Zero();
  Eigen::MatrixXd jacobian(n, n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(i)));
    State plus = x0, minus = x0;
    plus(i) += h;
    minus(i) -= h;
    jacobian.col(i) = (loop.derivative(plus, zero) - loop.derivative(minus, zero)) / (2 * h);
  }
  constexpr int minimum = 4;
  if (!jacobian.allFinite()) return minimum;
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(jacobian, false);
  if (eigen.info() != Eigen::Success) return minimum;
  const double radius = eigen.eigenvalues().cwiseAbs().maxCoeff();
  const double k = std::ceil(hold * radius / 0.7);
  return k < minimum ? minimum : k > 100000 ? 100000 : static_cast<int>(k);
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

/// Integrates `loop` from x0, writing every output to `csv` when given, and computes its metrics.
template <class Loop, class NoiseSource>
Outcome integrate(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& options,
                  NoiseSource&& noise, RunCsv* csv) {
  using State = typename Loop::State;
  Outcome out;
  RunMetrics& m = out.metrics;
  const auto start = Clock::now();
  State x = x0;
  const auto sink = [&](double t, const State& y) {
    if (csv == nullptr) {  // metrics only (sweeps, the twin): h1 without the rest of a sample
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
    {
      const auto row_start = Clock::now();
      csv->row(t, s, loop.trim(), Loop::LawType::has_lyapunov, Loop::GustType::has_gust_velocities);
      out.csv_seconds += seconds_since(row_start);
    }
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

/// Error(numerical_failure) naming the time reached.
[[noreturn]] void integrator_failed(const Scenario& s, const sim::SimulationReport& r, double duration,
                                    const char* which) {
  std::string text = s.where("simulation").str() +
                     ": simulation: the integrator failed at t = " + format_number(r.time) + " s (of " +
                     format_number(duration) + " s)" + which + ": " + sim::describe(r.status);
  if (r.flag != 0) text += " (CVODE flag " + std::to_string(r.flag) + ")";
  if (!r.message.empty()) text += ": " + r.message;
  if (r.status == sim::IntegrationStatus::too_many_steps)
    text += "; raise simulation.max_steps (" + std::to_string(s.simulation.max_steps.value_or(10000000)) + ")";
  throw Error(ExitCode::numerical_failure, text);
}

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
};

/// "sampled at f Hz (zero-order hold), limits ..." for the CSV metadata and the summary.
std::string sampled_text(const Scenario& s) {
  const ControllerSpec& c = s.controller;
  std::string text = "sampled-data controller at " + format_number(*c.sample_rate) + " Hz (zero-order hold)";
  const std::string force = s.units == Units::si ? "N" : "lbf";
  const std::string moment = s.units == Units::si ? "N*m" : "ft*lbf";
  const auto vector = [](const Vector3<double>& v) {
    return "[" + format_number(v(0)) + ", " + format_number(v(1)) + ", " + format_number(v(2)) + "]";
  };
  if (!c.force_limit_given && !c.moment_limit_given) return text + ", no saturation";
  text += ", saturation |u_sigma| <= " + (c.force_limit_given ? vector(c.force_limit) + " " + force : "none") +
          ", |u_omega| <= " + (c.moment_limit_given ? vector(c.moment_limit) + " " + moment : "none");
  return text;
}

std::string method_name(sim::Method m) {
  switch (m) {
    case sim::Method::adams: return "adams";
    case sim::Method::bdf: return "bdf";
    case sim::Method::rk4_hold: return "rk4_hold";
    case sim::Method::exponential_rk4: return "exponential_rk4";
  }
  return "?";
}

/// `sample_period` > 0: a sampled-data controller cuts the holds at its samples (sim::simulate).
std::string integrator_text(const sim::SimulationOptions& o, bool substeps_given, double sample_period = 0) {
  std::string text = method_name(o.method);
  const std::string per_hold = sample_period > 0
                                   ? " per segment (" + format_number(o.hold > 0 ? o.hold : o.output_step) +
                                         " s holds cut at the " + format_number(sample_period) + " s samples)"
                                   : " per " + format_number(o.hold > 0 ? o.hold : o.output_step) + " s hold";
  if (o.method == sim::Method::exponential_rk4) {
    text += ", " + std::to_string(o.substeps) + (o.substeps == 1 ? " step per " : " steps per ") +
            format_number(o.hold > 0 ? o.hold : o.output_step) + " s hold (ETDRK4 on the trim linearization)";
  } else if (o.method == sim::Method::rk4_hold) {
    text += ", " + std::to_string(o.substeps) + " substeps" + per_hold +
            (substeps_given ? "" : " (chosen from the loop's stiffness)");
  } else {
    text +=
        std::string(" (CVODE") + (sample_period > 0 ? ", re-initialized at every sample" : "") +
        "), rtol = " + format_number(o.cvode.rtol) + ", atol = " + format_number(o.cvode.atol) +
        ", max_step = " + (o.cvode.max_step > 0 ? format_number(o.cvode.max_step) : std::string("none")) +
        ", initial_step = " + (o.cvode.initial_step > 0 ? format_number(o.cvode.initial_step) : std::string("auto"));
  }
  text += ", max_steps = " + std::to_string(o.cvode.max_steps);
  return text;
}

/// Runs the loop (and its twin), formats the CSV into the context's result.
template <class Loop, class MakeNoise>
void run_loop(Context& c, const Loop& loop, MakeNoise make_noise) {
  const Scenario& s = c.scenario;
  RunResult& result = c.result;
  sim::SimulationOptions options = c.settings.options;
  const typename Loop::State x0 = loop.initial_state(s.initial.velocity_error, s.initial.rate_error, c.q0);
  if (options.method == sim::Method::rk4_hold && !c.settings.substeps_given)
    options.substeps = auto_substeps(loop, x0, options.hold > 0 ? options.hold : options.output_step);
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

  // The twin sees the same gusts: the closed loop's noise samples are recorded (up to 2^22 holds,
  // 128 MiB for Dryden) and replayed, instead of drawn again; beyond, the twin draws its own copy
  // of the same stream. One callable for both runs, so simulate() is instantiated once per loop.
  using Noise = typename Loop::Noise;
  constexpr std::size_t kTapeLimit = std::size_t(1) << 22;
  std::vector<Noise> tape;
  bool taped = c.twin, replaying = false;
  std::size_t next = 0;
  auto source = make_noise();
  auto fresh = make_noise();
  const auto noise = [&]() -> Noise {
    if (replaying) return taped && next < tape.size() ? tape[next++] : fresh();
    const Noise n = source();
    if (taped) {
      if (tape.size() < kTapeLimit) {
        tape.push_back(n);
      } else {
        taped = false;
        std::vector<Noise>().swap(tape);
      }
    }
    return n;
  };
  Outcome closed = integrate(loop, x0, options, noise, c.csv ? &csv : nullptr);
  if (closed.samples) {
    SampledRunStatistics st;
    st.sample_rate = *s.controller.sample_rate;
    st.samples = static_cast<long>(closed.samples->samples);
    st.saturated = static_cast<long>(closed.samples->saturated);
    st.rejected = static_cast<long>(closed.samples->rejected);
    result.sampled = st;
  }
  if (!closed.report.ok()) integrator_failed(s, closed.report, options.duration, "");
  result.metrics = closed.metrics;
  result.statistics = closed.statistics;
  result.rows = csv.rows();
  result.csv = csv.take();
  result.csv_seconds = closed.csv_seconds;

  if (c.twin) {
    const Loop open = loop.uncontrolled();
    // The twin's substeps from its own stiffness: without the controller it is not stiff (F-16:
    // 4 substeps instead of 18), and its only use is the integral metrics.
    sim::SimulationOptions twin_options = options;
    if (options.method == sim::Method::rk4_hold && !c.settings.substeps_given)
      twin_options.substeps = auto_substeps(open, x0, options.hold > 0 ? options.hold : options.output_step);
    result.twin_integrator = integrator_text(twin_options, c.settings.substeps_given, sample_period);
    replaying = true;
    Outcome twin = integrate(open, x0, twin_options, noise, nullptr);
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

template <class T>
const T& checked(const Result<T>& r) {
  if (!r.ok())
    throw Error(ExitCode::failure,
                std::string("internal error: the core refused the run's law: ") + describe(r.status));
  return r.value;
}

std::string gains_text(const DesignRow& row) {
  std::string text = ", design: " + std::string(name_of(row.design)) + ", gains (physical):";
  const auto add = [&](const char* name, const std::optional<double>& v) {
    if (v) text += std::string(" ") + name + " = " + format_number(*v);
  };
  add("c_sigma", row.c_sigma);
  add("c_omega", row.c_omega);
  add("c_omega_eps", row.c_omega_eps);
  text += ", (normalized):";
  add("c_sigma_bar", row.c_sigma_bar);
  add("c_omega_bar", row.c_omega_bar);
  add("c_omega_eps_bar", row.c_omega_eps_bar);
  text += std::string(", lambda_max_bar = ") + format_number(row.lambda_max_bar) +
          (row.feasible ? " (certified)" : " (NOT certified: the L2-gain bound is not guaranteed)");
  return text;
}

}  // namespace

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> columns{"t",  "u",  "v",  "w",   "p",    "q",    "r",    "U",  "V",  "W",
                                                "P",  "Q",  "R",  "eta", "eps1", "eps2", "eps3", "fx", "fy", "fz",
                                                "l",  "m",  "n",  "dx",  "dy",   "dz",   "dl",   "dm", "dn", "gu",
                                                "gv", "gw", "gp", "gq",  "gr",   "h1",   "E"};
  return columns;
}

RunResult compute_run(const Scenario& s, const std::vector<std::string>& overrides, bool open_loop_twin) {
  RunRequest request;
  request.open_loop_twin = open_loop_twin;
  return compute_run(s, overrides, request);
}

RunResult compute_run(const Scenario& s, const std::vector<std::string>& overrides, const RunRequest& request) {
  const auto start = Clock::now();
  RunResult result;
  Context c{s, overrides, resolve(s), identity_quaternion<double>(), "", false, request.csv, result};
  const bool open_loop_twin = request.open_loop_twin;
  const Mode mode = s.controller.mode;
  const bool attitude_law = mode == Mode::velocity_attitude || mode == Mode::hover || mode == Mode::hover_velocity_only;
  if (attitude_law) {
    const Vector3<double> rad = s.initial.attitude_deg * (kPi / 180);
    c.q0 = quaternion_from_euler(Euler321<double>{rad(0), rad(1), rad(2)});
  } else if (!s.initial.attitude_deg.isZero(0.0)) {
    result.warnings.push_back("initial.attitude_deg is ignored: mode " + std::string(name_of(mode)) +
                              " has no attitude state");
  }
  c.twin = open_loop_twin && s.gust.model != GustModel::none && mode != Mode::open_loop;

  const MassPropertiesd& body = s.vehicle.body;
  const Trim<double>& trim = s.trim.trim;
  const Normalizationd& n = s.normalization;
  const MassPropertiesd body_bar = n.normalize(body);
  const Trim<double> trim_bar = n.normalize(trim);
  const DesignWeightsd& w = s.controller.weights;

  if (mode == Mode::open_loop) {
    c.gains_text = " (u = 0)";
    run_law(c, sim::OpenLoopLaw<double>(body, w), sim::OpenLoopLaw<double>(body_bar, w));
  } else {
    // Exactly the gains `nlhinf design` prints (a sweep computes each design once and passes it).
    const DesignRow row = request.design != nullptr ? *request.design : compute_design(s);
    result.design = row;
    if (!row.feasible)
      result.warnings.push_back(
          "the gains do not satisfy the certificate (lambda_max_bar = " + format_number(row.lambda_max_bar) +
          " >= 0): the L2-gain bound gamma is not guaranteed for this run");
    c.gains_text = gains_text(row);
    const ControlGains<double> phys{row.c_sigma.value_or(0), row.c_omega.value_or(0), row.c_omega_eps.value_or(0)};
    const ControlGains<double> bar{row.c_sigma_bar.value_or(0), row.c_omega_bar.value_or(0),
                                   row.c_omega_eps_bar.value_or(0)};
    switch (mode) {
      case Mode::velocity_body_rate:
        run_law(c, sim::VelocityBodyRateLaw<double>(checked(VelocityBodyRateModed::create(body, trim, w, phys))),
                sim::VelocityBodyRateLaw<double>(checked(VelocityBodyRateModed::create(body_bar, trim_bar, w, bar))));
        break;
      case Mode::velocity_attitude:
        run_law(c, sim::VelocityAttitudeLaw<double>(checked(VelocityAttitudeModed::create(body, trim, w, phys))),
                sim::VelocityAttitudeLaw<double>(checked(VelocityAttitudeModed::create(body_bar, trim_bar, w, bar))));
        break;
      case Mode::hover:
        run_law(c, sim::HoverLaw<double>(checked(HoverModed::create(body, w, phys))),
                sim::HoverLaw<double>(checked(HoverModed::create(body_bar, w, bar))));
        break;
      case Mode::hover_velocity_only:
        run_law(c, sim::HoverVelocityOnlyLaw<double>(checked(HoverVelocityLoopd::create(body, w, phys))),
                sim::HoverVelocityOnlyLaw<double>(checked(HoverVelocityLoopd::create(body_bar, w, bar))));
        break;
      case Mode::open_loop: break;
    }
  }
  result.total_seconds = seconds_since(start);
  return result;
}

std::string run_summary(const RunResult& r) {
  std::ostringstream o;
  const auto num = [](double x) { return std::isnan(x) ? std::string("n/a") : format_number(x); };
  const auto short_num = [](double x) {
    if (std::isnan(x)) return std::string("n/a");
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
  };
  for (const std::string& w : r.warnings) o << "warning: " << w << '\n';
  o << "run: " << format_number(r.duration) << " s, " << r.rows << " output rows\n";
  o << "  disturbance: " << r.disturbance << '\n';
  o << "  integrator: " << r.integrator << '\n';
  if (r.sampled) {
    o << "  controller: " << r.controller << "; " << r.sampled->samples << " samples, " << r.sampled->saturated
      << " saturated, " << r.sampled->rejected << " rejected\n";
  }
  const RunStatistics& st = r.statistics;
  o << "  integrator statistics: " << st.steps << " steps, " << st.rhs_evaluations << " right-hand sides";
  if (st.jacobian_rhs_evaluations > 0) o << " (" << st.jacobian_rhs_evaluations << " for Jacobians)";
  const bool one_segment =
      r.disturbance.rfind("none", 0) == 0 && r.integrator.find("CVODE") != std::string::npos && !r.sampled;
  if (one_segment) {
    o << ", one segment (no noise holds)";
  } else {
    o << ", " << st.holds << " holds";
    if (st.holds > 0)
      o << " (" << short_num(double(st.rhs_evaluations) / double(st.holds)) << " right-hand sides per hold)";
  }
  o << '\n';
  const RunMetrics& m = r.metrics;
  o << "  rms h1 = " << short_num(m.rms_h1) << " (physical), " << short_num(m.rms_h1_bar)
    << " (normalized); peak h1 = " << short_num(m.peak_h1) << " (physical), " << short_num(m.peak_h1_bar)
    << " (normalized)\n";
  o << "  L2 gain (normalized, sqrt(int z'z / int d'd), z = [h1; rho_u u]) = " << short_num(m.l2_gain);
  if (r.open_loop) o << "; open loop (u = 0, same gusts) = " << short_num(r.open_loop->l2_gain);
  o << '\n';
  if (r.open_loop) {
    o << "  open loop: rms h1 = " << short_num(r.open_loop->rms_h1) << " (physical), "
      << short_num(r.open_loop->rms_h1_bar) << " (normalized); peak h1 = " << short_num(r.open_loop->peak_h1);
    if (r.open_loop_statistics)
      o << "; integrator " << r.twin_integrator << ", " << r.open_loop_statistics->steps << " steps, "
        << r.open_loop_statistics->rhs_evaluations << " right-hand sides";
    o << '\n';
  }
  o << "  final: |sigma| = " << short_num(m.final_sigma) << ", |omega| = " << short_num(m.final_omega) << " rad/s";
  if (!std::isnan(m.final_attitude_deg))
    o << ", attitude error = " << short_num(m.final_attitude_deg)
      << " deg (max | |q| - 1 | = " << short_num(m.max_quaternion_drift) << ")";
  if (!std::isnan(m.final_lyapunov)) o << ", E = " << num(m.final_lyapunov);
  o << '\n';
  o << "  wall time: " << short_num(r.total_seconds * 1e3) << " ms (closed loop " << short_num(st.wall_seconds * 1e3)
    << " ms, of which CSV rows " << short_num(r.csv_seconds * 1e3) << " ms";
  if (r.open_loop_statistics)
    o << ", open-loop twin " << short_num(r.open_loop_statistics->wall_seconds * 1e3) << " ms";
  o << ")\n";
  return o.str();
}

}  // namespace nlhinf::cli
