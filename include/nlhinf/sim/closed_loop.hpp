#pragma once
/// @file
/// The closed loop of Sec. VII as one right-hand side: the vehicle (Eq. 14) about its trim, a
/// mode's control law, a gust model and the disturbance it produces, the attitude (Eq. 34), and
/// four running integrals for the metrics. Real-time grade: Eigen and nlhinf headers only,
/// fixed-size state (its size a compile-time function of the mode and the gust model), noexcept,
/// allocation-free. Any mode of the mode concept (control/mode.hpp) and any gust model of the gust
/// concept (sim/gust_models.hpp) can be closed.
///
/// State layout, physical units (docs/simulation.md):
///
///   index               content
///   0-2                 σ = Σ − Σ0                         velocity deviation (ft/s or m/s)
///   3-5                 ω = Ω − Ω0                         body-rate deviation (rad/s)
///   attitude_index …    q = [η, ε1, ε2, ε3]                attitude (every loop integrates it)
///   gust_index …        the gust filter's states           (gust models with states only)
///   quadrature + 0      ∫ h1² dt                           physical (for rms h1)
///   quadrature + 1      ∫ h̄1² dt̄                           normalized (for rms h̄1)
///   quadrature + 2      ∫ z̄ᵀz̄ dt̄, z̄ = [h̄1; ρu ū]           normalized (ERRATA 14)
///   quadrature + 3      ∫ d̄ᵀd̄ dt̄                           normalized
///
/// The states [0, linear_size) — σ, ω, the attitude when the law reads it, and the gust filter —
/// are those the law and the disturbance feed back on; the attitude of a law that does not read it
/// comes after them (attitude_index = linear_size), with the integrals: it feeds nothing back, and
/// the exponential integrator (sim/exponential_rk4.hpp) need not carry it in its linear part.
///
/// The normalized integrals use Sec. VII.B (ERRATA 10): t̄ = t U0/r_g, ū_σ = u_σ r_g/(m_s U0²),
/// ū_ω = u_ω/(m_s U0²) (and d̄ alike), h̄1² = kinetic/(m_s U0²) + attitude (PerformanceParts).

#include <cmath>
#include <limits>

#include "nlhinf/control/mode.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/gust_models.hpp"

namespace nlhinf::sim {

/// h1 at one instant, physical and normalized (what metrics need, without a whole LoopSample).
template <class Scalar>
struct PerformanceSample {
  Scalar h1{};      ///< h1 (physical)
  Scalar h1_bar{};  ///< h̄1 (normalized)
};

/// What the loop looks like at one instant: everything the `run` CSV prints, plus the normalized
/// values the metrics and the dissipation inequality need.
template <class Scalar>
struct LoopSample {
  Vector3<Scalar> sigma, omega;  ///< σ, ω (physical)
  Quaternion<Scalar> attitude;   ///< q as integrated
  Vector6<Scalar> control;       ///< u = [u_σ; u_ω] (physical)
  Vector6<Scalar> disturbance;   ///< d = [d_σ; d_ω] (physical)
  Vector6<Scalar> gust;          ///< [Δσ; Δω] (NaN when the gust model has no gust velocities)
  Scalar h1{};                   ///< h1 (physical)
  Scalar h1_bar{};               ///< h̄1 (normalized)
  Scalar lyapunov{};             ///< E (physical gains and state; NaN without a Lyapunov function)
  Scalar lyapunov_bar{};         ///< Ē: E of the normalized problem at the normalized state
  Vector<Scalar, 4> integrals;   ///< [∫h1² dt, ∫h̄1² dt̄, ∫z̄ᵀz̄ dt̄, ∫d̄ᵀd̄ dt̄] from t = 0
};

/// The closed loop ẋ = f(x, n) for the held gust noise n (see the file comment for x).
///
/// The vehicle is Eq. (14) about the mode's trim (PerturbationDynamics) with u + d (the mode's
/// vehicle, or another plant: with_plant); the mode gives
/// u (or u = 0 for the open-loop twin, `uncontrolled()`); the gust model gives d from its states
/// and the vehicle's total Σ = Σ0 + σ, Ω = Ω0 + ω. The attitude follows Eq. (34) with Ω.
template <class Mode, class Gust>
class ClosedLoop {
 public:
  using Scalar = typename Mode::State::Scalar;
  using ModeType = Mode;
  using GustType = Gust;
  using Properties = ModeProperties<Mode>;
  static constexpr bool attitude_feedback = Properties::has_attitude;
  static constexpr int gust_size = Gust::state_size;
  static constexpr int quadrature_size = 4;
  static constexpr int sigma_index = 0;
  static constexpr int omega_index = 3;
  static constexpr int gust_index = attitude_feedback ? 10 : 6;  ///< = the vehicle states of the linear part
  static constexpr int linear_size = gust_index + gust_size;     ///< the states the loop feeds back on
  static constexpr int attitude_index = attitude_feedback ? 6 : linear_size;
  static constexpr int quadrature_index = attitude_feedback ? linear_size : linear_size + 4;
  static constexpr int size = quadrature_index + quadrature_size;
  /// States no other state depends on: the attitude of a law that does not read it. CvodeIntegrator
  /// gives them their plain error weight and scales the others' so that the WRMS norm of the
  /// states that matter is what it would be without them (docs/simulation.md).
  static constexpr int output_only_index = attitude_index;
  static constexpr int output_only_size = attitude_feedback ? 0 : 4;
  using State = Vector<Scalar, size>;
  using Noise = typename Gust::Noise;
  using GustState = typename Gust::State;
  using Sample = LoopSample<Scalar>;

  /// `mode` in physical units (its vehicle, trim, weights and gains); `normalization` the scales
  /// of Sec. VII.B, for the normalized metrics and Ē (the same mode in normalized units).
  ClosedLoop(const Mode& mode, const Normalization<Scalar>& normalization, const Gust& gust) noexcept
      : mode_(mode), normalized_mode_(normalized(mode, normalization)), normalization_(normalization),
        vehicle_(mode.body(), mode.trim()), gust_(gust) {
    const Scalar one(1);
    inverse_time_ = one / normalization.time();
    inverse_force_ = one / normalization.force();
    inverse_moment_ = one / normalization.moment();
    inverse_energy_ = one / (normalization.mass() * normalization.speed() * normalization.speed());
    rho_u_squared_ = mode.weights().rho_u * mode.weights().rho_u;
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return mode_.body(); }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return mode_.trim(); }
  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const Mode& normalized_mode() const noexcept { return normalized_mode_; }
  [[nodiscard]] const Normalization<Scalar>& normalization() const noexcept { return normalization_; }
  [[nodiscard]] const Gust& gust() const noexcept { return gust_; }
  /// False for the open-loop twin (u = 0).
  [[nodiscard]] bool controlled() const noexcept { return controlled_; }
  /// The true vehicle the loop flies (the mode's model unless with_plant() changed it).
  [[nodiscard]] const MassProperties<Scalar>& plant() const noexcept { return vehicle_.body(); }

  /// The same loop flying another vehicle than the one its law was designed for (model error):
  /// Eq. (14) with the plant's m_s and I_M, about the same trim Σ0, Ω0. The law still adds its
  /// deviations to the model's trim force and moment (below Eq. 13), so the plant also feels the
  /// constant excess u_Σ0(model) − u_Σ0(plant), u_Ω0(model) − u_Ω0(plant): the trim is then not
  /// its equilibrium unless Ω0 = 0 (docs/robustness.md). The controller, the performance output,
  /// E and the normalization stay the model's.
  [[nodiscard]] ClosedLoop with_plant(const MassProperties<Scalar>& plant) const noexcept {
    ClosedLoop loop = *this;
    loop.vehicle_ = PerturbationDynamics<Scalar>(plant, trim());
    loop.trim_excess_.template head<3>() = trim_force(body(), trim()) - trim_force(plant, trim());
    loop.trim_excess_.template tail<3>() = trim_moment(body(), trim()) - trim_moment(plant, trim());
    loop.has_trim_excess_ = !loop.trim_excess_.isZero(Scalar(0));
    return loop;
  }

  /// The same loop with u = 0 (the open-loop twin of the metrics): same vehicle, gust model and
  /// performance output; E is still the mode's.
  [[nodiscard]] ClosedLoop uncontrolled() const noexcept {
    ClosedLoop twin = *this;
    twin.controlled_ = false;
    return twin;
  }

  /// x(0): σ(0), ω(0), q(0), gust filters and integrals at zero.
  [[nodiscard]] State initial_state(const Deviation<Scalar>& d) const noexcept {
    State x = State::Zero();
    x.template segment<3>(sigma_index) = d.sigma;
    x.template segment<3>(omega_index) = d.omega;
    x.template segment<4>(attitude_index) = d.attitude;
    return x;
  }

  /// The trim in the loop's coordinates: zero deviation, identity attitude, gust filters and
  /// integrals at zero.
  [[nodiscard]] State trim_state() const noexcept { return initial_state(Deviation<Scalar>{}); }

  /// σ, ω and q of the state.
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept {
    return Deviation<Scalar>{x.template segment<3>(sigma_index), x.template segment<3>(omega_index),
                             x.template segment<4>(attitude_index)};
  }
  /// q of the state.
  [[nodiscard]] static Quaternion<Scalar> attitude(const State& x) noexcept {
    return x.template segment<4>(attitude_index);
  }

  /// Rescales q to unit norm (integration drifts it by about the tolerance). The simulation does
  /// this at every segment boundary only (docs/simulation.md); a zero or non-finite q is left alone.
  static void normalize_attitude(State& x) noexcept {
    const auto r = normalize_quaternion(Quaternion<Scalar>(x.template segment<4>(attitude_index)));
    if (r.ok()) x.template segment<4>(attitude_index) = r.value();
  }

  /// u at x: the mode's, or 0 for the open-loop twin.
  [[nodiscard]] Vector6<Scalar> control(const State& x) const noexcept {
    if (!controlled_) return Vector6<Scalar>::Zero();
    return mode_.control(Mode::state(deviation(x)));
  }

  /// d at x: the gust model's body-axis force and moment (zero without a gust).
  [[nodiscard]] Vector6<Scalar> disturbance(const State& x) const noexcept {
    return gust_.disturbance(plant(), trim(), trim().velocity + x.template segment<3>(sigma_index),
                             trim().body_rate + x.template segment<3>(omega_index), gust_state(x));
  }

  /// ẋ = f(x, n), the gust noise n held.
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept {
    return evaluate<true>(x, n, nullptr);
  }

  /// ẋ without the gust filter's rows (left zero): for exponential_rk4, whose stages need the
  /// gust rows only once per step (they are B n, the same at every stage).
  [[nodiscard]] State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    return evaluate<false>(x, n, nullptr);
  }

  /// ẋ with the control u given (a sampled-data controller's held command) instead of the law's.
  [[nodiscard]] State derivative_with_command(const State& x, const Noise& n, const Vector6<Scalar>& u) const noexcept {
    return evaluate<true>(x, n, &u);
  }

  /// h1 and h̄1 at x (as sample() gives them).
  [[nodiscard]] PerformanceSample<Scalar> performance(const State& x) const noexcept {
    using std::sqrt;
    const PerformanceParts<Scalar> h = mode_.performance(Mode::state(deviation(x)));
    return {sqrt(h.kinetic + h.attitude), sqrt(h.kinetic * inverse_energy_ + h.attitude)};
  }

  /// The loop at state x: u, d, gust velocities, h1, h̄1, E, Ē and the integrals.
  [[nodiscard]] Sample sample(const State& x) const noexcept {
    using std::sqrt;
    const Deviation<Scalar> dev = deviation(x);
    const typename Mode::State xm = Mode::state(dev);
    Sample s;
    s.sigma = dev.sigma;
    s.omega = dev.omega;
    s.attitude = dev.attitude;
    s.control = control(x);
    s.disturbance = disturbance(x);
    if constexpr (Gust::has_gust_velocities) {
      s.gust = gust_.gust_velocities(gust_state(x));
    } else {
      s.gust.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    }
    const PerformanceParts<Scalar> h = mode_.performance(xm);
    s.h1 = sqrt(h.kinetic + h.attitude);
    s.h1_bar = sqrt(h.kinetic * inverse_energy_ + h.attitude);
    s.lyapunov = mode_.lyapunov(xm);
    const Deviation<Scalar> bar{dev.sigma / normalization_.velocity(), dev.omega / normalization_.rate(), dev.attitude};
    s.lyapunov_bar = normalized_mode_.lyapunov(Mode::state(bar));
    s.integrals = x.template segment<quadrature_size>(quadrature_index);
    return s;
  }

  /// The gust filter's part of x.
  [[nodiscard]] static GustState gust_state(const State& x) noexcept {
    if constexpr (gust_size > 0) {
      return x.template segment<gust_size>(gust_index);
    } else {
      (void)x;
      return GustState();
    }
  }

 private:
  /// ẋ, with or without the gust filter's rows, for the control `command` when given, else the
  /// mode's (or 0 for the twin).
  template <bool with_gust_rows>
  [[nodiscard]] EIGEN_ALWAYS_INLINE State evaluate(const State& x, const Noise& n,
                                                   const Vector6<Scalar>* command) const noexcept {
    State dx;
    const Deviation<Scalar> dev = deviation(x);
    const Vector3<Scalar> total_rate = trim().body_rate + dev.omega;
    // First, so that the quaternion is not live across the calls below (gcc spills it).
    dx.template segment<4>(attitude_index) = quaternion_rate(dev.attitude, total_rate);  // Eq. (34)
    const GustState xg = gust_state(x);
    const typename Mode::State xm = Mode::state(dev);
    Vector6<Scalar> u = Vector6<Scalar>::Zero();
    if (command != nullptr) {
      u = *command;
    } else if (controlled_) {
      u = mode_.control(xm);
    }
    const Vector6<Scalar> d = gust_.disturbance(plant(), trim(), trim().velocity + dev.sigma, total_rate, xg);
    Vector6<Scalar> ud = u + d;
    if (has_trim_excess_) ud += trim_excess_;  // a plant other than the model (with_plant)
    const RigidBodyRates<Scalar> rates =
        vehicle_(dev.sigma, dev.omega, Vector3<Scalar>(ud.template head<3>()), Vector3<Scalar>(ud.template tail<3>()));
    dx.template segment<3>(sigma_index) = rates.velocity;   // Eq. (14a)
    dx.template segment<3>(omega_index) = rates.body_rate;  // Eq. (14b)
    if constexpr (gust_size > 0) {
      if constexpr (with_gust_rows) {
        dx.template segment<gust_size>(gust_index) = gust_.derivative(xg, n);
      } else {
        (void)n;
        dx.template segment<gust_size>(gust_index).setZero();
      }
    }
    const PerformanceParts<Scalar> h = mode_.performance(xm);
    const Scalar h1_bar_squared = h.kinetic * inverse_energy_ + h.attitude;
    const Scalar u_bar_squared =
        (u.template head<3>() * inverse_force_).squaredNorm() + (u.template tail<3>() * inverse_moment_).squaredNorm();
    const Scalar d_bar_squared =
        (d.template head<3>() * inverse_force_).squaredNorm() + (d.template tail<3>() * inverse_moment_).squaredNorm();
    dx(quadrature_index + 0) = h.kinetic + h.attitude;                                             // h1²
    dx(quadrature_index + 1) = h1_bar_squared * inverse_time_;                                     // dt̄ = dt U0/r_g
    dx(quadrature_index + 2) = (h1_bar_squared + rho_u_squared_ * u_bar_squared) * inverse_time_;  // z̄ᵀz̄
    dx(quadrature_index + 3) = d_bar_squared * inverse_time_;                                      // d̄ᵀd̄
    return dx;
  }

  Mode mode_;
  Mode normalized_mode_;
  Normalization<Scalar> normalization_;
  PerturbationDynamics<Scalar> vehicle_;  // Eq. (14) about the mode's trim
  Gust gust_;
  bool controlled_ = true;
  bool has_trim_excess_ = false;
  Vector6<Scalar> trim_excess_ = Vector6<Scalar>::Zero();  ///< model's trim force, moment − the plant's
  Scalar inverse_time_ = Scalar(1);
  Scalar inverse_force_ = Scalar(1);
  Scalar inverse_moment_ = Scalar(1);
  Scalar inverse_energy_ = Scalar(1);
  Scalar rho_u_squared_ = Scalar(1);
};

}  // namespace nlhinf::sim
