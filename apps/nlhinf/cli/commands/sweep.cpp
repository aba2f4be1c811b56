// `nlhinf sweep`: validate every point, compute each distinct design once, then simulate the
// points on a pool of threads; rows are stored by point index, so the output does not depend on
// the number of threads or on which thread ran which point.
#include "cli/commands/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <thread>
#include <utility>
#include <variant>

#include <unistd.h>

#include <nlhinf/gust/philox.hpp>

#include "cli/commands/design.hpp"
#include "cli/commands/run.hpp"
#include "cli/number_format.hpp"
#include "cli/output.hpp"
#include "cli/settings.hpp"

namespace nlhinf::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// The TOML text of a swept value, so the point is validated exactly like a --set override.
std::string toml_value(const SweepValue& v) {
  if (const double* x = std::get_if<double>(&v)) {
    std::string text = format_number(*x);
    // Keep a float a float ("100" would read back as a TOML integer).
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return format_number(*i);
  std::string text = "\"";
  for (const char c : std::get<std::string>(v)) {
    if (c == '"' || c == '\\') {
      text += '\\';
      text += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      text += escaped;
    } else {
      text += c;
    }
  }
  return text + "\"";
}

/// The swept value as its CSV field.
std::string csv_value(const SweepValue& v) {
  if (const double* x = std::get_if<double>(&v)) return format_number(*x);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return format_number(*i);
  return std::get<std::string>(v);
}

/// The Philox run of the Monte Carlo draws: their counters never meet the gust streams' (run 0),
/// and their key is sweep.random_seed, not gust.seed.
constexpr std::uint32_t kMonteCarloRun = 0x4D43;  // "MC"

/// The draw's channel: a hash (FNV-1a, 32 bits) of the key's path, so that a key's draws do not
/// depend on which other keys are drawn.
std::uint32_t random_channel(const std::string& key) {
  std::uint32_t h = 2166136261u;
  for (const char c : key) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h;
}

/// Sample `sample` (0-based) of `k` under `seed`: mean + sd·N (N from the sample's Box–Muller
/// block, gust/philox.hpp) or low + (high − low)·U, U ∈ (0, 1] (53 bits). A pure function of
/// (seed, key, sample): the same on every thread count, shard and compiler.
double draw(const RandomKey& k, std::uint64_t seed, std::size_t sample) {
  const std::uint32_t channel = random_channel(k.key);
  if (k.distribution == RandomKey::Distribution::normal) {
    NormalStream stream(seed, kMonteCarloRun, channel);
    stream.discard(2 * static_cast<std::uint64_t>(sample));
    return k.a + k.b * stream.next();
  }
  const std::uint64_t i = sample;
  const Philox4x32::Counter w =
      Philox4x32::generate({std::uint32_t(i), std::uint32_t(i >> 32), channel, kMonteCarloRun},
                           {std::uint32_t(seed), std::uint32_t(seed >> 32)});
  return k.a + (k.b - k.a) * NormalStream::uniform(w[0], w[1]);
}

/// Keys that cannot change the gains: a sweep over them needs each design once. (plant.: the gains
/// are designed for the model, whatever vehicle flies them.)
bool design_independent(const std::string& key) {
  for (const char* prefix : {"gust.", "simulation.", "initial.", "sweep.", "plant."})
    if (key.rfind(prefix, 0) == 0) return true;
  return false;
}

/// Runs fn(i) for i in [0, count) on `jobs` threads (work taken in index order from a shared
/// counter); `tick(done)` is called on the calling thread about ten times a second. The first
/// exception (lowest index) is rethrown after every thread has finished.
template <class Fn, class Tick>
void parallel_for(std::size_t count, unsigned jobs, Fn&& fn, Tick&& tick) {
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  std::condition_variable finished;
  std::exception_ptr error;
  std::size_t error_index = count;
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
        next.store(count);  // stop taking work
      }
      {
        const std::lock_guard<std::mutex> lock(mutex);
        done.fetch_add(1);
      }
      finished.notify_one();
    }
  };
  // Workers on their own threads (even one), so this thread can draw the progress.
  const unsigned threads =
      static_cast<unsigned>(std::min<std::size_t>(std::max(1u, jobs), std::max<std::size_t>(count, 1)));
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (done.load() < count && !error) {
      finished.wait_for(lock, std::chrono::milliseconds(100));
      lock.unlock();
      tick(done.load());
      lock.lock();
    }
  }
  for (std::thread& t : pool) t.join();
  tick(done.load());
  if (error) std::rethrow_exception(error);
}

struct Point {
  std::size_t value = 0;   ///< index into sweep.values (0 without a grid)
  std::size_t sample = 0;  ///< Monte Carlo sample (0 without sweep.random)
  std::int64_t seed = 1;
  std::size_t design = 0;  ///< index into the designs
};

/// The sweep's shape: V values (1 without a grid) × R samples (1 without sweep.random) × S seeds ×
/// D designs, design fastest.
struct Shape {
  std::size_t values = 1, samples = 1, designs = 1;
  explicit Shape(const SweepSpec& spec, std::size_t design_count)
      : values(spec.parameter.empty() ? 1 : spec.values.size()),
        samples(spec.random.empty() ? 1 : static_cast<std::size_t>(spec.samples)), designs(design_count) {}
  /// Index of the (value, sample, design) scenario.
  [[nodiscard]] std::size_t scenario(std::size_t v, std::size_t r, std::size_t d) const {
    return (v * samples + r) * designs + d;
  }
};

/// One design's outcome.
struct DesignOutcome {
  std::optional<DesignRow> row;  ///< empty: no gains (message says why)
  std::string message;
};

/// One point's outcome.
struct PointOutcome {
  std::vector<std::string> fields;
  std::string message;
  enum class Kind { ok, uncertified, bound_exceeded, no_gains, integrator_failure } kind = Kind::ok;
};

std::string optional_field(const std::optional<double>& x) { return format_optional(x); }

/// A point without numbers: the `keys` leading fields (swept value, drawn values, sample), seed
/// and design already in `fields`, then empty metric fields, the status, empty peak demands and
/// `bounded` (0 when the integration failed, empty without gains).
void fail_point(std::vector<std::string>& fields, std::size_t keys, const char* status, const char* bounded) {
  const auto& columns = sweep_columns();
  const auto status_column = std::find(columns.begin(), columns.end(), "status") - columns.begin();
  const auto bounded_column = std::find(columns.begin(), columns.end(), "bounded") - columns.begin();
  fields.resize(keys + static_cast<std::size_t>(status_column));  // the metrics before status: empty
  fields.push_back(status);
  fields.resize(keys + static_cast<std::size_t>(bounded_column));  // the peak demands after it: empty
  fields.push_back(bounded);
  fields.resize(keys + columns.size());  // dissipation_margin: empty
}

/// How far below 0 a run's dissipation margin may fall before its row says bound_exceeded: the
/// integrals' quadrature error (relative 1e-9 or below at the default tolerances) with room.
constexpr double kDissipationTolerance = 1e-6;

/// Clears the progress line on destruction (also when the sweep throws).
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { clear(); }
  void clear() {
    if (enabled_ && drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
  }
  void draw(std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    constexpr int width = 30;
    const int filled = static_cast<int>(width * done / total);
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[width] = '\0';
    char eta[32] = "--";
    if (done > 0 && done < total) {
      std::snprintf(eta, sizeof eta, "%.1f s", elapsed * static_cast<double>(total - done) / static_cast<double>(done));
    } else if (done == total) {
      std::snprintf(eta, sizeof eta, "0 s");
    }
    std::fprintf(stderr, "\r\033[Ksweep [%s] %zu/%zu points, %.1f s elapsed, ~%s left", bar, done, total, elapsed, eta);
    std::fflush(stderr);
    drawn_ = true;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_;
};

}  // namespace

const std::vector<std::string>& sweep_columns() {
  static const std::vector<std::string> columns{"seed",
                                                "design",
                                                "c_sigma_bar",
                                                "c_omega_bar",
                                                "rms_h1",
                                                "rms_h1_bar",
                                                "rms_h1_open",
                                                "l2_gain",
                                                "l2_gain_open",
                                                "max_h1",
                                                "status",
                                                "peak_force",
                                                "peak_load_factor",
                                                "peak_moment",
                                                "bounded",
                                                "dissipation_margin"};
  return columns;
}

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto number = [&](const std::string& part, std::size_t& out) {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) return false;
    out = static_cast<std::size_t>(std::stoul(part));
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count) || s.count == 0 || s.index == 0 || s.index > s.count)
    throw Error(ExitCode::usage, "--shard: expected K/N with 1 <= K <= N (e.g. --shard 2/8), got \"" + text + "\"");
  return s;
}

PointRange shard_range(std::size_t points, const Shard& shard) noexcept {
  // 64-bit products: points < 2^32 and count < 10^9 keep them exact.
  const auto bound = [&](std::size_t k) {
    return static_cast<std::size_t>(static_cast<unsigned long long>(points) * k / shard.count);
  };
  return {bound(shard.index - 1), bound(shard.index)};
}

/// The value of sweep.random's key k at sample r, as its CSV field and its --set text.
std::string drawn_text(const SweepSpec& spec, std::size_t k, std::size_t r) {
  return toml_value(SweepValue(draw(spec.random[k], spec.random_seed, r)));
}

std::vector<Scenario> load_sweep_points(const std::string& path, const std::vector<Override>& overrides,
                                        const Scenario& base) {
  const SweepSpec& spec = *base.sweep;
  const bool designs_given = !spec.designs.empty();
  const std::vector<DesignMethod> designs =
      designs_given ? spec.designs : std::vector<DesignMethod>{base.controller.design};
  const Shape shape(spec, designs.size());
  std::vector<Scenario> scenarios;
  scenarios.reserve(shape.values * shape.samples * shape.designs);
  std::vector<Diagnostic> problems;
  const auto seen = [&](const Diagnostic& d) {
    for (const Diagnostic& p : problems)
      if (p.str() == d.str()) return true;
    return false;
  };
  for (std::size_t v = 0; v < shape.values; ++v) {
    for (std::size_t r = 0; r < shape.samples; ++r) {
      for (std::size_t d = 0; d < designs.size(); ++d) {
        std::vector<Override> point = overrides;
        std::string label;
        if (!spec.parameter.empty()) {
          const Location at = v < spec.value_locations.size() ? spec.value_locations[v] : base.where("sweep.values");
          point.push_back({spec.parameter, toml_value(spec.values[v]), at});
          label = spec.parameter + " = " + csv_value(spec.values[v]);
        }
        for (std::size_t k = 0; k < spec.random.size(); ++k) {
          const std::string x = drawn_text(spec, k, r);
          point.push_back({spec.random[k].key, x, spec.random[k].where});
          label += (label.empty() ? "" : ", ") + spec.random[k].key + " = " + x;
        }
        if (!spec.random.empty()) label += ", sample " + std::to_string(r + 1);
        if (designs_given) {
          point.push_back(
              {"controller.design", "\"" + std::string(name_of(designs[d])) + "\"", base.where("sweep.designs")});
          label += ", design " + std::string(name_of(designs[d]));
        }
        try {
          scenarios.push_back(load_scenario(path, point));
        } catch (const ScenarioError& e) {
          for (Diagnostic p : e.diagnostics()) {
            p.message += " (sweep point " + label + ")";
            if (!seen(p)) problems.push_back(std::move(p));
          }
        }
      }
    }
  }
  if (!problems.empty()) throw ScenarioError(std::move(problems));
  return scenarios;
}

SweepResult compute_sweep(const std::string& path, const std::vector<Override>& overrides,
                          const SweepOptions& options) {
  const auto start = Clock::now();
  const Scenario base = load_scenario(path, overrides);
  if (!base.sweep)
    throw ScenarioError({Diagnostic{base.where(""), "sweep",
                                    "required table is missing (expected [sweep] with parameter and values, or "
                                    "random and samples: `nlhinf sweep` runs one point per value or sample)"}});
  if (!base.simulation.duration)
    throw ScenarioError({Diagnostic{base.where("simulation"), "simulation.duration",
                                    "required key is missing (expected a number > 0: the simulated time in s "
                                    "of every point)"}});
  const SweepSpec& spec = *base.sweep;
  const std::vector<std::int64_t> seeds =
      spec.seeds.empty() ? std::vector<std::int64_t>{static_cast<std::int64_t>(resolve_settings(base).seed)}
                         : spec.seeds;
  const bool designs_given = !spec.designs.empty();
  const std::vector<DesignMethod> designs =
      designs_given ? spec.designs : std::vector<DesignMethod>{base.controller.design};
  const bool open_loop = mode_info(base.controller.mode).gains.count() == 0;

  // Every (value, sample, design) scenario, validated before anything runs.
  const Shape shape(spec, designs.size());
  const std::size_t V = shape.values, R = shape.samples, S = seeds.size(), D = designs.size();
  const std::vector<Scenario> scenarios = load_sweep_points(path, overrides, base);

  // Leading columns: the swept key, the drawn keys and the sample number, as given.
  std::vector<std::string> columns;
  if (!spec.parameter.empty()) columns.push_back(spec.parameter);
  for (const RandomKey& k : spec.random) columns.push_back(k.key);
  if (!spec.random.empty()) columns.push_back("sample");
  const std::size_t keys = columns.size();
  for (const std::string& c : sweep_columns()) columns.push_back(c);
  SweepResult result{CsvTable(std::move(columns)), 0, 0, 0, 0, 0, {}, 0, 1, base.units};
  result.points = V * R * S * D;
  const PointRange range = shard_range(result.points, options.shard);
  const auto point_at = [&](std::size_t p) {
    return Point{p / (R * S * D), (p / (S * D)) % R, seeds[(p / D) % S], p % D};
  };
  const unsigned jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  result.jobs = jobs;

  // The distinct designs this shard needs, computed once each (in parallel: each is deterministic).
  // The drawn keys never change the design (read_random refuses those that could).
  const bool shared_designs = spec.parameter.empty() || design_independent(spec.parameter);
  const auto design_key = [&](const Point& p) { return shared_designs ? p.design : p.value * D + p.design; };
  std::map<std::size_t, std::size_t> design_slot;  // design key → index into design_outcomes
  std::vector<std::size_t> design_keys;
  if (!open_loop) {
    for (std::size_t p = range.first; p < range.last; ++p) {
      const std::size_t key = design_key(point_at(p));
      if (design_slot.emplace(key, design_keys.size()).second) design_keys.push_back(key);
    }
  }
  std::vector<DesignOutcome> design_outcomes(design_keys.size());
  const std::size_t total_work = design_keys.size() + (range.last - range.first);
  const auto tick = [&](std::size_t offset) {
    return [&, offset](std::size_t done) {
      if (options.progress) options.progress(offset + done, total_work);
    };
  };
  parallel_for(
      design_keys.size(), jobs,
      [&](std::size_t i) {
        const std::size_t key = design_keys[i];
        const Scenario& s =
            shared_designs ? scenarios[shape.scenario(0, 0, key)] : scenarios[shape.scenario(key / D, 0, key % D)];
        try {
          design_outcomes[i].row = compute_design(s);
        } catch (const ScenarioError&) {
          throw;
        } catch (const Error& e) {
          if (e.code() != ExitCode::design_infeasible) throw;
          std::string text = "design " + std::string(name_of(s.controller.design)) + ": ";
          for (std::size_t l = 0; l < e.lines().size(); ++l) text += (l ? "; " : "") + e.lines()[l];
          design_outcomes[i].message = text;
        }
      },
      tick(0));

  // The points.
  std::vector<PointOutcome> outcomes(range.last - range.first);
  parallel_for(
      outcomes.size(), jobs,
      [&](std::size_t i) {
        const std::size_t p = range.first + i;
        const Point pt = point_at(p);
        Scenario s = scenarios[shape.scenario(pt.value, pt.sample, pt.design)];
        s.gust.seed = pt.seed;
        PointOutcome& out = outcomes[i];
        std::string label;
        if (!spec.parameter.empty()) {
          out.fields.push_back(csv_value(spec.values[pt.value]));
          label = spec.parameter + " = " + out.fields.back() + ", ";
        }
        for (std::size_t k = 0; k < spec.random.size(); ++k) {
          out.fields.push_back(format_number(draw(spec.random[k], spec.random_seed, pt.sample)));
          label += spec.random[k].key + " = " + out.fields.back() + ", ";
        }
        if (!spec.random.empty()) {
          out.fields.push_back(std::to_string(pt.sample + 1));
          label += "sample " + out.fields.back() + ", ";
        }
        out.fields.push_back(format_number(pt.seed));
        out.fields.push_back(std::string(name_of(designs[pt.design])));
        const DesignRow* row = nullptr;
        if (!open_loop) {
          const DesignOutcome& design = design_outcomes[design_slot.at(design_key(pt))];
          if (!design.row) {
            out.kind = PointOutcome::Kind::no_gains;
            fail_point(out.fields, keys, "no_gains", "");
            out.message = "point " + std::to_string(p + 1) + ": " + design.message;
            return;
          }
          row = &*design.row;
        }
        RunRequest request;
        request.csv = false;
        request.design = row;
        try {
          const RunResult r = compute_run(s, {}, request);
          const bool certified = row == nullptr || (row->feasible && row->infeasible.empty());
          // The normalized certificate's dissipation inequality, checked on the run (the plant,
          // sampling or saturation may break what the model's certificate promises).
          const bool exceeded = certified && row != nullptr && row->lambda_max_bar < 0 &&
                                r.metrics.dissipation_margin < -kDissipationTolerance;
          out.kind = !certified ? PointOutcome::Kind::uncertified
                     : exceeded ? PointOutcome::Kind::bound_exceeded
                                : PointOutcome::Kind::ok;
          const auto number = [](double x) { return std::isnan(x) ? std::string() : format_number(x); };
          out.fields.push_back(row ? optional_field(row->c_sigma_bar) : std::string());
          out.fields.push_back(row ? optional_field(row->c_omega_bar) : std::string());
          out.fields.push_back(number(r.metrics.rms_h1));
          out.fields.push_back(number(r.metrics.rms_h1_bar));
          out.fields.push_back(r.open_loop ? number(r.open_loop->rms_h1) : std::string());
          out.fields.push_back(number(r.metrics.l2_gain));
          out.fields.push_back(r.open_loop ? number(r.open_loop->l2_gain) : std::string());
          out.fields.push_back(number(r.metrics.peak_h1));
          out.fields.push_back(!certified ? "uncertified" : exceeded ? "bound_exceeded" : "ok");
          out.fields.push_back(number(r.metrics.peak_force));
          out.fields.push_back(number(r.metrics.peak_force / r.weight));
          out.fields.push_back(number(r.metrics.peak_moment));
          out.fields.push_back("1");
          out.fields.push_back(number(r.metrics.dissipation_margin));
        } catch (const ScenarioError&) {
          throw;
        } catch (const Error& e) {
          if (e.code() != ExitCode::numerical_failure) throw;
          out.kind = PointOutcome::Kind::integrator_failure;
          fail_point(out.fields, keys, "integrator_failure", "0");
          out.message = "point " + std::to_string(p + 1) + " (" + label + "seed " + format_number(pt.seed) +
                        ", design " + std::string(name_of(designs[pt.design])) +
                        "): " + (e.lines().empty() ? e.what() : e.lines()[0]);
        }
      },
      tick(design_keys.size()));

  for (const DesignOutcome& d : design_outcomes)
    if (!d.row) result.messages.push_back(d.message);
  for (PointOutcome& o : outcomes) {
    switch (o.kind) {
      case PointOutcome::Kind::ok: break;
      case PointOutcome::Kind::uncertified: ++result.uncertified; break;
      case PointOutcome::Kind::bound_exceeded: ++result.bound_exceeded; break;
      case PointOutcome::Kind::no_gains: ++result.no_gains; break;
      case PointOutcome::Kind::integrator_failure:
        ++result.integrator_failures;
        result.messages.push_back(o.message);
        break;
    }
    result.table.add_row(std::move(o.fields));
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

void run_sweep(const CommandOptions& options, unsigned jobs, const std::string& shard_text, std::ostream& summary) {
  const std::vector<Override> overrides = parsed_overrides(options);
  SweepOptions o;
  o.jobs = jobs;
  if (!shard_text.empty()) o.shard = parse_shard(shard_text);
  ProgressLine progress(isatty(STDERR_FILENO) == 1);
  o.progress = [&](std::size_t done, std::size_t total) { progress.draw(done, total); };
  const SweepResult r = compute_sweep(options.scenario, overrides, o);

  // Shard 1 (and the whole sweep) carries the metadata and the header; the others only rows, so
  // that concatenating the shards in order gives the whole sweep's bytes.
  std::string text;
  if (o.shard.index == 1) {
    CsvTable head(r.table.columns());
    add_standard_metadata(head, options.scenario, options.sets, r.units);
    head.add_comment("sweep: " + std::to_string(r.points) + " points");
    text = head.str();
  }
  std::string body = r.table.str();  // header + rows (the table has no comment lines)
  body.erase(0, body.find('\n') + 1);
  text += body;
  write_output(options.output, text);
  progress.clear();
  const PointRange range = shard_range(r.points, o.shard);
  summary << "sweep: " << (range.last - range.first) << " of " << r.points << " points";
  if (o.shard.count > 1) summary << " (shard " << o.shard.index << "/" << o.shard.count << ")";
  summary << ", " << r.jobs << (r.jobs == 1 ? " thread" : " threads") << ", "
          << format_number(std::round(r.seconds * 1e3) / 1e3) << " s; " << r.uncertified << " uncertified, "
          << r.bound_exceeded << " beyond their certificate's bound, " << r.no_gains << " without gains, "
          << r.integrator_failures << " integrator failures\n";
  for (const std::string& m : r.messages) summary << "warning: " << m << '\n';
  if (r.integrator_failures > 0)
    throw Error(ExitCode::numerical_failure, std::to_string(r.integrator_failures) +
                                                 " sweep point(s) failed to integrate (status integrator_failure; "
                                                 "the CSV was written whole)");
}

}  // namespace nlhinf::cli
