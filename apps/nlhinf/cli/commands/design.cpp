#include "cli/commands/design.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/core/normalization.hpp>
#include <nlhinf/design.hpp>

#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

/// The vehicle and trim of one unit system (physical, or normalized by Sec. VII.B) as a design
/// problem of the scenario's mode.
DesignProblem problem_of(const Scenario& s, const MassPropertiesd& body, const Trim<double>& trim) {
  return DesignProblem{s.controller.mode, body, trim, s.controller.weights};
}

/// Whether the scenario's design certifies the normalized problem: the optimizing designs always
/// do, the others in the units `controller.gains` names.
bool designs_in_normalized_units(const ControllerSpec& c) {
  return c.gains == GainUnits::normalized || c.design == DesignMethod::min_energy ||
         c.design == DesignMethod::max_convergence || designs_weights(c.design);
}

/// The factors taking normalized gains to physical ones (Eq. 58, ERRATA 10 for Cωε).
ControlGains<double> gain_scales(const Normalizationd& n) {
  return ControlGains<double>{n.gain_sigma(), n.gain_omega(), n.gain_omega_eps()};
}

/// λmax of the mode's certificate; the scenario was validated, so a refusal is a bug.
double lambda_max_of(const DesignProblem& p, const ControlGains<double>& g) {
  const double lambda = certificate_lambda_max(p, g);
  const auto mode = visit_mode(p.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    return M::create(p.body, p.trim, p.weights, g).status();
  });
  if (mode != Status::ok)
    throw Error(ExitCode::failure, std::string("internal error: the core refused the design: ") + describe(mode));
  return lambda;
}

const char* const kGainNames[3] = {"C_sigma", "C_omega", "C_omega_eps"};

/// design = "bounds": margin × the analytic bounds in order; exit 4 when one leaves no positive
/// finite gain.
ControlGains<double> bounds_design(const Scenario& s, const DesignProblem& p) {
  const ControlGains<double> g = scaled_bounds(p, *s.controller.margin);
  const ControlGains<double> bound = analytic_bounds(p, g);
  const GainSet used = gains_used_by(p.mode);
  for (const int i : {0, 2, 1}) {  // the order of Sec. VII.D.1
    if (!used.uses(i) || (std::isfinite(g[i]) && g[i] > 0)) continue;
    throw Error(ExitCode::design_infeasible,
                s.where("controller.design").str() + ": controller.design: no " + kGainNames[i] +
                    " satisfies its analytic bound (bound = " + format_number(bound[i]) + ")");
  }
  return g;
}

std::optional<double> if_used(bool used, double x) { return used ? std::optional<double>(x) : std::nullopt; }

/// Six significant digits, for messages (the CSV has the exact values).
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

const char* const kBarredNames[3] = {"c_sigma_bar", "c_omega_bar", "c_omega_eps_bar"};

/// "FILE:LINE:COL: KEY: " — or "--set KEY: " for a value from the command line (as the loader
/// writes its diagnostics).
std::string located(const Scenario& s, const std::string& key) {
  const Location at = s.where(key);
  if (at.line == 0 && at.file == "--set " + key) return at.str() + ": ";
  return at.str() + ": " + key + ": ";
}

/// "c_sigma_bar = 1.2, c_omega_bar = 3.4" for the gains the mode uses.
std::string gains_text(ModeId mode, const ControlGains<double>& g) {
  const DecisionVector d = decision_of(mode, g);
  std::string out;
  for (int i = 0; i < decision_size(mode); ++i) {
    if (i > 0) out += ", ";
    out += std::string(kBarredNames[i]) + " = " + short_number(d.p[i]);
  }
  return out;
}

/// design = "min_energy" / "max_convergence": nlhinf::design in the normalized problem. Fills
/// `infeasible` with the exit-4 message when the request cannot be met.
DesignResult optimized_design(const Scenario& s, const DesignProblem& problem, std::vector<std::string>& infeasible) {
  const ControllerSpec& c = s.controller;
  const bool min_energy = c.design == DesignMethod::min_energy;
  if (min_energy && !(*c.beta < 0))
    throw ScenarioError({Diagnostic{s.where("controller.beta"),
                                    s.where("controller.beta").line == 0 ? "" : "controller.beta",  // as the loader
                                    "expected a number < 0 for design = \"min_energy\" (the paper's beta <= 0: "
                                    "lambda_max <= beta must certify lambda_max < 0) (got " +
                                        format_number(*c.beta) + ")"}});
  const DesignOptions options;
  const DesignResult r =
      min_energy ? design_min_energy(problem, *c.beta, options) : design_max_convergence(problem, *c.energy, options);
  switch (r.status) {
    case DesignStatus::ok: return r;
    case DesignStatus::infeasible: break;
    case DesignStatus::invalid_problem:  // the scenario was validated: a bug
      throw Error(ExitCode::failure,
                  std::string("internal error: nlhinf::design refused the problem: ") + describe(r.problem_status));
    case DesignStatus::optimizer_failed:
    case DesignStatus::certification_failed:
      throw Error(ExitCode::numerical_failure, located(s, "controller.design") + describe(r.status) +
                                                   " (nlopt_result " + std::to_string(r.nlopt_result) + ")");
  }
  const std::string equation = mode_info(c.mode).certificate_name;
  const std::string best = gains_text(problem.mode, r.gains_bar);
  if (min_energy) {
    infeasible.push_back(located(s, "controller.beta") + "no normalized gains up to " + short_number(options.max_gain) +
                         " reach lambda_max_bar <= beta = " + format_number(*c.beta) + " (design min_energy, " +
                         equation + ", normalized units)");
    infeasible.push_back("the lowest lambda_max_bar found is " + short_number(r.lambda_max_bar) + " at " + best +
                         "; the row printed is that point (feasible = 0)");
  } else {
    infeasible.push_back(located(s, "controller.energy") + "no gains with J = " + format_number(*c.energy) +
                         " make the certificate negative definite (design max_convergence, " + equation +
                         ", normalized units)");
    std::string line = "the least lambda_max_bar on J = " + format_number(*c.energy) + " is " +
                       short_number(r.lambda_max_bar) + ", at " + best;
    std::string floor;
    for (int i = 0; i < decision_size(problem.mode); ++i)
      if (r.at_floor[i]) floor += (floor.empty() ? "" : ", ") + std::string(kBarredNames[i]);
    if (!floor.empty()) line += " (an infimum, approached as " + floor + " -> 0)";
    // The least J with λ̄max ≤ 0: min_energy at β = 0.
    const DesignResult threshold = design_min_energy(problem, 0.0, options);
    if (threshold.status == DesignStatus::ok || threshold.status == DesignStatus::infeasible)
      line += "; lambda_max_bar < 0 needs J > " + short_number(threshold.J) + " (the least J with lambda_max_bar <= 0)";
    infeasible.push_back(line);
    infeasible.push_back("the row printed is that best point (feasible = 0)");
  }
  return r;
}

/// The first implementation limit the scenario gives, to name in messages.
const char* limit_key(const Scenario& s) {
  const ControllerSpec& c = s.controller;
  return c.min_delay_margin ? "controller.min_delay_margin"
         : c.max_crossover  ? "controller.max_crossover"
                            : "controller.sample_rate";
}

/// The price of the certificate at weights w (the scenario's, or a design's).
CertifiedBandwidthLimit price_at(const Scenario& s, const DesignWeightsd& w);

/// design = "min_gamma" / "max_performance" (nlhinf::design_min_gamma / design_max_performance)
/// in the normalized problem under the scenario's limits. Fills `infeasible` with the exit-4
/// message when no γ / weight scale certifies gains meeting them.
LimitedDesignResult limited_design(const Scenario& s, const DesignProblem& normalized,
                                   std::vector<std::string>& infeasible) {
  const ControllerSpec& c = s.controller;
  const Normalizationd& n = s.normalization;
  const LimitedProblem problem{normalized, gain_scales(n),
                               LoopModel{c.mode, s.vehicle.body, s.trim.trim, c.weights, s.plant.plant}, limits_of(s)};
  const bool min_gamma = c.design == DesignMethod::min_gamma;
  const LimitedDesignResult r = min_gamma ? design_min_gamma(problem) : design_max_performance(problem);
  switch (r.status) {
    case DesignStatus::ok: return r;
    case DesignStatus::infeasible: break;
    case DesignStatus::invalid_problem:
      throw ScenarioError({Diagnostic{s.where("controller.mode"), "controller.mode",
                                      "design = \"" + std::string(name_of(c.design)) +
                                          "\" needs a mode with a rate "
                                          "gain (" +
                                          describe(r.problem_status) + ")"}});
    case DesignStatus::optimizer_failed:
    case DesignStatus::certification_failed:
      throw Error(ExitCode::numerical_failure, located(s, "controller.design") + describe(r.status));
  }
  const std::string equation = mode_info(c.mode).certificate_name;
  const std::string at =
      "rho_sigma = " + format_number(c.weights.rho_sigma) + ", rho_omega = " + format_number(c.weights.rho_omega) +
      ", rho_eta = " + format_number(c.weights.rho_eta) + ", rho_u = " + format_number(c.weights.rho_u);
  if (min_gamma) {
    infeasible.push_back(located(s, limit_key(s)) + "no gains meeting the implementation limits are certified by " +
                         equation + " at any gamma up to 1e6 rho_u (design min_gamma at " + at + ", normalized units)");
  } else {
    infeasible.push_back(located(s, limit_key(s)) +
                         "no weight scale s > 0 certifies gains meeting the "
                         "implementation limits (design max_performance, " +
                         equation + " at gamma = " + format_number(c.weights.gamma) +
                         ", rho_u = " + format_number(c.weights.rho_u) + ", normalized units)");
  }
  DesignWeightsd far = c.weights;
  if (min_gamma) far.gamma = 1e6 * c.weights.rho_u;
  const CertifiedBandwidthLimit price = price_at(s, far);
  if (price.rate_gain > 0)
    infeasible.push_back(std::string("the certificate's price") + (min_gamma ? " as gamma grows" : "") +
                         ": every certified design has a delay margin of at most " +
                         short_number(price.max_delay_margin_s) + " s and a crossover of at least " +
                         short_number(price.min_crossover_rad_s) + " rad/s, " +
                         (std::isfinite(price.min_sample_rate_hz)
                              ? "and needs at least " + short_number(price.min_sample_rate_hz) + " Hz"
                              : std::string("so no sample rate leaves it controller.min_delay_margin")) +
                         " (docs/gain-design.md#the-price-of-the-certificate)");
  infeasible.push_back("the row printed is the best point found, " + gains_text(c.mode, r.gains) + " (feasible = 0)");
  return r;
}

}  // namespace

const std::vector<std::string>& design_columns() {
  static const std::vector<std::string> columns{
      "mode", "design", "gamma", "rho_sigma", "rho_omega", "rho_eta", "rho_u", "c_sigma_bar", "c_omega_bar",
      "c_omega_eps_bar", "c_eta_bar", "c_sigma", "c_omega", "c_omega_eps", "c_eta", "bound_c_sigma_bar",
      "bound_c_omega_bar", "bound_c_omega_eps_bar", "lambda_max", "lambda_max_bar", "J", "feasible",
      // The design's loop and the price of the certificate (docs/gain-design.md).
      "delay_margin_s", "crossover_rad_s", "limits_met", "max_certified_delay_margin_s",
      "min_certified_crossover_rad_s", "min_certified_sample_rate_hz", "min_certified_c_omega_bar",
      "min_certified_c_omega", "weight_scale", "certified_problem"};
  return columns;
}

ImplementationLimits limits_of(const Scenario& s) {
  ImplementationLimits l;
  const ControllerSpec& c = s.controller;
  l.min_delay_margin_s = c.min_delay_margin.value_or(0.0);
  l.max_crossover_rad_s = c.max_crossover.value_or(std::numeric_limits<double>::infinity());
  l.sample_rate_hz = c.sample_rate.value_or(0.0);
  return l;
}

CertifiedBandwidthLimit certificate_price(const Scenario& s) { return price_at(s, s.controller.weights); }

namespace {
CertifiedBandwidthLimit price_at(const Scenario& s, const DesignWeightsd& w) {
  const ControllerSpec& c = s.controller;
  if (!has_certificate(c.mode)) return {};
  const Normalizationd& n = s.normalization;
  const bool normalized = designs_in_normalized_units(c);
  DesignProblem problem = normalized ? problem_of(s, n.normalize(s.vehicle.body), n.normalize(s.trim.trim))
                                     : problem_of(s, s.vehicle.body, s.trim.trim);
  problem.weights = w;
  const LoopModel model{c.mode, s.vehicle.body, s.trim.trim, w, s.plant.plant};
  return certified_bandwidth_limit(problem, normalized ? gain_scales(n) : ControlGains<double>{1.0, 1.0, 1.0}, model,
                                   limits_of(s).min_delay_margin_s);
}
}  // namespace

std::string sample_rate_warning(const Scenario& s, const CertifiedBandwidthLimit& limit) {
  const std::optional<double>& rate = s.controller.sample_rate;
  if (!rate || !(limit.min_sample_rate_hz > *rate)) return {};
  const ControllerSpec& c = s.controller;
  std::string text = located(s, "controller.sample_rate") + "no design certified by " +
                     mode_info(c.mode).certificate_name + " at gamma = " + format_number(c.weights.gamma) +
                     ", rho_u = " + format_number(c.weights.rho_u) + " (" +
                     (designs_in_normalized_units(c) ? "normalized" : "physical") + " units) can be held at " +
                     format_number(*rate) + " Hz";
  if (c.min_delay_margin) text += " with controller.min_delay_margin = " + format_number(*c.min_delay_margin) + " s";
  text += ": it needs " +
          (std::isfinite(limit.min_sample_rate_hz) ? "at least " + short_number(limit.min_sample_rate_hz) + " Hz"
                                                   : std::string("more delay margin than any has")) +
          " (the certificate's least rate gain gives a crossover of at least " +
          short_number(limit.min_crossover_rad_s) + " rad/s and a delay margin of at most " +
          short_number(limit.max_delay_margin_s) + " s, docs/gain-design.md#the-price-of-the-certificate)";
  return text;
}

void time_design(const Scenario& s, DesignRow& row) {
  const ControllerSpec& c = s.controller;
  const LoopModel model{c.mode, s.vehicle.body, s.trim.trim, c.weights, s.plant.plant};
  const ControlGains<double> phys{row.c_sigma.value_or(0), row.c_omega.value_or(0), row.c_omega_eps.value_or(0)};
  row.limits = limits_of(s);
  const LoopTiming t = loop_timing(linear_loop(model, phys), row.limits.sample_rate_hz);
  row.timing = t;
  const CertifiedBandwidthLimit limit = price_at(s, row.weights);
  row.limit = limit;
  if (std::isfinite(limit.rate_gain)) {
    const double g = s.normalization.gain_omega();
    const bool normalized = designs_in_normalized_units(c);
    row.limit_c_omega_bar = normalized ? limit.rate_gain : limit.rate_gain / g;
    row.limit_c_omega = normalized ? limit.rate_gain * g : limit.rate_gain;
  }
  row.limit_failures.clear();
  if (!row.limits.any()) return;
  const LimitVerdict v = judge(t, row.limits);
  const std::string certified = " at gamma = " + format_number(row.weights.gamma) +
                                ", rho_u = " + format_number(row.weights.rho_u) + " (" +
                                mode_info(c.mode).certificate_name + ", " +
                                (designs_in_normalized_units(c) ? "normalized" : "physical") + " units)";
  const auto channel = [](int i) {
    return i >= 0 ? std::string(" (loop ") + control_channel_name(i) + ")" : std::string();
  };
  if (!v.stable)
    row.limit_failures.push_back(located(s, "controller") +
                                 "the design's linearized loop is not stable: no margin or limit applies to it");
  if (v.stable && !v.delay) {
    const char* key = c.min_delay_margin ? "controller.min_delay_margin" : "controller.sample_rate";
    std::string need = short_number(row.limits.required_delay_margin_s()) + " s";
    if (c.min_delay_margin && c.sample_rate)
      need +=
          " (" + format_number(*c.min_delay_margin) + " s + half a sample at " + format_number(*c.sample_rate) + " Hz)";
    else if (c.sample_rate)
      need += " (half a sample at " + format_number(*c.sample_rate) + " Hz)";
    std::string text = located(s, key) + "the design's smallest loop-at-a-time delay margin is " +
                       short_number(t.delay_margin_s) + " s" + channel(t.delay_channel) + ", below the " + need +
                       " the limits ask";
    if (std::isfinite(limit.max_delay_margin_s))
      text += "; no design certified" + certified + " has more than " + short_number(limit.max_delay_margin_s) +
              " s (max_certified_delay_margin_s)";
    else
      text += " (certified designs with more exist: design = \"max_performance\" finds one)";
    row.limit_failures.push_back(text);
  }
  if (v.stable && !v.crossover) {
    std::string text = located(s, "controller.max_crossover") + "the design's crossover is " +
                       short_number(t.crossover_rad_s) + " rad/s" + channel(t.crossover_channel) +
                       ", above controller.max_crossover = " + format_number(*c.max_crossover) + " rad/s";
    if (limit.min_crossover_rad_s > 0)
      text += "; every design certified" + certified + " crosses over at " + short_number(limit.min_crossover_rad_s) +
              " rad/s or more (min_certified_crossover_rad_s)";
    row.limit_failures.push_back(text);
  }
  if (v.stable && !v.hold) {
    std::string text = located(s, "controller.sample_rate") + "a zero-order hold at " + format_number(*c.sample_rate) +
                       " Hz does not hold the design's loop (spectral radius of its sampled linearization " +
                       short_number(t.hold_spectral_radius) + " >= 1)";
    if (limit.min_sample_rate_hz > 0)
      text += "; a design certified" + certified + " needs " + short_number(limit.min_sample_rate_hz) +
              " Hz or more (min_certified_sample_rate_hz)";
    row.limit_failures.push_back(text);
  }
}

DesignRow compute_design(const Scenario& s) {
  const ControllerSpec& c = s.controller;
  if (!has_certificate(c.mode)) {
    std::string modes;
    for (std::size_t i = 0; i < ModeId::count(); ++i)
      if (has_certificate(ModeId::at(i))) modes += (modes.empty() ? "" : ", ") + std::string(ModeId::at(i).name());
    throw ScenarioError({Diagnostic{s.where("controller.mode"), "controller.mode",
                                    "mode " + std::string(c.mode.name()) + " has no gains to design (" +
                                        describe(Status::mode_without_certificate) + "; choose " + modes + ")"}});
  }
  const Normalizationd& n = s.normalization;
  DesignProblem physical = problem_of(s, s.vehicle.body, s.trim.trim);
  DesignProblem normalized = problem_of(s, n.normalize(s.vehicle.body), n.normalize(s.trim.trim));
  const bool in_normalized = designs_in_normalized_units(c);
  const GainSet use = gains_used_by(c.mode);

  ControlGains<double> design_gains;  // in the units of `gains` (normalized for the optimizing designs)
  std::optional<DesignResult> optimized;
  std::optional<LimitedDesignResult> limited;
  std::vector<std::string> infeasible;
  if (c.design == DesignMethod::given) {
    design_gains.c_sigma = use.c_sigma ? *c.c_sigma : 0.0;
    design_gains.c_omega = use.c_omega ? *c.c_omega : 0.0;
    design_gains.c_omega_eps = use.c_omega_eps ? *c.c_omega_eps : 0.0;
  } else if (c.design == DesignMethod::bounds) {
    design_gains = bounds_design(s, in_normalized ? normalized : physical);
  } else if (designs_weights(c.design)) {
    limited = limited_design(s, normalized, infeasible);
    design_gains = limited->gains;
    physical.weights = normalized.weights = limited->weights;  // the designed γ or ρ's
  } else {
    optimized = optimized_design(s, normalized, infeasible);
    design_gains = optimized->gains_bar;
  }
  const DesignWeightsd& weights = normalized.weights;
  // Eq. (58) (and ERRATA 10 for Cωε).
  const ControlGains<double> barred = in_normalized ? design_gains : n.normalize(design_gains);
  const ControlGains<double> phys = in_normalized ? n.to_physical(design_gains) : design_gains;

  DesignRow row;
  row.mode = c.mode;
  row.design = c.design;
  row.gains = in_normalized ? GainUnits::normalized : GainUnits::physical;
  row.weights = weights;
  if (limited) row.weight_scale = limited->weight_scale;
  row.c_sigma_bar = if_used(use.c_sigma, barred.c_sigma);
  row.c_omega_bar = if_used(use.c_omega, barred.c_omega);
  row.c_omega_eps_bar = if_used(use.c_omega_eps, barred.c_omega_eps);
  row.c_eta_bar = if_used(use.c_omega_eps, attitude_gain_eta(barred, weights));  // Eq. (41)
  row.c_sigma = if_used(use.c_sigma, phys.c_sigma);
  row.c_omega = if_used(use.c_omega, phys.c_omega);
  row.c_omega_eps = if_used(use.c_omega_eps, phys.c_omega_eps);
  row.c_eta = if_used(use.c_omega_eps, attitude_gain_eta(phys, weights));

  const ControlGains<double> bounds = analytic_bounds(normalized, barred);
  row.bound_c_sigma_bar = if_used(use.c_sigma, bounds.c_sigma);
  row.bound_c_omega_bar = if_used(use.c_omega, bounds.c_omega);
  row.bound_c_omega_eps_bar = if_used(use.c_omega_eps, bounds.c_omega_eps);

  row.lambda_max = lambda_max_of(physical, phys);
  row.lambda_max_bar = lambda_max_of(normalized, barred);
  row.J = gain_energy(c.mode, barred);
  row.feasible = row.lambda_max_design_units() < 0;  // false for NaN
  if (optimized) {
    row.lambda_max_bar = optimized->lambda_max_bar;  // the same mode-class value, as certified
    row.J = optimized->J;
    row.feasible = optimized->feasible;  // λ̄max < 0 and the design's target met
    row.infeasible = std::move(infeasible);
  }
  if (limited) {
    row.lambda_max_bar = limited->lambda_max;
    row.feasible = limited->status == DesignStatus::ok;  // λ̄max < 0 and the limits met
    row.infeasible = std::move(infeasible);
  }
  if (limits_of(s).any()) time_design(s, row);
  return row;
}

CsvTable design_table(const DesignRow& r) {
  CsvTable table(design_columns());
  const DesignWeightsd& w = r.weights;
  table.add_row({std::string(r.mode.name()),
                 std::string(name_of(r.design)),
                 format_number(w.gamma),
                 format_number(w.rho_sigma),
                 format_number(w.rho_omega),
                 format_number(w.rho_eta),
                 format_number(w.rho_u),
                 format_optional(r.c_sigma_bar),
                 format_optional(r.c_omega_bar),
                 format_optional(r.c_omega_eps_bar),
                 format_optional(r.c_eta_bar),
                 format_optional(r.c_sigma),
                 format_optional(r.c_omega),
                 format_optional(r.c_omega_eps),
                 format_optional(r.c_eta),
                 format_optional(r.bound_c_sigma_bar),
                 format_optional(r.bound_c_omega_bar),
                 format_optional(r.bound_c_omega_eps_bar),
                 format_number(r.lambda_max),
                 format_number(r.lambda_max_bar),
                 format_number(r.J),
                 r.feasible ? "1" : "0",
                 r.timing ? format_number(r.timing->delay_margin_s) : std::string(),
                 r.timing ? format_number(r.timing->crossover_rad_s) : std::string(),
                 r.timing && r.limits.any() ? (r.limit_failures.empty() ? "1" : "0") : std::string(),
                 r.limit ? format_number(r.limit->max_delay_margin_s) : std::string(),
                 r.limit ? format_number(r.limit->min_crossover_rad_s) : std::string(),
                 r.limit ? format_number(r.limit->min_sample_rate_hz) : std::string(),
                 format_optional(r.limit_c_omega_bar),
                 format_optional(r.limit_c_omega),
                 format_optional(r.weight_scale),
                 r.gains == GainUnits::normalized ? "normalized" : "physical"});
  return table;
}

std::string design_warning(const DesignRow& r) {
  if (!r.infeasible.empty()) {
    std::vector<std::string> lines = r.infeasible;
    lines.insert(lines.end(), r.limit_failures.begin(), r.limit_failures.end());
    throw Error(ExitCode::design_infeasible, lines);
  }
  if (!r.limit_failures.empty() && r.design != DesignMethod::given)
    throw Error(ExitCode::design_infeasible, r.limit_failures);
  std::string out;
  if (!r.feasible) {
    const bool in_normalized = r.gains == GainUnits::normalized;
    out = std::string("the certificate is not negative definite: ") +
          (in_normalized ? "lambda_max_bar = " : "lambda_max = ") + format_number(r.lambda_max_design_units()) +
          " >= 0 (" + mode_info(r.mode).certificate_name + ", " + (in_normalized ? "normalized" : "physical") +
          " units), so these gains do not guarantee the L2-gain bound gamma (feasible = 0)";
  }
  for (const std::string& line : r.limit_failures) out += (out.empty() ? "" : "\nwarning: ") + line;
  return out;
}

}  // namespace nlhinf::cli
