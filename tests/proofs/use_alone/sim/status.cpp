#include <nlhinf/sim/status.hpp>

static_assert(nlhinf::sim::describe(nlhinf::sim::IntegrationStatus::ok)[0] == 'o');
[[maybe_unused]] static const char* const describe_failure =
    nlhinf::sim::describe(nlhinf::sim::IntegrationStatus::integrator_failure);

[[maybe_unused]] static bool use_status() {
  const nlhinf::sim::StepReport step;
  const nlhinf::sim::SimulationReport report;
  const nlhinf::sim::SimulationStatistics statistics;
  return step.ok() && report.ok() && statistics.segments == 0;
}
