// gust/held_noise.hpp: each channel is its own NormalStream scaled by sqrt(π/Δt), so a channel's
// samples do not depend on how many channels the filter has, and the same (seed, run) reproduces
// the same samples.
#include <catch2/catch.hpp>

#include <cmath>

#include "gust/gust_support.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/gauss_markov.hpp"
#include "nlhinf/gust/held_noise.hpp"

using namespace nlhinf;
using namespace nlhinf::gust_test;

namespace {
GaussMarkovFilter<double> gauss_markov(double dt) {
  GaussMarkovParameters<double> p;
  p.intensity.setOnes();
  p.correlation_time.setOnes();
  return GaussMarkovFilter<double>::create(p, dt).value();
}
}  // namespace

TEST_CASE("HeldNoiseSource: channel k is NormalStream(seed, run, k) scaled by sqrt(pi/dt), bit for bit") {
  const DrydenFilter<double> f = DrydenFilter<double>::create(f16_gust(1750), 0.01).value();
  HeldNoiseSource<DrydenFilter<double>> source(77, 4, f);
  CHECK(source.scale() == std::sqrt(pi / 0.01));
  NormalStream streams[4] = {NormalStream(77, 4, 0), NormalStream(77, 4, 1), NormalStream(77, 4, 2),
                             NormalStream(77, 4, 3)};
  for (int k = 0; k < 1000; ++k) {
    const DrydenFilter<double>::Noise n = source.next();
    for (int c = 0; c < 4; ++c) CHECK(n(c) == source.scale() * streams[c].next());
  }
  CHECK(source.samples() == 1000);
}

TEST_CASE("Noise streams are independent of how many channels are used (Dryden 4 vs Gauss-Markov 6)") {
  const DrydenFilter<double> dryden = DrydenFilter<double>::create(f16_gust(500), 0.01).value();
  const GaussMarkovFilter<double> gm = gauss_markov(0.01);
  HeldNoiseSource<DrydenFilter<double>> four(3, 1, dryden);
  HeldNoiseSource<GaussMarkovFilter<double>> six(3, 1, gm);
  HeldNoiseSource<GaussMarkovFilter<double>> shifted(3, 1, gm, 4);  // channels 4..9
  HeldNoiseSource<DrydenFilter<double>> tail(3, 1, dryden, 4);      // channels 4..7
  for (int k = 0; k < 500; ++k) {
    const auto a = four.next();
    const auto b = six.next();
    const auto c = shifted.next();
    const auto d = tail.next();
    CHECK(a == b.head<4>());            // u, v, w, p: the same noise in either model
    CHECK(b.tail<2>() == c.head<2>());  // channels 4, 5
    CHECK(c.head<4>() == d);            // channels 4..7
  }
}

TEST_CASE("HeldNoiseSource: same (seed, run) repeats, another seed or run does not") {
  const GaussMarkovFilter<double> gm = gauss_markov(0.02);
  HeldNoiseSource<GaussMarkovFilter<double>> a(10, 0, gm), b(10, 0, gm), c(11, 0, gm), d(10, 1, gm);
  int equal_c = 0, equal_d = 0;
  for (int k = 0; k < 200; ++k) {
    const auto x = a.next();
    CHECK(x == b.next());
    const auto y = c.next(), z = d.next();
    for (int i = 0; i < 6; ++i) {
      equal_c += x(i) == y(i) ? 1 : 0;
      equal_d += x(i) == z(i) ? 1 : 0;
    }
  }
  CHECK(equal_c == 0);
  CHECK(equal_d == 0);
}

TEST_CASE("HeldNoiseSource for a float filter rounds the double samples to float") {
  GaussMarkovParameters<float> p;
  p.intensity.setOnes();
  p.correlation_time.setOnes();
  const GaussMarkovFilter<float> f = GaussMarkovFilter<float>::create(p, 0.01f).value();
  HeldNoiseSource<GaussMarkovFilter<float>> source(1, 0, f);
  NormalStream s(1, 0, 0);
  const double scale = std::sqrt(double(f.noise_variance()));
  const auto n = source.next();
  CHECK(n(0) == float(scale * s.next()));
}

TEST_CASE("Dryden gusts of a fixed seed are pinned bit for bit (same on gcc and clang, -O0 and -O2)") {
  // The whole chain from seed to gust velocity uses IEEE +, −, ×, ÷ and sqrt only (no libm), so
  // every compiler and optimization level computes the same bits on a non-FMA target; the same
  // value is checked in the -O2 statistics TU.
  // Re-pinned when Γ moved from the block exponential exp([[A, B], [0, 0]]Δt) to Δt φ1(AΔt) B
  // (core/matrix_exponential.hpp): the new Φ and Γ of this filter differ from the old by at most
  // 1 ulp per entry (2.2e-16 relative) and the 1000 gust outputs by at most 7.5e-13 ft/s of 64.5;
  // the new bits are the same with gcc 12 and clang 14 at -O0 and -O2 (was 0x545c8f1a98f8cc27).
  const std::uint64_t h = dryden_fingerprint();
  if (fma_target) {
    WARN("FMA target: the pinned bits hold only with -ffp-contract=off; got " << h);
  } else {
    CHECK(h == 0x1a3b6e90992d6c5cull);
  }
}
