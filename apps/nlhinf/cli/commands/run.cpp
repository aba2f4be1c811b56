// `nlhinf run`: resolve the run's settings, pick the law (run_mode: one translation unit per law,
// run_mode_*.cpp, where the gust model and the loop type are chosen), simulate the closed loop and
// its open-loop twin, format the CSV.
#include "cli/commands/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands/design.hpp"
#include "cli/commands/run_loop.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

using run_detail::Settings;

// ---- settings ---------------------------------------------------------------------------------

/// Default integrator for a gust scenario when simulation.method is not given (docs/simulation.md,
/// "Integrators"): exponential_rk4_gust at steps of at most kGustDefaultStep, which keeps the
/// 60-s F-16 run within 1e-6 of CVODE at rtol 1e-10 in every block of the state at a third of
/// rk4_hold's cost; rk4_hold for a sampled-data controller (which exponential_rk4 cannot
/// integrate) and for runs started too far from the trim (run_loop, exponential_suits).
constexpr sim::Method kGustDefault = sim::Method::exponential_rk4_gust;
constexpr double kGustDefaultStep = 0.005;  // s: 2 steps per 0.01 s hold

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
    o.method = *sim.method == IntegrationMethod::bdf                    ? sim::Method::bdf
               : *sim.method == IntegrationMethod::rk4_hold             ? sim::Method::rk4_hold
               : *sim.method == IntegrationMethod::exponential_rk4      ? sim::Method::exponential_rk4
               : *sim.method == IntegrationMethod::exponential_rk4_gust ? sim::Method::exponential_rk4_gust
                                                                        : sim::Method::adams;
  } else if (s.gust.model == GustModel::none) {
    o.method = sim::Method::adams;
  } else {
    o.method = s.controller.sample_rate ? sim::Method::rk4_hold : kGustDefault;
    r.method_defaulted = true;
  }
  r.substeps_given = sim.substeps.has_value();
  o.substeps = sim.substeps ? static_cast<int>(std::min<std::int64_t>(*sim.substeps, 1000000)) : 1;
  if (!sim.substeps && o.method == sim::Method::exponential_rk4_gust && o.hold > 0)
    o.substeps = static_cast<int>(std::min(1e6, std::max(1.0, std::ceil(o.hold / kGustDefaultStep - 1e-9))));
  o.cvode.rtol = sim.rtol.value_or(1e-8);
  o.cvode.atol = sim.atol.value_or(1e-10);
  o.cvode.max_step = sim.max_step.value_or(0.0);
  o.cvode.initial_step = sim.initial_step.value_or(0.0);
  o.cvode.max_steps = static_cast<long>(sim.max_steps.value_or(10000000));
  return r;
}

std::string method_name(sim::Method m) {
  switch (m) {
    case sim::Method::adams: return "adams";
    case sim::Method::bdf: return "bdf";
    case sim::Method::rk4_hold: return "rk4_hold";
    case sim::Method::exponential_rk4: return "exponential_rk4";
    case sim::Method::exponential_rk4_gust: return "exponential_rk4_gust";
  }
  return "?";
}

}  // namespace

namespace run_detail {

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

/// `sample_period` > 0: a sampled-data controller cuts the holds at its samples (sim::simulate).
std::string integrator_text(const sim::SimulationOptions& o, bool substeps_given, double sample_period) {
  std::string text = method_name(o.method);
  const std::string per_hold = sample_period > 0
                                   ? " per segment (" + format_number(o.hold > 0 ? o.hold : o.output_step) +
                                         " s holds cut at the " + format_number(sample_period) + " s samples)"
                                   : " per " + format_number(o.hold > 0 ? o.hold : o.output_step) + " s hold";
  if (o.method == sim::Method::exponential_rk4 || o.method == sim::Method::exponential_rk4_gust) {
    text += ", " + std::to_string(o.substeps) + (o.substeps == 1 ? " step per " : " steps per ") +
            format_number(o.hold > 0 ? o.hold : o.output_step) + " s hold (ETDRK4 on the trim linearization" +
            (o.method == sim::Method::exponential_rk4_gust ? ", the gust-only forcing by quadrature)" : ")");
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

}  // namespace run_detail

using namespace run_detail;

namespace {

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
  Context c{s, overrides, resolve(s), identity_quaternion<double>(), "", false, request.csv, result, request.jobs};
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
    run_mode(c, sim::OpenLoopLaw<double>(body, w), sim::OpenLoopLaw<double>(body_bar, w));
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
        run_mode(c, sim::VelocityBodyRateLaw<double>(checked(VelocityBodyRateModed::create(body, trim, w, phys))),
                 sim::VelocityBodyRateLaw<double>(checked(VelocityBodyRateModed::create(body_bar, trim_bar, w, bar))));
        break;
      case Mode::velocity_attitude:
        run_mode(c, sim::VelocityAttitudeLaw<double>(checked(VelocityAttitudeModed::create(body, trim, w, phys))),
                 sim::VelocityAttitudeLaw<double>(checked(VelocityAttitudeModed::create(body_bar, trim_bar, w, bar))));
        break;
      case Mode::hover:
        run_mode(c, sim::HoverLaw<double>(checked(HoverModed::create(body, w, phys))),
                 sim::HoverLaw<double>(checked(HoverModed::create(body_bar, w, bar))));
        break;
      case Mode::hover_velocity_only:
        run_mode(c, sim::HoverVelocityOnlyLaw<double>(checked(HoverVelocityLoopd::create(body, w, phys))),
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