#pragma once
// No-heap proof, gust/: every real-time entry point of the gust model allocates nothing: Philox,
// NormalStream, HeldNoiseSource, the matrix exponential and Van Loan discretization, Dryden and
// Gauss–Markov create (success and refusal), derivative, output, step, and Eq. (56). Included with
// NLHINF_PROOF_SCALAR defined (tests/gust/no_heap.test.cpp instantiates float and double);
// tests/gust holds the correctness tests.
#include "no_heap_common.hpp"

#include <cstdint>

TEMPLATE_TEST_CASE("gust: Philox, NormalStream and HeldNoiseSource allocate nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  Philox4x32::Counter block{};
  NLHINF_CHECK_NO_HEAP(block = Philox4x32::generate({1, 2, 3, 4}, {5, 6}));
  CHECK(block[0] != 0u);

  double draws[4] = {};
  std::uint64_t position = 0;
  NLHINF_CHECK_NO_HEAP(NormalStream s(1, 2, 3); draws[0] = s.next(); draws[1] = s.next(); s.discard(5);
                       draws[2] = s.next(); position = s.draws());
  CHECK(position == 8u);
  for (const double d : draws) CHECK(std::isfinite(d));

  DrydenParameters<S> p{S(500), S(1750), S(21), S(30)};
  const DrydenFilter<S> f = DrydenFilter<S>::create(p, S(0.01)).value();
  typename DrydenFilter<S>::Noise n = DrydenFilter<S>::Noise::Zero();
  NLHINF_CHECK_NO_HEAP(HeldNoiseSource<DrydenFilter<S>> source(7, 1, f); n = source.next(); n += source.next());
  CHECK(n.allFinite());
  CHECK(n.norm() > S(0));
}

TEMPLATE_TEST_CASE("gust: matrix exponential, Dryden and Gauss-Markov filters allocate nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  using Dryden = DrydenFilter<S>;
  using GaussMarkov = GaussMarkovFilter<S>;
  Matrix<S, 12, 12> x = Matrix<S, 12, 12>::Identity() * S(-0.3);
  x(0, 11) = S(2);
  Matrix<S, 12, 12> e;
  NLHINF_CHECK_NO_HEAP(e = matrix_exponential(x));
  CHECK(e.allFinite());
  HeldInputDiscretization<S, 8, 4> held;
  const Matrix<S, 8, 8> a = Matrix<S, 8, 8>::Identity() * S(-1);
  const Matrix<S, 8, 4> b = Matrix<S, 8, 4>::Ones();
  NLHINF_CHECK_NO_HEAP(held = discretize_held_input(a, b, S(0.01)));
  CHECK(held.gamma.allFinite());

  const DrydenParameters<S> p{S(500), S(1750), thunderstorm_intensity(S(1750), UnitSystem::imperial), S(30)};
  const DrydenParameters<S> at_hover{S(0), S(1750), S(21), S(30)};
  // Made once outside the armed window, then again inside it (a Result holds a value or a status;
  // starting from a made one keeps gcc's -Wmaybe-uninitialized quiet about the assignment).
  Result<Dryden> made = Dryden::create(p, S(0.01)), hover = Dryden::create(at_hover, S(0.01));
  NLHINF_CHECK_NO_HEAP(made = Dryden::create(p, S(0.01)));
  NLHINF_CHECK_NO_HEAP(hover = Dryden::create(at_hover, S(0.01)));
  REQUIRE(made.ok());
  CHECK(hover.status() == Status::non_positive_speed);
  const Dryden& f = made.value();
  typename Dryden::State state = Dryden::State::Ones(), dx, next;
  const typename Dryden::Noise n = Dryden::Noise::Ones();
  typename Dryden::Output y;
  S accessors = 0;
  NLHINF_CHECK_NO_HEAP(dx = f.derivative(state, n));
  NLHINF_CHECK_NO_HEAP(y = f.output(state));
  NLHINF_CHECK_NO_HEAP(next = f.step(state, n));
  NLHINF_CHECK_NO_HEAP(accessors = f.noise_variance() + f.sample_time() + f.a()(0, 0) + f.b()(0, 0) + f.c()(0, 0) +
                                   f.phi()(0, 0) + f.gamma()(0, 0) + f.parameters().speed);
  CHECK(dx.allFinite());
  CHECK(y.allFinite());
  CHECK(next.allFinite());
  CHECK(std::isfinite(accessors));

  GaussMarkovParameters<S> gp;
  gp.intensity.setOnes();
  gp.correlation_time.setOnes();
  Result<GaussMarkov> gm = GaussMarkov::create(gp, S(0.01)), bad = GaussMarkov::create(gp, S(0));
  NLHINF_CHECK_NO_HEAP(gm = GaussMarkov::create(gp, S(0.01)));
  NLHINF_CHECK_NO_HEAP(bad = GaussMarkov::create(gp, S(0)));
  REQUIRE(gm.ok());
  CHECK(bad.status() == Status::non_positive_sample_time);
  typename GaussMarkov::State gs = GaussMarkov::State::Ones(), gdx, gnext;
  typename GaussMarkov::Output gy;
  NLHINF_CHECK_NO_HEAP(gdx = gm.value().derivative(gs, gs); gy = gm.value().output(gs);
                       gnext = gm.value().step(gs, gs));
  CHECK(gdx.allFinite());
  CHECK(gy.allFinite());
  CHECK(gnext.allFinite());
}

TEMPLATE_TEST_CASE("gust: Eq. (56) disturbance allocates nothing", "[no-heap]", NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const MassProperties<S> body = fx::f16<S>();
  const Trim<S> trim = fx::f16_trim<S>();
  const Vector6<S> gust = (Vector6<S>() << S(10), S(-5), S(3), S(0.01), S(-0.02), S(0.03)).finished();
  Vector6<S> d;
  NLHINF_CHECK_NO_HEAP(d = gust_disturbance(body, trim, trim.velocity, trim.body_rate, gust));
  CHECK(d.allFinite());
}
