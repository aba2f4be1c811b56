#include "cli/settings.hpp"

#include <algorithm>

namespace nlhinf::cli {

RunSettings resolve_settings(const Scenario& s) {
  const SimulationSpec& sim = s.simulation;
  RunSettings r;
  sim::SimulationOptions& o = r.options;
  const sim::CvodeOptions cvode_defaults;
  o.duration = sim.duration.value_or(0.0);
  o.output_step = sim.output_step.value_or(std::min(kDefaultOutputStep, o.duration));
  r.sample_time = s.gust.sample_time.value_or(kDefaultSampleTime);
  r.seed = static_cast<std::uint64_t>(s.gust.seed.value_or(kDefaultSeed));
  o.hold = s.gust.model == GustModel::none ? 0.0 : r.sample_time;
  r.method_given = sim.method.has_value();
  if (sim.method) o.method = *sim.method;
  r.substeps_given = sim.substeps.has_value();
  if (sim.substeps) o.substeps = static_cast<int>(std::min<std::int64_t>(*sim.substeps, 1000000));
  o.cvode.rtol = sim.rtol.value_or(cvode_defaults.rtol);
  o.cvode.atol = sim.atol.value_or(cvode_defaults.atol);
  o.cvode.max_step = sim.max_step.value_or(cvode_defaults.max_step);
  o.cvode.initial_step = sim.initial_step.value_or(cvode_defaults.initial_step);
  o.cvode.max_steps = static_cast<long>(sim.max_steps.value_or(cvode_defaults.max_steps));
  return r;
}

}  // namespace nlhinf::cli
