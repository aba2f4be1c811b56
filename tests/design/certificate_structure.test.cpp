// design/certificate_structure.hpp: λmax of each certificate as the largest of smooth groups, with
// analytic gradients — checked against the mode classes' own certificate() and finite differences.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <nlhinf/design/certificate_structure.hpp>
#include <nlhinf/detail/symmetric.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;

namespace {

std::vector<DesignProblem> all_problems() {
  return {f16_mode1(), f16_mode2(), lynx_mode1(), lynx_mode2(), lynx_hover(),
          lynx_hover(DesignMode::hover_velocity_only),
          // Σ0 = 0: the groups change shape (M = diag(a I3, M22); A's σ block decouples).
          problem(DesignMode::velocity_body_rate, f16_body(), trim_of(0, 0, 0, 0.1, -0.2, 0.05), 500),
          problem(DesignMode::velocity_attitude, f16_body(), trim_of(0, 0, 0, 0, 0, 0), 500),
          // other weights
          problem(DesignMode::velocity_body_rate, f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500,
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

template <class Mode>
Eigen::VectorXd spectrum(const Mode& m) {
  return nlhinf::detail::symmetric_eigenvalues(m.certificate_matrix());
}

Eigen::VectorXd certificate_spectrum(const DesignProblem& p, const ControlGains<double>& g) {
  switch (p.mode) {
    case DesignMode::velocity_body_rate:
      return spectrum(nlhinf::VelocityBodyRateModed::create(p.body, p.trim, p.weights, g).value);
    case DesignMode::velocity_attitude:
      return spectrum(nlhinf::VelocityAttitudeModed::create(p.body, p.trim, p.weights, g).value);
    case DesignMode::hover: return spectrum(nlhinf::HoverModed::create(p.body, p.weights, g).value);
    case DesignMode::hover_velocity_only:
      return spectrum(nlhinf::HoverVelocityLoopd::create(p.body, p.weights, g).value);
  }
  return {};
}

}  // namespace

TEST_CASE(
    "lambda_max of every certificate (Eqs. 28, 42) is the largest structural group, and each group is an eigenvalue") {
  for (const DesignProblem& p : all_problems()) {
    for (const auto& d : gain_samples()) {
      const ControlGains<double> g = nlhinf::gains_of(p.mode, d.p);
      const nlhinf::CertificateGroups groups = nlhinf::certificate_groups(p, d.p);
      const double reference = nlhinf::certificate_lambda_max(p, g);
      const Eigen::VectorXd eig = certificate_spectrum(p, g);
      const double scale = std::max(1.0, eig.cwiseAbs().maxCoeff());
      INFO("mode " << nlhinf::name_of(p.mode) << ", gains " << d.p[0] << ", " << d.p[1] << ", " << d.p[2]);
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
      const nlhinf::CertificateGroups g = nlhinf::certificate_groups(p, d.p);
      for (int j = 0; j < n; ++j) {
        // Step h = 1e-6 × the gain: the central difference's error O(h²·λ''') ≈ 1e-12 relative,
        // rounding ε|λ|/h ≈ 1e-10 relative; 1e-6 relative to the gradient's scale covers both.
        const double h = 1e-6 * d.p[j];
        nlhinf::DecisionVector plus = d, minus = d;
        plus.p[j] += h;
        minus.p[j] -= h;
        const nlhinf::CertificateGroups gp = nlhinf::certificate_groups(p, plus.p);
        const nlhinf::CertificateGroups gm = nlhinf::certificate_groups(p, minus.p);
        for (int i = 0; i < g.count; ++i) {
          if (!g.simple[i]) continue;  // a multiple eigenvalue has no derivative
          const double fd = (gp.value[i] - gm.value[i]) / (2 * h);
          const double scale = std::max({1.0, std::abs(g.gradient[i][j]), std::abs(g.value[i]) / d.p[j]});
          INFO("mode " << nlhinf::name_of(p.mode) << " group " << i << " d/dp" << j << " at " << d.p[0] << ", "
                       << d.p[1] << ", " << d.p[2]);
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
      nlhinf::VelocityBodyRateModed::create(p.body, p.trim, p.weights, ControlGains<double>{1.3, 2.7, 0}).value;
  nlhinf::Vector6<double> v = nlhinf::Vector6<double>::Zero();
  v.head<3>() = p.trim.velocity.normalized();
  const double a = nlhinf::certificate_groups(p, gains).value[0];
  CHECK((m.certificate_matrix() * v - a * v).norm() <= 1e-15 * m.certificate_matrix().norm());
  CHECK(a == Approx(0.25 - 0.375 * 1.3 * 1.3).epsilon(1e-15));
}
