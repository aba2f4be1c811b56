#pragma once
/// @file
/// The closed loop linearized at the trim and broken at the plant input, for the margins
/// (analysis/margins.hpp): the plant (core/plant.hpp) — the true vehicle's Eq. (15), the attitude
/// kinematics of Eq. (34) when the law reads the attitude, the actuators — and the law's own
/// linearization u = K x at the trim.
///
/// States, in order: σ (3), ω (3), ε (3, only for a law with attitude feedback: q = [√(1 − |ε|²), ε],
/// whose η has no first-order part at the identity), then the actuator states (core/plant.hpp:
/// a_j for a first-order channel, a_j and ȧ_j for a second-order one, channels in order
/// fx, fy, fz, l, m, n). The plant input v is the commanded force and moment; the law reads σ, ω
/// (and ε) only, so K is zero on the actuator states; the loop is closed by v(t) = u(t − τ_d).
///
/// Where the plant is not the model (core/plant.hpp), the trim is not the plant's equilibrium unless
/// Ω0 = 0 (sim::ClosedLoop::with_plant): the linearization is still taken at the trim, the point the
/// law regulates to.
///
/// K (∂u/∂x) and the ε rows (∂ε̇/∂[ω, ε]) are central differences of the law and of Eq. (34) with
/// step 1e-6: the laws are polynomials of low degree in the state, so the truncation is O(1e-12)
/// of their cubic terms and the rounding O(1e-10) of the entries (tests compare with the laws'
/// closed-form linearizations). The σ, ω rows are Eq. (15) itself.

#include <cmath>

#include "nlhinf/analysis/margins.hpp"
#include "nlhinf/control/mode.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/plant.hpp"
#include "nlhinf/core/rigid_body.hpp"

namespace nlhinf::analysis {

/// The linear loop of `mode` flying `plant` (see the file comment). noexcept and allocation-free.
template <class Mode, class Scalar = typename Mode::State::Scalar>
[[nodiscard]] LinearLoop<Scalar> linearize_loop(const Mode& mode, const Plant<Scalar>& plant) noexcept {
  constexpr bool attitude = ModeProperties<Mode>::has_attitude;
  constexpr int rigid = attitude ? 9 : 6;  // σ, ω (, ε)
  const Actuators<Scalar>& act = plant.actuators;
  const int n = rigid + act.state_count();
  const Trim<Scalar>& trim = mode.trim();

  LinearLoop<Scalar> loop;
  loop.a.setZero(n, n);
  loop.b.setZero(n, 6);
  loop.k.setZero(6, n);
  loop.delay = plant.delay;

  // Rigid body, Eq. (15) with the plant's m_s and I_M, and where the applied force enters.
  const Linearization<Scalar> lin = linearize(plant.body, trim);
  loop.a.template topLeftCorner<6, 6>() = lin.a;
  Matrix<Scalar, 6, 6> applied_into = lin.b2;  // ∂[σ̇; ω̇]/∂(applied force, moment)

  const Scalar h(1e-6);
  const auto q_of = [](const Vector3<Scalar>& eps) {
    Quaternion<Scalar> q;
    q(0) = std::sqrt(Scalar(1) - eps.squaredNorm());
    q.template tail<3>() = eps;
    return q;
  };
  // Attitude: ε̇ = tail of Eq. (34) at Ω = Ω0 + ω, q = q(ε).
  if constexpr (attitude) {
    for (int j = 0; j < 6; ++j) {
      Vector3<Scalar> wp = Vector3<Scalar>::Zero(), wm = Vector3<Scalar>::Zero();
      Vector3<Scalar> ep = Vector3<Scalar>::Zero(), em = Vector3<Scalar>::Zero();
      if (j < 3) {
        wp(j) = h;
        wm(j) = -h;
      } else {
        ep(j - 3) = h;
        em(j - 3) = -h;
      }
      const Vector3<Scalar> plus = quaternion_rate(q_of(ep), Vector3<Scalar>(trim.body_rate + wp)).template tail<3>();
      const Vector3<Scalar> minus = quaternion_rate(q_of(em), Vector3<Scalar>(trim.body_rate + wm)).template tail<3>();
      loop.a.template block<3, 1>(6, 3 + j) = (plus - minus) / (Scalar(2) * h);
    }
  }

  // The law: u = K [σ; ω; ε] by central differences at the trim.
  for (int j = 0; j < rigid; ++j) {
    Deviation<Scalar> plus, minus;
    if (j < 3) {
      plus.sigma(j) = h;
      minus.sigma(j) = -h;
    } else if (j < 6) {
      plus.omega(j - 3) = h;
      minus.omega(j - 3) = -h;
    } else {
      Vector3<Scalar> e = Vector3<Scalar>::Zero();
      e(j - 6) = h;
      plus.attitude = q_of(e);
      minus.attitude = q_of(Vector3<Scalar>(-e));
    }
    const Vector6<Scalar> up = mode.control(Mode::state(plus));
    const Vector6<Scalar> um = mode.control(Mode::state(minus));
    loop.k.col(j) = (up - um) / (Scalar(2) * h);
  }

  // Actuators: applied = C x_a + D v; their states follow v.
  int s = rigid;
  for (int c = 0; c < 6; ++c) {
    switch (act.order(c)) {
      case ActuatorOrder::ideal: loop.b.template topRows<6>().col(c) = applied_into.col(c); break;
      case ActuatorOrder::first: {
        const Scalar tau = act.time_constant(c);
        loop.a.template block<6, 1>(0, s) = applied_into.col(c);  // the lagged force drives the body
        loop.a(s, s) = -Scalar(1) / tau;                          // τ ȧ = v − a
        loop.b(s, c) = Scalar(1) / tau;
        s += 1;
        break;
      }
      case ActuatorOrder::second: {
        const Scalar w = act.natural_frequency(c), z = act.damping(c);
        loop.a.template block<6, 1>(0, s) = applied_into.col(c);
        loop.a(s, s + 1) = Scalar(1);  // d a/dt = ȧ
        loop.a(s + 1, s) = -w * w;     // d ȧ/dt = ω² (v − a) − 2ζω ȧ
        loop.a(s + 1, s + 1) = -Scalar(2) * z * w;
        loop.b(s + 1, c) = w * w;
        s += 2;
        break;
      }
    }
  }
  return loop;
}

}  // namespace nlhinf::analysis
