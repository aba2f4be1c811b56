#pragma once
/// @file
/// The gain-design problem of Sec. VII.D: which mode, the (normalized) vehicle and trim, the
/// weights, and the decision variables each mode's design searches over.
///
/// Units: the paper's J, β and λmax are those of the normalized problem of Sec. VII.B (m̄ = 1,
/// Ī_M = I_M/‖I_M‖, Σ̄0 = Σ0/U0, Ω̄0 = Ω0 r_g/U0), and the stopping rules of nlhinf::design are
/// chosen for its O(1) magnitudes. normalized_design_problem() builds it from physical data;
/// Normalization::to_physical (Eq. 58) maps the designed barred gains back.

#include <cmath>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// The flight modes whose gains can be designed, with their certificates:
/// velocity_body_rate M of Eq. (28); velocity_attitude A of Eq. (42); hover Eq. (42) with Σ0 = 0
/// (both loops, HoverMode); hover_velocity_only the velocity loop of Sec. VI.B alone (A11).
enum class DesignMode { velocity_body_rate, velocity_attitude, hover, hover_velocity_only };

/// The scenario-file spelling of a mode ("velocity_body_rate", ...).
[[nodiscard]] constexpr const char* name_of(DesignMode mode) noexcept {
  switch (mode) {
    case DesignMode::velocity_body_rate: return "velocity_body_rate";
    case DesignMode::velocity_attitude: return "velocity_attitude";
    case DesignMode::hover: return "hover";
    case DesignMode::hover_velocity_only: return "hover_velocity_only";
  }
  return "unknown";
}

/// Number of decision variables: (C̄σ, C̄ω) for velocity_body_rate; (C̄σ, C̄ω, C̄ωε) for the attitude
/// and hover modes, Cη being tied to them by Eq. (41); C̄σ alone for hover_velocity_only.
[[nodiscard]] constexpr int decision_size(DesignMode mode) noexcept {
  switch (mode) {
    case DesignMode::velocity_body_rate: return 2;
    case DesignMode::velocity_attitude:
    case DesignMode::hover: return 3;
    case DesignMode::hover_velocity_only: return 1;
  }
  return 0;
}

/// Decision vector p = (Cσ, Cω, Cωε) truncated to decision_size(mode) entries.
struct DecisionVector {
  double p[3] = {0, 0, 0};
};

/// The gains of a decision vector; the gains a mode does not use are 0.
[[nodiscard]] inline ControlGains<double> gains_of(DesignMode mode, const double* p) noexcept {
  ControlGains<double> g{p[0], 0.0, 0.0};
  if (decision_size(mode) >= 2) g.c_omega = p[1];
  if (decision_size(mode) >= 3) g.c_omega_eps = p[2];
  return g;
}

/// The decision vector of a set of gains (the entries the mode uses).
[[nodiscard]] inline DecisionVector decision_of(DesignMode mode, const ControlGains<double>& g) noexcept {
  DecisionVector d;
  d.p[0] = g.c_sigma;
  if (decision_size(mode) >= 2) d.p[1] = g.c_omega;
  if (decision_size(mode) >= 3) d.p[2] = g.c_omega_eps;
  return d;
}

/// The paper's performance index J = sqrt(C̄σ² + C̄ω² [+ C̄ωε²]) (Sec. VII.D): the Euclidean norm of
/// the gains the mode uses. For hover it spans both loops, J = ‖(C̄σ, C̄ω, C̄ωε)‖.
[[nodiscard]] inline double gain_energy(DesignMode mode, const ControlGains<double>& g) noexcept {
  const DecisionVector d = decision_of(mode, g);
  double sum = 0;
  for (int i = 0; i < decision_size(mode); ++i) sum += d.p[i] * d.p[i];
  return std::sqrt(sum);
}

/// A gain-design problem: the mode, the vehicle and trim (normalized for the paper's units, see
/// the file comment) and the weights γ, ρσ, ρω, ρη, ρu.
struct DesignProblem {
  DesignMode mode = DesignMode::velocity_body_rate;
  MassPropertiesd body;  ///< m̄ = 1, Ī_M for the paper's units
  Trim<double> trim;     ///< Σ̄0, Ω̄0
  DesignWeightsd weights;
};

/// Checks what the mode classes check: γ > ρu > 0 and the other weights (validate(weights)), a
/// finite trim, Ω0 = 0 for velocity_attitude (Sec. III.B), Σ0 = Ω0 = 0 for the hover modes (Sec. III.C).
[[nodiscard]] inline Status validate(const DesignProblem& problem) noexcept {
  const Status w = validate(problem.weights);
  if (w != Status::ok) return w;
  if (!problem.trim.finite()) return Status::non_finite_input;
  switch (problem.mode) {
    case DesignMode::velocity_body_rate: break;
    case DesignMode::velocity_attitude:
      if (!problem.trim.body_rate.isZero(0.0)) return Status::trim_body_rate_not_zero;
      break;
    case DesignMode::hover:
    case DesignMode::hover_velocity_only:
      if (!problem.trim.velocity.isZero(0.0) || !problem.trim.body_rate.isZero(0.0)) return Status::trim_not_hover;
      break;
  }
  return Status::ok;
}

/// The normalized problem of Sec. VII.B from physical data: Normalization::create(body,
/// reference_speed), then the normalized vehicle and trim. Fails as Normalization::create does
/// (non-positive or non-finite reference speed) or as validate(DesignProblem) does.
[[nodiscard]] inline Result<DesignProblem> normalized_design_problem(DesignMode mode, const MassPropertiesd& body,
                                                                     const Trim<double>& trim,
                                                                     const DesignWeightsd& weights,
                                                                     double reference_speed) noexcept {
  Result<DesignProblem> r;
  const Result<Normalizationd> n = Normalizationd::create(body, reference_speed);
  if (!n.ok()) {
    r.status = n.status;
    return r;
  }
  if (!trim.finite()) {
    r.status = Status::non_finite_input;
    return r;
  }
  r.value = DesignProblem{mode, n.value.normalize(body), n.value.normalize(trim), weights};
  r.status = validate(r.value);
  return r;
}

}  // namespace nlhinf
