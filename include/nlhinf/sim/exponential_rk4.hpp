#pragma once
/// @file
/// `exponential_rk4`: the exponential time-differencing fourth-order Runge–Kutta method of Cox &
/// Matthews ("Exponential time differencing for stiff systems", J. Comput. Phys. 176, 2002,
/// Eqs. 26–29) for a closed loop ẋ = f(x, n) with the gust noise n held over each step.
///
/// Why: the certified gains make the rate loop stiff (F-16, 1.1 × the bounds of Eq. 30: spectral
/// radius ≈ 1.2e3 /s), so classical RK4 needs ≈ 18 steps per 0.01 s hold only to stay stable. Here
/// the loop is split as f(x, n) = L (x − x_ref) + N(x, n), L = ∂f/∂x at the trim x_ref (zero
/// deviation, identity attitude, zero gust state, n = 0), and L is integrated exactly through
/// e^{Lh} and the φ-functions: the stiffness costs nothing, the step is limited by the accuracy of
/// the small remainder N (the nonlinear terms, the held noise). The method is exact for
/// ẋ = L x + c with c constant, so the gust filters (linear, input held) come out exact, and the
/// closed loop linearized at the trim too.
///
/// L covers the vehicle (σ, ω and q when the law has attitude) and the gust filters together, with
/// the coupling of the gust into the vehicle (the linear part of Eq. 56): the response to the
/// gust, smooth but fast (filter poles up to πV/(3b) ≈ 17.5 /s), is then exact too, and N holds
/// only products of small deviations (measured: leaving the coupling in N costs a factor ~700 in
/// accuracy at one step per hold). L is zero on the four quadrature integrals, where the method
/// reduces to classical RK4. L is found by central differences of f; its accuracy does not affect
/// the method's (N is f − L(x − x_ref) with the same L), only how much stiffness is removed.
///
/// Coefficients for a step h (with M = hL, φ0(M) = e^M, φ_{k+1}(M) = Σ_j M^j/(j + k + 1)!):
///   E = e^M, E2 = e^{M/2}, Q = (h/2) φ1(M/2),
///   f1 = h (φ1 − 3φ2 + 4φ3)(M), f2 = h (φ2 − 2φ3)(M), f3 = h (4φ3 − φ2)(M)
/// by scaling and squaring of the φ-functions (ExponentialBlock::compute). One step from x
/// (d = x − x_ref):
///   a = x_ref + E2 d + Q N(x),           b = x_ref + E2 d + Q N(a),
///   c = x_ref + E2 (a − x_ref) + Q (2N(b) − N(x)),
///   x⁺ = x_ref + E d + f1 N(x) + 2 f2 (N(a) + N(b)) + f3 N(c).
///
/// Real-time grade for the stepping (Eigen only, noexcept, fixed-size, no heap); computing the
/// coefficients is a setup step (≈ 30 products of matrices of up to 18 × 18), once per step size.

#include <cmath>
#include <limits>
#include <utility>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/status.hpp"

namespace nlhinf::sim {

/// The ETDRK4 matrices of one linear block of size N for one step size.
template <class Scalar, int N>
struct ExponentialBlock {
  using Square = Matrix<Scalar, N, N>;
  Square e = Square::Zero(), e_half = Square::Zero(), q = Square::Zero();
  Square f1 = Square::Zero(), f2 = Square::Zero(), f3 = Square::Zero();
  Square h_phi1 = Square::Zero();  ///< h φ1(M) = f1 + 4 f2 + f3: the weight of a constant N

  /// The coefficients of L for step h (see the file comment); NaN when L h is not finite.
  ///
  /// Scaling and squaring for the φ-functions (Skaflestad & Wright, "The scaling and modified
  /// squaring method for matrix functions related to the exponential", Appl. Numer. Math. 59,
  /// 2009): with Y = M/2^s, s ≥ 1 and ‖Y‖₁ ≤ 1, φ3(Y) by the degree-18 Taylor polynomial
  /// (truncation < 1/19! relative), φ_k(Y) = I/k! + Y φ_{k+1}(Y) for k = 2, 1, 0, then s doublings
  ///   φ_k(2Z) = 2^−k [φ0(Z) φ_k(Z) + Σ_{j=1..k} φ_j(Z)/(k − j)!],
  /// the one before last giving e^{M/2} and φ1(M/2).
  [[nodiscard]] static ExponentialBlock compute(const Square& l, Scalar h) noexcept {
    ExponentialBlock c;
    if constexpr (N > 0) {
      // Plain loops rather than Eigen products and expressions: this runs once per run, and the
      // loops compile in a fraction of the time (this header is instantiated for every loop type).
      using Array = Scalar[N][N];
      struct Work {
        Array y, p0, p1, p2, p3, t0, t1, t2, t3;
      };
      Work w{};  // every entry is written before it is read; zeroed once per step size
      const auto multiply = [](const Array& a, const Array& b, Array& out) noexcept {
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) {
            Scalar sum(0);
            for (int k = 0; k < N; ++k) sum += a[i][k] * b[k][j];
            out[i][j] = sum;
          }
      };
      const auto store = [](const Array& a, Scalar scale, Square& out) noexcept {
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) out(i, j) = scale * a[i][j];
      };
      Scalar norm(0);  // ‖hL‖₁
      bool finite = true;
      for (int j = 0; j < N; ++j) {
        Scalar column(0);
        for (int i = 0; i < N; ++i) {
          const Scalar m = l(i, j) * h;
          finite = finite && std::isfinite(static_cast<double>(m));
          column += m < Scalar(0) ? -m : m;
        }
        norm = column > norm ? column : norm;
      }
      if (!finite) {
        c.e = c.e_half = c.q = c.f1 = c.f2 = c.f3 = c.h_phi1 =
            Square::Constant(std::numeric_limits<Scalar>::quiet_NaN());
        return c;
      }
      int s = 1;
      Scalar scale = Scalar(0.5);
      while (norm * scale > Scalar(1) && s < 2100) {
        scale *= Scalar(0.5);
        ++s;
      }
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.y[i][j] = l(i, j) * h * scale;
      constexpr int degree = 18;
      // φ3(Y) = Σ_j Y^j/(j + 3)!, Horner: 1/3! (I + Y/4 (I + Y/5 (… (I + Y/(degree + 3))))).
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.p3[i][j] = i == j ? Scalar(1) : Scalar(0);
      for (int k = degree; k >= 1; --k) {
        multiply(w.y, w.p3, w.t0);
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) w.p3[i][j] = (i == j ? Scalar(1) : Scalar(0)) + w.t0[i][j] / Scalar(k + 3);
      }
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.p3[i][j] /= Scalar(6);
      // φ_k(Y) = I/k! + Y φ_{k+1}(Y), k = 2, 1, 0.
      multiply(w.y, w.p3, w.t0);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.p2[i][j] = (i == j ? Scalar(0.5) : Scalar(0)) + w.t0[i][j];
      multiply(w.y, w.p2, w.t0);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.p1[i][j] = (i == j ? Scalar(1) : Scalar(0)) + w.t0[i][j];
      multiply(w.y, w.p1, w.t0);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) w.p0[i][j] = (i == j ? Scalar(1) : Scalar(0)) + w.t0[i][j];
      for (int step = 0; step < s; ++step) {
        if (step + 1 == s) {  // the φ's at M/2
          store(w.p0, Scalar(1), c.e_half);
          store(w.p1, h / Scalar(2), c.q);
        }
        multiply(w.p0, w.p3, w.t3);
        multiply(w.p0, w.p2, w.t2);
        multiply(w.p0, w.p1, w.t1);
        multiply(w.p0, w.p0, w.t0);
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) {
            const Scalar q1 = w.p1[i][j], q2 = w.p2[i][j], q3 = w.p3[i][j];
            w.p3[i][j] = (w.t3[i][j] + q1 / Scalar(2) + q2 + q3) / Scalar(8);
            w.p2[i][j] = (w.t2[i][j] + q1 + q2) / Scalar(4);
            w.p1[i][j] = (w.t1[i][j] + q1) / Scalar(2);
            w.p0[i][j] = w.t0[i][j];
          }
      }
      store(w.p0, Scalar(1), c.e);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
          const Scalar q1 = w.p1[i][j], q2 = w.p2[i][j], q3 = w.p3[i][j];
          c.f1(i, j) = h * (q1 - Scalar(3) * q2 + Scalar(4) * q3);
          c.f2(i, j) = h * (q2 - Scalar(2) * q3);
          c.f3(i, j) = h * (Scalar(4) * q3 - q2);
          c.h_phi1(i, j) = h * q1;
        }
    } else {
      (void)l;
      (void)h;
    }
    return c;
  }

  [[nodiscard]] bool finite() const noexcept {
    if constexpr (N > 0) {
      return nlhinf::detail::all_finite(e) && nlhinf::detail::all_finite(e_half) && nlhinf::detail::all_finite(q) &&
             nlhinf::detail::all_finite(f1) && nlhinf::detail::all_finite(f2) && nlhinf::detail::all_finite(f3) &&
             nlhinf::detail::all_finite(h_phi1);
    } else {
      return true;
    }
  }
};

/// ETDRK4 for a sim::ClosedLoop (or any System with the same state layout: Scalar, State, Noise,
/// size, gust_index, gust_size, derivative(x, n), initial_state(σ, ω, q)).
template <class Loop>
class ExponentialRk4 {
 public:
  using Scalar = typename Loop::Scalar;
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;
  /// The linear block: the vehicle (σ, ω and q) and the gust filters; the quadratures after it.
  static constexpr int linear_size = Loop::gust_index + Loop::gust_size;
  using Block = ExponentialBlock<Scalar, linear_size>;
  using Jacobian = typename Block::Square;

  /// The coefficients of one step size.
  struct Coefficients {
    Scalar h = Scalar(0);
    Block block;
  };

  ExponentialRk4() noexcept = default;

  /// Linearizes `loop` at its trim and computes the coefficients for steps of h. The loop is
  /// copied (a small value type). Status::non_finite_input when L or a coefficient is not finite,
  /// Status::non_positive_sample_time when h is not a finite number > 0.
  [[nodiscard]] static Result<ExponentialRk4> create(const Loop& loop, Scalar h) noexcept {
    ExponentialRk4 r;
    if (!(h > Scalar(0)) || !std::isfinite(static_cast<double>(h))) return {Status::non_positive_sample_time, r};
    r.loop_ = loop;
    r.reference_ = loop.initial_state(Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero(), identity_quaternion<Scalar>());
    const Noise zero = Noise::Zero();
    // Central differences with step 1e-6 (the reference entries are 0 or 1): truncation
    // O(1e-12 |f'''|), rounding O(1e-10 |f|). Either only moves a little stiffness from L to N.
    for (int j = 0; j < linear_size; ++j) {
      State plus = r.reference_, minus = r.reference_;
      plus(j) += Scalar(1e-6);
      minus(j) -= Scalar(1e-6);
      const State column = (loop.derivative(plus, zero) - loop.derivative(minus, zero)) / Scalar(2e-6);
      r.l_.col(j) = column.template head<linear_size>();
    }
    if (!nlhinf::detail::all_finite(r.l_)) return {Status::non_finite_input, r};
    // step() relies on the gust filters not seeing the vehicle (ClosedLoop's gust models).
    if constexpr (Loop::gust_size > 0 && Loop::gust_index > 0)
      if (!r.l_.template bottomLeftCorner<Loop::gust_size, Loop::gust_index>().isZero(Scalar(0)))
        return {Status::non_finite_input, r};
    r.main_ = r.coefficients(h);
    if (!r.main_.block.finite()) return {Status::non_finite_input, r};
    return {Status::ok, r};
  }

  /// The coefficients for another step size (a short last hold, an output inside a hold).
  [[nodiscard]] Coefficients coefficients(Scalar h) const noexcept { return {h, Block::compute(l_, h)}; }

  [[nodiscard]] const Coefficients& main_coefficients() const noexcept { return main_; }
  [[nodiscard]] Scalar step_size() const noexcept { return main_.h; }
  /// L: ∂f/∂x of the vehicle and gust rows and columns at the trim.
  [[nodiscard]] const Jacobian& jacobian() const noexcept { return l_; }
  [[nodiscard]] const State& reference() const noexcept { return reference_; }

  /// N(x, n) = f(x, n) − L (x − x_ref) (L zero on the quadratures).
  [[nodiscard]] State remainder(const State& x, const Noise& n) const noexcept {
    State r = loop_.derivative(x, n);
    r.template head<linear_size>() -= l_.lazyProduct((x - reference_).template head<linear_size>());
    return r;
  }

  /// One step of the main step size.
  [[nodiscard]] State step(const State& x, const Noise& n) const noexcept { return step(x, n, main_); }

  /// One step of c.h (Cox & Matthews 2002, Eqs. 26–29; see the file comment), evaluated by blocks.
  /// The gust filters are linear in their own state and do not see the vehicle (create() checks
  /// that L has no gust-row, vehicle-column entries), so their part of N is the same constant
  /// G = B n at every stage: their rows come out as the exact held-input response, and the vehicle
  /// rows need only [X_vv X_vg] of each coefficient X, with X_vg G formed once.
  [[nodiscard]] State step(const State& x, const Noise& n, const Coefficients& c) const noexcept {
    const Scalar h = c.h;
    const Block& k = c.block;
    const Scalar half = h / Scalar(2);
    const State d = x - reference_;
    const VehicleVector dv = d.template head<vehicle_size>();
    const GustVector dg = gust_part(d);
    const VehicleVector ref_v = reference_.template head<vehicle_size>();

    State nx = loop_.derivative(x, n);
    const GustVector g = gust_remainder(nx, dg);  // B n
    nx.template head<vehicle_size>() -= vehicle_rows(l_, dv, dg);
    const VehicleVector q_g = vehicle_gust(k.q, g), phi1_g = vehicle_gust(k.h_phi1, g);
    const VehicleVector e2d = vehicle_rows(k.e_half, dv, dg);
    const VehicleVector ed = vehicle_rows(k.e, dv, dg);

    // Gust rows: exact at h/2 (stages a, b) and at h (stage c and the result).
    GustVector a_g = GustVector::Zero(), end_g = GustVector::Zero();
    if constexpr (gust_size > 0) {
      a_g = gust_block(k.e_half).lazyProduct(dg) + gust_block(k.q).lazyProduct(g);
      end_g = gust_block(k.e).lazyProduct(dg) + gust_block(k.h_phi1).lazyProduct(g);
    }

    State a = x;
    a.template head<vehicle_size>() = ref_v + e2d + vehicle_block(k.q).lazyProduct(vehicle_part(nx)) + q_g;
    set_gust(a, a_g);
    a.template tail<quadrature_size>() += half * nx.template tail<quadrature_size>();
    // Stages a and b share their gust state, hence the gust columns of L (x − x_ref).
    const VehicleVector l_a_g = vehicle_gust(l_, GustVector(a_g - gust_part(reference_)));
    const State na = vehicle_remainder(a, n, l_a_g);

    State b = x;
    b.template head<vehicle_size>() = ref_v + e2d + vehicle_block(k.q).lazyProduct(vehicle_part(na)) + q_g;
    set_gust(b, a_g);
    b.template tail<quadrature_size>() += half * na.template tail<quadrature_size>();
    const State nb = vehicle_remainder(b, n, l_a_g);

    State cs = a;
    const VehicleVector av = a.template head<vehicle_size>() - ref_v;
    cs.template head<vehicle_size>() =
        ref_v + vehicle_rows(k.e_half, av, GustVector(a_g - gust_part(reference_))) +
        vehicle_block(k.q).lazyProduct(VehicleVector(Scalar(2) * vehicle_part(nb) - vehicle_part(nx))) + q_g;
    set_gust(cs, end_g);
    cs.template tail<quadrature_size>() +=
        half * (Scalar(2) * nb.template tail<quadrature_size>() - nx.template tail<quadrature_size>());
    const State nc = vehicle_remainder(cs, n, vehicle_gust(l_, GustVector(end_g - gust_part(reference_))));

    State out;
    out.template head<vehicle_size>() =
        ref_v + ed + vehicle_block(k.f1).lazyProduct(vehicle_part(nx)) +
        vehicle_block(k.f2).lazyProduct(VehicleVector(Scalar(2) * (vehicle_part(na) + vehicle_part(nb)))) +
        vehicle_block(k.f3).lazyProduct(vehicle_part(nc)) + phi1_g;
    set_gust(out, end_g);
    // The weights for L = 0 (the quadratures): h/6 (1, 2, 2, 1), classical RK4.
    out.template tail<quadrature_size>() =
        x.template tail<quadrature_size>() +
        (h / Scalar(6)) * (nx.template tail<quadrature_size>() +
                           Scalar(2) * (na.template tail<quadrature_size>() + nb.template tail<quadrature_size>()) +
                           nc.template tail<quadrature_size>());
    return out;
  }

 private:
  static constexpr int vehicle_size = Loop::gust_index;
  static constexpr int gust_size = Loop::gust_size;
  static constexpr int quadrature_size = Loop::size - linear_size;
  using VehicleVector = Vector<Scalar, vehicle_size>;
  using GustVector = Vector<Scalar, gust_size>;

  /// N(x, n) with only the vehicle rows corrected by L (the gust rows of N are G, formed once by
  /// gust_remainder; the quadrature rows are f's); l_gust = L_vg (x_g − x_ref,g), given.
  [[nodiscard]] State vehicle_remainder(const State& x, const Noise& n, const VehicleVector& l_gust) const noexcept {
    State r = derivative_without_gust_rows(x, n);
    r.template head<vehicle_size>() -= VehicleVector(vehicle_block(l_).lazyProduct(
                                           VehicleVector(vehicle_part(x) - reference_.template head<vehicle_size>()))) +
                                       l_gust;
    return r;
  }
  /// f without the gust rows where the loop offers it (sim::ClosedLoop), else f.
  template <class L = Loop>
  [[nodiscard]] auto derivative_without_gust_rows(const State& x, const Noise& n) const noexcept
      -> decltype(std::declval<const L&>().derivative_without_gust_rows(x, n)) {
    return loop_.derivative_without_gust_rows(x, n);
  }
  template <class L = Loop, class... Ignored>
  [[nodiscard]] State derivative_without_gust_rows(const State& x, const Noise& n, Ignored...) const noexcept {
    return loop_.derivative(x, n);
  }
  [[nodiscard]] static VehicleVector vehicle_part(const State& v) noexcept { return v.template head<vehicle_size>(); }
  [[nodiscard]] static GustVector gust_part(const State& v) noexcept {
    if constexpr (gust_size > 0) {
      return v.template segment<gust_size>(vehicle_size);
    } else {
      (void)v;
      return GustVector();
    }
  }
  static void set_gust(State& v, const GustVector& g) noexcept {
    if constexpr (gust_size > 0) {
      v.template segment<gust_size>(vehicle_size) = g;
    } else {
      (void)v;
      (void)g;
    }
  }
  /// G = f_g − L_gg d_g from a state's derivative rows (nx holds f's gust rows, uncorrected).
  [[nodiscard]] GustVector gust_remainder(const State& f, const GustVector& dg) const noexcept {
    if constexpr (gust_size > 0) {
      return gust_part(f) - l_.template bottomRightCorner<gust_size, gust_size>().lazyProduct(dg);
    } else {
      (void)f;
      (void)dg;
      return GustVector();
    }
  }
  [[nodiscard]] static auto vehicle_block(const Jacobian& m) noexcept {
    return m.template topLeftCorner<vehicle_size, vehicle_size>();
  }
  [[nodiscard]] static auto gust_block(const Jacobian& m) noexcept {
    return m.template bottomRightCorner<gust_size, gust_size>();
  }
  /// X_vg G.
  [[nodiscard]] static VehicleVector vehicle_gust(const Jacobian& m, const GustVector& g) noexcept {
    if constexpr (gust_size > 0) {
      return m.template topRightCorner<vehicle_size, gust_size>().lazyProduct(g);
    } else {
      (void)m;
      (void)g;
      return VehicleVector::Zero();
    }
  }
  /// X_vv v + X_vg g.
  [[nodiscard]] static VehicleVector vehicle_rows(const Jacobian& m, const VehicleVector& v,
                                                  const GustVector& g) noexcept {
    return VehicleVector(vehicle_block(m).lazyProduct(v)) + vehicle_gust(m, g);
  }

  Loop loop_;
  State reference_ = State::Zero();
  Jacobian l_ = Jacobian::Zero();
  Coefficients main_;
};

}  // namespace nlhinf::sim
