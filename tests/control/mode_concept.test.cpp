// The mode concept (control/mode.hpp), checked for EVERY registered mode (control/modes.hpp) with the
// same tests, in the spirit of manif's common tester: create() refuses what it must, the state
// layout round-trips, the law is Eq. (6) of the mode's own Lyapunov function, the dynamics is the
// drift plus g1 d + g2 u and the drift is Eq. (14) with Eq. (34), the certificate bounds the HJPDI,
// the certificate groups are λmax with the right gradients, normalized() is the same mode in the
// units of Sec. VII.B, and the ModeProperties traits say what the mode does.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "nlhinf/control/modes.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;

// Every registered mode, in registration order: "mode concept: the tested modes are the registry"
// fails when a mode is registered without being added here.
#define NLHINF_TESTED_MODES \
  VelocityBodyRateModed, VelocityAttitudeModed, HoverModed, HoverVelocityOnlyModed, OpenLoopModed

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class M>
using Props = ModeProperties<M>;

// The trims of Sec. III each requirement admits, on the paper's vehicles: the F-16 (Sec. VII.C)
// for the forward-flight modes, the Lynx (Fig. 7) in hover.
struct Case {
  const char* name;
  test::Problem<double> problem;
  double velocity_scale, rate_scale;
};

template <class M>
std::vector<Case> cases() {
  constexpr TrimRequirement requirement = Props<M>::trim;
  const auto w = test::paper_weights();
  if constexpr (requirement == TrimRequirement::hover) {
    const test::Problem<double> p{test::lynx(), Trimd{}, w};
    const double speed = 715;  // rotor tip speed (an assumed value, as in hover.test.cpp)
    const double rg = p.body.radius_of_gyration();
    return {{"Lynx hover, physical", p, 100, 3},
            {"Lynx hover, normalized", test::normalized(p, speed), 0.2, 3 * rg / speed}};
  } else {
    const Trimd trim =
        requirement == TrimRequirement::zero_body_rate ? Trimd{V3(500, 20, 2), V3::Zero()} : test::f16_trim();
    const test::Problem<double> p{test::f16(), trim, w};
    const double rg = p.body.radius_of_gyration();
    return {{"F-16, physical", p, 500, 3}, {"F-16, normalized", test::normalized(p, 500.0), 1, 3 * rg / 500}};
  }
}

// The normalized case only: for finite differences in the state and in the gains, whose rounding
// needs O(1) magnitudes (physical gains reach 1e6 and certificates 1e12).
template <class M>
Case normalized_case() {
  return cases<M>()[1];
}

// margin × the analytic bounds for a mode with a certificate (the gains it does not use are 0);
// for the open loop, no gains at all.
template <class M>
ControlGainsd gains_at(const test::Problem<double>& p, double margin) {
  if constexpr (Props<M>::has_certificate)
    return scaled_gain_bounds<M>(p.body, p.trim, p.weights, margin);
  else
    return ControlGainsd{};
}

template <class M>
M make(const test::Problem<double>& p, const ControlGainsd& g) {
  const Result<M> r = M::create(p.body, p.trim, p.weights, g);
  REQUIRE(r.ok());
  return r.value();
}

// A deviation with log-uniform magnitudes (sometimes zero) and a uniform random attitude
// (sometimes the identity).
Deviationd random_deviation(test::Random& rng, double velocity_scale, double rate_scale) {
  Deviationd d;
  d.sigma = rng.uniform() < 0.1 ? V3(V3::Zero()) : V3(rng.vector3<double>(1) * velocity_scale * rng.log_uniform(-4, 0));
  d.omega = rng.uniform() < 0.1 ? V3(V3::Zero()) : V3(rng.vector3<double>(1) * rate_scale * rng.log_uniform(-4, 0));
  d.attitude = rng.uniform() < 0.1 ? identity_quaternion<double>() : rng.quaternion<double>();
  return d;
}

template <class M>
typename M::State random_state(test::Random& rng, const Case& c) {
  return M::state(random_deviation(rng, c.velocity_scale, c.rate_scale));
}

template <class M>
constexpr int state_size = M::State::RowsAtCompileTime;

// What a mode without a certificate (the open loop) offers instead: no gains and no certificate in
// its properties, gains that are not read (create() accepts any, even NaN), u = 0 and E = NaN at
// every state, so there is nothing to bound, group or certify.
template <class M>
void check_no_certificate() {
  using P = Props<M>;
  STATIC_REQUIRE(P::certificate_size == 0);
  STATIC_REQUIRE(P::gains.count() == 0);
  CHECK(std::string(P::certificate_name).empty());
  CHECK_FALSE(P::has_lyapunov);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Case& c : cases<M>()) {
    INFO(c.name);
    const M mode = make<M>(c.problem, ControlGainsd{nan, -1.0, 0.0});
    test::Random rng(7);
    for (int k = 0; k < 20; ++k) {
      const typename M::State x = random_state<M>(rng, c);
      CHECK(mode.control(x).isZero(0));
      CHECK(std::isnan(mode.lyapunov(x)));
    }
  }
}
// The State holds the attitude (x = [σ; ε; η; ω] of Eq. 35) or not (x = [σ; ω] of Eq. 16).
template <class M>
constexpr bool state_holds_attitude = state_size<M> == AttitudeStateLayout::size;

// The expected trim rule of each mode, written from the paper (Sec. III), not from the traits.
TrimRequirement paper_trim_rule(const std::string& name) {
  if (name == "velocity_attitude") return TrimRequirement::zero_body_rate;              // Sec. III.B
  if (name == "hover" || name == "hover_velocity_only") return TrimRequirement::hover;  // Sec. III.C
  return TrimRequirement::any;                                                          // Sec. III.A, and the open loop
}

// Detects M::certificate().
template <class M, class = void>
struct has_certificate_member : std::false_type {};
template <class M>
struct has_certificate_member<M, std::void_t<decltype(std::declval<const M&>().certificate())>> : std::true_type {};
}  // namespace

TEST_CASE("mode concept: the tested modes are the registry, in registration order") {
  const std::vector<std::string> tested = {Props<VelocityBodyRateModed>::name, Props<VelocityAttitudeModed>::name,
                                           Props<HoverModed>::name, Props<HoverVelocityOnlyModed>::name,
                                           Props<OpenLoopModed>::name};
  static_assert(std::tuple_size<std::tuple<NLHINF_TESTED_MODES>>::value == RegisteredModes::size,
                "every registered mode must be in NLHINF_TESTED_MODES");
  REQUIRE(tested.size() == ModeId::count());
  for (std::size_t i = 0; i < ModeId::count(); ++i) CHECK(tested[i] == ModeId::at(i).name());
}

TEMPLATE_TEST_CASE("mode concept: ModeProperties are consistent with the mode", "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  using P = Props<M>;
  static_assert(std::is_same<typename M::Properties, P>::value, "M::Properties is ModeProperties<M>");
  static_assert(P::state_size == state_size<M>, "state_size is the size of State");
  static_assert(!std::is_default_constructible<M>::value, "no default constructor: only create() makes a mode");
  static_assert(P::has_certificate == has_certificate_member<M>::value, "has_certificate: certificate() exists");
  if constexpr (P::has_certificate) {
    static_assert(P::certificate_size == M::CertificateMatrix::RowsAtCompileTime, "certificate matrix size");
    static_assert(P::certificate_size ==
                      decltype(M::certificate_coordinates(std::declval<typename M::State>()))::RowsAtCompileTime,
                  "the certificate acts on certificate_coordinates(x)");
    static_assert(P::has_lyapunov, "a certificate certifies a Lyapunov function");
    CHECK(std::string(P::certificate_name) != "");
  } else {
    static_assert(P::certificate_size == 0, "no certificate: size 0");
    CHECK(std::string(P::certificate_name) == "");
  }
  CHECK(std::string(P::law) != "");
  // The name round-trips through the registry.
  const auto id = ModeId::find(P::name);
  REQUIRE(id.has_value());
  CHECK(std::string(id->name()) == P::name);
  CHECK(ModeId::at(id->index()) == *id);
  CHECK(
      visit_mode(*id, [](auto tag) { return std::is_same<typename decltype(tag)::template type<double>, M>::value; }));
  // The trim rule is the paper's.
  CHECK(P::trim == paper_trim_rule(P::name));
  // gains.count() is the number of gains the law reads.
  int used = 0;
  for (int i = 0; i < 3; ++i) used += P::gains.uses(i);
  CHECK(P::gains.count() == used);

  for (const Case& c : cases<M>()) {
    INFO(c.name);
    const ControlGainsd g = gains_at<M>(c.problem, 1.3);
    const M mode = make<M>(c.problem, g);
    test::Random rng(7);
    for (int k = 0; k < 200; ++k) {
      const Deviationd d = random_deviation(rng, c.velocity_scale, c.rate_scale);
      const typename M::State x = M::state(d);
      // has_attitude: the law reads q, i.e. another attitude gives another command.
      Deviationd turned = d;
      turned.attitude = rng.quaternion<double>();
      const bool reads_q = mode.control(M::state(turned)) != mode.control(x);
      if (!P::has_attitude) CHECK_FALSE(reads_q);
      if (P::has_attitude && !d.attitude.tail<3>().isZero(0)) CHECK(reads_q);
      // has_lyapunov: lyapunov() is a number (else NaN).
      CHECK(std::isnan(mode.lyapunov(x)) == !P::has_lyapunov);
      // gains: the law reads gain i iff the GainSet says so (doubling it changes the command).
      for (int i = 0; i < 3 && P::has_certificate; ++i) {
        ControlGainsd doubled = g;
        (i == 0 ? doubled.c_sigma : i == 1 ? doubled.c_omega : doubled.c_omega_eps) *= 2;
        if (!P::gains.uses(i))
          doubled = ControlGainsd{i == 0 ? kNaN : g.c_sigma, i == 1 ? kNaN : g.c_omega,
                                  i == 2 ? kNaN : g.c_omega_eps};  // not even read
        const bool changes = make<M>(c.problem, doubled).control(x) != mode.control(x);
        const bool sensitive = i == 0   ? !d.sigma.isZero(0)
                               : i == 1 ? !d.omega.isZero(0)
                                        : !d.attitude.tail<3>().isZero(0);
        if (!P::gains.uses(i)) CHECK_FALSE(changes);
        if (P::gains.uses(i) && sensitive) CHECK(changes);
      }
    }
  }
}

TEMPLATE_TEST_CASE(
    "mode concept: create() refuses gamma <= rho_u, the non-positive or NaN gains it uses and the trims its Sec. III "
    "excludes",
    "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  using P = Props<M>;
  for (const Case& c : cases<M>()) {
    INFO(c.name);
    const auto& p = c.problem;
    const ControlGainsd g = gains_at<M>(p, 1.3);
    const auto create = [&](const Trimd& t, const DesignWeightsd& w, const ControlGainsd& gains) {
      return M::create(p.body, t, w, gains).status();
    };
    CHECK(create(p.trim, p.weights, g) == Status::ok);
    // Weights: γ ≤ ρu leaves the bounds without solution, for every mode with gains; the open loop
    // reads only ρσ and ρω (its h1, Eq. 21).
    for (const double gamma : {1.0, 0.5}) {
      DesignWeightsd w = p.weights;
      w.gamma = gamma;
      CHECK(create(p.trim, w, g) == (P::gains.count() > 0 ? Status::gamma_not_above_rho_u : Status::ok));
    }
    for (int k = 0; k < 5; ++k) {
      for (const double bad : {0.0, -1.0, kNaN}) {
        DesignWeightsd w = p.weights;
        double* weight[] = {&w.gamma, &w.rho_sigma, &w.rho_omega, &w.rho_eta, &w.rho_u};
        *weight[k] = bad;
        const bool read = P::gains.count() > 0 || k == 1 || k == 2;
        const Status expected = !read        ? Status::ok
                                : bad != bad ? Status::non_finite_input
                                             : Status::non_positive_weight;
        // γ ≤ ρu comes after the weights themselves: a zero γ is a non-positive weight.
        INFO("weight " << k << " = " << bad);
        CHECK(create(p.trim, w, g) == expected);
      }
    }
    // Gains: every gain the law uses must be finite and > 0; the others are not read.
    for (int i = 0; i < 3; ++i) {
      for (const double bad : {0.0, -1.0, kNaN}) {
        ControlGainsd b = g;
        (i == 0 ? b.c_sigma : i == 1 ? b.c_omega : b.c_omega_eps) = bad;
        const Status expected = !P::gains.uses(i) ? Status::ok
                                : bad != bad      ? Status::non_finite_input
                                                  : Status::non_positive_gain;
        INFO("gain " << i << " = " << bad);
        CHECK(create(p.trim, p.weights, b) == expected);
      }
    }
    // Trims: finite, and the rule of the mode's Sec. III.
    Trimd nan_trim = p.trim;
    nan_trim.velocity(1) = kNaN;
    CHECK(create(nan_trim, p.weights, g) == Status::non_finite_input);
    const Trimd turning{p.trim.velocity, V3(0.1, 0.1, 0.1)}, moving{V3(500, 20, 2), p.trim.body_rate};
    const Trimd slow_turn{V3::Zero(), V3(0, 0, 1e-300)}, creeping{V3(1e-300, 0, 0), V3::Zero()};
    switch (paper_trim_rule(P::name)) {
      case TrimRequirement::any:
        CHECK(create(turning, p.weights, g) == Status::ok);
        CHECK(create(Trimd{}, p.weights, g) == Status::ok);
        break;
      case TrimRequirement::zero_body_rate:
        CHECK(create(turning, p.weights, g) == Status::trim_body_rate_not_zero);
        CHECK(create(slow_turn, p.weights, g) == Status::trim_body_rate_not_zero);  // exactly zero, not small
        CHECK(create(Trimd{V3(-30, 5, 60), V3::Zero()}, p.weights, g) == Status::ok);
        CHECK(create(Trimd{}, p.weights, g) == Status::ok);
        break;
      case TrimRequirement::hover:
        CHECK(create(turning, p.weights, g) == Status::trim_not_hover);
        CHECK(create(moving, p.weights, g) == Status::trim_not_hover);
        CHECK(create(slow_turn, p.weights, g) == Status::trim_not_hover);
        CHECK(create(creeping, p.weights, g) == Status::trim_not_hover);
        CHECK(create(Trimd{}, p.weights, g) == Status::ok);
        break;
    }
  }
}

TEMPLATE_TEST_CASE("mode concept: deviation(state(d)) round-trips sigma, omega and the attitude the state holds",
                   "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  test::Random rng(35);
  for (int k = 0; k < 500; ++k) {
    const Deviationd d = random_deviation(rng, 500, 3);
    const typename M::State x = M::state(d);
    const Deviationd back = M::deviation(x);
    CHECK(back.sigma == d.sigma);  // a re-layout: exact
    CHECK(back.omega == d.omega);
    if (state_holds_attitude<M>)
      CHECK(back.attitude == d.attitude);
    else
      CHECK(back.attitude == identity_quaternion<double>());  // [σ; ω] carries no attitude
    CHECK(M::state(back) == x);
  }
  // The paper's layouts: [σ; ω] (Eq. 16) or [σ; ε; η; ω] (Eq. 35).
  const Deviationd d{V3(1, 2, 3), V3(4, 5, 6), Quaternion<double>(7, 8, 9, 10)};
  const typename M::State x = M::state(d);
  CHECK(x.template head<3>() == d.sigma);
  CHECK(x.template tail<3>() == d.omega);
  if constexpr (state_holds_attitude<M>) {
    CHECK(x.template segment<3>(3) == V3(8, 9, 10));
    CHECK(x(6) == 7);
  }
}

TEMPLATE_TEST_CASE("mode concept: control(x) is Eq. (6), u = -(1/rho_u^2) g2^T dE/dx with dE/dx by central differences",
                   "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  using P = Props<M>;
  Case c = normalized_case<M>();
  c.problem.weights.rho_u = 0.7;  // a non-unit ρu, so a missing 1/ρu² shows
  c.problem.weights.gamma = 1.6;
  const M mode = make<M>(c.problem, gains_at<M>(c.problem, 1.2));
  const double k = 1 / (0.7 * 0.7);
  test::Random rng(6);
  for (int i = 0; i < 300; ++i) {
    const typename M::State x = random_state<M>(rng, c);
    const Vector6<double> u = mode.control(x);
    CHECK(u.allFinite());
    if constexpr (P::has_lyapunov) {
      // E is quadratic in σ, ε, ω and linear in η: central differences are exact but for
      // rounding, ≈ ε|E|/h = 2e-12 |E| with h = 1e-4 in these O(1) units (measured max 4.5e-13
      // of the scale, gcc 12 -O2): 1e-10.
      const typename M::State grad =
          test::central_gradient([&](const typename M::State& y) { return mode.lyapunov(y); }, x, 1e-4);
      const Vector6<double> from_lemma = -k * mode.input_matrix().transpose() * grad;
      const double scale = k * mode.input_matrix().norm() * (grad.norm() + std::abs(mode.lyapunov(x)));
      CHECK((u - from_lemma).norm() <= 1e-10 * scale);
    } else {
      CHECK(u == Vector6<double>::Zero());  // the open loop: u = 0
    }
  }
}

TEMPLATE_TEST_CASE(
    "mode concept: dynamics(x, 0, 0) = drift(x), dynamics(x, u, d) = drift(x) + g1 d + g2 u, and the drift is Eq. (14) "
    "with Eq. (34)",
    "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  using State = typename M::State;
  for (const Case& c : cases<M>()) {
    INFO(c.name);
    const auto& p = c.problem;
    const M mode = make<M>(p, gains_at<M>(p, 1.3));
    const auto g = mode.input_matrix();
    test::Random rng(16);
    for (int i = 0; i < 300; ++i) {
      const Deviationd dev = random_deviation(rng, c.velocity_scale, c.rate_scale);
      const State x = M::state(dev);
      const State f = mode.drift(x);
      CHECK(mode.dynamics(x, Vector6<double>::Zero(), Vector6<double>::Zero()) == f);
      // Forces and moments of the order of the laws' commands.
      const double size = mode.control(x).norm() + p.body.mass() * c.velocity_scale;
      const Vector6<double> u = rng.vector<double, 6>(1) * size, d = rng.vector<double, 6>(1) * size;
      const State expected = f + g * d + g * u;
      // A few roundings per entry of the sum: measured max 1.7e-16 of the scale (gcc 12 -O2).
      const double scale = f.norm() + g.norm() * (u.norm() + d.norm());
      CHECK((mode.dynamics(x, u, d) - expected).norm() <= 1e-15 * scale);
      // The drift: Eq. (14) at u = d = 0 for σ, ω; Eq. (34) with Ω = Ω0 + ω for q (where x holds q).
      const RigidBodyRates<double> r =
          perturbation_dynamics(p.body, p.trim, dev.sigma, dev.omega, V3(V3::Zero()), V3(V3::Zero()));
      const Quaternion<double> dq = quaternion_rate(dev.attitude, V3(p.trim.body_rate + dev.omega));
      const State eq14_34 = M::state(Deviationd{r.velocity, r.body_rate, dq});
      // The same two functions: measured equal bitwise; 1e-15 leaves room for reordering.
      CHECK(test::relative_error(f, eq14_34, 1e-300) <= 1e-15);
      // g1 = g2 = diag(m_s⁻¹ I3, [0 for q,] I_M⁻¹) (Eqs. 16, 35).
      for (int j = 0; j < 3; ++j) {
        Vector6<double> e = Vector6<double>::Zero();
        e(j) = 1;
        CHECK(State(g * e) ==
              M::state(Deviationd{V3(V3::Unit(j) / p.body.mass()), V3(V3::Zero()), Quaternion<double>::Zero()}));
        e.setZero();
        e(3 + j) = 1;
        CHECK(State(g * e) ==
              M::state(Deviationd{V3(V3::Zero()), V3(p.body.inertia_inverse().col(j)), Quaternion<double>::Zero()}));
      }
    }
  }
}

TEMPLATE_TEST_CASE(
    "mode concept: certificate lambda_max >= hjpdi(x) / |certificate_coordinates(x)|^2 at random states and gains",
    "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  if constexpr (Props<M>::has_certificate) {
    for (const Case& c : cases<M>()) {
      INFO(c.name);
      test::Random rng(42);
      int certified = 0, not_certified = 0;
      for (int k = 0; k < 20; ++k) {
        // Gains from 0.3 to 3 × the bounds: both signs of λmax.
        const ControlGainsd base = gains_at<M>(c.problem, 1.05);
        const ControlGainsd g{base.c_sigma * rng.uniform(0.3, 3), base.c_omega * rng.uniform(0.3, 3),
                              base.c_omega_eps * rng.uniform(0.3, 3)};
        const M mode = make<M>(c.problem, g);
        const auto cert = mode.certificate();
        (cert.lambda_max < 0 ? certified : not_certified) += 1;
        const double entries = cert.matrix.cwiseAbs().maxCoeff();
        for (int i = 0; i < 500; ++i) {
          const typename M::State x = random_state<M>(rng, c);
          const double c2 = M::certificate_coordinates(x).squaredNorm();
          // Rayleigh: hjpdi(x) ≤ yᵀ M y ≤ λmax |y|², y = certificate_coordinates(x), up to the
          // rounding of the terms that cancel in the HJPDI (the gyroscopic ones, Sec. IV): measured
          // max excess 7e-14 |M| |y|² (gcc 12 -O2), 1e-12 as in the per-mode tests.
          CHECK(mode.hjpdi(x) <= cert.lambda_max * c2 + 1e-12 * entries * c2);
        }
      }
      CHECK(certified > 0);
      CHECK(not_certified > 0);
    }
  } else {
    check_no_certificate<M>();
  }
}

TEMPLATE_TEST_CASE(
    "mode concept: certificate_groups().lambda_max() equals certificate().lambda_max, gradients equal central "
    "differences in the gains",
    "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  using P = Props<M>;
  if constexpr (P::has_certificate) {
    for (const Case& c : cases<M>()) {
      INFO(c.name);
      test::Random rng(58);
      for (int k = 0; k < 40; ++k) {
        const ControlGainsd base = gains_at<M>(c.problem, 1.05);
        const ControlGainsd g{base.c_sigma * rng.uniform(0.3, 3), base.c_omega * rng.uniform(0.3, 3),
                              base.c_omega_eps * rng.uniform(0.3, 3)};
        const M mode = make<M>(c.problem, g);
        const CertificateGroups<double> groups = mode.certificate_groups();
        const auto cert = mode.certificate();
        const double entries = cert.matrix.cwiseAbs().maxCoeff();
        REQUIRE(groups.count >= 1);
        // Two evaluations of the same eigenvalue: Jacobi on the matrix vs each mode's structure,
        // both backward stable (≈ ε|M|); measured max 6.2e-16 |M| (gcc 12 -O2).
        CHECK(std::abs(groups.lambda_max() - cert.lambda_max) <= 1e-14 * entries);
        // Unused gains have no gradient.
        for (int i = 0; i < groups.count; ++i)
          for (int j = 0; j < 3; ++j)
            if (!P::gains.uses(j)) CHECK(groups.gradient[i][j] == 0);
        // Central differences, in normalized units only (O(1) certificates): relative step 1e-5,
        // truncation ≈ 1e-10 and rounding ≈ ε|M|/h ≈ 1e-11 relative to |M|/C; measured max
        // 3.1e-10 of the scale (gcc 12 -O2): 1e-8.
        if (std::string(c.name).find("normalized") == std::string::npos) continue;
        for (int j = 0; j < 3; ++j) {
          if (!P::gains.uses(j)) continue;
          const double h = 1e-5 * g[j];
          ControlGainsd up = g, down = g;
          (j == 0 ? up.c_sigma : j == 1 ? up.c_omega : up.c_omega_eps) += h;
          (j == 0 ? down.c_sigma : j == 1 ? down.c_omega : down.c_omega_eps) -= h;
          const CertificateGroups<double> gu = make<M>(c.problem, up).certificate_groups();
          const CertificateGroups<double> gd = make<M>(c.problem, down).certificate_groups();
          REQUIRE(gu.count == groups.count);
          REQUIRE(gd.count == groups.count);
          for (int i = 0; i < groups.count; ++i) {
            if (!groups.simple[i]) continue;  // a multiple eigenvalue: its cluster-mean gradient is not a derivative
            const double fd = (gu.value[i] - gd.value[i]) / (2 * h);
            INFO("group " << i << ", gain " << j << ": " << groups.gradient[i][j] << " vs " << fd);
            CHECK(std::abs(groups.gradient[i][j] - fd) <= 1e-8 * (std::abs(fd) + entries / g[j]));
          }
        }
      }
    }
  } else {
    check_no_certificate<M>();
  }
}

TEMPLATE_TEST_CASE("mode concept: normalized(mode, n) is create() of the normalized problem (Eq. 58)", "[mode]",
                   NLHINF_TESTED_MODES) {
  using M = TestType;
  const Case c = cases<M>()[0];  // physical
  const auto& p = c.problem;
  const double speed = Props<M>::trim == TrimRequirement::hover ? 715 : 500;
  const Normalizationd n = Normalizationd::create(p.body, p.trim, speed).value();
  const ControlGainsd g = gains_at<M>(p, 1.3);
  const M mode = make<M>(p, g);
  const M bar = normalized(mode, n);
  const M direct = make<M>(test::Problem<double>{n.normalize(p.body), n.normalize(p.trim), p.weights}, n.normalize(g));
  CHECK(bar.body().mass() == direct.body().mass());
  CHECK(bar.body().inertia() == direct.body().inertia());
  CHECK(bar.trim().velocity == direct.trim().velocity);
  CHECK(bar.trim().body_rate == direct.trim().body_rate);
  for (int i = 0; i < 3; ++i) CHECK(bar.gains()[i] == direct.gains()[i]);
  CHECK(bar.weights().gamma == p.weights.gamma);  // the weights are dimensionless: unchanged
  CHECK(bar.weights().rho_u == p.weights.rho_u);
  CHECK(bar.body().mass() == Approx(1).epsilon(1e-15));
  CHECK(bar.body().inertia_norm() == Approx(1).epsilon(1e-14));
  // The same mode in other units: ū = u scaled by Sec. VII.B (force m_s U0²/r_g, moment m_s U0²),
  // and the drift by velocity/time, rate/time and 1/time. A few roundings on each side: measured
  // max 4.4e-16 relative (gcc 12 -O2), 2e-15 here.
  test::Random rng(57);
  for (int i = 0; i < 200; ++i) {
    const Deviationd d = random_deviation(rng, c.velocity_scale, c.rate_scale);
    const Deviationd d_bar{d.sigma / n.velocity(), d.omega / n.rate(), d.attitude};
    const Vector6<double> u = mode.control(M::state(d)), u_bar = bar.control(M::state(d_bar));
    CHECK(test::relative_error(V3(u.head<3>()), V3(u_bar.head<3>() * n.force()), 1e-300) <= 2e-15);
    CHECK(test::relative_error(V3(u.tail<3>()), V3(u_bar.tail<3>() * n.moment()), 1e-300) <= 2e-15);
    const Deviationd f = M::deviation(mode.drift(M::state(d)));
    const Deviationd f_bar = M::deviation(bar.drift(M::state(d_bar)));
    const V3 drift_scale = V3(n.velocity() / n.time(), n.rate() / n.time(), 1 / n.time());
    // Eq. (14) rounds to ε of its terms, which cancel (−Ω × I_M Ω + Ω0 × I_M Ω0 is O(|Ω0| |ω|)
    // where each is O(|Ω0|²)): the rounding reference of each row is the size of those terms.
    const double rate = p.trim.body_rate.norm() + d.omega.norm();
    const double velocity_terms = rate * (p.trim.velocity.norm() + d.sigma.norm());
    const double rate_terms = p.body.inertia_inverse().norm() * p.body.inertia().norm() * rate * rate;
    CHECK((f.sigma - f_bar.sigma * drift_scale(0)).norm() <= 2e-15 * velocity_terms);
    CHECK((f.omega - f_bar.omega * drift_scale(1)).norm() <= 2e-15 * rate_terms);
    if (state_holds_attitude<M>)
      CHECK(test::relative_error(f.attitude, Quaternion<double>(f_bar.attitude * drift_scale(2)), 1e-300) <= 2e-15);
  }
}

TEMPLATE_TEST_CASE("mode concept: scaled_gain_bounds is margin x the per-equation bounds, in the order of Sec. VII.D.1",
                   "[mode]", NLHINF_TESTED_MODES) {
  using M = TestType;
  if constexpr (Props<M>::has_certificate) {
    for (const Case& c : cases<M>()) {
      INFO(c.name);
      const auto& p = c.problem;
      for (const double margin : {1.01, 1.5}) {
        const ControlGainsd s = scaled_gain_bounds<M>(p.body, p.trim, p.weights, margin);
        ControlGainsd expected{};
        // Each mode's printed equations, called one by one (Eqs. 30, 43, 49, 53).
        if constexpr (std::is_same<M, VelocityBodyRateModed>::value) {
          expected.c_sigma = margin * M::c_sigma_bound(p.body, p.weights);                            // (30a)
          expected.c_omega = margin * M::c_omega_bound(p.body, p.trim, p.weights, expected.c_sigma);  // (30b)
        } else if constexpr (std::is_same<M, VelocityAttitudeModed>::value) {
          expected.c_sigma = margin * M::c_sigma_bound(p.body, p.weights);  // (43b)
          expected.c_omega_eps = margin * M::c_omega_eps_bound(p.weights);  // (43a)
          expected.c_omega =
              margin * M::c_omega_bound(p.body, p.trim, p.weights, expected.c_sigma, expected.c_omega_eps);  // (43c)
        } else if constexpr (std::is_same<M, HoverModed>::value) {
          expected.c_sigma = margin * HoverVelocityLoopd::c_sigma_bound(p.body, p.weights);  // (53)
          expected.c_omega_eps = margin * HoverAttitudeLoopd::c_omega_eps_bound(p.weights);  // (49)
          expected.c_omega = margin * HoverAttitudeLoopd::c_omega_bound(p.body, p.weights, expected.c_omega_eps);
        } else {
          static_assert(std::is_same<M, HoverVelocityOnlyModed>::value, "a new mode: add its bounds here");
          expected.c_sigma = margin * HoverVelocityLoopd::c_sigma_bound(p.body, p.weights);  // (53)
        }
        for (int i = 0; i < 3; ++i) CHECK(s[i] == Approx(expected[i]).epsilon(1e-15));
        for (int i = 0; i < 3; ++i) CHECK((s[i] > 0) == Props<M>::gains.uses(i));
        // gain_bounds at those gains gives the unscaled bounds.
        const ControlGainsd at = M::gain_bounds(p.body, p.trim, p.weights, s);
        for (int i = 0; i < 3; ++i)
          if (Props<M>::gains.uses(i)) CHECK(margin * at[i] == Approx(s[i]).epsilon(1e-15));
        // Above every bound the certificate holds (Eqs. 30, 43, 49, 53 are sufficient).
        CHECK(make<M>(p, s).certificate().lambda_max < 0);
      }
      // γ ≤ ρu: no bound exists (+∞).
      DesignWeightsd w = p.weights;
      w.gamma = w.rho_u;
      CHECK(std::isinf(scaled_gain_bounds<M>(p.body, p.trim, w, 1.1).c_sigma));
    }
  } else {
    check_no_certificate<M>();
  }
}

TEST_CASE("validate(trim, TrimRequirement): finite, then any / zero body rate / hover") {
  const Trimd zero{}, level{V3(500, 20, 2), V3::Zero()}, turning{V3(500, 20, 2), V3(0, 0, 0.1)},
      spinning{V3::Zero(), V3(0.1, 0, 0)};
  Trimd nan_trim = level;
  nan_trim.body_rate(0) = kNaN;
  Trimd inf_trim = level;
  inf_trim.velocity(2) = std::numeric_limits<double>::infinity();
  for (const TrimRequirement r : {TrimRequirement::any, TrimRequirement::zero_body_rate, TrimRequirement::hover}) {
    CHECK(validate(nan_trim, r) == Status::non_finite_input);
    CHECK(validate(inf_trim, r) == Status::non_finite_input);
    CHECK(validate(zero, r) == Status::ok);
  }
  CHECK(validate(turning, TrimRequirement::any) == Status::ok);
  CHECK(validate(level, TrimRequirement::zero_body_rate) == Status::ok);
  CHECK(validate(turning, TrimRequirement::zero_body_rate) == Status::trim_body_rate_not_zero);
  CHECK(validate(spinning, TrimRequirement::zero_body_rate) == Status::trim_body_rate_not_zero);
  CHECK(validate(level, TrimRequirement::hover) == Status::trim_not_hover);
  CHECK(validate(spinning, TrimRequirement::hover) == Status::trim_not_hover);
  // −0 is zero.
  CHECK(validate(Trimd{V3(-0.0, 0, 0), V3(0, -0.0, 0)}, TrimRequirement::hover) == Status::ok);
  CHECK(validate(Trimf{Vector3<float>(1, 0, 0), Vector3<float>::Zero()}, TrimRequirement::zero_body_rate) ==
        Status::ok);
}
