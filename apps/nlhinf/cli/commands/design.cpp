#include "cli/commands/design.hpp"

#include <cmath>
#include <cstdio>

#include <nlhinf/control/hover.hpp>
#include <nlhinf/control/velocity_attitude.hpp>
#include <nlhinf/control/velocity_body_rate.hpp>
#include <nlhinf/core/normalization.hpp>
#include <nlhinf/design.hpp>

#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

/// The vehicle and trim of one unit system (physical, or normalized by Sec. VII.B).
struct Problem {
  MassPropertiesd body;
  Trim<double> trim;
};

template <class T>
const T& checked(const Result<T>& r) {
  // The scenario was validated, so the core only refuses what validation missed: a bug.
  if (!r.ok())
    throw Error(ExitCode::failure, std::string("internal error: the core refused the design: ") + describe(r.status));
  return r.value;
}

/// λmax of the mode's certificate matrix.
double certificate_lambda_max(Mode mode, const Problem& p, const DesignWeightsd& w, const ControlGains<double>& g) {
  switch (mode) {
    case Mode::velocity_body_rate:  // M of Eq. (28)
      return checked(VelocityBodyRateModed::create(p.body, p.trim, w, g)).certificate().lambda_max;
    case Mode::velocity_attitude:  // A of Eq. (42)
      return checked(VelocityAttitudeModed::create(p.body, p.trim, w, g)).certificate().lambda_max;
    case Mode::hover:  // Eq. (42) with Σ0 = 0: both hover loops (9×9)
      return checked(HoverModed::create(p.body, w, g)).certificate().lambda_max;
    case Mode::hover_velocity_only:  // the velocity loop alone (3×3, A11 of Eq. 42)
      return checked(HoverVelocityLoop<double>::create(p.body, w, g)).certificate().lambda_max;
    case Mode::open_loop: break;
  }
  throw Error(ExitCode::failure, "internal error: no certificate for mode open_loop");
}

/// The analytic bounds of the mode in problem p; Cω's at the given Cσ and Cωε.
struct Bounds {
  std::optional<double> c_sigma, c_omega, c_omega_eps;
};

Bounds analytic_bounds(Mode mode, const Problem& p, const DesignWeightsd& w, double c_sigma, double c_omega_eps) {
  Bounds b;
  switch (mode) {
    case Mode::velocity_body_rate:  // Eq. (30)
      b.c_sigma = VelocityBodyRateModed::c_sigma_bound(p.body, w);
      b.c_omega = VelocityBodyRateModed::c_omega_bound(p.body, p.trim, w, c_sigma);
      break;
    case Mode::velocity_attitude:  // Eq. (43)
      b.c_sigma = VelocityAttitudeModed::c_sigma_bound(p.body, w);
      b.c_omega_eps = VelocityAttitudeModed::c_omega_eps_bound(w);
      b.c_omega = VelocityAttitudeModed::c_omega_bound(p.body, p.trim, w, c_sigma, c_omega_eps);
      break;
    case Mode::hover:  // Eq. (53) and Eq. (49) corrected (ERRATA 4)
      b.c_sigma = HoverVelocityLoop<double>::c_sigma_bound(p.body, w);
      b.c_omega_eps = HoverAttitudeLoop<double>::c_omega_eps_bound(w);
      b.c_omega = HoverAttitudeLoop<double>::c_omega_bound(p.body, w, c_omega_eps);
      break;
    case Mode::hover_velocity_only:  // Eq. (53)
      b.c_sigma = HoverVelocityLoop<double>::c_sigma_bound(p.body, w);
      break;
    case Mode::open_loop: break;
  }
  return b;
}

/// margin × bound, or exit 4 when the bound leaves no positive finite gain.
double scaled_bound(const std::optional<double>& bound, double margin, const char* gain, const Scenario& s) {
  const double value = margin * *bound;
  if (!std::isfinite(value) || !(value > 0))
    throw Error(ExitCode::design_infeasible, s.where("controller.design").str() + ": controller.design: no " + gain +
                                                 " satisfies its analytic bound (bound = " + format_number(*bound) +
                                                 ")");
  return value;
}

/// design = "bounds": Cσ first, then Cωε, then Cω at those values.
ControlGains<double> bounds_design(const Scenario& s, const Problem& p) {
  const Mode mode = s.controller.mode;
  const DesignWeightsd& w = s.controller.weights;
  const double margin = *s.controller.margin;
  const GainUse use = gains_used_by(mode);
  ControlGains<double> g;
  const Bounds first = analytic_bounds(mode, p, w, 0, 0);
  g.c_sigma = scaled_bound(first.c_sigma, margin, "C_sigma", s);
  if (use.c_omega_eps) g.c_omega_eps = scaled_bound(first.c_omega_eps, margin, "C_omega_eps", s);
  if (use.c_omega) {
    const Bounds at = analytic_bounds(mode, p, w, g.c_sigma, g.c_omega_eps);
    g.c_omega = scaled_bound(at.c_omega, margin, "C_omega", s);
  }
  return g;
}

std::optional<double> if_used(bool used, double x) { return used ? std::optional<double>(x) : std::nullopt; }

const char* certificate_equation(Mode mode) {
  switch (mode) {
    case Mode::velocity_body_rate: return "M of Eq. (28)";
    case Mode::velocity_attitude: return "A of Eq. (42)";
    case Mode::hover: return "A of Eq. (42) with Sigma0 = 0";
    case Mode::hover_velocity_only: return "A11 of Eq. (42)";
    case Mode::open_loop: break;
  }
  return "the certificate";
}

DesignMode design_mode_of(Mode mode) {
  switch (mode) {
    case Mode::velocity_body_rate: return DesignMode::velocity_body_rate;
    case Mode::velocity_attitude: return DesignMode::velocity_attitude;
    case Mode::hover: return DesignMode::hover;
    case Mode::hover_velocity_only: return DesignMode::hover_velocity_only;
    case Mode::open_loop: break;
  }
  throw Error(ExitCode::failure, "internal error: mode open_loop has no design problem");
}

/// Six significant digits, for messages (the CSV has the exact values).
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

const char* const kGainNames[3] = {"c_sigma_bar", "c_omega_bar", "c_omega_eps_bar"};

/// "FILE:LINE:COL: KEY: " — or "--set KEY: " for a value from the command line (as the loader
/// writes its diagnostics).
std::string located(const Scenario& s, const std::string& key) {
  const Location at = s.where(key);
  if (at.line == 0 && at.file == "--set " + key) return at.str() + ": ";
  return at.str() + ": " + key + ": ";
}

/// "c_sigma_bar = 1.2, c_omega_bar = 3.4" for the gains the mode uses.
std::string gains_text(DesignMode mode, const ControlGains<double>& g) {
  const DecisionVector d = decision_of(mode, g);
  std::string out;
  for (int i = 0; i < decision_size(mode); ++i) {
    if (i > 0) out += ", ";
    out += std::string(kGainNames[i]) + " = " + short_number(d.p[i]);
  }
  return out;
}

/// design = "min_energy" / "max_convergence": nlhinf::design in the normalized problem. Fills
/// `infeasible` with the exit-4 message when the request cannot be met.
DesignResult optimized_design(const Scenario& s, const Problem& normalized, std::vector<std::string>& infeasible) {
  const ControllerSpec& c = s.controller;
  const DesignProblem problem{design_mode_of(c.mode), normalized.body, normalized.trim, c.weights};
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
  const std::string equation = certificate_equation(c.mode);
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
      if (r.at_floor[i]) floor += (floor.empty() ? "" : ", ") + std::string(kGainNames[i]);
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

}  // namespace

const std::vector<std::string>& design_columns() {
  static const std::vector<std::string> columns{
      "mode",       "design",         "gamma",       "rho_sigma",         "rho_omega",         "rho_eta",
      "rho_u",      "c_sigma_bar",    "c_omega_bar", "c_omega_eps_bar",   "c_eta_bar",         "c_sigma",
      "c_omega",    "c_omega_eps",    "c_eta",       "bound_c_sigma_bar", "bound_c_omega_bar", "bound_c_omega_eps_bar",
      "lambda_max", "lambda_max_bar", "J",           "feasible"};
  return columns;
}

DesignRow compute_design(const Scenario& s) {
  const ControllerSpec& c = s.controller;
  if (c.mode == Mode::open_loop)
    throw ScenarioError({Diagnostic{s.where("controller.mode"), "controller.mode",
                                    "mode open_loop has no gains to design (choose velocity_body_rate, "
                                    "velocity_attitude, hover or hover_velocity_only)"}});
  const Normalizationd& n = s.normalization;
  const Problem physical{s.vehicle.body, s.trim.trim};
  const Problem normalized{n.normalize(s.vehicle.body), n.normalize(s.trim.trim)};  // m̄ = 1, Ī_M, Σ̄0, Ω̄0
  const bool optimizing = c.design == DesignMethod::min_energy || c.design == DesignMethod::max_convergence;
  const bool in_normalized = c.gains == GainUnits::normalized || optimizing;  // optimizing designs are normalized
  const GainUse use = gains_used_by(c.mode);

  ControlGains<double> design_gains;  // in the units of `gains` (normalized for the optimizing designs)
  std::optional<DesignResult> optimized;
  std::vector<std::string> infeasible;
  if (c.design == DesignMethod::given) {
    design_gains.c_sigma = use.c_sigma ? *c.c_sigma : 0.0;
    design_gains.c_omega = use.c_omega ? *c.c_omega : 0.0;
    design_gains.c_omega_eps = use.c_omega_eps ? *c.c_omega_eps : 0.0;
  } else if (c.design == DesignMethod::bounds) {
    design_gains = bounds_design(s, in_normalized ? normalized : physical);
  } else {
    optimized = optimized_design(s, normalized, infeasible);
    design_gains = optimized->gains_bar;
  }
  // Eq. (58) (and ERRATA 10 for Cωε).
  const ControlGains<double> barred = in_normalized ? design_gains : n.normalize(design_gains);
  const ControlGains<double> phys = in_normalized ? n.to_physical(design_gains) : design_gains;

  DesignRow row;
  row.mode = c.mode;
  row.design = c.design;
  row.gains = in_normalized ? GainUnits::normalized : GainUnits::physical;
  row.weights = c.weights;
  row.c_sigma_bar = if_used(use.c_sigma, barred.c_sigma);
  row.c_omega_bar = if_used(use.c_omega, barred.c_omega);
  row.c_omega_eps_bar = if_used(use.c_omega_eps, barred.c_omega_eps);
  row.c_eta_bar = if_used(use.c_omega_eps, attitude_gain_eta(barred, c.weights));  // Eq. (41)
  row.c_sigma = if_used(use.c_sigma, phys.c_sigma);
  row.c_omega = if_used(use.c_omega, phys.c_omega);
  row.c_omega_eps = if_used(use.c_omega_eps, phys.c_omega_eps);
  row.c_eta = if_used(use.c_omega_eps, attitude_gain_eta(phys, c.weights));

  const Bounds bounds = analytic_bounds(c.mode, normalized, c.weights, barred.c_sigma, barred.c_omega_eps);
  row.bound_c_sigma_bar = bounds.c_sigma;
  row.bound_c_omega_bar = bounds.c_omega;
  row.bound_c_omega_eps_bar = bounds.c_omega_eps;

  row.lambda_max = certificate_lambda_max(c.mode, physical, c.weights, phys);
  row.lambda_max_bar = certificate_lambda_max(c.mode, normalized, c.weights, barred);
  double sum = 0;
  if (use.c_sigma) sum += barred.c_sigma * barred.c_sigma;
  if (use.c_omega) sum += barred.c_omega * barred.c_omega;
  if (use.c_omega_eps) sum += barred.c_omega_eps * barred.c_omega_eps;
  row.J = std::sqrt(sum);
  row.feasible = row.lambda_max_design_units() < 0;  // false for NaN
  if (optimized) {
    row.lambda_max_bar = optimized->lambda_max_bar;  // the same mode-class value, as certified
    row.J = optimized->J;
    row.feasible = optimized->feasible;  // λ̄max < 0 and the design's target met
    row.infeasible = std::move(infeasible);
  }
  return row;
}

CsvTable design_table(const DesignRow& r) {
  CsvTable table(design_columns());
  const DesignWeightsd& w = r.weights;
  table.add_row({std::string(name_of(r.mode)),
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
                 r.feasible ? "1" : "0"});
  return table;
}

std::string design_warning(const DesignRow& r) {
  if (!r.infeasible.empty()) throw Error(ExitCode::design_infeasible, r.infeasible);
  if (r.feasible) return {};
  const bool in_normalized = r.gains == GainUnits::normalized;
  return std::string("the certificate is not negative definite: ") +
         (in_normalized ? "lambda_max_bar = " : "lambda_max = ") + format_number(r.lambda_max_design_units()) +
         " >= 0 (" + certificate_equation(r.mode) + ", " + (in_normalized ? "normalized" : "physical") +
         " units), so these gains do not guarantee the L2-gain bound gamma (feasible = 0)";
}

}  // namespace nlhinf::cli
