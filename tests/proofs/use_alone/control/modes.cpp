#include <nlhinf/control/modes.hpp>

static_assert(nlhinf::RegisteredModes::size == nlhinf::ModeId::count(), "one ModeId per registered mode");
static_assert(nlhinf::ModeId::of<nlhinf::HoverMode>().index() ==
                  nlhinf::mode_index(nlhinf::ModeTag<nlhinf::HoverMode>{}),
              "ModeId::of and mode_index are constexpr and agree");

namespace nlhinf_use_alone {
// Odr-used: the registry's name table (a static constexpr array) must be defined where it is read.
int use() {
  int with_certificate = 0;
  nlhinf::for_each_mode([&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    with_certificate += nlhinf::ModeProperties<M>::has_certificate ? 1 : 0;
  });
  const nlhinf::ModeId id = nlhinf::ModeId::of<nlhinf::HoverMode>();
  const auto found = nlhinf::ModeId::find(id.name());
  const int size = nlhinf::visit_mode(nlhinf::ModeId::at(0), [](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    return nlhinf::ModeProperties<M>::state_size;
  });
  const nlhinf::ModeInfo info = nlhinf::mode_info(id);
  return with_certificate + size + (found && *found == id ? int(id.index()) : -1) +
         (nlhinf::ModeId::at(1) != id ? 1 : 0) + info.state_size + info.gains.count();
}
}  // namespace nlhinf_use_alone
