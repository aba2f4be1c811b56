// `nlhinf run` with the velocity_attitude law: its loops (gust models × continuous or sampled controller)
// in a translation unit of their own (run_loop.hpp says why).
#include "cli/commands/run_loop.hpp"

namespace nlhinf::cli::run_detail {

void run_mode(Context& c, const sim::VelocityAttitudeLaw<double>& law,
              const sim::VelocityAttitudeLaw<double>& normalized_law) {
  run_law(c, law, normalized_law);
}

}  // namespace nlhinf::cli::run_detail
