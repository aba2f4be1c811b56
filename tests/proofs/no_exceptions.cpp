// The real-time core without exceptions and RTTI (STYLE.md points 4 and 5; fmt's noexception-test):
// this TU is compiled with -fno-exceptions -fno-rtti, includes the umbrella header first, runs
// every registered mode (and its sampled-data controller) in double and float, and checks
// regression values of docs/errata.md. A plain main (Catch2 needs exceptions): exit status 0 when every
// check passes, 1 otherwise.

// Route NLHINF_ASSERT to a handler, as flight software would (core/assert.hpp).
// [[maybe_unused]]: under NDEBUG, NLHINF_ASSERT expands to void(0) and never names the handler.
namespace {
int assertions_failed = 0;
[[maybe_unused]] void count_assertion(const char*, const char*, int) noexcept { ++assertions_failed; }
}  // namespace
#define NLHINF_ASSERT_HANDLER count_assertion

#include <nlhinf/nlhinf.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "proof_fixtures.hpp"

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "this TU must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "this TU must be compiled with -fno-rtti"
#endif

using namespace nlhinf;

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    ++failures;
    std::fprintf(stderr, "FAILED: %s\n", what);
  }
}

/// |actual − expected| ≤ tolerance, reported with both values.
template <class S>
void check_near(S actual, double expected, double tolerance, const char* what, const char* scalar) {
  if (!(std::abs(double(actual) - expected) <= tolerance)) {
    ++failures;
    std::fprintf(stderr, "FAILED (%s): %s = %.8g, expected %.8g ± %.2g\n", scalar, what, double(actual), expected,
                 tolerance);
  }
}

template <class S>
void run(const char* scalar, double tolerance) {
  const MassProperties<S> f16 =
      MassProperties<S>::create(S(636.6), InertiaComponents<S>{S(9496), S(55814), S(63100), S(0), S(-982), S(0)})
          .value();
  const MassProperties<S> lynx =
      MassProperties<S>::create(S(295.6),
                                InertiaComponents<S>{S(2041.1), S(10256.42), S(9005.61), S(0), S(-1500.9), S(0)})
          .value();
  const Trim<S> f16_trim{Vector3<S>(S(500), S(20), S(2)), Vector3<S>(S(0.1), S(0.1), S(0.1))};
  const DesignWeights<S> w{S(2), S(1), S(1), S(1), S(1)};
  check_near(f16.inertia_norm(), 63117.98374, 63117.98 * tolerance, "F-16 |I_M| (ERRATA 8)", scalar);

  const auto scale = Normalization<S>::create(f16, S(500));
  check(scale.ok(), "Normalization::create(F-16, 500 ft/s)");
  const MassProperties<S> body = scale.value().normalize(f16);
  const Trim<S> trim = scale.value().normalize(f16_trim);

  // Mode 1 (Sec. IV) at the printed normalized gains: the literal M of Eq. (28) is not ≺ 0.
  const auto printed = VelocityBodyRateMode<S>::create(body, trim, w, ControlGains<S>{S(0.0356), S(0.0281), S(0)});
  check(printed.ok(), "VelocityBodyRateMode::create at the printed gains");
  check_near(printed.value().certificate().lambda_max, 0.2674248781, 10 * tolerance,
             "lambda_max(M), Eq. (28), printed gains (ERRATA: +0.2674)", scalar);
  const S c_sigma_bound = VelocityBodyRateMode<S>::c_sigma_bound(body, w);
  check_near(c_sigma_bound, 0.8164965809, tolerance, "Eq. (30a) bound on C_sigma", scalar);
  const S c_omega_bound = VelocityBodyRateMode<S>::c_omega_bound(body, trim, w, S(1.1) * c_sigma_bound);
  check_near(c_omega_bound, 3.310144041, 10 * tolerance, "Eq. (30b) bound on C_omega at 1.1 x Eq. (30a)", scalar);
  const auto mode1 = VelocityBodyRateMode<S>::create(
      body, trim, w, ControlGains<S>{S(1.1) * c_sigma_bound, S(1.1) * c_omega_bound, S(0)});
  check(mode1.ok(), "VelocityBodyRateMode::create above the bounds");
  check(mode1.value().certificate().negative_definite(), "Eq. (30) bounds make M of Eq. (28) negative definite");
  check(mode1.value().schur_test().negative_definite(), "Eq. (29) via Eq. (10) agrees");
  Vector6<S> x1;
  x1 << S(1), S(2), S(3), S(4), S(5), S(6);
  const Vector6<S> u1 = mode1.value().control(x1);  // Eq. (31) with ρu = 1: u = −[Cσ σ; Cω ω]
  check_near(u1(0), -1.1 * double(c_sigma_bound), tolerance, "Eq. (31a) u_sigma[0]", scalar);
  check_near(u1(5), -6 * 1.1 * double(c_omega_bound), 10 * tolerance, "Eq. (31b) u_omega[2]", scalar);
  DesignWeights<S> gamma_too_small = w;
  gamma_too_small.gamma = S(0.5);
  check(VelocityBodyRateMode<S>::create(body, trim, gamma_too_small, mode1.value().gains()).status() ==
            Status::gamma_not_above_rho_u,
        "gamma <= rho_u is refused with a status, not an exception");

  // Mode 2 (Sec. V): Ω0 = 0.
  Trim<S> level = trim;
  level.body_rate.setZero();
  const S c_omega_eps_bound = VelocityAttitudeMode<S>::c_omega_eps_bound(w);
  check_near(c_omega_eps_bound, 3.627598728, tolerance, "Eq. (43a) bound on C_omega_eps", scalar);
  const S c_omega_bound2 =
      VelocityAttitudeMode<S>::c_omega_bound(body, level, w, S(1.1) * c_sigma_bound, c_omega_eps_bound);
  check_near(c_omega_bound2, 5.043510795, 10 * tolerance, "Eq. (43c) bound on C_omega (ERRATA 3)", scalar);
  const auto mode2 = VelocityAttitudeMode<S>::create(
      body, level, w, ControlGains<S>{S(1.1) * c_sigma_bound, S(1.1) * c_omega_bound2, S(1.1) * c_omega_eps_bound});
  check(mode2.ok(), "VelocityAttitudeMode::create above the bounds");
  check(mode2.value().certificate().negative_definite(), "Eq. (43) bounds make A of Eq. (42) negative definite");
  check(
      VelocityAttitudeMode<S>::create(body, trim, w, mode2.value().gains()).status() == Status::trim_body_rate_not_zero,
      "the attitude mode refuses a trim with Omega0 != 0");
  const Quaternion<S> q = quaternion_from_euler(Euler321<S>{S(0.5), S(0.2), S(-0.3)});
  const Vector<S, 10> x2 = attitude_state(Deviation<S>{Vector3<S>(S(0.1), S(0), S(0)), Vector3<S>::Zero(), q});
  const Vector6<S> u2 = mode2.value().control(x2);  // Eq. (45): u_ω = −(Cω ω + Cωε ε) with ω = 0
  check_near(u2(3), -1.1 * double(c_omega_eps_bound) * double(q(1)), 10 * tolerance, "Eq. (45) u_omega[0]", scalar);

  // Mode 3 (Sec. VI), Lynx in physical units.
  const S c_sigma_hover = HoverVelocityLoop<S>::c_sigma_bound(lynx, w);
  check_near(c_sigma_hover, 14.03804355, 14.04 * tolerance, "Eq. (53) bound on C_sigma, Lynx", scalar);
  const S c_omega_hover = HoverAttitudeLoop<S>::c_omega_bound(lynx, w, HoverAttitudeLoop<S>::c_omega_eps_bound(w));
  check_near(c_omega_hover, 394.5406417, 394.6 * tolerance, "Eq. (49) corrected bound on C_omega, Lynx (ERRATA 4)",
             scalar);
  const ControlGains<S> hover_gains{S(1.1) * c_sigma_hover, S(2) * c_omega_hover, S(1.1) * c_omega_eps_bound};
  const auto velocity_loop = HoverVelocityLoop<S>::create(lynx, w, hover_gains);
  const auto attitude_loop = HoverAttitudeLoop<S>::create(lynx, w, hover_gains);
  const auto hover = HoverMode<S>::create(lynx, Trim<S>{}, w, hover_gains);
  check(velocity_loop.ok() && attitude_loop.ok() && hover.ok(), "hover loops and HoverMode::create");
  check(velocity_loop.value().certificate().negative_definite(), "hover velocity loop certificate");
  check(attitude_loop.value().certificate().negative_definite(), "hover attitude loop certificate");
  check(hover.value().certificate().negative_definite(), "hover mode certificate");
  const Vector3<S> sigma(S(100), S(100), S(100));
  check_near(velocity_loop.value().control(sigma)(1), -100 * double(hover_gains.c_sigma), 1e3 * tolerance,
             "Eq. (52) u_sigma[1]", scalar);
  const Vector<S, 7> xa = HoverAttitudeLoop<S>::make_state(q, Vector3<S>(S(0.1), S(0.1), S(0.1)));
  const Vector3<S> ua = attitude_loop.value().control(xa);
  const Vector<S, 10> x3 = HoverMode<S>::state(Deviation<S>{sigma, Vector3<S>(S(0.1), S(0.1), S(0.1)), q});
  const Vector6<S> u3 = hover.value().control(x3);
  check((u3.template tail<3>() - ua).norm() <= S(1e-6) * ua.norm(), "HoverMode::control = [Eq. (52); Eq. (48)]");
  check(HoverMode<S>::create(lynx, Trim<S>{}, gamma_too_small, hover_gains).status() == Status::gamma_not_above_rho_u,
        "HoverMode refuses gamma <= rho_u with a status");

  // The sampled-data controller (flight software): the hover mode's law at a sample, clamped,
  // a NaN rejected with the previous command held, bad limits refused with a status.
  SaturationLimits<S> limits;
  limits.moment = Vector3<S>::Constant(S(0.5) * ua.cwiseAbs().maxCoeff());
  auto sampled = SampledHoverController<S>::create(hover.value(), limits);
  check(sampled.ok(), "SampledHoverController::create");
  Measurement<S> m;
  m.velocity = sigma;
  m.body_rate = Vector3<S>(S(0.1), S(0.1), S(0.1));
  m.attitude = q;
  const Command<S> c = sampled.value().update(m);
  check(c.force == u3.template head<3>(), "sampled controller: the force is Eq. (52) at the sample");
  check((c.status.bits & ControllerStatus::saturated_moment) != 0 &&
            (c.status.bits & ControllerStatus::saturated_force) == 0,
        "sampled controller: the moment is clamped and flagged, the force not");
  check((c.moment.cwiseAbs().array() <= limits.moment.array()).all(), "sampled controller: |u_omega| <= limit");
  m.body_rate(0) = std::numeric_limits<S>::quiet_NaN();
  const Command<S> r = sampled.value().update(m);
  check(r.status.bits == ControllerStatus::input_rejected && r.stacked() == c.stacked(),
        "sampled controller: a NaN is rejected, the previous command held");
  limits.force(2) = S(-1);
  check(SampledHoverController<S>::create(hover.value(), limits).status() == Status::non_positive_limit,
        "sampled controller: a negative limit is refused with a status");
}

/// One registered mode, at a problem it accepts (normalized, gains above every bound): create, the
/// state layout, the law, E, h1, the dynamics, the certificate and its groups, and its sampled-data
/// controller with a NaN measurement rejected.
template <class Mode>
void run_mode(const char* scalar, double tolerance) {
  using S = typename Mode::State::Scalar;
  using P = ModeProperties<Mode>;
  char what[160];
  const auto label = [&](const char* text) {
    std::snprintf(what, sizeof what, "%s (%s): %s", P::name, scalar, text);
    return what;
  };
  const nlhinf_proofs::fixtures::NormalizedVehicle<S> v = nlhinf_proofs::fixtures::vehicle_for<Mode>();
  const DesignWeights<S> w{S(2), S(1), S(1), S(1), S(1)};
  const ControlGains<S> gains{S(2), S(12), S(8)};
  const auto found = ModeId::find(P::name);
  check(found.has_value() && std::strcmp(found->name(), P::name) == 0, label("ModeId::find finds the mode by name"));
  const auto made = Mode::create(v.body, v.trim, w, gains);
  check(made.ok(), label("create at a trim its Sec. III allows"));
  if (!made.ok()) return;
  const Mode& mode = made.value();
  const Deviation<S> d{Vector3<S>(S(0.1), S(-0.05), S(0.02)), Vector3<S>(S(0.01), S(-0.02), S(0.03)),
                       quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)})};
  const typename Mode::State x = Mode::state(d);
  check(Mode::deviation(x).sigma == d.sigma, label("deviation(state(d)) holds sigma"));
  const Vector6<S> u = mode.control(x);
  check(u.allFinite(), label("the law's command is finite"));
  check(std::isfinite(mode.lyapunov(x)) == P::has_lyapunov, label("E exists exactly when the mode has one"));
  check(mode.performance(x).squared() > S(0), label("h1^2 > 0 off the trim"));
  check(mode.dynamics(x, u, Vector6<S>::Zero().eval()).allFinite(), label("the dynamics are finite"));
  if constexpr (P::has_certificate) {
    const auto c = mode.certificate();
    check(c.negative_definite(), label("gains above the bounds make the certificate negative definite"));
    check_near(mode.certificate_groups().lambda_max(), double(c.lambda_max),
               tolerance * (1 + std::abs(double(c.lambda_max))),
               label("lambda_max of the certificate groups = lambda_max of the certificate"), scalar);
    check(mode.hjpdi(x) < S(0), label("the HJPDI holds at a sampled state"));
    const ControlGains<S> bounds = scaled_gain_bounds<Mode>(v.body, v.trim, w, S(1.1));
    for (int i = 0; i < 3; ++i)
      check((bounds[i] > S(0)) == P::gains.uses(i), label("scaled_gain_bounds: a bound for each gain the law uses"));
  } else {
    check(u.isZero(S(0)), label("a mode without a certificate here is the open loop: u = 0"));
  }
  SaturationLimits<S> limits;
  limits.force = Vector3<S>::Constant(S(1e-3));
  auto controller = SampledController<Mode>::create(mode, limits);
  check(controller.ok(), label("SampledController::create"));
  if (!controller.ok()) return;
  Measurement<S> m;
  m.velocity = v.trim.velocity + d.sigma;
  m.body_rate = v.trim.body_rate + d.omega;
  m.attitude = d.attitude;
  const Command<S> first = controller.value().update(m);
  check(first.stacked().allFinite() && (first.force.cwiseAbs().array() <= limits.force.array()).all(),
        label("the sampled command is finite and within its limits"));
  m.velocity(2) = std::numeric_limits<S>::quiet_NaN();
  const Command<S> second = controller.value().update(m);
  check(second.status.rejected() && second.stacked() == first.stacked(),
        label("the sampled controller rejects a NaN and holds its command"));
}

/// Every registered mode (control/modes.hpp), through the registry.
template <class S>
void run_every_mode(const char* scalar, double tolerance) {
  std::size_t visited = 0;
  for_each_mode([&](auto tag) {
    run_mode<typename decltype(tag)::template type<S>>(scalar, tolerance);
    ++visited;
  });
  check(visited == ModeId::count(), "for_each_mode visits every registered mode");
}

}  // namespace

int main() {
  run<double>("double", 1e-6);
  run<float>("float", 1e-4);
  run_every_mode<double>("double", 1e-9);
  run_every_mode<float>("float", 1e-4);
#ifndef NDEBUG
  NLHINF_ASSERT(1 + 1 == 3);  // the handler runs instead of abort
  check(assertions_failed == 1, "NLHINF_ASSERT reaches NLHINF_ASSERT_HANDLER");
#else
  check(assertions_failed == 0, "NLHINF_ASSERT compiles out under NDEBUG");
#endif
  if (failures != 0) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("nlhinf %s: every mode runs without exceptions and RTTI (double and float)\n", NLHINF_VERSION_STRING);
  return 0;
}
