#include "cli/commands/run_report.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <nlhinf/version.hpp>

#include "cli/csv.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

/// Six significant digits, "n/a" for NaN.
std::string short_number(double x) {
  if (std::isnan(x)) return "n/a";
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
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

std::string describe(const IntegratorChoice& c) {
  std::string text = sim::name_of(c.method);
  const std::string per = c.sample_rate > 0 ? " per segment (" + format_number(c.segment) + " s holds cut at the " +
                                                  format_number(1 / c.sample_rate) + " s samples)"
                                            : " per " + format_number(c.segment) + " s hold";
  switch (c.method) {
    case sim::Method::exponential_rk4:
    case sim::Method::exponential_rk4_gust:
      text += ", " + std::to_string(c.substeps) + (c.substeps == 1 ? " step" : " steps") + per +
              " (ETDRK4 on the trim linearization" +
              (c.method == sim::Method::exponential_rk4_gust ? ", the gust-only forcing by quadrature)" : ")");
      break;
    case sim::Method::rk4_hold:
      text +=
          ", " + std::to_string(c.substeps) + " substeps" + per +
          (c.substeps_chosen ? " (chosen from the loop's stiffness, rho = " + short_number(c.spectral_radius) + " /s)"
                             : "");
      break;
    case sim::Method::adams:
    case sim::Method::bdf:
      text +=
          std::string(" (CVODE") + (c.sample_rate > 0 ? ", re-initialized at every sample" : "") +
          "), rtol = " + format_number(c.cvode.rtol) + ", atol = " + format_number(c.cvode.atol) +
          ", max_step = " + (c.cvode.max_step > 0 ? format_number(c.cvode.max_step) : std::string("none")) +
          ", initial_step = " + (c.cvode.initial_step > 0 ? format_number(c.cvode.initial_step) : std::string("auto"));
      break;
  }
  switch (c.reason) {
    case IntegratorReason::given: break;
    case IntegratorReason::gust_default: text += "; the default with a gust from the trim"; break;
    case IntegratorReason::away_from_trim: text += "; the default with a gust away from the trim"; break;
    case IntegratorReason::sampled: text += "; the default with a gust and a sampled-data controller"; break;
    case IntegratorReason::twin: text += "; the default of the open-loop twin"; break;
    case IntegratorReason::plant:
      text += "; the default with a gust and actuators, a delay or sensor errors ([plant], [sensor])";
      break;
    case IntegratorReason::non_stiff:
    case IntegratorReason::stiff:
      text +=
          "; the default without a gust: the loop's stiffness rho = " + short_number(c.spectral_radius) + " /s at x(0)";
      break;
  }
  return text + ", max_steps = " + std::to_string(c.cvode.max_steps);
}

std::string describe(const DisturbanceSettings& d, UnitSystem units) {
  const UnitSymbols u = symbols(units);
  const std::string noise = ", noise held " + format_number(d.sample_time) + " s, seed " + std::to_string(d.seed);
  switch (d.model) {
    case GustModel::none: return "none (d = 0)";
    case GustModel::dryden:
      return "dryden (Eq. 56 of the Eq. 54 gust velocities), L_w = " + format_number(d.scale_length) + " " + u.length +
             ", sigma_w = " + format_number(d.intensity) + " " + u.speed +
             (d.intensity_from_eq55 ? " (Eq. 55)" : " (gust.intensity)") +
             ", V_t = |Sigma0| = " + format_number(d.airspeed) + " " + u.speed + ", b = " + format_number(d.span) +
             " " + u.length + noise;
    case GustModel::gauss_markov:
      return "gauss_markov (body-axis force and moment), rms force " + format_vector(d.rms.head<3>()) + " " + u.force +
             ", rms moment " + format_vector(d.rms.tail<3>()) + " " + u.moment + ", correlation time " +
             format_number(d.correlation_time) + " s" + noise;
  }
  return "?";
}

std::string describe(const PlantSpec& spec) {
  const Plantd& p = spec.plant;
  std::string text = spec.model_error ? "m_s = " + format_number(p.body.mass()) +
                                            ", ||I_M|| = " + format_number(p.body.inertia_norm()) + " (not the model)"
                                      : "the model";
  if (p.actuators.ideal()) {
    text += ", ideal actuators";
  } else {
    text += ", actuators";
    for (int j = 0; j < 6; ++j) {
      text += std::string(j == 0 ? " " : "; ") + control_channel_name(j) + ": ";
      switch (p.actuators.order(j)) {
        case ActuatorOrder::ideal: text += "ideal"; break;
        case ActuatorOrder::first: text += "tau = " + format_number(p.actuators.time_constant(j)) + " s"; break;
        case ActuatorOrder::second:
          text += "wn = " + format_number(p.actuators.natural_frequency(j)) +
                  " rad/s, zeta = " + format_number(p.actuators.damping(j));
          break;
      }
      if (p.actuators.rate_limited(j)) text += ", rate <= " + format_number(p.actuators.rate_limit(j)) + "/s";
    }
  }
  text += ", delay " + format_number(p.delay) + " s";
  const Sensorsd& e = p.sensors;
  if (!e.ideal()) {
    const double deg = Constants<double>::degrees_per_radian();
    text += "; sensors: bias velocity " + format_vector(e.velocity_bias) + ", rate " + format_vector(e.rate_bias) +
            " rad/s, attitude " + format_vector(e.attitude_bias * deg) + " deg";
    if (e.has_noise())
      text += ", noise rms velocity " + format_vector(e.velocity_noise) + ", rate " + format_vector(e.rate_noise) +
              " rad/s, attitude " + format_vector(e.attitude_noise * deg) + " deg per sample, seed " +
              std::to_string(e.seed);
  }
  return text;
}

std::string describe(const ControllerSettings& c, UnitSystem units) {
  if (!c.sampled) return "continuous law";
  const UnitSymbols u = symbols(units);
  std::string text = "sampled-data controller at " + format_number(c.sample_rate) + " Hz (zero-order hold)";
  const double inf = std::numeric_limits<double>::infinity();
  const bool force = !(c.limits.force.array() == inf).all(), moment = !(c.limits.moment.array() == inf).all();
  if (!force && !moment) return text + ", no saturation";
  return text +
         ", saturation |u_sigma| <= " + (force ? format_vector(c.limits.force) + " " + u.force : std::string("none")) +
         ", |u_omega| <= " + (moment ? format_vector(c.limits.moment) + " " + u.moment : std::string("none"));
}

std::vector<std::string> run_metadata(const Scenario& s, const std::vector<std::string>& overrides,
                                      const RunResult& r) {
  std::vector<std::string> lines;
  lines.push_back("nlhinf " NLHINF_VERSION_STRING);
  lines.push_back("scenario: " + s.path);
  for (const std::string& o : overrides) lines.push_back("set: " + o);
  lines.push_back("units: " + units_text(s.units));
  lines.push_back("mode: " + std::string(s.controller.mode.name()) + (r.design ? gains_text(*r.design) : " (u = 0)"));
  lines.push_back("disturbance: " + describe(r.disturbance, s.units));
  lines.push_back("integrator: " + describe(r.integrator));
  lines.push_back("duration: " + format_number(r.duration) + " s, output_step: " + format_number(r.output_step) +
                  " s, units: " + symbols(s.units).system);
  if (r.controller.sampled) lines.push_back("controller: " + describe(r.controller, s.units));
  if (s.plant.model_error || s.plant.dynamic()) lines.push_back("plant: " + describe(s.plant));
  return lines;
}

std::string run_summary(const RunResult& r) {
  std::ostringstream o;
  const UnitSymbols u = symbols(r.units);
  const std::string h1_unit = std::string("sqrt(") + u.moment + ")";  // h1² is an energy (docs/csv-format.md)
  for (const std::string& w : r.warnings) o << "warning: " << w << '\n';
  o << "run: " << format_number(r.duration) << " s, " << r.rows << " output rows, units " << units_text(r.units)
    << '\n';
  o << "  disturbance: " << describe(r.disturbance, r.units) << '\n';
  o << "  integrator: " << describe(r.integrator) << '\n';
  if (r.sampled) {
    o << "  controller: " << describe(r.controller, r.units) << "; " << r.sampled->samples << " samples, "
      << r.sampled->saturated << " saturated, " << r.sampled->rejected << " rejected\n";
  }
  const RunStatistics& st = r.statistics;
  o << "  integrator statistics: " << st.steps << " steps, " << st.rhs_evaluations << " right-hand sides";
  if (st.jacobian_rhs_evaluations > 0) o << " (" << st.jacobian_rhs_evaluations << " for Jacobians)";
  const bool cvode = r.integrator.method == sim::Method::adams || r.integrator.method == sim::Method::bdf;
  if (r.disturbance.model == GustModel::none && cvode && !r.controller.sampled) {
    o << ", one segment (no noise holds)";
  } else {
    o << ", " << st.segments << " segments";
    if (st.segments > 0)
      o << " (" << short_number(double(st.rhs_evaluations) / double(st.segments)) << " right-hand sides per segment)";
  }
  o << '\n';
  const sim::Metrics& m = r.metrics;
  o << "  rms h1 = " << short_number(m.rms_h1) << " " << h1_unit << " (physical), " << short_number(m.rms_h1_bar)
    << " (normalized); peak h1 = " << short_number(m.peak_h1) << " " << h1_unit << " (physical), "
    << short_number(m.peak_h1_bar) << " (normalized)\n";
  o << "  peak demand: |u_sigma| = " << short_number(m.peak_force) << " " << u.force
    << " (load factor |u_sigma|/(m_s g) = " << short_number(m.peak_force / r.weight)
    << "), |u_omega| = " << short_number(m.peak_moment) << " " << u.moment << '\n';
  o << "  L2 gain (normalized, sqrt(int z'z / int d'd), z = [h1; rho_u u]) = " << short_number(m.l2_gain);
  if (r.open_loop) o << "; open loop (u = 0, same gusts) = " << short_number(r.open_loop->l2_gain);
  o << '\n';
  if (!std::isnan(m.dissipation_margin)) {
    // What the certificate bounds from this x(0) (docs/simulation.md#outputs-and-metrics).
    const double gamma = r.design ? r.design->weights.gamma : 0.0;
    o << "  dissipation (normalized): int z'z = " << short_number(m.z_energy)
      << " <= gamma^2 int d'd + 2 E_bar(x(0)) = " << short_number(gamma * gamma * m.d_energy) << " + "
      << short_number(2 * m.initial_storage) << ": margin " << short_number(m.dissipation_margin)
      << (m.dissipation_margin >= 0 ? "" : " (EXCEEDED)");
    if (m.initial_storage > 0) o << "; from x(0) != 0 the bound is this inequality, not L2 gain <= gamma";
    o << '\n';
  }
  if (r.open_loop) {
    o << "  open loop: rms h1 = " << short_number(r.open_loop->rms_h1) << " " << h1_unit << " (physical), "
      << short_number(r.open_loop->rms_h1_bar) << " (normalized); peak h1 = " << short_number(r.open_loop->peak_h1)
      << " " << h1_unit;
    if (r.open_loop_statistics && r.twin_integrator)
      o << "; integrator " << describe(*r.twin_integrator) << ", " << r.open_loop_statistics->steps << " steps, "
        << r.open_loop_statistics->rhs_evaluations << " right-hand sides";
    o << '\n';
  }
  o << "  final: |sigma| = " << short_number(m.final_sigma) << " " << u.speed
    << ", |omega| = " << short_number(m.final_omega)
    << " rad/s, attitude angle D = " << short_number(m.final_attitude_deg)
    << " deg (max | |q| - 1 | = " << short_number(m.max_quaternion_drift) << ")";
  if (!std::isnan(m.final_lyapunov)) o << ", E = " << format_number(m.final_lyapunov) << " (physical)";
  o << '\n';
  o << "  wall time: " << short_number(r.total_seconds * 1e3) << " ms (closed loop "
    << short_number(st.wall_seconds * 1e3) << " ms, of which CSV rows " << short_number(r.csv_seconds * 1e3) << " ms";
  if (r.open_loop_statistics)
    o << ", open-loop twin " << short_number(r.open_loop_statistics->wall_seconds * 1e3) << " ms";
  o << ")\n";
  return o.str();
}

}  // namespace nlhinf::cli
