// `nlhinf run` with the velocity_body_rate law: its loops (gust models × continuous or sampled controller)
// in a translation unit of their own (run_loop.hpp says why).
#include "cli/commands/run_loop.hpp"

namespace nlhinf::cli::run_detail {

void run_mode(Context& c, const sim::VelocityBodyRateLaw<double>& law,
              const sim::VelocityBodyRateLaw<double>& normalized_law) {
  run_law(c, law, normalized_law);
}

}  // namespace nlhinf::cli::run_detail
