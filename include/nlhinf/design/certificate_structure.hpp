#pragma once
/// @file
/// λmax of a mode's certificate as the maximum of a few smooth pieces ("groups"), with their
/// gradients in the design's decision variables: what makes a gradient-based design well posed.
/// Each mode derives its groups from the structure of its certificate (Mode::certificate_groups(),
/// e.g. VelocityBodyRateMode's [Σ̂0; 0] eigenvector, VelocityAttitudeMode's closed-form
/// eigenvalues); here they are expressed in the decision vector (the gains of its GainSet).
/// Each group's value is an eigenvalue of the certificate and the largest is λmax; tests check
/// both against the modes' own certificate().

#include <limits>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/design/problem.hpp"

namespace nlhinf {

/// The groups of one decision vector: values and ∂value[i]/∂p[j] in the decision variables.
using DecisionGroups = CertificateGroups<double>;

/// The groups of the problem's certificate at the decision vector p (decision_size(mode) entries,
/// each > 0). NaN values when the mode has no certificate or its create() refuses the problem.
[[nodiscard]] inline DecisionGroups certificate_groups(const DesignProblem& problem, const double* p) noexcept {
  return visit_mode(problem.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    DecisionGroups out;
    if constexpr (ModeProperties<M>::has_certificate) {
      const auto m = M::create(problem.body, problem.trim, problem.weights, gains_of(problem.mode, p));
      if (m.ok()) {
        const CertificateGroups<double> g = m.value().certificate_groups();
        constexpr GainSet used = ModeProperties<M>::gains;
        for (int i = 0; i < g.count; ++i) {
          double d[3] = {0, 0, 0};
          for (int j = 0, k = 0; j < 3; ++j)
            if (used.uses(j)) d[k++] = g.gradient[i][j];
          out.add(g.value[i], d[0], d[1], d[2], g.simple[i]);
        }
        return out;
      }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.add(nan, nan, nan, nan);
    return out;
  });
}

}  // namespace nlhinf
