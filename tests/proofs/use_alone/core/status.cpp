#include <nlhinf/core/status.hpp>

static_assert(nlhinf::describe(nlhinf::Status::ok)[0] == 'o', "describe() is constexpr");
template class nlhinf::Result<double>;

namespace nlhinf_use_alone {
double use() {
  const nlhinf::Result<double> made = 2.0;
  const nlhinf::Result<double> refused = nlhinf::Status::non_finite_input;
  nlhinf::Result<double> moved = made;
  return (refused.ok() || !made ? 0.0 : made.value() + std::move(moved).value()) +
         (refused.status() == nlhinf::Status::non_finite_input ? 1.0 : 0.0);
}
}  // namespace nlhinf_use_alone
