// gust/philox.hpp and gust/portable_math.hpp: Philox4x32-10 bit-for-bit against Random123 (the
// reference implementation, used only here) and its published known-answer vectors; NormalStream
// is deterministic, standard normal, and independent across channels, runs and seeds.
#include <catch2/catch.hpp>

#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "gust/gust_support.hpp"
#include "nlhinf/gust/philox.hpp"
#include "nlhinf/gust/portable_math.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;

namespace {

// Random123's tests/kat_vectors, the three "philox4x32 10" lines: counter (4 words), key (2 words),
// expected output (4 words).
struct KnownAnswer {
  Philox4x32::Counter counter;
  Philox4x32::Key key;
  Philox4x32::Counter expected;
};
constexpr KnownAnswer known_answers[3] = {
    {{0x00000000, 0x00000000, 0x00000000, 0x00000000},
     {0x00000000, 0x00000000},
     {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
    {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
     {0xffffffff, 0xffffffff},
     {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
    {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
     {0xa4093822, 0x299f31d0},  // digits of π
     {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
};

constexpr bool same(const Philox4x32::Counter& a, const Philox4x32::Counter& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
}
// generate() is constexpr: the known answers hold at compile time too.
static_assert(same(Philox4x32::generate(known_answers[0].counter, known_answers[0].key), known_answers[0].expected));
static_assert(same(Philox4x32::generate(known_answers[2].counter, known_answers[2].key), known_answers[2].expected));

Philox4x32::Counter reference(const Philox4x32::Counter& c, const Philox4x32::Key& k) {
  r123::Philox4x32 philox;
  const r123::Philox4x32::ctr_type ctr = {{c[0], c[1], c[2], c[3]}};
  const r123::Philox4x32::key_type key = {{k[0], k[1]}};
  const r123::Philox4x32::ctr_type out = philox(ctr, key);
  return {out[0], out[1], out[2], out[3]};
}

std::uint64_t bits_of(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// FNV-1a over the bit patterns of the first n draws of a stream.
std::uint64_t fingerprint(NormalStream s, int n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t b = bits_of(s.next());
    for (int byte = 0; byte < 8; ++byte) {
      h ^= (b >> (8 * byte)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}

std::vector<double> draws(NormalStream s, int n) {
  std::vector<double> v(std::size_t(n), 0.0);
  for (double& x : v) x = s.next();
  return v;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= double(a.size());
  mb /= double(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

TEST_CASE("Philox4x32-10 reproduces Random123's published known-answer vectors") {
  for (const KnownAnswer& k : known_answers) {
    const Philox4x32::Counter out = Philox4x32::generate(k.counter, k.key);
    for (int i = 0; i < 4; ++i) CHECK(out[std::size_t(i)] == k.expected[std::size_t(i)]);
    // And so does the reference implementation itself (the vectors are read right).
    CHECK(same(reference(k.counter, k.key), k.expected));
  }
}

TEST_CASE("Philox4x32-10 is bit-for-bit Random123's philox4x32 on 100 000 random counters and keys") {
  test::Random rng(123);
  int mismatches = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t a = rng.bits(), b = rng.bits(), c = rng.bits();
    const Philox4x32::Counter ctr = {std::uint32_t(a), std::uint32_t(a >> 32), std::uint32_t(b),
                                     std::uint32_t(b >> 32)};
    const Philox4x32::Key key = {std::uint32_t(c), std::uint32_t(c >> 32)};
    if (!same(Philox4x32::generate(ctr, key), reference(ctr, key))) ++mismatches;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("Portable log, sin, cos and cbrt agree with libm to a few ulp") {
  // They replace libm so that results do not depend on it; accuracy only needs to be that of a
  // good libm (≤ 1 ulp) within a small factor: 4 ulp.
  test::Random rng(7);
  double worst_log = 0, worst_sin = 0, worst_cos = 0, worst_cbrt = 0;
  for (int i = 0; i < 200000; ++i) {
    const double u = NormalStream::uniform(std::uint32_t(rng.bits()), std::uint32_t(rng.bits()));  // (0, 1]
    const double x = i % 2 == 0 ? u : std::ldexp(u, int(rng.uniform(-60, 60)));
    const double l = std::log(x);
    if (l != 0)
      worst_log = std::max(worst_log, std::abs(detail::portable_log(x) - l) / (std::abs(l) * 0x1.0p-52));
    else
      CHECK(detail::portable_log(x) == 0.0);
    const double psi = rng.uniform(-0.7853981633974483, 0.7853981633974483);
    double s = 0, c = 0;
    detail::portable_sin_cos_quarter(psi, s, c);
    worst_sin = std::max(worst_sin, std::abs(s - std::sin(psi)) / (std::abs(std::sin(psi)) * 0x1.0p-52));
    worst_cos = std::max(worst_cos, std::abs(c - std::cos(psi)) / (std::cos(psi) * 0x1.0p-52));
    const double y = std::ldexp(1 + u, int(rng.uniform(-300, 300)));
    worst_cbrt = std::max(worst_cbrt, std::abs(detail::portable_cbrt(y) - std::cbrt(y)) / (std::cbrt(y) * 0x1.0p-52));
  }
  INFO("worst relative errors in ulp: log " << worst_log << ", sin " << worst_sin << ", cos " << worst_cos << ", cbrt "
                                            << worst_cbrt);
  CHECK(worst_log < 4);
  CHECK(worst_sin < 4);
  CHECK(worst_cos < 4);
  CHECK(worst_cbrt < 4);
  CHECK(detail::portable_log(1.0) == 0.0);
  CHECK(detail::portable_log(0x1.0p-53) == Approx(-53 * std::log(2.0)).epsilon(1e-15));
  CHECK(detail::portable_cbrt(27.0) == Approx(3.0).epsilon(1e-15));
  CHECK(detail::portable_cbrt(0.0) == 0.0);
  CHECK(std::isnan(detail::portable_cbrt(-1.0)));
}

TEST_CASE("NormalStream uniforms take 53 bits exactly and lie in 0 < u <= 1") {
  CHECK(NormalStream::uniform(0, 0) == 0x1.0p-53);
  CHECK(NormalStream::uniform(0xffffffffu, 0xffffffffu) == 1.0);
  CHECK(NormalStream::uniform(0x80000000u, 0) == 0.5 + 0x1.0p-53);
  CHECK(NormalStream::uniform(0, 0x7ffu) == 0x1.0p-53);  // the 11 low bits are dropped
  CHECK(NormalStream::uniform(0, 0x800u) == 2 * 0x1.0p-53);
}

TEST_CASE("NormalStream: same (seed, run, channel) gives the identical sequence, pinned bit for bit") {
  const NormalStream a(20240601u, 3, 2);
  NormalStream b(20240601u, 3, 2), c(20240601u, 3, 2);
  for (int i = 0; i < 1000; ++i) CHECK(bits_of(b.next()) == bits_of(c.next()));
  CHECK(b.draws() == 1000);
  // The first 4096 draws, bit for bit, as gcc and clang (and any IEEE-754 platform without FMA
  // contraction, whatever its libm) compute them: a change of the transform or of the counter
  // layout shows here.
  NormalStream first(1, 0, 0);
  const double x0 = first.next(), x1 = first.next();
  if (gust_test::fma_target) {
    WARN("FMA target: the pinned bits hold only with -ffp-contract=off");
  } else {
    CHECK(fingerprint(a, 4096) == 0xd79cfa9d57175df8ull);
    CHECK(bits_of(x0) == 0xbfddec85db3e63a8ull);
    CHECK(bits_of(x1) == 0x3fbe26be8f1a8c05ull);
  }
  CHECK(x0 == Approx(-0.46756121073263524).epsilon(1e-15));
  CHECK(x1 == Approx(0.11777869218580868).epsilon(1e-15));
}

TEST_CASE("NormalStream::discard(n) skips exactly n draws") {
  for (const std::uint64_t n : {0ull, 1ull, 2ull, 7ull, 1000ull, 1001ull}) {
    NormalStream drawn(5, 6, 7), skipped(5, 6, 7);
    for (std::uint64_t i = 0; i < n; ++i) (void)drawn.next();
    skipped.discard(n);
    CHECK(skipped.draws() == n);
    for (int i = 0; i < 5; ++i) CHECK(bits_of(skipped.next()) == bits_of(drawn.next()));
  }
  NormalStream odd(5, 6, 7);
  (void)odd.next();
  odd.discard(2);
  NormalStream reference_stream(5, 6, 7);
  reference_stream.discard(3);
  CHECK(bits_of(odd.next()) == bits_of(reference_stream.next()));
}

TEST_CASE("NormalStream draws are standard normal: mean, variance, skewness, kurtosis, quantiles") {
  // 10⁶ independent draws: standard errors are 1e-3 (mean), 1.4e-3 (variance), 2.4e-3 (skewness),
  // 4.9e-3 (excess kurtosis); every bound below is 5 standard errors. The quantile fractions have
  // standard errors sqrt(F(1 − F)/n) ≤ 5e-4; bound 5 of them.
  const int n = 1000000;
  const std::vector<double> x = draws(NormalStream(42, 0, 0), n);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (const double v : x) {
    m1 += v;
    m2 += v * v;
    m3 += v * v * v;
    m4 += v * v * v * v;
  }
  m1 /= n;
  m2 /= n;
  m3 /= n;
  m4 /= n;
  CHECK(std::abs(m1) < 5e-3);
  CHECK(std::abs(m2 - 1) < 5 * std::sqrt(2.0 / n));
  CHECK(std::abs(m3) < 5 * std::sqrt(6.0 / n));
  CHECK(std::abs(m4 - 3) < 5 * std::sqrt(24.0 / n));
  for (const double z : {-3.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0}) {
    long below = 0;
    for (const double v : x) below += v < z ? 1 : 0;
    const double expected = 0.5 * std::erfc(-z / std::sqrt(2.0));
    const double fraction = double(below) / n;
    INFO("z = " << z);
    CHECK(std::abs(fraction - expected) < 5 * std::sqrt(expected * (1 - expected) / n) + 1e-6);
  }
  // Consecutive draws are uncorrelated: within a Box–Muller pair (x[2i], x[2i+1]) and across
  // pairs (x[2i+1], x[2i+2]).
  std::vector<double> first(std::size_t(n / 2 - 1)), second(first.size()), third(first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    first[i] = x[2 * i];
    second[i] = x[2 * i + 1];
    third[i] = x[2 * i + 2];
  }
  CHECK(std::abs(correlation(first, second)) < 5 / std::sqrt(n / 2.0));
  CHECK(std::abs(correlation(second, third)) < 5 / std::sqrt(n / 2.0));
}

TEST_CASE("NormalStream: channels, runs and seeds give different, uncorrelated streams") {
  // Sample correlation of independent series of length n has standard deviation 1/sqrt(n);
  // bound 5/sqrt(n) = 0.016.
  const int n = 100000;
  const std::vector<double> base = draws(NormalStream(1, 0, 0), n);
  const std::vector<std::vector<double>> others = {
      draws(NormalStream(1, 0, 1), n),            // next channel
      draws(NormalStream(1, 1, 0), n),            // next run
      draws(NormalStream(2, 0, 0), n),            // next seed
      draws(NormalStream(1ull << 32, 0, 0), n),   // seed differing only in its high word
      draws(NormalStream(1, 0, 0xffffffffu), n),  // far channel
  };
  for (std::size_t k = 0; k < others.size(); ++k) {
    INFO("stream " << k);
    int equal = 0;
    for (int i = 0; i < n; ++i) equal += bits_of(base[std::size_t(i)]) == bits_of(others[k][std::size_t(i)]) ? 1 : 0;
    CHECK(equal == 0);
    CHECK(std::abs(correlation(base, others[k])) < 5 / std::sqrt(double(n)));
  }
}
