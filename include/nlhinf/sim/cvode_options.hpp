#pragma once
/// @file
/// CVODE's settings, apart from the wrapper (sim/cvode_integrator.hpp), so that what asks for an
/// integration does not need SUNDIALS' headers.

namespace nlhinf::sim {

/// CVODE's linear multistep family.
enum class CvodeMethod {
  adams,  ///< Adams–Moulton, orders 1-12, fixed-point (functional) iteration: non-stiff problems
  bdf,    ///< BDF, orders 1-5, Newton iteration with a dense solver: stiff problems
};

/// CVODE settings (scenario keys simulation.rtol, atol, max_step, initial_step, max_steps).
struct CvodeOptions {
  double rtol = 1e-8;         ///< relative tolerance
  double atol = 1e-10;        ///< absolute tolerance (every component, in its physical unit)
  double max_step = 0;        ///< largest step (s); 0 = no limit
  double initial_step = 0;    ///< first step (s); 0 = CVODE's estimate. Later holds reuse CVODE's step.
  long max_steps = 10000000;  ///< step budget for the whole integration (all holds together)
};

}  // namespace nlhinf::sim
