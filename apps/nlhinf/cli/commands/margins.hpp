#pragma once
/// @file
/// `nlhinf margins`: the stability margins of the scenario's closed loop at its trim, broken at the
/// plant input (analysis/margins.hpp, docs/cli.md): one row per control channel (loop at a time)
/// and one for all six perturbed at once.

#include <optional>
#include <string>

#include "cli/commands/design.hpp"
#include "cli/csv.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// What `margins` computed.
struct MarginsResult {
  CsvTable table;                   ///< the rows fx, fy, fz, l, m, n, all (no metadata lines)
  bool stable = false;              ///< the linearized closed loop (with the plant's delay) is stable
  double spectral_abscissa = 0;     ///< max Re λ(A + BK), delay-free (1/s)
  int states = 0;                   ///< states of the linear loop
  std::optional<DesignRow> design;  ///< the gains analysed (empty for a mode without gains)
};

/// The column names of the `margins` CSV, in order (docs/cli.md).
[[nodiscard]] const std::vector<std::string>& margins_columns();

/// Linearizes the scenario's loop (its mode with the gains `nlhinf design` prints, flying the
/// [plant]) and computes its margins.
[[nodiscard]] MarginsResult compute_margins(const Scenario& scenario);

/// The `#` lines `margins` adds to the standard metadata: the loop analysed and its stability.
[[nodiscard]] std::vector<std::string> margins_metadata(const Scenario& scenario, const MarginsResult& result);

}  // namespace nlhinf::cli
