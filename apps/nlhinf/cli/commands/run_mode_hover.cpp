// `nlhinf run` with the hover law: its loops (gust models × continuous or sampled controller)
// in a translation unit of their own (run_loop.hpp says why).
#include "cli/commands/run_loop.hpp"

namespace nlhinf::cli::run_detail {

void run_mode(Context& c, const sim::HoverLaw<double>& law, const sim::HoverLaw<double>& normalized_law) {
  run_law(c, law, normalized_law);
}

}  // namespace nlhinf::cli::run_detail
