#pragma once
/// @file
/// Portable random numbers for the gust model: the counter-based generator Philox4x32-10
/// (Salmon, Moraes, Dror, Shaw, "Parallel Random Numbers: As Easy as 1, 2, 3", SC11, 2011) and
/// NormalStream, one independent standard-normal stream per (seed, run, channel).
///
/// Same inputs give the same bits on every compiler and standard library: Philox is integer
/// arithmetic, uniforms take 53 bits exactly, and the normal transform (Box–Muller) uses only
/// IEEE-754 +, −, ×, ÷, std::sqrt and the exact std::frexp (gust/portable_math.hpp), never libm's
/// log/sin/cos nor std::normal_distribution (whose algorithm the standard leaves open). The one
/// condition: no FMA contraction (-ffp-contract=off on FMA targets) and no -ffast-math.

#include <array>
#include <cstdint>

#include "nlhinf/gust/portable_math.hpp"

namespace nlhinf {

/// Philox4x32-10: a keyed bijection of 128-bit counters (Salmon et al. 2011, Sec. 5.1), bit-for-bit
/// Random123's philox4x32 (tested against it and against Random123's kat_vectors).
struct Philox4x32 {
  using Counter = std::array<std::uint32_t, 4>;
  using Key = std::array<std::uint32_t, 2>;

  static constexpr std::uint32_t multiplier0 = 0xD2511F53u;  ///< M0 of the S-box (Salmon et al., Table 2)
  static constexpr std::uint32_t multiplier1 = 0xCD9E8D57u;  ///< M1
  static constexpr std::uint32_t weyl0 = 0x9E3779B9u;        ///< key schedule: golden ratio
  static constexpr std::uint32_t weyl1 = 0xBB67AE85u;        ///< key schedule: √3 − 1
  static constexpr int rounds = 10;

  /// The 128-bit output block for `counter` under `key`: ten rounds of
  ///   (x0, x1, x2, x3) ← (hi(M1·x2) ⊕ x1 ⊕ k0, lo(M1·x2), hi(M0·x0) ⊕ x3 ⊕ k1, lo(M0·x0)),
  /// the key bumped by the Weyl constants between rounds.
  [[nodiscard]] static constexpr Counter generate(Counter counter, Key key) noexcept {
    for (int round = 0; round < rounds; ++round) {
      if (round > 0) {
        key[0] += weyl0;
        key[1] += weyl1;
      }
      const std::uint64_t p0 = std::uint64_t(multiplier0) * counter[0];
      const std::uint64_t p1 = std::uint64_t(multiplier1) * counter[2];
      const Counter next = {std::uint32_t(p1 >> 32) ^ counter[1] ^ key[0], std::uint32_t(p1),
                            std::uint32_t(p0 >> 32) ^ counter[3] ^ key[1], std::uint32_t(p0)};
      counter = next;
    }
    return counter;
  }
};

/// An endless stream of independent standard-normal doubles, a pure function of
/// (seed, run, channel, index): key = (seed mod 2³², seed / 2³²); the i-th Philox block of a
/// stream has counter (i mod 2³², i / 2³², channel, run). Distinct (run, channel) pairs use
/// disjoint counters under the same key, so their streams are independent and a stream does not
/// depend on how many other channels exist; different seeds use different keys.
///
/// Each block (128 bits) gives two uniforms of 53 bits, u = (j + 1)·2⁻⁵³ ∈ (0, 1], and two
/// normals by Box–Muller: r = sqrt(−2 ln u1), angle θ = 2π u2 − π/4 (a uniform angle: Box–Muller
/// only needs θ uniform on the circle; the offset lets the quadrant come exactly from the top two
/// bits of u2 and sin, cos be evaluated on [−π/4, π/4]). Output: r cos θ, then r sin θ.
class NormalStream {
 public:
  /// The stream of `channel` in `run` under `seed`, positioned at its first draw.
  NormalStream(std::uint64_t seed, std::uint32_t run, std::uint32_t channel) noexcept
      : key_{std::uint32_t(seed), std::uint32_t(seed >> 32)}, run_(run), channel_(channel) {}

  /// The next standard-normal draw.
  [[nodiscard]] double next() noexcept {
    if ((draws_ & 1u) == 0) {
      double first = 0;
      pair(draws_ >> 1, first, second_);
      ++draws_;
      return first;
    }
    ++draws_;
    return second_;
  }

  /// How many draws next() has returned (the stream's position).
  [[nodiscard]] std::uint64_t draws() const noexcept { return draws_; }

  /// Skips n draws in O(1) (the generator is counter-based): discard(n) then next() equals the
  /// (draws() + n + 1)-th draw.
  void discard(std::uint64_t n) noexcept {
    const std::uint64_t target = draws_ + n;
    draws_ = target & ~std::uint64_t(1);
    if ((target & 1u) != 0) (void)next();
  }

  /// The uniform (j + 1)·2⁻⁵³ ∈ (0, 1] of the 53 high bits j of the 64-bit word (hi, lo).
  [[nodiscard]] static double uniform(std::uint32_t hi, std::uint32_t lo) noexcept {
    const std::uint64_t j = ((std::uint64_t(hi) << 32) | lo) >> 11;
    return double(j + 1) * 0x1.0p-53;  // exact: j + 1 ≤ 2⁵³
  }

  /// The two normals of block `block` of this stream (Box–Muller, see the class comment).
  void pair(std::uint64_t block, double& first, double& second) const noexcept {
    using std::sqrt;
    const Philox4x32::Counter ctr = {std::uint32_t(block), std::uint32_t(block >> 32), channel_, run_};
    const Philox4x32::Counter w = Philox4x32::generate(ctr, key_);
    const double u1 = uniform(w[0], w[1]);
    const double radius = sqrt(-2.0 * detail::portable_log(u1));  // u1 ∈ (0, 1]: radius ∈ [0, 8.58]
    // Angle from the 53 bits of the second word: quadrant k (top 2 bits), and within it
    // g ∈ (−½, ½) from the other 51 bits, all exact; θ = k·π/2 + (π/2)·g.
    const std::uint64_t j2 = ((std::uint64_t(w[2]) << 32) | w[3]) >> 11;
    const unsigned quadrant = unsigned(j2 >> 51);
    const double g = (double(j2 & ((std::uint64_t(1) << 51) - 1)) + 0.5) * 0x1.0p-51 - 0.5;  // exact
    double s = 0, c = 0;
    detail::portable_sin_cos_quarter(1.57079632679489661923 * g, s, c);
    double cos_theta = c, sin_theta = s;
    switch (quadrant) {  // rotate by k quarter turns: exact
      case 1:
        cos_theta = -s;
        sin_theta = c;
        break;
      case 2:
        cos_theta = -c;
        sin_theta = -s;
        break;
      case 3:
        cos_theta = s;
        sin_theta = -c;
        break;
      default: break;
    }
    first = radius * cos_theta;
    second = radius * sin_theta;
  }

 private:
  Philox4x32::Key key_;
  std::uint32_t run_;
  std::uint32_t channel_;
  std::uint64_t draws_ = 0;
  double second_ = 0;  // the pair's second normal, returned by the next odd draw
};

}  // namespace nlhinf
