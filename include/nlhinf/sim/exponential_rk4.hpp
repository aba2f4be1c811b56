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
/// by the φ-functions of core/matrix_exponential.hpp (ExponentialBlock::compute). One step from x
/// (d = x − x_ref):
///   a = x_ref + E2 d + Q N(x),           b = x_ref + E2 d + Q N(a),
///   c = x_ref + E2 (a − x_ref) + Q (2N(b) − N(x)),
///   x⁺ = x_ref + E d + f1 N(x) + 2 f2 (N(a) + N(b)) + f3 N(c).
///
/// Real-time grade for the stepping (Eigen only, noexcept, fixed-size, no heap); computing the
/// coefficients is a setup step (≈ 30 products of matrices of up to 18 × 18), once per step size.

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/matrix_exponential.hpp"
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

  /// The coefficients of L for step h (see the file comment), from φ0…φ3 of hL and hL/2
  /// (core/matrix_exponential.hpp); NaN when L h is not finite.
  [[nodiscard]] static ExponentialBlock compute(const Square& l, Scalar h) noexcept {
    ExponentialBlock c;
    if constexpr (N > 0) {
      Square m;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) m(i, j) = l(i, j) * h;
      const PhiFunctions<Scalar, N, 3> phi = phi_functions<3>(m);
      if (!phi.finite) {
        c.e = c.e_half = c.q = c.f1 = c.f2 = c.f3 = c.h_phi1 =
            Square::Constant(std::numeric_limits<Scalar>::quiet_NaN());
        return c;
      }
      c.e = phi.at_full[0];
      c.e_half = phi.at_half[0];
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
          c.q(i, j) = h / Scalar(2) * phi.at_half[1](i, j);
          const Scalar q1 = phi.at_full[1](i, j), q2 = phi.at_full[2](i, j), q3 = phi.at_full[3](i, j);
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

/// ETDRK4 for a sim::ClosedLoop: its layout (size, gust_index, gust_size, linear_size), derivative,
/// derivative_without_gust_rows and trim_state.
template <class Loop>
class ExponentialRk4 {
 public:
  using Scalar = typename Loop::Scalar;
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;
  /// The linear block: the states the loop feeds back on (σ, ω, and q when the law reads it) and the
  /// gust filters; after it, integrated with RK4's weights (L = 0 there), the attitude of a law that
  /// does not read it and the integrals (the "tail").
  static constexpr int linear_size = Loop::linear_size;
  using Block = ExponentialBlock<Scalar, linear_size>;
  using Jacobian = typename Block::Square;

  /// Quadrature nodes of the gust-only forcing over a step (equally spaced, ends included).
  static constexpr int gust_nodes = 5;  // s = 0, h/4, h/2, 3h/4, h (step_with_gust_quadrature relies on it)
  static_assert(gust_nodes == 5, "the node states are formed for s = 0, h/4, h/2, 3h/4, h");
  using VehicleSquare = Matrix<Scalar, Loop::gust_index, Loop::gust_index>;
  using GustSquare = Matrix<Scalar, Loop::gust_size, Loop::gust_size>;

  /// The weights of the gust-only forcing (create with gust_quadrature = true; see
  /// step_with_gust_quadrature): the gust block's transition to the interior nodes s = h/4, 3h/4,
  /// and the matrices W_j, W'_j of p(h) = Σ_j W_j g(s_j), p(h/2) = Σ_j W'_j g(s_j), where p solves
  /// ṗ = L_vv p + g(t), p(0) = 0, with g interpolated by the degree-4 polynomial through the nodes:
  ///   W_j = h Σ_k c_jk k! φ_{k+1}(h L_vv),   W'_j = (h/2) Σ_k c_jk k! 2^−k φ_{k+1}(h L_vv/2),
  /// c_jk the monomial coefficients (in s/h) of node j's Lagrange polynomial.
  struct GustQuadrature {
    bool enabled = false;
    GustSquare e_quarter = GustSquare::Zero(), phi_quarter = GustSquare::Zero();
    GustSquare e_three_quarters = GustSquare::Zero(), phi_three_quarters = GustSquare::Zero();
    std::array<VehicleSquare, gust_nodes> to_end{}, to_half{};
  };

  /// The coefficients of one step size.
  struct Coefficients {
    Scalar h = Scalar(0);
    Block block;
    GustQuadrature quadrature;  ///< used only when created with gust_quadrature
  };

  /// Linearizes `loop` at its trim and computes the coefficients for steps of h. The loop is
  /// copied (a small value type). `gust_quadrature`: integrate the gust-only forcing separately
  /// (step_with_gust_quadrature; the method `exponential_rk4_gust`). Status::non_finite_input when
  /// L or a coefficient is not finite, Status::non_positive_sample_time when h is not a finite
  /// number > 0.
  [[nodiscard]] static Result<ExponentialRk4> create(const Loop& loop, Scalar h,
                                                     bool gust_quadrature = false) noexcept {
    if (!(h > Scalar(0)) || !std::isfinite(static_cast<double>(h))) return Status::non_positive_sample_time;
    ExponentialRk4 r(loop, gust_quadrature);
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
    if (!nlhinf::detail::all_finite(r.l_)) return Status::non_finite_input;
    // step() relies on the gust filters not seeing the vehicle (ClosedLoop's gust models).
    if constexpr (Loop::gust_size > 0 && Loop::gust_index > 0)
      if (!r.l_.template bottomLeftCorner<Loop::gust_size, Loop::gust_index>().isZero(Scalar(0)))
        return Status::non_finite_input;
    r.main_ = r.coefficients(h);
    if (!r.main_.block.finite() || !r.quadrature_finite(r.main_.quadrature)) return Status::non_finite_input;
    return r;
  }

  /// The coefficients for another step size (a short last hold, an output inside a hold).
  [[nodiscard]] Coefficients coefficients(Scalar h) const noexcept {
    Coefficients c{h, Block::compute(l_, h), GustQuadrature{}};
    if (gust_quadrature_) c.quadrature = quadrature(h);
    return c;
  }

  /// Right-hand sides per step: 4, plus the gust_nodes evaluations of the gust-only forcing.
  [[nodiscard]] int rhs_per_step() const noexcept { return gust_quadrature_ ? 4 + gust_nodes : 4; }
  [[nodiscard]] bool gust_quadrature() const noexcept { return gust_quadrature_; }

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
    if (c.quadrature.enabled) return step_with_gust_quadrature(x, n, c);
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
    a.template tail<tail_size>() += half * nx.template tail<tail_size>();
    // Stages a and b share their gust state, hence the gust columns of L (x − x_ref).
    const VehicleVector l_a_g = vehicle_gust(l_, GustVector(a_g - gust_part(reference_)));
    const State na = vehicle_remainder(a, n, l_a_g);

    State b = x;
    b.template head<vehicle_size>() = ref_v + e2d + vehicle_block(k.q).lazyProduct(vehicle_part(na)) + q_g;
    set_gust(b, a_g);
    b.template tail<tail_size>() += half * na.template tail<tail_size>();
    const State nb = vehicle_remainder(b, n, l_a_g);

    State cs = a;
    const VehicleVector av = a.template head<vehicle_size>() - ref_v;
    cs.template head<vehicle_size>() =
        ref_v + vehicle_rows(k.e_half, av, GustVector(a_g - gust_part(reference_))) +
        vehicle_block(k.q).lazyProduct(VehicleVector(Scalar(2) * vehicle_part(nb) - vehicle_part(nx))) + q_g;
    set_gust(cs, end_g);
    cs.template tail<tail_size>() += half * (Scalar(2) * nb.template tail<tail_size>() - nx.template tail<tail_size>());
    const State nc = vehicle_remainder(cs, n, vehicle_gust(l_, GustVector(end_g - gust_part(reference_))));

    State out;
    out.template head<vehicle_size>() =
        ref_v + ed + vehicle_block(k.f1).lazyProduct(vehicle_part(nx)) +
        vehicle_block(k.f2).lazyProduct(VehicleVector(Scalar(2) * (vehicle_part(na) + vehicle_part(nb)))) +
        vehicle_block(k.f3).lazyProduct(vehicle_part(nc)) + phi1_g;
    set_gust(out, end_g);
    // The weights for L = 0 (the quadratures): h/6 (1, 2, 2, 1), classical RK4.
    out.template tail<tail_size>() = quadrature_step(x, nx, na, nb, nc, h);
    return out;
  }

  /// One step of c.h with the gust-only forcing integrated separately (`exponential_rk4_gust`).
  ///
  /// Why: at one step per hold ETDRK4's ω error (7.5e-4 relative on the certified F-16 loop) comes
  /// almost all from Eq. (56)'s gust-by-gust terms (−m_s Δω × Δσ, −Δω × I_M Δω): they vary fast
  /// within a hold and reach the stiff rate loop through ETDRK4's crude last stage. They do not
  /// depend on the vehicle, and the gust state x_g(t) is known exactly within a step, so they are
  /// a known function of time: g(t) = N_v(x_ref,v, x_g(t)), the vehicle rows of N with the vehicle
  /// at the trim. With p the exact response of the vehicle's linear part to g (ṗ = L_vv p + g,
  /// p(0) = 0; p(h/2), p(h) by the weights of GustQuadrature: exact for g of degree 4 in t, g
  /// sampled at the gust_nodes nodes), y = x − p obeys ẏ = L (y − x_ref) + N(x) − g(t), whose
  /// remainder vanishes with the vehicle's deviation. ETDRK4 is applied to y (the stages at h/2
  /// and h add p back before N is evaluated); the gust rows and the quadratures are as in step().
  [[nodiscard]] State step_with_gust_quadrature(const State& x, const Noise& n, const Coefficients& c) const noexcept {
    const Scalar h = c.h;
    const Block& k = c.block;
    const GustQuadrature& w = c.quadrature;
    const Scalar half = h / Scalar(2);
    const State d = x - reference_;
    const VehicleVector dv = d.template head<vehicle_size>();
    const GustVector dg = gust_part(d);
    const VehicleVector ref_v = reference_.template head<vehicle_size>();
    const GustVector ref_g = gust_part(reference_);

    State nx = loop_.derivative(x, n);
    const GustVector g = gust_remainder(nx, dg);  // B n
    nx.template head<vehicle_size>() -= vehicle_rows(l_, dv, dg);
    const VehicleVector q_g = vehicle_gust(k.q, g), phi1_g = vehicle_gust(k.h_phi1, g);
    const VehicleVector e2d = vehicle_rows(k.e_half, dv, dg);
    const VehicleVector ed = vehicle_rows(k.e, dv, dg);

    // The gust state, exact, at the nodes s_j = j h/4: deviations E(s) d_g + s φ1(s L_gg) B n.
    std::array<GustVector, gust_nodes> node_g{};
    if constexpr (gust_size > 0) {
      node_g[0] = dg;
      node_g[1] = w.e_quarter.lazyProduct(dg) + w.phi_quarter.lazyProduct(g);
      node_g[2] = gust_block(k.e_half).lazyProduct(dg) + gust_block(k.q).lazyProduct(g);
      node_g[3] = w.e_three_quarters.lazyProduct(dg) + w.phi_three_quarters.lazyProduct(g);
      node_g[4] = gust_block(k.e).lazyProduct(dg) + gust_block(k.h_phi1).lazyProduct(g);
    }
    // The gust-only forcing at the nodes, and p(h/2), p(h).
    std::array<VehicleVector, gust_nodes> forcing{};
    VehicleVector p_half = VehicleVector::Zero(), p_end = VehicleVector::Zero();
    for (int j = 0; j < gust_nodes; ++j) {
      forcing[j] = vehicle_forcing(x, GustVector(ref_g + node_g[j]), node_g[j], n);
      p_half += w.to_half[j].lazyProduct(forcing[j]);
      p_end += w.to_end[j].lazyProduct(forcing[j]);
    }
    const GustVector a_g = ref_g + node_g[2], end_g = ref_g + node_g[4];
    const VehicleVector nx_r = vehicle_part(nx) - forcing[0];

    State a = x;
    a.template head<vehicle_size>() = ref_v + e2d + vehicle_block(k.q).lazyProduct(nx_r) + q_g + p_half;
    set_gust(a, a_g);
    a.template tail<tail_size>() += half * nx.template tail<tail_size>();
    const VehicleVector l_a_g = vehicle_gust(l_, node_g[2]);
    const State na = vehicle_remainder(a, n, l_a_g);
    const VehicleVector na_r = vehicle_part(na) - forcing[2];

    State b = x;
    b.template head<vehicle_size>() = ref_v + e2d + vehicle_block(k.q).lazyProduct(na_r) + q_g + p_half;
    set_gust(b, a_g);
    b.template tail<tail_size>() += half * na.template tail<tail_size>();
    const State nb = vehicle_remainder(b, n, l_a_g);
    const VehicleVector nb_r = vehicle_part(nb) - forcing[2];

    State cs = a;
    const VehicleVector ay = a.template head<vehicle_size>() - p_half - ref_v;  // y's deviation at h/2
    cs.template head<vehicle_size>() = ref_v + vehicle_rows(k.e_half, ay, node_g[2]) +
                                       vehicle_block(k.q).lazyProduct(VehicleVector(Scalar(2) * nb_r - nx_r)) + q_g +
                                       p_end;
    set_gust(cs, end_g);
    cs.template tail<tail_size>() += half * (Scalar(2) * nb.template tail<tail_size>() - nx.template tail<tail_size>());
    const State nc = vehicle_remainder(cs, n, vehicle_gust(l_, node_g[4]));
    const VehicleVector nc_r = vehicle_part(nc) - forcing[4];

    State out;
    out.template head<vehicle_size>() = ref_v + ed + vehicle_block(k.f1).lazyProduct(nx_r) +
                                        vehicle_block(k.f2).lazyProduct(VehicleVector(Scalar(2) * (na_r + nb_r))) +
                                        vehicle_block(k.f3).lazyProduct(nc_r) + phi1_g + p_end;
    set_gust(out, end_g);
    out.template tail<tail_size>() = quadrature_step(x, nx, na, nb, nc, h);
    return out;
  }

 private:
  static constexpr int vehicle_size = Loop::gust_index;
  static constexpr int gust_size = Loop::gust_size;
  static constexpr int tail_size = Loop::size - linear_size;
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
  /// The gust-only forcing g = N_v(x_ref,v, x_g): the vehicle rows of N with the vehicle at the trim
  /// and the gust state x_g (its deviation dg); the other rows of `x` are irrelevant to it.
  [[nodiscard]] VehicleVector vehicle_forcing(const State& x, const GustVector& x_g, const GustVector& dg,
                                              const Noise& n) const noexcept {
    State s = x;
    s.template head<vehicle_size>() = reference_.template head<vehicle_size>();
    set_gust(s, x_g);
    return VehicleVector(derivative_without_gust_rows(s, n).template head<vehicle_size>()) - vehicle_gust(l_, dg);
  }

  /// The GustQuadrature of step h (see its comment); enabled = false when a weight is not finite.
  [[nodiscard]] GustQuadrature quadrature(Scalar h) const noexcept {
    GustQuadrature q;
    if constexpr (gust_size > 0) {
      const Block quarter = Block::compute(l_, h / Scalar(4)), three = Block::compute(l_, Scalar(3) * h / Scalar(4));
      q.e_quarter = gust_block(quarter.e);
      q.phi_quarter = gust_block(quarter.h_phi1);
      q.e_three_quarters = gust_block(three.e);
      q.phi_three_quarters = gust_block(three.h_phi1);
    }
    const PhiFunctions<Scalar, vehicle_size, gust_nodes> phi =
        phi_functions<gust_nodes>(VehicleSquare(vehicle_block(l_) * h));
    if (!phi.finite) return q;
    const std::array<VehicleSquare, gust_nodes + 1>& at_h = phi.at_full;
    const std::array<VehicleSquare, gust_nodes + 1>& at_half = phi.at_half;
    // Monomial coefficients c_jk of the Lagrange polynomials of the nodes t_j = j/(gust_nodes − 1).
    std::array<std::array<Scalar, gust_nodes>, gust_nodes> c{};
    for (int j = 0; j < gust_nodes; ++j) {
      std::array<Scalar, gust_nodes> poly{};  // Π_{m ≠ j} (t − t_m)/(t_j − t_m), lowest degree first
      poly[0] = Scalar(1);
      int degree = 0;
      const Scalar tj = Scalar(j) / Scalar(gust_nodes - 1);
      for (int m = 0; m < gust_nodes; ++m) {
        if (m == j) continue;
        const Scalar tm = Scalar(m) / Scalar(gust_nodes - 1);
        const Scalar scale = Scalar(1) / (tj - tm);
        for (int i = degree + 1; i >= 0; --i)
          poly[i] = ((i > 0 ? poly[i - 1] : Scalar(0)) - tm * (i <= degree ? poly[i] : Scalar(0))) * scale;
        ++degree;
      }
      c[j] = poly;
    }
    for (int j = 0; j < gust_nodes; ++j) {
      q.to_end[j].setZero();
      q.to_half[j].setZero();
    }
    Scalar factorial(1), power(1);  // k!, 2^−k
    for (int kk = 0; kk < gust_nodes; ++kk) {
      for (int j = 0; j < gust_nodes; ++j) {
        q.to_end[j] += (h * c[j][kk] * factorial) * at_h[kk + 1];
        q.to_half[j] += (h / Scalar(2) * c[j][kk] * factorial * power) * at_half[kk + 1];
      }
      factorial *= Scalar(kk + 1);
      power /= Scalar(2);
    }
    q.enabled = true;
    return q;
  }
  /// True unless the gust quadrature was asked for and a weight is not finite.
  [[nodiscard]] bool quadrature_finite(const GustQuadrature& q) const noexcept {
    if (!gust_quadrature_) return true;
    if (!q.enabled) return false;
    bool ok = nlhinf::detail::all_finite(q.e_quarter) && nlhinf::detail::all_finite(q.phi_quarter) &&
              nlhinf::detail::all_finite(q.e_three_quarters) && nlhinf::detail::all_finite(q.phi_three_quarters);
    for (int j = 0; j < gust_nodes; ++j)
      ok = ok && nlhinf::detail::all_finite(q.to_end[j]) && nlhinf::detail::all_finite(q.to_half[j]);
    return ok;
  }

  /// The quadrature rows after a step (L = 0 there: classical RK4, weights h/6 (1, 2, 2, 1) on the
  /// stages' right-hand sides).
  [[nodiscard]] static Vector<Scalar, Loop::size - linear_size> quadrature_step(const State& x, const State& nx,
                                                                                const State& na, const State& nb,
                                                                                const State& nc, Scalar h) noexcept {
    return x.template tail<tail_size>() +
           (h / Scalar(6)) * (nx.template tail<tail_size>() +
                              Scalar(2) * (na.template tail<tail_size>() + nb.template tail<tail_size>()) +
                              nc.template tail<tail_size>());
  }

  /// f without the gust rows (ClosedLoop::derivative_without_gust_rows).
  [[nodiscard]] State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    return loop_.derivative_without_gust_rows(x, n);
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

  ExponentialRk4(const Loop& loop, bool gust_quadrature) noexcept
      : loop_(loop), reference_(loop.trim_state()), gust_quadrature_(gust_quadrature) {}

  Loop loop_;
  State reference_;
  Jacobian l_ = Jacobian::Zero();
  Coefficients main_;
  bool gust_quadrature_;
};

}  // namespace nlhinf::sim
