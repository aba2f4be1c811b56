#pragma once
// No-heap proof, core/: every real-time entry point allocates nothing. Each call runs alone in an
// armed window, so a failure names the call; the values are only sanity-checked (tests/core holds
// the correctness tests). Included by no_heap_<scalar>.test.cpp with NLHINF_PROOF_SCALAR defined.
#include "no_heap_common.hpp"

TEMPLATE_TEST_CASE("core: mass properties and normalization allocate nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const InertiaComponents<S> printed = fx::f16_inertia<S>();
  const S nan = std::numeric_limits<S>::quiet_NaN();

  Matrix3<S> im;
  NLHINF_CHECK_NO_HEAP(im = inertia_matrix(printed));
  using Body = MassProperties<S>;
  Result<Body> body = unset<Body>(), from_matrix = unset<Body>(), negative = unset<Body>(), asymmetric = unset<Body>(),
               singular = unset<Body>(), not_finite = unset<Body>(), ill_conditioned = unset<Body>();
  NLHINF_CHECK_NO_HEAP(body = MassProperties<S>::create(S(636.6), printed));
  NLHINF_CHECK_NO_HEAP(from_matrix = MassProperties<S>::create(S(636.6), im));
  NLHINF_CHECK_NO_HEAP(negative = MassProperties<S>::create(S(-1), im));
  Matrix3<S> skew = im;
  skew(0, 1) += S(100);
  NLHINF_CHECK_NO_HEAP(asymmetric = MassProperties<S>::create(S(1), skew));
  NLHINF_CHECK_NO_HEAP(singular = MassProperties<S>::create(S(1), Matrix3<S>::Zero().eval()));
  NLHINF_CHECK_NO_HEAP(not_finite = MassProperties<S>::create(nan, im));
  const Matrix3<S> needle = Vector3<S>(S(1), S(1), S(1e-16)).asDiagonal();  // λmin/λmax below 16 ε
  NLHINF_CHECK_NO_HEAP(ill_conditioned = MassProperties<S>::create(S(1), needle));
  REQUIRE(body.ok());
  CHECK(from_matrix.ok());
  CHECK(negative.status() == Status::non_positive_mass);
  CHECK(asymmetric.status() == Status::inertia_not_symmetric);
  CHECK(singular.status() == Status::inertia_not_positive_definite);
  CHECK(not_finite.status() == Status::non_finite_input);
  CHECK(ill_conditioned.status() == Status::inertia_ill_conditioned);

  S norm = 0, radius = 0;
  NLHINF_CHECK_NO_HEAP(norm = body.value().inertia_norm(); radius = body.value().radius_of_gyration());
  CHECK(norm == Approx(S(63117.98)).epsilon(1e-5));
  CHECK(radius > S(0));

  using Scales = Normalization<S>;
  Result<Scales> scale = unset<Scales>(), zero_speed = unset<Scales>(), with_trim = unset<Scales>(),
                 tiny = unset<Scales>();
  NLHINF_CHECK_NO_HEAP(scale = Normalization<S>::create(body.value(), S(500)));
  NLHINF_CHECK_NO_HEAP(zero_speed = Normalization<S>::create(body.value(), S(0)));
  NLHINF_CHECK_NO_HEAP(with_trim = Normalization<S>::create(body.value(), fx::f16_trim<S>(), S(500)));
  NLHINF_CHECK_NO_HEAP(tiny = Normalization<S>::create(body.value(), std::numeric_limits<S>::denorm_min()));
  REQUIRE(scale.ok());
  CHECK(zero_speed.status() == Status::non_positive_speed);
  CHECK(with_trim.ok());
  CHECK(tiny.status() == Status::scale_not_representable);

  const Normalization<S>& n = scale.value();
  MassProperties<S> unit_body;
  Trim<S> unit_trim;
  ControlGains<S> barred, physical;
  S factors[11] = {};
  NLHINF_CHECK_NO_HEAP(unit_body = n.normalize(body.value()));
  NLHINF_CHECK_NO_HEAP(unit_trim = n.normalize(fx::f16_trim<S>()));
  NLHINF_CHECK_NO_HEAP(barred = n.normalize(fx::paper_gains<S>()));
  NLHINF_CHECK_NO_HEAP(physical = n.to_physical(barred));
  NLHINF_CHECK_NO_HEAP(factors[0] = n.mass(); factors[1] = n.length(); factors[2] = n.speed(); factors[3] = n.time();
                       factors[4] = n.velocity(); factors[5] = n.rate(); factors[6] = n.force();
                       factors[7] = n.moment(); factors[8] = n.inertia(); factors[9] = n.gain_sigma();
                       factors[10] = n.gain_eta() / n.gain_omega_eps());
  CHECK(unit_body.mass() == Approx(S(1)));
  CHECK(unit_body.inertia_norm() == Approx(S(1)));
  CHECK(unit_trim.velocity(0) == Approx(S(1)));
  CHECK(physical.c_sigma == Approx(fx::paper_gains<S>().c_sigma));
  for (const S f : factors) CHECK(std::isfinite(f));
}

TEMPLATE_TEST_CASE("core: rigid-body dynamics, trim and linearization allocate nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const MassProperties<S> body = fx::f16<S>();
  const Trim<S> trim = fx::f16_trim<S>();
  const Vector3<S> sigma(S(10), S(-5), S(3)), omega(S(0.05), S(-0.03), S(0.02));
  const Vector3<S> force(S(100), S(200), S(-300)), moment(S(1000), S(-2000), S(500));

  RigidBodyRates<S> total, perturbation;
  Vector3<S> u0, m0;
  Linearization<S> lin;
  Matrix3<S> s;
  bool finite = false;
  NLHINF_CHECK_NO_HEAP(total = total_dynamics(body, trim.velocity, trim.body_rate, force, moment));
  NLHINF_CHECK_NO_HEAP(perturbation = perturbation_dynamics(body, trim, sigma, omega, force, moment));
  RigidBodyRates<S> regrouped;
  NLHINF_CHECK_NO_HEAP(const PerturbationDynamics<S> eq14(body, trim); regrouped = eq14(sigma, omega, force, moment));
  CHECK(regrouped.velocity.cwiseEqual(perturbation.velocity).all());
  CHECK(regrouped.body_rate.cwiseEqual(perturbation.body_rate).all());
  NLHINF_CHECK_NO_HEAP(u0 = trim_force(body, trim));
  NLHINF_CHECK_NO_HEAP(m0 = trim_moment(body, trim));
  NLHINF_CHECK_NO_HEAP(lin = linearize(body, trim));
  NLHINF_CHECK_NO_HEAP(s = cross_product_matrix(sigma));
  NLHINF_CHECK_NO_HEAP(finite = trim.finite());
  CHECK(finite);
  CHECK(total.velocity.allFinite());
  CHECK(total.body_rate.allFinite());
  CHECK(perturbation.velocity.allFinite());
  CHECK(perturbation.body_rate.allFinite());
  CHECK(u0.allFinite());
  CHECK(m0.allFinite());
  CHECK(lin.a.allFinite());
  CHECK(lin.b1.cwiseEqual(lin.b2).all());
  CHECK(s(0, 1) == -sigma(2));
}

TEMPLATE_TEST_CASE("core: attitude (Euler 3-2-1, quaternion, DCM, geodesic metric) allocates nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const Euler321<S> angles{S(0.5), S(0.2), S(-0.35)};
  const Vector3<S> omega(S(0.1), S(-0.2), S(0.3));

  Quaternion<S> identity, q, dq;
  Euler321<S> back;
  Matrix3<S> dcm_euler, dcm_quaternion;
  S d_quaternion = -1, d_matrix = -1;
  using Q = Quaternion<S>;
  Result<Q> unit = unset<Q>(), zero = unset<Q>(), not_finite = unset<Q>();
  Quaternion<S> from_degrees;
  NLHINF_CHECK_NO_HEAP(from_degrees = quaternion_from_euler_degrees(Vector3<S>(S(30), S(-10), S(20))));
  CHECK(from_degrees.allFinite());
  NLHINF_CHECK_NO_HEAP(identity = identity_quaternion<S>());
  NLHINF_CHECK_NO_HEAP(q = quaternion_from_euler(angles));
  NLHINF_CHECK_NO_HEAP(back = euler_from_quaternion(q));
  NLHINF_CHECK_NO_HEAP(dcm_euler = direction_cosine_matrix(angles));
  NLHINF_CHECK_NO_HEAP(dcm_quaternion = direction_cosine_matrix(q));
  NLHINF_CHECK_NO_HEAP(dq = quaternion_rate(q, omega));
  NLHINF_CHECK_NO_HEAP(d_quaternion = geodesic_distance(q));
  NLHINF_CHECK_NO_HEAP(d_matrix = geodesic_distance(dcm_quaternion));
  NLHINF_CHECK_NO_HEAP(unit = normalize_quaternion((S(3) * q).eval()));
  NLHINF_CHECK_NO_HEAP(zero = normalize_quaternion(Quaternion<S>::Zero().eval()));
  NLHINF_CHECK_NO_HEAP(not_finite =
                           normalize_quaternion(Quaternion<S>::Constant(std::numeric_limits<S>::infinity()).eval()));
  CHECK(identity(0) == S(1));
  CHECK(back.roll == Approx(angles.roll).margin(1e-5));
  CHECK((dcm_euler - dcm_quaternion).cwiseAbs().maxCoeff() < S(1e-5));
  CHECK(dq.allFinite());
  CHECK(d_quaternion == Approx(d_matrix).margin(1e-3));
  CHECK(unit.ok());
  CHECK(zero.status() == Status::zero_quaternion);
  CHECK(not_finite.status() == Status::zero_quaternion);
}

TEMPLATE_TEST_CASE("core: weights, gains, HJPDI, certificates and Schur test allocate nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const DesignWeights<S> w = fx::paper_weights<S>();
  DesignWeights<S> bad = w;
  bad.gamma = S(0.5);

  Status ok_status = Status::non_finite_input, bad_status = Status::ok;
  S coefficient = 0, factor = 0, c_eta = 0;
  const char* text = nullptr;
  NLHINF_CHECK_NO_HEAP(ok_status = validate(w));
  NLHINF_CHECK_NO_HEAP(bad_status = validate(bad));
  NLHINF_CHECK_NO_HEAP(coefficient = w.hjpdi_coefficient(); factor = w.bound_factor());
  NLHINF_CHECK_NO_HEAP(c_eta = attitude_gain_eta(fx::paper_gains<S>(), w));
  Status weight = Status::ok, gains_ok = Status::non_finite_input, gain_refused = Status::ok;
  const ControlGains<S> no_c_omega{S(1), S(0), S(1)};
  NLHINF_CHECK_NO_HEAP(weight = validate_weight(S(-1)));
  NLHINF_CHECK_NO_HEAP(gains_ok = validate(no_c_omega, GainSet{true, false, true}));
  NLHINF_CHECK_NO_HEAP(gain_refused = validate(no_c_omega, GainSet{true, true, true}));
  CHECK(weight == Status::non_positive_weight);
  CHECK(gains_ok == Status::ok);
  CHECK(gain_refused == Status::non_positive_gain);
  NLHINF_CHECK_NO_HEAP(text = describe(Status::gamma_not_above_rho_u));
  CHECK(ok_status == Status::ok);
  CHECK(bad_status == Status::gamma_not_above_rho_u);
  CHECK(coefficient < S(0));
  CHECK(factor > S(0));
  CHECK(c_eta > S(0));
  CHECK(text != nullptr);

  // A 6×6 and a 9×9 symmetric matrix, negative definite, plus one with a positive leading block.
  Matrix6<S> m6 = -Matrix6<S>::Identity();
  m6(0, 4) = m6(4, 0) = S(0.3);
  Matrix<S, 9, 9> m9 = -S(2) * Matrix<S, 9, 9>::Identity();
  m9(1, 7) = m9(7, 1) = S(0.5);
  const Matrix6<S> indefinite = Matrix6<S>::Identity();
  Matrix6<S> with_nan = m6;
  with_nan(2, 2) = std::numeric_limits<S>::quiet_NaN();

  Certificate<S, 6> c6, c_nan;
  Certificate<S, 9> c9;
  SchurComplementTest<S> t6, t9, t_indefinite;
  bool nd6 = false, nd9 = false, nd_indefinite = true;
  NLHINF_CHECK_NO_HEAP(c6 = make_certificate(m6));
  NLHINF_CHECK_NO_HEAP(c9 = make_certificate(m9));
  NLHINF_CHECK_NO_HEAP(c_nan = make_certificate(with_nan));
  NLHINF_CHECK_NO_HEAP(t6 = schur_complement_test<3>(m6); nd6 = t6.negative_definite());
  NLHINF_CHECK_NO_HEAP(t9 = schur_complement_test<6>(m9); nd9 = t9.negative_definite());
  NLHINF_CHECK_NO_HEAP(t_indefinite = schur_complement_test<3>(indefinite);
                       nd_indefinite = t_indefinite.negative_definite());
  CertificateGroups<S> groups;
  S lambda_groups = 0;
  NLHINF_CHECK_NO_HEAP(groups.add(S(-2), S(1), S(0), S(0)); groups.add(S(-1), S(0), S(1), S(0), false);
                       lambda_groups = groups.lambda_max());
  CHECK(lambda_groups == S(-1));
  detail::SymmetricEigenSystem<S, 6> system;
  NLHINF_CHECK_NO_HEAP(system = detail::symmetric_eigen_system(m6));
  CHECK(system.values(5) == Approx(c6.lambda_max));
  CHECK(c6.negative_definite());
  CHECK(c9.negative_definite());
  CHECK(std::isnan(c_nan.lambda_max));
  CHECK(nd6);
  CHECK(nd9);
  CHECK_FALSE(nd_indefinite);

  const Vector6<S> gradient = Vector6<S>::Constant(S(0.5)), drift = Vector6<S>::Constant(S(-1));
  const Matrix6<S> g = Matrix6<S>::Identity();
  S lhs = 0;
  NLHINF_CHECK_NO_HEAP(lhs = hjpdi_left_hand_side<S, 6, 6>(gradient, drift, g, g, S(1), w));
  CHECK(std::isfinite(lhs));
}

TEMPLATE_TEST_CASE(
    "core: Result, constants, phi-functions, matrix exponential and held-input discretization allocate nothing",
    "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  // Result: a value, or a status and no value (std::optional inside: no heap).
  Result<Matrix6<S>> made = unset<Matrix6<S>>(), refused = unset<Matrix6<S>>();
  S trace = 0;
  NLHINF_CHECK_NO_HEAP(made = Matrix6<S>(Matrix6<S>::Identity()); refused = Status::non_positive_mass;
                       trace = made.ok() ? made.value().trace() : S(0));
  CHECK(trace == S(6));
  CHECK(refused.status() == Status::non_positive_mass);
  CHECK_FALSE(refused.ok());
  S pi = 0, degrees = 0;
  NLHINF_CHECK_NO_HEAP(pi = Constants<S>::pi(); degrees = Constants<S>::degrees_per_radian());
  CHECK(pi * degrees == Approx(S(180)));

  // φ0..φ3 of a 12×12 matrix (the size of the Dryden loop's linear block), e^X, and Φ, Γ.
  Matrix<S, 12, 12> x = Matrix<S, 12, 12>::Identity() * S(-0.3);
  x(0, 11) = S(2);
  PhiFunctions<S, 12, 3> phi;
  Matrix<S, 12, 12> e;
  NLHINF_CHECK_NO_HEAP(phi = phi_functions<3>(x));
  NLHINF_CHECK_NO_HEAP(e = matrix_exponential(x));
  REQUIRE(phi.finite);
  CHECK(phi.at_full[0].cwiseEqual(e).all());  // one implementation
  CHECK(phi.at_half[3].allFinite());
  HeldInputDiscretization<S, 8, 4> held;
  const Matrix<S, 8, 8> a = Matrix<S, 8, 8>::Identity() * S(-1);
  const Matrix<S, 8, 4> b = Matrix<S, 8, 4>::Ones();
  NLHINF_CHECK_NO_HEAP(held = discretize_held_input(a, b, S(0.01)));
  CHECK(held.phi.allFinite());
  CHECK(held.gamma.allFinite());
  Matrix<S, 12, 12> with_nan = x;
  with_nan(3, 4) = std::numeric_limits<S>::quiet_NaN();
  NLHINF_CHECK_NO_HEAP(phi = phi_functions<3>(with_nan));
  CHECK_FALSE(phi.finite);
}
