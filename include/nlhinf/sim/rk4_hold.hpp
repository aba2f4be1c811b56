#pragma once
/// @file
/// `rk4_hold`: the classical fourth-order Runge–Kutta method over one noise hold, in a fixed number
/// of equal substeps, with the held input constant throughout (so the right-hand side is smooth
/// within the hold and the method keeps its fourth order). Real-time grade: Eigen only, noexcept,
/// allocation-free; works for any `System` with
///   Scalar, State, Noise  and  State derivative(const State&, const Noise&) const noexcept
/// (e.g. sim::ClosedLoop).

#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/status.hpp"

namespace nlhinf::sim {

/// One classical RK4 step of size h for ẋ = f(x, n), n held.
template <class System>
[[nodiscard]] typename System::State rk4_step(const System& system, const typename System::State& x,
                                              const typename System::Noise& n, typename System::Scalar h) noexcept {
  using State = typename System::State;
  using Scalar = typename System::Scalar;
  const Scalar half = h / Scalar(2);
  const State k1 = system.derivative(x, n);
  const State k2 = system.derivative(State(x + half * k1), n);
  const State k3 = system.derivative(State(x + half * k2), n);
  const State k4 = system.derivative(State(x + h * k3), n);
  return x + (h / Scalar(6)) * (k1 + Scalar(2) * (k2 + k3) + k4);
}

/// What rk4_hold did: `steps` substeps completed (all of them when status is ok).
struct Rk4HoldResult {
  IntegrationStatus status = IntegrationStatus::ok;
  int steps = 0;

  [[nodiscard]] bool ok() const noexcept { return status == IntegrationStatus::ok; }
};

/// Advances x over one hold of length `duration` in `substeps` ≥ 1 equal RK4 steps, n held. On a
/// non-finite result the step is not taken: x holds the last finite state, `steps` says how many
/// substeps were completed, and status is non_finite_state.
template <class System>
[[nodiscard]] Rk4HoldResult rk4_hold(const System& system, typename System::State& x, const typename System::Noise& n,
                                     typename System::Scalar duration, int substeps) noexcept {
  using State = typename System::State;
  using Scalar = typename System::Scalar;
  Rk4HoldResult r;
  if (substeps < 1) substeps = 1;
  const Scalar h = duration / Scalar(substeps);
  for (int i = 0; i < substeps; ++i) {
    const State next = rk4_step(system, x, n, h);
    if (!nlhinf::detail::all_finite(next)) {
      r.status = IntegrationStatus::non_finite_state;
      return r;
    }
    x = next;
    r.steps = i + 1;
  }
  return r;
}

}  // namespace nlhinf::sim
