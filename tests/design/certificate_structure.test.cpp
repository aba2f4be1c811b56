// The certificate groups of every mode with a certificate (its certificate_groups(), read by the
// designs through certificate_groups(problem, p) in decision coordinates): λmax of each certificate
// as the largest of smooth groups, with analytic gradients — checked against the mode classes' own
// certificate() and central differences.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlhinf/design/certificate_structure.hpp>
#include <nlhinf/detail/symmetric.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;

namespace {

std::vector<DesignProblem> all_problems() {
  return {f16_mode1(), f16_mode2(), lynx_mode1(), lynx_mode2(), lynx_hover(), lynx_hover(hover_velocity_only()),
          // Σ0 = 0: the groups change shape (M = diag(a I3, M22); A's σ block decouples).
          problem(velocity_body_rate(), f16_body(), trim_of(0, 0, 0, 0.1, -0.2, 0.05), 500),
          problem(velocity_attitude(), f16_body(), trim_of(0, 0, 0, 0, 0, 0), 500),
          // other weights
          problem(velocity_body_rate(), f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500,
                  DesignWeightsd{3.0, 0.5, 2.0, 1.5, 0.7})};
}

/// Deterministic gains spread log-uniformly over 1e-2 … 1e2.
std::vector<nlhinf::DecisionVector> gain_samples() {
  std::vector<nlhinf::DecisionVector> out;
  nlhinf::detail::SplitMix64 rng(7);
  for (int i = 0; i < 40; ++i) {
    nlhinf::DecisionVector d;
    for (double& g : d.p) g = std::pow(10.0, 2.0 * rng.symmetric_unit());
    out.push_back(d);
  }
  return out;
}

/// The eigenvalues of the mode class's own certificate matrix (Eq. 28, Eq. 42, A11 of Eq. 42), for
/// whichever registered mode the problem names.
Eigen::VectorXd certificate_spectrum(const DesignProblem& p, const ControlGains<double>& g) {
  return nlhinf::visit_mode(p.mode, [&](auto tag) -> Eigen::VectorXd {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (nlhinf::ModeProperties<M>::has_certificate) {
      const M m = M::create(p.body, p.trim, p.weights, g).value();
      return nlhinf::detail::symmetric_eigenvalues(m.certificate_matrix());
    } else {
      return {};
    }
  });
}

}  // namespace

TEST_CASE(
    "lambda_max of every certificate (Eqs. 28, 42) is the largest structural group, and each group is an eigenvalue") {
  for (const DesignProblem& p : all_problems()) {
    for (const auto& d : gain_samples()) {
      const ControlGains<double> g = nlhinf::gains_of(p.mode, d.p);
      const nlhinf::DecisionGroups groups = nlhinf::certificate_groups(p, d.p);
      const double reference = nlhinf::certificate_lambda_max(p, g);
      const Eigen::VectorXd eig = certificate_spectrum(p, g);
      const double scale = std::max(1.0, eig.cwiseAbs().maxCoeff());
      INFO("mode " << p.mode.name() << ", gains " << d.p[0] << ", " << d.p[1] << ", " << d.p[2]);
      // Tolerance: both are Jacobi results (or closed forms) accurate to a few ε‖M‖.
      CHECK(std::abs(groups.lambda_max() - reference) <= 1e-13 * scale);
      for (int i = 0; i < groups.count; ++i) {
        const double distance = (eig.array() - groups.value[i]).abs().minCoeff();
        CHECK(distance <= 1e-12 * scale);
      }
    }
  }
}

TEST_CASE(
    "Analytic gradients of the groups (Hellmann-Feynman for mode 1, closed forms otherwise) match central "
    "differences") {
  for (const DesignProblem& p : all_problems()) {
    const int n = nlhinf::decision_size(p.mode);
    for (const auto& d : gain_samples()) {
      const nlhinf::DecisionGroups g = nlhinf::certificate_groups(p, d.p);
      for (int j = 0; j < n; ++j) {
        // Step h = 1e-6 × the gain: the central difference's error O(h²·λ''') ≈ 1e-12 relative,
        // rounding ε|λ|/h ≈ 1e-10 relative; 1e-6 relative to the gradient's scale covers both.
        const double h = 1e-6 * d.p[j];
        nlhinf::DecisionVector plus = d, minus = d;
        plus.p[j] += h;
        minus.p[j] -= h;
        const nlhinf::DecisionGroups gp = nlhinf::certificate_groups(p, plus.p);
        const nlhinf::DecisionGroups gm = nlhinf::certificate_groups(p, minus.p);
        for (int i = 0; i < g.count; ++i) {
          if (!g.simple[i]) continue;  // a multiple eigenvalue has no derivative
          const double fd = (gp.value[i] - gm.value[i]) / (2 * h);
          const double scale = std::max({1.0, std::abs(g.gradient[i][j]), std::abs(g.value[i]) / d.p[j]});
          INFO("mode " << p.mode.name() << " group " << i << " d/dp" << j << " at " << d.p[0] << ", " << d.p[1] << ", "
                       << d.p[2]);
          CHECK(std::abs(fd - g.gradient[i][j]) <= 1e-6 * scale);
        }
      }
    }
  }
}

TEST_CASE(
    "Mode 1 groups: [Sigma0; 0] carries the eigenvalue a = rho_sigma/4 - k C_sigma^2 exactly (S(Sigma0)^T Sigma0 = "
    "0)") {
  const DesignProblem p = f16_mode1();
  const double gains[2] = {1.3, 2.7};
  const auto m =
      nlhinf::VelocityBodyRateModed::create(p.body, p.trim, p.weights, ControlGains<double>{1.3, 2.7, 0}).value();
  nlhinf::Vector6<double> v = nlhinf::Vector6<double>::Zero();
  v.head<3>() = p.trim.velocity.normalized();
  const double a = nlhinf::certificate_groups(p, gains).value[0];
  CHECK((m.certificate_matrix() * v - a * v).norm() <= 1e-15 * m.certificate_matrix().norm());
  CHECK(a == Approx(0.25 - 0.375 * 1.3 * 1.3).epsilon(1e-15));
}

TEST_CASE(
    "certificate_groups(problem, p) is each registered mode's own certificate_groups() in decision coordinates, for "
    "every mode with a certificate") {
  const std::vector<DesignProblem> problems = all_problems();
  for (std::size_t id = 0; id < ModeId::count(); ++id) {
    const ModeId mode = ModeId::at(id);
    INFO("mode " << mode.name());
    if (!nlhinf::has_certificate(mode)) continue;
    const auto covered =
        std::count_if(problems.begin(), problems.end(), [&](const DesignProblem& p) { return p.mode == mode; });
    CHECK(covered > 0);  // the tests above see every mode the designs apply to
  }
  for (const DesignProblem& p : problems) {
    const nlhinf::GainSet used = nlhinf::gains_used_by(p.mode);
    for (const auto& d : gain_samples()) {
      const nlhinf::DecisionGroups groups = nlhinf::certificate_groups(p, d.p);
      const nlhinf::CertificateGroups<double> own = nlhinf::visit_mode(p.mode, [&](auto tag) {
        using M = typename decltype(tag)::template type<double>;
        if constexpr (nlhinf::ModeProperties<M>::has_certificate) {
          return M::create(p.body, p.trim, p.weights, nlhinf::gains_of(p.mode, d.p)).value().certificate_groups();
        } else {
          return nlhinf::CertificateGroups<double>{};
        }
      });
      INFO("mode " << p.mode.name() << ", gains " << d.p[0] << ", " << d.p[1] << ", " << d.p[2]);
      REQUIRE(groups.count == own.count);
      for (int i = 0; i < own.count; ++i) {
        CHECK(groups.value[i] == own.value[i]);
        CHECK(groups.simple[i] == own.simple[i]);
        for (int j = 0, k = 0; j < 3; ++j) {
          if (used.uses(j)) {
            CHECK(groups.gradient[i][k++] == own.gradient[i][j]);
          } else {
            CHECK(own.gradient[i][j] == 0);  // a gain the law does not read moves no eigenvalue
          }
        }
      }
    }
  }
}
