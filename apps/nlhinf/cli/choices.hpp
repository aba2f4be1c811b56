#pragma once
/// @file
/// The enumerations of a scenario file and their spellings, each written once: a choice's text and
/// its value come from one table, so they cannot drift apart (the idea of CLI11's
/// CheckedTransformer). The modes come from the library's registry (ModeId, control/modes.hpp),
/// the integrators from sim::Method (sim/options.hpp), the unit systems from core/units.hpp.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/core/units.hpp>
#include <nlhinf/sim/options.hpp>

namespace nlhinf::cli {

/// How the gains are obtained (controller.design).
enum class DesignMethod { given, bounds, min_energy, max_convergence, min_gamma, max_performance };
/// Whether a design chooses weights as well as gains: γ (min_gamma) or the scale of ρσ, ρω, ρη
/// (max_performance), both under the scenario's implementation limits.
[[nodiscard]] constexpr bool designs_weights(DesignMethod d) noexcept {
  return d == DesignMethod::min_gamma || d == DesignMethod::max_performance;
}
/// The units of controller.c_* (controller.gains).
enum class GainUnits { normalized, physical };
/// The disturbance model (gust.model).
enum class GustModel { none, dryden, gauss_markov };

/// One spelling of a value of T.
template <class T>
struct Choice {
  std::string_view name;
  T value;
};

/// The table of T's choices, in the order messages list them (specialized below).
template <class T>
struct Choices;

template <>
struct Choices<DesignMethod> {
  static constexpr Choice<DesignMethod> table[] = {
      {"given", DesignMethod::given},           {"bounds", DesignMethod::bounds},
      {"min_energy", DesignMethod::min_energy}, {"max_convergence", DesignMethod::max_convergence},
      {"min_gamma", DesignMethod::min_gamma},   {"max_performance", DesignMethod::max_performance}};
};
template <>
struct Choices<GainUnits> {
  static constexpr Choice<GainUnits> table[] = {{"normalized", GainUnits::normalized},
                                                {"physical", GainUnits::physical}};
};
template <>
struct Choices<GustModel> {
  static constexpr Choice<GustModel> table[] = {
      {"none", GustModel::none}, {"dryden", GustModel::dryden}, {"gauss_markov", GustModel::gauss_markov}};
};
template <>
struct Choices<UnitSystem> {
  static constexpr Choice<UnitSystem> table[] = {{"imperial", UnitSystem::imperial}, {"si", UnitSystem::si}};
};
template <>
struct Choices<sim::Method> {
  static constexpr Choice<sim::Method> table[] = {
      {sim::name_of(sim::Method::adams), sim::Method::adams},
      {sim::name_of(sim::Method::bdf), sim::Method::bdf},
      {sim::name_of(sim::Method::rk4_hold), sim::Method::rk4_hold},
      {sim::name_of(sim::Method::exponential_rk4), sim::Method::exponential_rk4},
      {sim::name_of(sim::Method::exponential_rk4_gust), sim::Method::exponential_rk4_gust}};
};

/// The spelling of a value.
template <class T>
[[nodiscard]] std::string_view name_of(T value) noexcept {
  for (const Choice<T>& c : Choices<T>::table)
    if (c.value == value) return c.name;
  return "?";
}
[[nodiscard]] inline std::string_view name_of(ModeId mode) noexcept { return mode.name(); }

/// The value of a spelling, or none.
template <class T>
[[nodiscard]] std::optional<T> choice_named(std::string_view name) noexcept {
  for (const Choice<T>& c : Choices<T>::table)
    if (c.name == name) return c.value;
  return std::nullopt;
}
template <>
[[nodiscard]] inline std::optional<ModeId> choice_named<ModeId>(std::string_view name) noexcept {
  return ModeId::find(name);
}

/// Every spelling of T, in order (the scenario schema's list of choices).
template <class T>
[[nodiscard]] std::vector<std::string_view> choice_names() {
  std::vector<std::string_view> names;
  for (const Choice<T>& c : Choices<T>::table) names.push_back(c.name);
  return names;
}
template <>
[[nodiscard]] inline std::vector<std::string_view> choice_names<ModeId>() {
  std::vector<std::string_view> names;
  for (std::size_t i = 0; i < ModeId::count(); ++i) names.push_back(ModeId::at(i).name());
  return names;
}

}  // namespace nlhinf::cli
