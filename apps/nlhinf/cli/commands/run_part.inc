// One of the kRunParts translation units of `nlhinf run` (apps/nlhinf/CMakeLists.txt generates
// run_part_<k>.cpp, which defines NLHINF_RUN_PART = k and includes this file): the loops of the
// registered modes whose index % kRunParts is k, so that their instantiations of sim::simulate
// compile in parallel.
#include "cli/commands/run_loop.hpp"

namespace nlhinf::cli::run_detail {

template <>
void run_part<NLHINF_RUN_PART>(Context& c, const ControlGains<double>& gains) {
  visit_mode(c.scenario.controller.mode, [&](auto tag) {
    if constexpr (mode_index(decltype(tag){}) % kRunParts == NLHINF_RUN_PART) {
      run_scenario_mode<typename decltype(tag)::template type<double>>(c, gains);
    } else {
      throw Error(ExitCode::failure, "internal error: a mode was sent to the wrong translation unit");
    }
  });
}

}  // namespace nlhinf::cli::run_detail
