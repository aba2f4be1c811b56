#include <nlhinf/control/mode.hpp>

// mode.hpp defines the concept, not a mode: the smallest mode (one gain, state x = σ) exercises
// every template of it.
namespace nlhinf_use_alone {
template <class S>
class Tiny;
}  // namespace nlhinf_use_alone

template <class S>
struct nlhinf::ModeProperties<nlhinf_use_alone::Tiny<S>> {
  static constexpr const char* name = "tiny";
  static constexpr const char* law = "u_sigma = -C_sigma sigma";
  static constexpr const char* certificate_name = "";
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = false;
  static constexpr bool has_certificate = true;
  static constexpr nlhinf::GainSet gains{true, false, false};
  static constexpr nlhinf::TrimRequirement trim = nlhinf::TrimRequirement::zero_body_rate;
  static constexpr int state_size = 3;
  static constexpr int certificate_size = 0;
};

namespace nlhinf_use_alone {
template <class S>
class Tiny : public nlhinf::ModeData<S> {
 public:
  [[nodiscard]] static nlhinf::Result<Tiny> create(const nlhinf::MassProperties<S>& body, const nlhinf::Trim<S>& trim,
                                                   const nlhinf::DesignWeights<S>& weights,
                                                   const nlhinf::ControlGains<S>& gains) noexcept {
    if (const nlhinf::Status s = nlhinf::validate_mode_inputs<Tiny>(trim, weights, gains); s != nlhinf::Status::ok)
      return s;
    return Tiny(body, trim, weights, gains);
  }
  [[nodiscard]] static nlhinf::ControlGains<S> gain_bounds(const nlhinf::MassProperties<S>& body,
                                                           const nlhinf::Trim<S>&, const nlhinf::DesignWeights<S>& w,
                                                           const nlhinf::ControlGains<S>&) noexcept {
    return {S(0.5) * body.mass() * w.rho_sigma, S(0), S(0)};
  }
  [[nodiscard]] nlhinf::PerformanceParts<S> performance(const nlhinf::Deviation<S>& d) const noexcept {
    return nlhinf::PerformanceParts<S>{nlhinf::velocity_performance(this->body(), this->weights(), d.sigma) +
                                           nlhinf::rate_performance(this->body(), this->weights(), d.omega),
                                       nlhinf::attitude_performance(this->weights(), d.attitude)} +
           nlhinf::PerformanceParts<S>{};
  }
  [[nodiscard]] S effort() const noexcept { return this->inverse_rho_u_squared() * this->gains().c_sigma; }

 private:
  using nlhinf::ModeData<S>::ModeData;
};

template <class S>
S use() {
  const nlhinf::MassProperties<S> body;
  const nlhinf::Trim<S> trim;
  const nlhinf::DesignWeights<S> w;
  const Tiny<S> mode = Tiny<S>::create(body, trim, w, nlhinf::ControlGains<S>{S(1), S(0), S(0)}).value();
  const auto n = nlhinf::Normalization<S>::create(body, S(10));
  const Tiny<S> bar = nlhinf::normalized(mode, n.value());
  const nlhinf::PerformanceParts<S> h = bar.performance(nlhinf::Deviation<S>{});
  const nlhinf::ControlGains<S> bounds = nlhinf::scaled_gain_bounds<Tiny<S>>(body, trim, w, S(1.1));
  return h.squared() + h.h1() + bounds.c_sigma + mode.effort() +
         (nlhinf::validate(trim, nlhinf::TrimRequirement::hover) == nlhinf::Status::ok ? S(1) : S(0));
}
}  // namespace nlhinf_use_alone

template double nlhinf_use_alone::use<double>();
template class nlhinf_use_alone::Tiny<double>;
template struct nlhinf::PerformanceParts<double>;
template struct nlhinf::Deviation<double>;
template class nlhinf::ModeData<double>;
