#pragma once
/// @file
/// The gain-design problem of Sec. VII.D: which mode, the (normalized) vehicle and trim, the
/// weights, and the decision variables each mode's design searches over.
///
/// Units: the paper's J, β and λmax are those of the normalized problem of Sec. VII.B (m̄ = 1,
/// Ī_M = I_M/‖I_M‖, Σ̄0 = Σ0/U0, Ω̄0 = Ω0 r_g/U0), and the stopping rules of nlhinf::design are
/// chosen for its O(1) magnitudes. normalized_design_problem() builds it from physical data;
/// Normalization::to_physical (Eq. 58) maps the designed barred gains back. A problem in
/// physical units is a problem too (design_bounds and certify work in either).
///
/// Any registered mode with a certificate (ModeProperties::has_certificate) can be designed; its
/// decision vector is the gains of its GainSet, in the order Cσ, Cω, Cωε.

#include <cmath>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// The gains a mode feeds back (ModeProperties::gains).
[[nodiscard]] inline GainSet gains_used_by(ModeId mode) noexcept { return mode_info(mode).gains; }

/// Whether a mode has a certificate, analytic bounds and certificate groups: what a design needs.
[[nodiscard]] inline bool has_certificate(ModeId mode) noexcept { return mode_info(mode).has_certificate; }

/// Number of decision variables: the gains the mode uses (Cη is tied to them by Eq. 41).
[[nodiscard]] inline int decision_size(ModeId mode) noexcept { return gains_used_by(mode).count(); }

/// Decision vector p: the used gains in the order Cσ, Cω, Cωε (decision_size(mode) entries).
struct DecisionVector {
  double p[3] = {0, 0, 0};
};

/// The gains of a decision vector; the gains a mode does not use are 0.
[[nodiscard]] inline ControlGains<double> gains_of(ModeId mode, const double* p) noexcept {
  const GainSet used = gains_used_by(mode);
  double g[3] = {0, 0, 0};
  for (int i = 0, k = 0; i < 3; ++i)
    if (used.uses(i)) g[i] = p[k++];
  return ControlGains<double>{g[0], g[1], g[2]};
}

/// The decision vector of a set of gains (the entries the mode uses).
[[nodiscard]] inline DecisionVector decision_of(ModeId mode, const ControlGains<double>& g) noexcept {
  const GainSet used = gains_used_by(mode);
  DecisionVector d;
  for (int i = 0, k = 0; i < 3; ++i)
    if (used.uses(i)) d.p[k++] = g[i];
  return d;
}

/// The paper's performance index J = sqrt(C̄σ² + C̄ω² [+ C̄ωε²]) (Sec. VII.D): the Euclidean norm of
/// the gains the mode uses. For hover it spans both loops, J = ‖(C̄σ, C̄ω, C̄ωε)‖.
[[nodiscard]] inline double gain_energy(ModeId mode, const ControlGains<double>& g) noexcept {
  const DecisionVector d = decision_of(mode, g);
  double sum = 0;
  for (int i = 0; i < decision_size(mode); ++i) sum += d.p[i] * d.p[i];
  return std::sqrt(sum);
}

/// The rule a bounds margin obeys (design_bounds): finite and > 1 (the bounds are strict inequalities).
[[nodiscard]] inline bool is_valid_margin(double margin) noexcept { return margin > 1 && std::isfinite(margin); }

/// The rule a max_convergence energy E obeys (design_max_convergence): finite and > 0.
[[nodiscard]] inline bool is_valid_energy(double energy) noexcept { return energy > 0 && std::isfinite(energy); }

/// A gain-design problem: the mode, the vehicle and trim (normalized for the paper's units, see
/// the file comment) and the weights γ, ρσ, ρω, ρη, ρu.
struct DesignProblem {
  ModeId mode = ModeId::of<VelocityBodyRateMode>();
  MassPropertiesd body;  ///< m̄ = 1, Ī_M for the paper's units
  Trim<double> trim;     ///< Σ̄0, Ω̄0
  DesignWeightsd weights;
};

/// What the mode's create() checks of everything but the gains (validate_mode_inputs: γ > ρu and
/// the other weights, a finite trim and the trim of its Sec. III), and that the mode has a
/// certificate to design (mode_without_certificate otherwise).
[[nodiscard]] inline Status validate(const DesignProblem& problem) noexcept {
  return visit_mode(problem.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (!ModeProperties<M>::has_certificate) {
      return Status::mode_without_certificate;
    } else {
      return validate_mode_inputs<M>(problem.trim, problem.weights,
                                     ControlGains<double>{1.0, 1.0, 1.0});  // gains are the design's output
    }
  });
}

/// The normalized problem of Sec. VII.B from physical data: Normalization::create(body, trim,
/// reference_speed), then the normalized vehicle and trim. Fails as Normalization::create does
/// or as validate(DesignProblem) does.
[[nodiscard]] inline Result<DesignProblem> normalized_design_problem(ModeId mode, const MassPropertiesd& body,
                                                                     const Trim<double>& trim,
                                                                     const DesignWeightsd& weights,
                                                                     double reference_speed) noexcept {
  const Result<Normalizationd> n = Normalizationd::create(body, trim, reference_speed);
  if (!n.ok()) return n.status();
  const DesignProblem problem{mode, n.value().normalize(body), n.value().normalize(trim), weights};
  if (const Status s = validate(problem); s != Status::ok) return s;
  return problem;
}

}  // namespace nlhinf
