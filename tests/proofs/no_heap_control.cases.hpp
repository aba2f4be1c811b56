#pragma once
// No-heap proof, control/: every member of every registered mode (and of the hover loops) allocates
// nothing: create (success and refusal), the state layout, the Lyapunov function and its gradient,
// the control law, the performance output, f, g1 = g2, the dynamics, the HJPDI, the certificate,
// its groups and Schur test, the static gain bounds; and the registry (ModeId, visit_mode).
// Included by no_heap_<scalar>.test.cpp with NLHINF_PROOF_SCALAR defined; tests/control holds the
// correctness tests.
#include "no_heap_common.hpp"

TEMPLATE_TEST_CASE("control: velocity + body-rate mode (Sec. IV) allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Mode = VelocityBodyRateMode<S>;
  const NormalizedF16<S> f16;
  const DesignWeights<S> w = fx::paper_weights<S>();
  DesignWeights<S> bad = w;
  bad.rho_u = S(3);

  Result<Mode> made = unset<Mode>(), refused = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(made = Mode::create(f16.body, f16.trim, w, fx::paper_gains<S>()));
  NLHINF_CHECK_NO_HEAP(refused = Mode::create(f16.body, f16.trim, bad, fx::paper_gains<S>()));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::gamma_not_above_rho_u);
  const Mode& mode = made.value();

  typename Mode::State x, gradient, f, dx;
  x << S(0.1), S(-0.05), S(0.02), S(0.01), S(-0.02), S(0.03);
  const typename Mode::Disturbance d = Mode::Disturbance::Constant(S(0.01));
  typename Mode::Control u;
  typename Mode::InputMatrix g;
  typename Mode::CertificateMatrix m;
  Certificate<S, 6> certificate;
  SchurComplementTest<S> schur;
  S e = 0, h1_squared = 0, h1 = 0, lhs = 0, c_sigma_bound = 0, c_omega_bound = 0, accessors = 0;
  NLHINF_CHECK_NO_HEAP(accessors =
                           mode.body().mass() + mode.trim().velocity(0) + mode.weights().gamma + mode.gains().c_sigma);
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(gradient = mode.lyapunov_gradient(x));
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(h1_squared = mode.performance(x).squared());
  NLHINF_CHECK_NO_HEAP(h1 = mode.performance(x).h1());
  NLHINF_CHECK_NO_HEAP(f = mode.drift(x));
  NLHINF_CHECK_NO_HEAP(g = mode.input_matrix());
  NLHINF_CHECK_NO_HEAP(dx = mode.dynamics(x, u, d));
  NLHINF_CHECK_NO_HEAP(lhs = mode.hjpdi(x));
  NLHINF_CHECK_NO_HEAP(m = mode.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = mode.certificate());
  NLHINF_CHECK_NO_HEAP(schur = mode.schur_test());
  NLHINF_CHECK_NO_HEAP(c_sigma_bound = Mode::c_sigma_bound(f16.body, w));
  NLHINF_CHECK_NO_HEAP(c_omega_bound = Mode::c_omega_bound(f16.body, f16.trim, w, S(1.1) * c_sigma_bound));
  CertificateGroups<S> groups;  // Σ0 ≠ 0: the Householder complement and the 5×5 eigen-system
  ControlGains<S> bounds;
  NLHINF_CHECK_NO_HEAP(groups = mode.certificate_groups());
  NLHINF_CHECK_NO_HEAP(bounds = scaled_gain_bounds<Mode>(f16.body, f16.trim, w, S(1.1)));
  CHECK(finite(accessors));
  CHECK(e > S(0));
  CHECK(groups.lambda_max() == Approx(certificate.lambda_max).epsilon(1e-4));
  CHECK(bounds.c_omega == Approx(S(1.1) * c_omega_bound).epsilon(1e-5));  // margin × Eq. (30b) at 1.1 × (30a)
  CHECK(gradient.allFinite());
  CHECK(u.allFinite());
  CHECK(h1 == Approx(std::sqrt(h1_squared)));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(dx.allFinite());
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(finite(certificate.lambda_max));
  CHECK(finite(schur.lambda_max_leading));
  CHECK(c_sigma_bound == Approx(S(0.8165)).epsilon(1e-4));
  CHECK(c_omega_bound == Approx(S(3.3101)).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("control: velocity + attitude mode (Sec. V) allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Mode = VelocityAttitudeMode<S>;
  const NormalizedF16<S> f16;
  Trim<S> trim = f16.trim;
  trim.body_rate.setZero();  // Ω0 = 0 is this mode's premise
  const DesignWeights<S> w = fx::paper_weights<S>();

  Result<Mode> made = unset<Mode>(), refused = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(made = Mode::create(f16.body, trim, w, fx::stabilizing_gains<S>()));
  NLHINF_CHECK_NO_HEAP(refused = Mode::create(f16.body, f16.trim, w, fx::stabilizing_gains<S>()));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::trim_body_rate_not_zero);
  const Mode& mode = made.value();

  const Quaternion<S> q0 = quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)});
  const Vector3<S> sigma(S(0.1), S(0.02), S(-0.03)), omega(S(0.01), S(0.02), S(-0.01));
  typename Mode::State x, gradient, f, dx;
  Quaternion<S> q;
  NLHINF_CHECK_NO_HEAP(x = Mode::state(Deviation<S>{sigma, omega, q0}));
  NLHINF_CHECK_NO_HEAP(q = attitude_of(x));
  CHECK(q.cwiseEqual(q0).all());

  const typename Mode::Disturbance d = Mode::Disturbance::Constant(S(0.01));
  typename Mode::Control u;
  typename Mode::InputMatrix g;
  typename Mode::CertificateMatrix m;
  Certificate<S, 9> certificate;
  SchurComplementTest<S> schur;
  S e = 0, c_eta = 0, h1_squared = 0, h1 = 0, lhs = 0, margin = 0, accessors = 0;
  S c_omega_eps_bound = 0, c_sigma_bound = 0, c_omega_bound = 0;
  NLHINF_CHECK_NO_HEAP(accessors = mode.body().mass() + mode.trim().velocity(0) + mode.weights().gamma +
                                   mode.gains().c_omega_eps);
  NLHINF_CHECK_NO_HEAP(c_eta = mode.c_eta());
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(gradient = mode.lyapunov_gradient(x));
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(h1_squared = mode.performance(x).squared());
  NLHINF_CHECK_NO_HEAP(h1 = mode.performance(x).h1());
  NLHINF_CHECK_NO_HEAP(f = mode.drift(x));
  NLHINF_CHECK_NO_HEAP(g = mode.input_matrix());
  NLHINF_CHECK_NO_HEAP(dx = mode.dynamics(x, u, d));
  NLHINF_CHECK_NO_HEAP(lhs = mode.hjpdi(x));
  NLHINF_CHECK_NO_HEAP(m = mode.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = mode.certificate());
  NLHINF_CHECK_NO_HEAP(schur = mode.schur_test());
  NLHINF_CHECK_NO_HEAP(margin = mode.lyapunov_positivity_margin());
  NLHINF_CHECK_NO_HEAP(c_omega_eps_bound = Mode::c_omega_eps_bound(w));
  NLHINF_CHECK_NO_HEAP(c_sigma_bound = Mode::c_sigma_bound(f16.body, w));
  NLHINF_CHECK_NO_HEAP(c_omega_bound =
                           Mode::c_omega_bound(f16.body, trim, w, S(1.1) * c_sigma_bound, c_omega_eps_bound));
  CertificateGroups<S> groups;
  NLHINF_CHECK_NO_HEAP(groups = mode.certificate_groups());
  CHECK(groups.lambda_max() == Approx(certificate.lambda_max).epsilon(1e-4));
  CHECK(finite(accessors));
  CHECK(c_eta > S(0));
  CHECK(finite(e));
  CHECK(gradient.allFinite());
  CHECK(u.allFinite());
  CHECK(h1 == Approx(std::sqrt(h1_squared)));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(dx.allFinite());
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(finite(certificate.lambda_max));
  CHECK(finite(schur.lambda_max_leading));
  CHECK(finite(margin));
  CHECK(c_omega_eps_bound == Approx(S(3.6276)).epsilon(1e-4));
  CHECK(c_omega_bound == Approx(S(5.0435)).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("control: hover attitude loop (Sec. VI.A) allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Loop = HoverAttitudeLoop<S>;
  const MassProperties<S> lynx = fx::lynx<S>();
  const DesignWeights<S> w = fx::paper_weights<S>();
  ControlGains<S> no_c_omega = fx::stabilizing_gains<S>();
  no_c_omega.c_omega = S(0);

  Result<Loop> made = unset<Loop>(), refused = unset<Loop>();
  NLHINF_CHECK_NO_HEAP(made = Loop::create(lynx, w, fx::stabilizing_gains<S>()));
  NLHINF_CHECK_NO_HEAP(refused = Loop::create(lynx, w, no_c_omega));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::non_positive_gain);
  const Loop& loop = made.value();

  const Quaternion<S> q = quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)});
  const Vector3<S> omega(S(0.1), S(0.1), S(0.1));
  typename Loop::State x, gradient, f;
  NLHINF_CHECK_NO_HEAP(x = Loop::make_state(q, omega));
  typename Loop::Control u;
  typename Loop::InputMatrix g;
  typename Loop::CertificateMatrix m;
  Certificate<S, 6> certificate;
  SchurComplementTest<S> schur;
  S e = 0, c_eta = 0, h1_squared = 0, h1 = 0, lhs = 0, accessors = 0, c_omega_eps_bound = 0, c_omega_bound = 0;
  NLHINF_CHECK_NO_HEAP(accessors = loop.body().mass() + loop.weights().gamma + loop.gains().c_omega);
  NLHINF_CHECK_NO_HEAP(c_eta = loop.c_eta());
  NLHINF_CHECK_NO_HEAP(e = loop.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(gradient = loop.lyapunov_gradient(x));
  NLHINF_CHECK_NO_HEAP(u = loop.control(x));
  NLHINF_CHECK_NO_HEAP(h1_squared = loop.performance(x).squared());
  NLHINF_CHECK_NO_HEAP(h1 = loop.performance(x).h1());
  NLHINF_CHECK_NO_HEAP(f = loop.drift(x));
  NLHINF_CHECK_NO_HEAP(g = loop.input_matrix());
  NLHINF_CHECK_NO_HEAP(lhs = loop.hjpdi(x));
  NLHINF_CHECK_NO_HEAP(m = loop.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = loop.certificate());
  NLHINF_CHECK_NO_HEAP(schur = loop.schur_test());
  NLHINF_CHECK_NO_HEAP(c_omega_eps_bound = Loop::c_omega_eps_bound(w));
  NLHINF_CHECK_NO_HEAP(c_omega_bound = Loop::c_omega_bound(lynx, w, c_omega_eps_bound));
  CHECK(finite(accessors));
  CHECK(c_eta > S(0));
  CHECK(finite(e));
  CHECK(gradient.allFinite());
  CHECK(u.allFinite());
  CHECK(h1 == Approx(std::sqrt(h1_squared)));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(finite(certificate.lambda_max));
  CHECK(finite(schur.lambda_max_leading));
  CHECK(c_omega_bound == Approx(S(394.54)).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("control: hover velocity loop (Sec. VI.B) allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Loop = HoverVelocityLoop<S>;
  const MassProperties<S> lynx = fx::lynx<S>();
  const DesignWeights<S> w = fx::paper_weights<S>();
  DesignWeights<S> bad = w;
  bad.rho_sigma = S(-1);

  Result<Loop> made = unset<Loop>(), refused = unset<Loop>();
  NLHINF_CHECK_NO_HEAP(made = Loop::create(lynx, w, ControlGains<S>{S(30), S(0), S(0)}));
  NLHINF_CHECK_NO_HEAP(refused = Loop::create(lynx, bad, ControlGains<S>{S(30), S(0), S(0)}));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::non_positive_weight);
  const Loop& loop = made.value();

  const typename Loop::State sigma(S(100), S(100), S(100));
  const Vector3<S> omega(S(0.1), S(0.1), S(0.1));
  typename Loop::State gradient, f;
  typename Loop::Control u;
  typename Loop::InputMatrix g;
  typename Loop::CertificateMatrix m;
  Certificate<S, 3> certificate;
  S e = 0, h1_squared = 0, h1 = 0, lhs = 0, accessors = 0, c_sigma_bound = 0;
  NLHINF_CHECK_NO_HEAP(accessors = loop.body().mass() + loop.weights().gamma + loop.gains().c_sigma);
  NLHINF_CHECK_NO_HEAP(e = loop.lyapunov(sigma));
  NLHINF_CHECK_NO_HEAP(gradient = loop.lyapunov_gradient(sigma));
  NLHINF_CHECK_NO_HEAP(u = loop.control(sigma));
  NLHINF_CHECK_NO_HEAP(h1_squared = loop.performance(sigma).squared());
  NLHINF_CHECK_NO_HEAP(h1 = loop.performance(sigma).h1());
  NLHINF_CHECK_NO_HEAP(f = loop.drift(sigma, omega));
  NLHINF_CHECK_NO_HEAP(g = loop.input_matrix());
  NLHINF_CHECK_NO_HEAP(lhs = loop.hjpdi(sigma, omega));
  NLHINF_CHECK_NO_HEAP(m = loop.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = loop.certificate());
  NLHINF_CHECK_NO_HEAP(c_sigma_bound = Loop::c_sigma_bound(lynx, w));
  CertificateGroups<S> groups;
  NLHINF_CHECK_NO_HEAP(groups = loop.certificate_groups());
  CHECK(groups.lambda_max() == certificate.lambda_max);
  CHECK(finite(accessors));
  CHECK(e > S(0));
  CHECK(gradient.allFinite());
  CHECK(u.allFinite());
  CHECK(h1 == Approx(std::sqrt(h1_squared)));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(certificate.negative_definite());
  CHECK(c_sigma_bound == Approx(S(14.038)).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("control: hover mode, both loops on the 6-DOF state, allocates nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Mode = HoverMode<S>;
  const MassProperties<S> lynx = fx::lynx<S>();
  const DesignWeights<S> w = fx::paper_weights<S>();
  DesignWeights<S> bad = w;
  bad.gamma = S(1);

  const ControlGains<S> gains{S(30), S(600), S(8)};
  Result<Mode> made = unset<Mode>(), refused = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(made = Mode::create(lynx, Trim<S>{}, w, gains));
  NLHINF_CHECK_NO_HEAP(refused = Mode::create(lynx, Trim<S>{}, bad, gains));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::gamma_not_above_rho_u);
  const Mode& mode = made.value();

  const Quaternion<S> q = quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)});
  const typename Mode::State x =
      Mode::state(Deviation<S>{Vector3<S>(S(100), S(100), S(100)), Vector3<S>(S(0.1), S(0.1), S(0.1)), q});
  typename Mode::Control u;
  typename Mode::CertificateMatrix m;
  Certificate<S, 9> certificate;
  CertificateGroups<S> groups;
  S e = 0, h1_squared = 0, lhs = 0, accessors = 0;
  NLHINF_CHECK_NO_HEAP(accessors = mode.velocity_loop().gains().c_sigma + mode.attitude_loop().gains().c_omega);
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(h1_squared = mode.performance(x).squared());
  NLHINF_CHECK_NO_HEAP(lhs = mode.hjpdi(x));
  NLHINF_CHECK_NO_HEAP(m = mode.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = mode.certificate());
  NLHINF_CHECK_NO_HEAP(groups = mode.certificate_groups());
  CHECK(finite(accessors));
  CHECK(finite(e));
  CHECK(u.allFinite());
  CHECK(h1_squared >= S(0));
  CHECK(groups.lambda_max() == Approx(certificate.lambda_max).epsilon(1e-4));
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(certificate.negative_definite());
}

TEMPLATE_TEST_CASE("control: hover velocity loop alone on the 6-DOF state (hover_velocity_only) allocates nothing",
                   "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Mode = HoverVelocityOnlyMode<S>;
  const MassProperties<S> lynx = fx::lynx<S>();
  const DesignWeights<S> w = fx::paper_weights<S>();
  Trim<S> moving;
  moving.velocity(0) = S(1);

  const ControlGains<S> gains{S(30), S(0), S(0)};  // Cσ only: the others are not read
  Result<Mode> made = unset<Mode>(), refused = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(made = Mode::create(lynx, Trim<S>{}, w, gains));
  NLHINF_CHECK_NO_HEAP(refused = Mode::create(lynx, moving, w, gains));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::trim_not_hover);
  const Mode& mode = made.value();

  const Quaternion<S> q = quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)});
  typename Mode::State x, gradient, f, dx;
  Deviation<S> back;
  Vector3<S> coordinates;
  NLHINF_CHECK_NO_HEAP(
      x = Mode::state(Deviation<S>{Vector3<S>(S(100), S(100), S(100)), Vector3<S>(S(0.1), S(0.1), S(0.1)), q}));
  NLHINF_CHECK_NO_HEAP(back = Mode::deviation(x); coordinates = Mode::certificate_coordinates(x));
  const typename Mode::Disturbance d = Mode::Disturbance::Constant(S(0.01));
  typename Mode::Control u;
  typename Mode::InputMatrix g;
  typename Mode::CertificateMatrix m;
  Certificate<S, 3> certificate;
  CertificateGroups<S> groups;
  ControlGains<S> bounds;
  S e = 0, h1 = 0, lhs = 0, accessors = 0;
  NLHINF_CHECK_NO_HEAP(accessors = mode.body().mass() + mode.trim().velocity(0) + mode.weights().gamma +
                                   mode.gains().c_sigma + mode.velocity_loop().gains().c_sigma);
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(gradient = mode.lyapunov_gradient(x));
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(h1 = mode.performance(x).h1());
  NLHINF_CHECK_NO_HEAP(f = mode.drift(x));
  NLHINF_CHECK_NO_HEAP(g = mode.input_matrix());
  NLHINF_CHECK_NO_HEAP(dx = mode.dynamics(x, u, d));
  NLHINF_CHECK_NO_HEAP(lhs = mode.hjpdi(x));
  NLHINF_CHECK_NO_HEAP(m = mode.certificate_matrix());
  NLHINF_CHECK_NO_HEAP(certificate = mode.certificate());
  NLHINF_CHECK_NO_HEAP(groups = mode.certificate_groups());
  NLHINF_CHECK_NO_HEAP(bounds = Mode::gain_bounds(lynx, Trim<S>{}, w, gains));
  CHECK(back.attitude.cwiseEqual(q).all());
  CHECK(coordinates(0) == S(100));
  CHECK(finite(accessors));
  CHECK(e > S(0));
  CHECK(gradient.allFinite());
  CHECK(u.template tail<3>().isZero(S(0)));  // the attitude loop is open
  CHECK(finite(h1));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(dx.allFinite());
  CHECK(finite(lhs));
  CHECK(m.cwiseEqual(certificate.matrix).all());
  CHECK(certificate.negative_definite());
  CHECK(groups.lambda_max() == certificate.lambda_max);
  CHECK(bounds.c_sigma == Approx(S(14.038)).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("control: the open loop (u = 0) allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Mode = OpenLoopMode<S>;
  const NormalizedF16<S> f16;
  DesignWeights<S> w = fx::paper_weights<S>();
  w.gamma = S(0.5);  // not read: the open loop has no H-infinity design
  DesignWeights<S> bad = w;
  bad.rho_omega = S(0);

  Result<Mode> made = unset<Mode>(), refused = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(made = Mode::create(f16.body, f16.trim, w));
  NLHINF_CHECK_NO_HEAP(refused = Mode::create(f16.body, f16.trim, bad));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::non_positive_weight);
  const Mode& mode = made.value();

  typename Mode::State x, f, dx;
  NLHINF_CHECK_NO_HEAP(x = Mode::state(Deviation<S>{Vector3<S>(S(0.1), S(-0.05), S(0.02)),
                                                    Vector3<S>(S(0.01), S(-0.02), S(0.03)), identity_quaternion<S>()}));
  const typename Mode::Disturbance d = Mode::Disturbance::Constant(S(0.01));
  typename Mode::Control u;
  typename Mode::InputMatrix g;
  S e = 0, h1_squared = 0;
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(h1_squared = mode.performance(x).squared());
  NLHINF_CHECK_NO_HEAP(f = mode.drift(x));
  NLHINF_CHECK_NO_HEAP(g = mode.input_matrix());
  NLHINF_CHECK_NO_HEAP(dx = mode.dynamics(x, u, d));
  CHECK(u.isZero(S(0)));
  CHECK(std::isnan(e));
  CHECK(h1_squared > S(0));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(dx.allFinite());
}

namespace {
/// Every entry point of the mode concept (control/mode.hpp) for `Mode`, at a problem it accepts.
template <class Mode>
void mode_allocates_nothing() {
  using S = typename Mode::State::Scalar;
  using P = ModeProperties<Mode>;
  const fx::NormalizedVehicle<S> v = fx::vehicle_for<Mode>();
  const DesignWeights<S> w = fx::paper_weights<S>();
  const ControlGains<S> gains = fx::stabilizing_gains<S>();
  INFO("mode " << P::name);
  Status inputs = Status::non_finite_input;
  Result<Mode> made = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(inputs = validate_mode_inputs<Mode>(v.trim, w, gains));
  NLHINF_CHECK_NO_HEAP(made = Mode::create(v.body, v.trim, w, gains));
  CHECK(inputs == Status::ok);
  REQUIRE(made.ok());
  const Mode& mode = made.value();

  const Deviation<S> deviation{Vector3<S>(S(0.1), S(-0.05), S(0.02)), Vector3<S>(S(0.01), S(-0.02), S(0.03)),
                               quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)})};
  typename Mode::State x, f, dx;
  Deviation<S> back;
  Vector6<S> u;
  typename Mode::InputMatrix g;
  PerformanceParts<S> h;
  S e = 0;
  NLHINF_CHECK_NO_HEAP(x = Mode::state(deviation); back = Mode::deviation(x));
  NLHINF_CHECK_NO_HEAP(u = mode.control(x));
  NLHINF_CHECK_NO_HEAP(e = mode.lyapunov(x));
  NLHINF_CHECK_NO_HEAP(h = mode.performance(x));
  NLHINF_CHECK_NO_HEAP(f = mode.drift(x));
  NLHINF_CHECK_NO_HEAP(g = mode.input_matrix());
  NLHINF_CHECK_NO_HEAP(dx = mode.dynamics(x, u, Vector6<S>::Constant(S(0.01)).eval()));
  CHECK(back.sigma.cwiseEqual(deviation.sigma).all());
  CHECK(u.allFinite());
  CHECK(finite(e) == P::has_lyapunov);
  CHECK(finite(h.squared()));
  CHECK(f.allFinite());
  CHECK(g.allFinite());
  CHECK(dx.allFinite());
  CHECK(int(x.size()) == P::state_size);

  const auto n = Normalization<S>::create(v.body, S(1));  // the identity scales: normalized() twice
  REQUIRE(n.ok());
  Result<Mode> again = unset<Mode>();
  NLHINF_CHECK_NO_HEAP(again = Mode::create(mode.body(), mode.trim(), mode.weights(), mode.gains()));
  REQUIRE(again.ok());
  NLHINF_CHECK_NO_HEAP(again = normalized(mode, n.value()));
  CHECK(again.value().gains().c_sigma == Approx(gains.c_sigma));

  if constexpr (P::has_certificate) {
    S lhs = 0;
    CertificateGroups<S> groups;
    ControlGains<S> bounds, scaled;
    bool negative = false;
    S lambda = 0, coordinates = 0;
    NLHINF_CHECK_NO_HEAP(lhs = mode.hjpdi(x));
    NLHINF_CHECK_NO_HEAP(const auto c = mode.certificate(); lambda = c.lambda_max; negative = c.negative_definite());
    NLHINF_CHECK_NO_HEAP(groups = mode.certificate_groups());
    NLHINF_CHECK_NO_HEAP(coordinates = Mode::certificate_coordinates(x).squaredNorm());
    NLHINF_CHECK_NO_HEAP(bounds = Mode::gain_bounds(v.body, v.trim, w, gains));
    NLHINF_CHECK_NO_HEAP(scaled = scaled_gain_bounds<Mode>(v.body, v.trim, w, S(1.1)));
    S floor = -1;
    NLHINF_CHECK_NO_HEAP(floor = Mode::rate_gain_infimum(v.body, v.trim, w));
    CHECK(floor >= S(0));
    CHECK(lhs < S(0));
    CHECK(negative);
    CHECK(groups.lambda_max() == Approx(lambda).epsilon(1e-4));
    CHECK(coordinates > S(0));
    for (int i = 0; i < 3; ++i) CHECK((bounds[i] > S(0)) == P::gains.uses(i));
    CHECK(finite(scaled.c_sigma));
  }
}
}  // namespace

TEMPLATE_TEST_CASE(
    "control: every registered mode (create, state layout, control, lyapunov, performance, dynamics, hjpdi, "
    "certificate, certificate_groups, gain bounds) and the registry allocate nothing",
    "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  int visited = 0;
  for_each_mode([&](auto tag) {
    using Mode = typename decltype(tag)::template type<S>;
    mode_allocates_nothing<Mode>();
    ++visited;
  });
  CHECK(visited == int(ModeId::count()));

  // The registry: names, lookups and dispatch are compile-time tables, no strings built.
  std::optional<ModeId> found;
  ModeId hover = ModeId::at(0);
  int state_size = 0;
  const char* name = nullptr;
  NLHINF_CHECK_NO_HEAP(found = ModeId::find("velocity_attitude"));
  NLHINF_CHECK_NO_HEAP(hover = ModeId::of<HoverMode>(); name = hover.name());
  NLHINF_CHECK_NO_HEAP(state_size = visit_mode(hover, [](auto tag) {
                         return ModeProperties<typename decltype(tag)::template type<S>>::state_size;
                       }));
  ModeInfo info = mode_info(ModeId::at(0));
  NLHINF_CHECK_NO_HEAP(info = mode_info(hover));
  REQUIRE(found.has_value());
  CHECK(*found == ModeId::of<VelocityAttitudeMode>());
  CHECK(std::string(name) == "hover");
  CHECK(state_size == 10);
  CHECK(info.state_size == 10);
  CHECK(info.gains.count() == 3);
  CHECK(std::string(info.name) == "hover");
}
