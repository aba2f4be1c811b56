#pragma once
// The paper's vehicles and design point in any scalar, for the proofs (kept apart from
// tests/support so the proofs depend on nothing but the public headers).
#include <nlhinf/nlhinf.hpp>

namespace nlhinf_proofs::fixtures {

/// F-16 of Sec. VII.C, as printed: Ixx 9496, Iyy 55 814, Izz 63 100, Ixz −982 slug·ft².
template <class S>
nlhinf::InertiaComponents<S> f16_inertia() {
  return nlhinf::InertiaComponents<S>{S(9496), S(55814), S(63100), S(0), S(-982), S(0)};
}
/// F-16 mass properties: m_s = 636.6 slug.
template <class S>
nlhinf::MassProperties<S> f16() {
  return nlhinf::MassProperties<S>::create(S(636.6), f16_inertia<S>()).value();
}
/// DRA Research Lynx ZD559 (Sec. VII, Fig. 7): 295.6 slug, Ixx 2041.1, Iyy 10 256.42, Izz 9005.61,
/// Ixz −1500.9 slug·ft².
template <class S>
nlhinf::MassProperties<S> lynx() {
  return nlhinf::MassProperties<S>::create(
             S(295.6), nlhinf::InertiaComponents<S>{S(2041.1), S(10256.42), S(9005.61), S(0), S(-1500.9), S(0)})
      .value();
}
/// F-16 trim: Σ0 = [500, 20, 2] ft/s, Ω0 = [0.1, 0.1, 0.1] rad/s.
template <class S>
nlhinf::Trim<S> f16_trim() {
  return nlhinf::Trim<S>{nlhinf::Vector3<S>(S(500), S(20), S(2)), nlhinf::Vector3<S>(S(0.1), S(0.1), S(0.1))};
}
/// γ = 2, every ρ = 1 (Sec. VII.C).
template <class S>
nlhinf::DesignWeights<S> paper_weights() {
  return nlhinf::DesignWeights<S>{S(2), S(1), S(1), S(1), S(1)};
}
/// The normalized gains printed in Sec. VII.D (C̄σ = 0.0356, C̄ω = 0.0281), with C̄ωε = 4.
template <class S>
nlhinf::ControlGains<S> paper_gains() {
  return nlhinf::ControlGains<S>{S(0.0356), S(0.0281), S(4)};
}
/// Gains that satisfy every bound of the paper for the normalized F-16 and Lynx (margin ≈ 2).
template <class S>
nlhinf::ControlGains<S> stabilizing_gains() {
  return nlhinf::ControlGains<S>{S(2), S(12), S(8)};
}

/// A vehicle and a trim in normalized units (Sec. VII.B).
template <class S>
struct NormalizedVehicle {
  nlhinf::MassProperties<S> body;
  nlhinf::Trim<S> trim;
};
/// The normalized vehicle and trim of a problem `Mode` accepts (its trim rule of Sec. III): the
/// F-16 at its trim (any trim), the F-16 with Ω0 = 0 (zero body rate), the Lynx in hover with the
/// scenarios' 715 ft/s reference speed (hover).
template <class Mode>
NormalizedVehicle<typename Mode::State::Scalar> vehicle_for() {
  using S = typename Mode::State::Scalar;
  constexpr nlhinf::TrimRequirement requirement = nlhinf::ModeProperties<Mode>::trim;
  const nlhinf::MassProperties<S> body = requirement == nlhinf::TrimRequirement::hover ? lynx<S>() : f16<S>();
  nlhinf::Trim<S> trim = requirement == nlhinf::TrimRequirement::hover ? nlhinf::Trim<S>{} : f16_trim<S>();
  if (requirement == nlhinf::TrimRequirement::zero_body_rate) trim.body_rate.setZero();
  const S speed = requirement == nlhinf::TrimRequirement::hover ? S(715) : S(500);
  const nlhinf::Normalization<S> n = nlhinf::Normalization<S>::create(body, trim, speed).value();
  return NormalizedVehicle<S>{n.normalize(body), n.normalize(trim)};
}

}  // namespace nlhinf_proofs::fixtures
