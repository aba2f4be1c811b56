#pragma once
/// @file
/// The registry of modes: the one place where a mode's name maps to its type. Everything that
/// chooses a mode at run time (the scenario loader, `nlhinf design`, `run`, `sweep`, the benchmarks)
/// goes through ModeId and visit_mode; everything else is written once against the mode concept
/// (control/mode.hpp).
///
/// Adding a law: its header, its tests, and its line in RegisteredModes below.

#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/hover_velocity_only.hpp"
#include "nlhinf/control/open_loop.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"

namespace nlhinf {

/// A list of mode templates (each M<Scalar>).
template <template <class> class... Modes>
struct ModeList {
  static constexpr std::size_t size = sizeof...(Modes);
};

/// Every mode of the tool, in the order their names are listed in messages and documents.
using RegisteredModes = ModeList<VelocityBodyRateMode,   //
                                 VelocityAttitudeMode,   //
                                 HoverMode,              //
                                 HoverVelocityOnlyMode,  //
                                 OpenLoopMode>;

/// Names a mode template, for visit_mode: `typename decltype(tag)::template type<double>`.
template <template <class> class M>
struct ModeTag {
  template <class Scalar>
  using type = M<Scalar>;
};

namespace detail {
template <std::size_t I, template <class> class First, template <class> class... Rest>
struct ModeAt {
  using type = typename ModeAt<I - 1, Rest...>::type;
};
template <template <class> class First, template <class> class... Rest>
struct ModeAt<0, First, Rest...> {
  using type = ModeTag<First>;
};

template <class List>
struct RegistryOf;
template <template <class> class... Modes>
struct RegistryOf<ModeList<Modes...>> {
  static constexpr const char* names[] = {ModeProperties<Modes<double>>::name...};

  /// The index of a mode template in the list (size when it is not registered).
  template <template <class> class T>
  static constexpr std::size_t index_of() noexcept {
    constexpr bool match[] = {std::is_same_v<ModeTag<T>, ModeTag<Modes>>...};
    for (std::size_t i = 0; i < sizeof...(Modes); ++i)
      if (match[i]) return i;
    return sizeof...(Modes);
  }

  template <class F>
  static decltype(auto) visit(std::size_t index, F&& f) {
    return visit_from<0, Modes...>(index, std::forward<F>(f));
  }
  template <std::size_t I, template <class> class M, template <class> class... Rest, class F>
  static decltype(auto) visit_from(std::size_t index, F&& f) {
    if constexpr (sizeof...(Rest) == 0) {
      (void)index;
      return f(ModeTag<M>{});
    } else {
      if (index == I) return f(ModeTag<M>{});
      return visit_from<I + 1, Rest...>(index, std::forward<F>(f));
    }
  }
};
using Registry = RegistryOf<RegisteredModes>;
}  // namespace detail

/// A registered mode, as chosen at run time (a scenario's `controller.mode`).
class ModeId {
 public:
  /// The number of registered modes.
  static constexpr std::size_t count() noexcept { return RegisteredModes::size; }
  /// The i-th registered mode (i < count()).
  static constexpr ModeId at(std::size_t i) noexcept { return ModeId(i); }
  /// The mode of that name, or none.
  [[nodiscard]] static std::optional<ModeId> find(std::string_view name) noexcept {
    for (std::size_t i = 0; i < count(); ++i)
      if (name == detail::Registry::names[i]) return ModeId(i);
    return std::nullopt;
  }
  /// The id of a registered mode template.
  template <template <class> class M>
  [[nodiscard]] static constexpr ModeId of() noexcept {
    static_assert(detail::Registry::index_of<M>() < RegisteredModes::size, "not a registered mode");
    return ModeId(detail::Registry::index_of<M>());
  }

  /// Its scenario-file spelling.
  [[nodiscard]] constexpr const char* name() const noexcept { return detail::Registry::names[index_]; }
  [[nodiscard]] constexpr std::size_t index() const noexcept { return index_; }
  [[nodiscard]] constexpr bool operator==(ModeId other) const noexcept { return index_ == other.index_; }
  [[nodiscard]] constexpr bool operator!=(ModeId other) const noexcept { return index_ != other.index_; }

 private:
  constexpr explicit ModeId(std::size_t i) noexcept : index_(i) {}
  std::size_t index_;
};

/// The index of a mode template in RegisteredModes, at compile time (from the tag visit_mode hands out).
template <template <class> class M>
[[nodiscard]] constexpr std::size_t mode_index(ModeTag<M>) noexcept {
  return detail::Registry::index_of<M>();
}

/// Calls f(ModeTag<M>{}) with M the mode template of `id`, and returns what f returns (the same
/// type for every mode). In f, `using Mode = typename decltype(tag)::template type<double>;`.
template <class F>
decltype(auto) visit_mode(ModeId id, F&& f) {
  return detail::Registry::visit(id.index(), std::forward<F>(f));
}

/// A registered mode's properties at run time: its ModeProperties, as values.
struct ModeInfo {
  const char* name = "";
  const char* law = "";
  const char* certificate_name = "";
  bool has_attitude = false;
  bool has_lyapunov = false;
  bool has_certificate = false;
  GainSet gains{};
  TrimRequirement trim{};
  int state_size = 0;
  int certificate_size = 0;
};

/// The properties of the mode of `id`.
[[nodiscard]] inline ModeInfo mode_info(ModeId id) noexcept {
  return visit_mode(id, [](auto tag) {
    using P = ModeProperties<typename decltype(tag)::template type<double>>;
    return ModeInfo{P::name,  P::law,  P::certificate_name, P::has_attitude,    P::has_lyapunov, P::has_certificate,
                    P::gains, P::trim, P::state_size,       P::certificate_size};
  });
}

/// Calls f(ModeTag<M>{}) for every registered mode, in order.
template <class F>
void for_each_mode(F&& f) {
  for (std::size_t i = 0; i < ModeId::count(); ++i) visit_mode(ModeId::at(i), f);
}

}  // namespace nlhinf
