// control/modes.hpp: the registry. ModeId names are the scenario spellings in registration order,
// find() knows exactly those, visit_mode dispatches to the registered type, for_each_mode visits
// each once, in order.
#include <catch2/catch.hpp>

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "nlhinf/control/modes.hpp"

using namespace nlhinf;

namespace {
// The scenario-file spellings (docs/scenario-format.md, `controller.mode`), in registration order.
const std::vector<std::string> scenario_names = {"velocity_body_rate", "velocity_attitude", "hover",
                                                 "hover_velocity_only", "open_loop"};

// The index of M<double> in the registration order, written out independently of the registry.
template <class M>
int expected_index() {
  if (std::is_same<M, VelocityBodyRateModed>::value) return 0;
  if (std::is_same<M, VelocityAttitudeModed>::value) return 1;
  if (std::is_same<M, HoverModed>::value) return 2;
  if (std::is_same<M, HoverVelocityOnlyModed>::value) return 3;
  if (std::is_same<M, OpenLoopModed>::value) return 4;
  return -1;
}
}  // namespace

TEST_CASE("ModeId: the names are the scenario spellings, in registration order") {
  static_assert(ModeId::count() == 5, "five registered modes");
  static_assert(RegisteredModes::size == ModeId::count(), "count() is the registry's size");
  REQUIRE(ModeId::count() == scenario_names.size());
  for (std::size_t i = 0; i < ModeId::count(); ++i) {
    const ModeId id = ModeId::at(i);
    CHECK(id.index() == i);
    CHECK(std::string(id.name()) == scenario_names[i]);
    const auto found = ModeId::find(scenario_names[i]);
    REQUIRE(found.has_value());
    CHECK(*found == id);
    CHECK_FALSE(*found != id);
    for (std::size_t j = 0; j < ModeId::count(); ++j) CHECK((ModeId::at(j) == id) == (i == j));
  }
  CHECK(ModeId::of<VelocityBodyRateMode>() == ModeId::at(0));
  CHECK(ModeId::of<VelocityAttitudeMode>() == ModeId::at(1));
  CHECK(ModeId::of<HoverMode>() == ModeId::at(2));
  CHECK(ModeId::of<HoverVelocityOnlyMode>() == ModeId::at(3));
  CHECK(ModeId::of<OpenLoopMode>() == ModeId::at(4));
  CHECK(std::string(ModeId::of<HoverMode>().name()) == ModeProperties<HoverModed>::name);
}

TEST_CASE("ModeId::find: an unknown or misspelled name is empty") {
  for (const char* name : {"", "Hover", "hover ", " hover", "velocity", "velocity_body_rate_", "hover-velocity-only",
                           "open-loop", "openloop", "mode1", "VELOCITY_ATTITUDE", "hover_velocity"})
    CHECK_FALSE(ModeId::find(name).has_value());
  // A std::string_view that is a prefix of a valid name inside a longer buffer.
  const std::string buffer = "hover_velocity_only";
  CHECK(*ModeId::find(std::string_view(buffer).substr(0, 5)) == ModeId::of<HoverMode>());
  CHECK_FALSE(ModeId::find(std::string_view(buffer).substr(0, 14)).has_value());
}

TEST_CASE("visit_mode dispatches to the registered type of the id and returns what f returns") {
  for (std::size_t i = 0; i < ModeId::count(); ++i) {
    const ModeId id = ModeId::at(i);
    const int index = visit_mode(id, [](auto tag) {
      using M = typename decltype(tag)::template type<double>;
      return expected_index<M>();
    });
    CHECK(index == int(i));
    const std::string name = visit_mode(id, [](auto tag) {
      using M = typename decltype(tag)::template type<double>;
      return std::string(ModeProperties<M>::name);
    });
    CHECK(name == id.name());
    // The tag names the template: its float instance is the same mode in float.
    const bool float_too = visit_mode(id, [](auto tag) {
      using Md = typename decltype(tag)::template type<double>;
      using Mf = typename decltype(tag)::template type<float>;
      return std::is_same<typename Mf::State::Scalar, float>::value &&
             std::string(ModeProperties<Mf>::name) == ModeProperties<Md>::name;
    });
    CHECK(float_too);
  }
}

TEST_CASE("for_each_mode visits every registered mode once, in registration order") {
  std::vector<std::string> visited;
  std::vector<int> indices;
  for_each_mode([&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    visited.emplace_back(ModeProperties<M>::name);
    indices.push_back(expected_index<M>());
  });
  CHECK(visited == scenario_names);
  CHECK(indices == std::vector<int>{0, 1, 2, 3, 4});
}
