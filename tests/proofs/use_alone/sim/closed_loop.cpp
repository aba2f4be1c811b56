#include <nlhinf/sim/closed_loop.hpp>

// closed_loop.hpp depends on the mode concept (control/mode.hpp), not on the registered modes: the
// loop is instantiated for the smallest mode of the concept, u = −σ on x = [σ; ω], with and
// without attitude feedback (the two state layouts), and every gust model. sampled_loop.cpp
// closes the registered modes.
namespace nlhinf_use_alone {
template <class S, bool Attitude>
class Tiny {
 public:
  using State = nlhinf::Vector6<S>;
  [[nodiscard]] static nlhinf::Result<Tiny> create(const nlhinf::MassProperties<S>& body, const nlhinf::Trim<S>& trim,
                                                   const nlhinf::DesignWeights<S>& w,
                                                   const nlhinf::ControlGains<S>& g) noexcept {
    return Tiny(body, trim, w, g);
  }
  [[nodiscard]] static State state(const nlhinf::Deviation<S>& d) noexcept {
    State x;
    x.template head<3>() = d.sigma;
    x.template tail<3>() = d.omega;
    return x;
  }
  [[nodiscard]] const nlhinf::MassProperties<S>& body() const noexcept { return body_; }
  [[nodiscard]] const nlhinf::Trim<S>& trim() const noexcept { return trim_; }
  [[nodiscard]] const nlhinf::DesignWeights<S>& weights() const noexcept { return weights_; }
  [[nodiscard]] const nlhinf::ControlGains<S>& gains() const noexcept { return gains_; }
  [[nodiscard]] nlhinf::Vector6<S> control(const State& x) const noexcept {
    nlhinf::Vector6<S> u = nlhinf::Vector6<S>::Zero();
    u.template head<3>() = -gains_.c_sigma * x.template head<3>();
    return u;
  }
  [[nodiscard]] S lyapunov(const State& x) const noexcept { return x.squaredNorm(); }
  [[nodiscard]] nlhinf::PerformanceParts<S> performance(const State& x) const noexcept {
    return {x.squaredNorm(), S(0)};
  }

 private:
  Tiny(const nlhinf::MassProperties<S>& body, const nlhinf::Trim<S>& trim, const nlhinf::DesignWeights<S>& w,
       const nlhinf::ControlGains<S>& g) noexcept
      : body_(body), trim_(trim), weights_(w), gains_(g) {}
  nlhinf::MassProperties<S> body_;
  nlhinf::Trim<S> trim_;
  nlhinf::DesignWeights<S> weights_;
  nlhinf::ControlGains<S> gains_;
};
}  // namespace nlhinf_use_alone

template <class S, bool Attitude>
struct nlhinf::ModeProperties<nlhinf_use_alone::Tiny<S, Attitude>> {
  static constexpr const char* name = "tiny";
  static constexpr const char* law = "u_sigma = -C_sigma sigma";
  static constexpr const char* certificate_name = "";
  static constexpr bool has_attitude = Attitude;
  static constexpr bool has_lyapunov = true;
  static constexpr bool has_certificate = false;
  static constexpr nlhinf::GainSet gains{true, false, false};
  static constexpr nlhinf::TrimRequirement trim = nlhinf::TrimRequirement::any;
  static constexpr int state_size = 6;
  static constexpr int certificate_size = 0;
};

template struct nlhinf::sim::PerformanceSample<double>;
template struct nlhinf::sim::LoopSample<double>;
template class nlhinf::sim::ClosedLoop<nlhinf_use_alone::Tiny<double, false>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf_use_alone::Tiny<double, true>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf_use_alone::Tiny<double, false>, nlhinf::sim::DrydenGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf_use_alone::Tiny<double, true>, nlhinf::sim::GaussMarkovGust<double>>;
