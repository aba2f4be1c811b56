#include <nlhinf/sim/cvode_options.hpp>

[[maybe_unused]] static double use_cvode_options() {
  const nlhinf::sim::CvodeOptions o;
  const nlhinf::sim::CvodeMethod m = nlhinf::sim::CvodeMethod::bdf;
  return o.rtol + o.atol + o.max_step + o.initial_step + double(o.max_steps) +
         (m == nlhinf::sim::CvodeMethod::adams ? 1 : 0);
}
