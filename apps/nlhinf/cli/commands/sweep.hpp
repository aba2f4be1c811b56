#pragma once
/// @file
/// `nlhinf sweep`: every combination of sweep.values × samples × sweep.seeds × sweep.designs, one
/// `sweep` CSV row each (docs/csv-format.md), in a stable order, in parallel, optionally one shard.
///
/// - A Monte Carlo sweep (sweep.random, sweep.samples) draws each random key's value of sample r
///   as a pure function of (sweep.random_seed, the key, r) (Philox, gust/philox.hpp): independent
///   of gust.seed, --jobs and --shard. Without a grid (sweep.parameter) the points are the samples.
/// - Points in value-major order: for each value, for each sample, for each seed, for each design. Seeds default to
///   [gust.seed] (1), designs to [controller.design]. Point p (0-based) of P belongs to shard K of
///   N when floor((K−1)·P/N) ≤ p < floor(K·P/N): shards are contiguous, so `cat` of the shard
///   outputs in shard order is the whole sweep, byte for byte. Only shard 1 writes the metadata
///   lines and the header.
/// - Each point is the scenario with `--set PARAMETER=VALUE`, `--set KEY=DRAW` per random key (and controller.design
/// when
///   sweep.designs is given) validated exactly like the file, then gust.seed = the point's seed.
///   Every (value, design) is validated before anything runs (load_sweep_points, which `check`
///   runs too): an invalid point is exit 3, reported at the value's position in sweep.values.
/// - Each design is computed once: per design when the swept key is under gust., simulation.,
///   initial. or plant. (it cannot change the gains: they are the model's), else per (value, design).
/// - Each point is `nlhinf run` without the time series: the closed loop and, with a gust and a
///   controller, its open-loop twin under the same gusts (*_open columns).
/// - status: ok | uncertified (simulated, but the gains' certificate is not negative or the
///   optimizing design missed its request: no L2-gain guarantee) | bound_exceeded (certified, but
///   the run broke the dissipation inequality of the normalized certificate, which the plant,
///   sampling or saturation can do; dissipation_margin < −1e-6) | no_gains (the design found no
///   gains; numbers empty) | integrator_failure (numbers empty; exit 5 after the whole CSV is
///   written). bounded: 1 when the run reached the end of simulation.duration with a finite
///   state, 0 when its integration failed (a diverging loop), empty without gains.
/// - Results do not depend on --jobs: each point is computed independently and deterministically
///   and rows are written in point order.

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "cli/commands/commands.hpp"
#include "cli/csv.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// --shard K/N (1 ≤ K ≤ N); the default 1/1 is the whole sweep.
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
};

/// Parses "K/N"; throws Error(usage) unless 1 ≤ K ≤ N.
[[nodiscard]] Shard parse_shard(const std::string& text);

/// The half-open range [first, last) of points of `shard` among `points`.
struct PointRange {
  std::size_t first = 0;
  std::size_t last = 0;
};
[[nodiscard]] PointRange shard_range(std::size_t points, const Shard& shard) noexcept;

/// How to run a sweep.
struct SweepOptions {
  unsigned jobs = 0;  ///< worker threads; 0 = every core
  Shard shard;
  /// Called from the calling thread about ten times a second and at the end: (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// What a sweep computed.
struct SweepResult {
  CsvTable table;          ///< header + rows of this shard (no metadata lines)
  std::size_t points = 0;  ///< in the whole sweep
  std::size_t integrator_failures = 0;
  std::size_t uncertified = 0;
  std::size_t bound_exceeded = 0;  ///< certified, but the run broke the dissipation inequality
  std::size_t no_gains = 0;
  std::vector<std::string> messages;  ///< one per failed design or point (in point order)
  double seconds = 0;                 ///< wall time
  unsigned jobs = 1;                  ///< threads used
  UnitSystem units = UnitSystem::imperial;
};

/// The columns after the swept key's name (docs/csv-format.md).
[[nodiscard]] const std::vector<std::string>& sweep_columns();

/// Every (value, design) scenario of the sweep of `base` (loaded from `path` with `overrides`),
/// value-major, validated; a point's problems are reported at its value's position in
/// sweep.values (ScenarioError with all of them, each once).
[[nodiscard]] std::vector<Scenario> load_sweep_points(const std::string& path, const std::vector<Override>& overrides,
                                                      const Scenario& base);

/// Runs the sweep of the scenario file `path` with `overrides` (the --set options).
/// Throws ScenarioError (exit 3) when the scenario has no [sweep] or a point is invalid.
[[nodiscard]] SweepResult compute_sweep(const std::string& path, const std::vector<Override>& overrides,
                                        const SweepOptions& options);

/// `nlhinf sweep`: the `sweep` CSV; a summary on `summary`; a progress bar on stderr when it is a
/// terminal.
void run_sweep(const CommandOptions& options, unsigned jobs, const std::string& shard, std::ostream& summary);

}  // namespace nlhinf::cli
