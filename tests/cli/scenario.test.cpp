// Loading and validating scenario files: merging (vehicle file < scenario < --set), every problem
// reported with its position and key, and the values that reach the core.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "cli/errors.hpp"
#include "cli/scenario.hpp"
#include "cli/scenario_schema.hpp"

using namespace nlhinf::cli;

namespace {

const std::string kSource = NLHINF_SOURCE_DIR;
const std::string kScenarios = kSource + "/data/scenarios/";

/// A valid mode-1 scenario with an inline F-16 (the numbers of Sec. VII.C).
const char* const kInline = R"(schema = 1
[vehicle]
mass = 636.6
inertia = { xx = 9496.0, yy = 55814.0, zz = 63100.0, xz = -982.0 }
[trim]
velocity = [500, 20, 2]
body_rate = [0.1, 0.1, 0.1]
[controller]
mode = "velocity_body_rate"
gamma = 2
rho_u = 1
c_sigma = 0.0356
c_omega = 0.0281
)";

/// The diagnostics of a scenario that must fail validation.
std::vector<Diagnostic> problems(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    (void)load_scenario_text(text, kScenarios + "test.toml", overrides);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  FAIL("the scenario was accepted");
  return {};
}

bool mentions(const std::vector<Diagnostic>& ds, const std::string& key, const std::string& text) {
  for (const Diagnostic& d : ds)
    if (d.key == key && d.message.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("scenario: the shipped F-16 vehicle file gives the paper's ||I_M|| = 63 118 slug ft^2 (ERRATA 8, 9)") {
  const Scenario s = load_scenario(kScenarios + "f16_velocity_body_rate.toml");
  CHECK(s.vehicle.name == "F-16");
  CHECK(s.vehicle.mass == 636.6);
  CHECK(s.vehicle.body.inertia()(0, 2) == 982.0);  // products enter with a minus sign (ERRATA 9)
  CHECK(s.vehicle.body.inertia_norm() == Approx(63117.98).epsilon(1e-6));  // spectral norm (ERRATA 8)
  CHECK(s.vehicle.span == 30.0);
  CHECK(s.trim.reference_speed == 500.0);  // defaults to U0
  CHECK_FALSE(s.trim.reference_speed_given);
  CHECK(s.controller.mode == nlhinf::ModeId::of<nlhinf::VelocityBodyRateMode>());
  CHECK(s.controller.weights.gamma == 2.0);
  CHECK(s.controller.weights.rho_eta == 1.0);
  CHECK(*s.controller.c_sigma == 0.0356);
  CHECK(s.normalization.length() == Approx(9.9573).epsilon(1e-4));  // r_g = sqrt(63118 / 636.6) ft
  CHECK(s.where("controller.c_omega").line == 29);
}

TEST_CASE("scenario: keys beside vehicle.file override the file's, key by key, and --set overrides both") {
  const std::string text = R"(schema = 1
[vehicle]
file = "../vehicles/f16.toml"
mass = 700.0
inertia = { xz = 0.0 }
[trim]
velocity = [500, 20, 2]
[controller]
mode = "velocity_body_rate"
gamma = 2
rho_u = 1
c_sigma = 1
c_omega = 4
)";
  const Scenario s =
      load_scenario_text(text, kScenarios + "test.toml", {{"vehicle.inertia.yy", "60000"}, {"vehicle.mass", "800"}});
  CHECK(s.vehicle.mass == 800.0);          // --set beats the scenario
  CHECK(s.vehicle.inertia.xx == 9496.0);   // from the file
  CHECK(s.vehicle.inertia.xz == 0.0);      // the scenario's inline component beats the file
  CHECK(s.vehicle.inertia.yy == 60000.0);  // --set
  CHECK(s.vehicle.span == 30.0);           // from the file
  CHECK(s.where("vehicle.mass").str() == "--set vehicle.mass");
  CHECK(s.where("vehicle.inertia.xx").file.find("f16.toml") != std::string::npos);
}

TEST_CASE("scenario: every problem is reported, not just the first, each with a position") {
  const auto ds = problems(R"(schema = 1
units = "metric"
[vehicle]
mass = -1
inertia = { xx = 1, yy = 1, zz = 1 }
[trim]
velocity = [1, 2]
[controller]
mode = "velocity_body_rate"
gamma = 2
rho_u = 1
rho_sgima = 1
)");
  CHECK(mentions(ds, "units", "expected \"imperial\" or \"si\""));
  CHECK(mentions(ds, "vehicle.mass", "expected a number > 0 (got integer -1)"));
  CHECK(mentions(ds, "trim.velocity", "an array of 3 numbers"));
  CHECK(mentions(ds, "controller.rho_sgima", "did you mean 'rho_sigma'?"));
  CHECK(mentions(ds, "controller.c_sigma", "required key is missing"));
  CHECK(mentions(ds, "controller.c_omega", "required key is missing"));
  for (const Diagnostic& d : ds) {
    CHECK(d.where.line > 0);
    CHECK(d.where.file == kScenarios + "test.toml");
  }
  // In file order.
  for (std::size_t i = 1; i < ds.size(); ++i) CHECK(ds[i - 1].where.line <= ds[i].where.line);
}

TEST_CASE("scenario: reference_speed defaults to U0, and is required (> 0) when U0 <= 0") {
  const Scenario s = load_scenario(kScenarios + "lynx_hover.toml");
  CHECK(s.trim.reference_speed == 715.0);
  CHECK(s.trim.reference_speed_given);
  CHECK(s.normalization.speed() == 715.0);

  std::string hover = kInline;
  hover.replace(hover.find("velocity = [500, 20, 2]"), 23, "velocity = [-5, 0, 0]");
  const auto ds = problems(hover);
  CHECK(mentions(ds, "trim.reference_speed", "required when U0"));
  const auto ds2 = problems(kInline, {{"trim.reference_speed", "0"}});
  CHECK(ds2.size() == 1);
  CHECK(ds2.front().where.str() == "--set trim.reference_speed");
  CHECK(ds2.front().message == "expected a number > 0 (got integer 0)");
}

TEST_CASE("scenario: integers are accepted as numbers, but a float is not an integer") {
  const Scenario s = load_scenario_text(kInline, kScenarios + "test.toml", {{"simulation.substeps", "4"}});
  CHECK(s.controller.weights.gamma == 2.0);
  CHECK(s.trim.trim.velocity(0) == 500.0);
  CHECK(*s.simulation.substeps == 4);
  CHECK(mentions(problems(kInline, {{"simulation.substeps", "4.0"}}), "", "expected an integer >= 1 (got 4)"));
  CHECK(mentions(problems(kInline, {{"schema", "1.0"}}), "", "expected an integer"));
}

TEST_CASE("scenario: non-finite numbers are rejected") {
  CHECK(mentions(problems(kInline, {{"controller.gamma", "inf"}}), "", "expected a number > 0 (got inf)"));
  CHECK(mentions(problems(kInline, {{"vehicle.inertia.xx", "nan"}}), "", "expected a number (got nan)"));
  CHECK(mentions(problems(kInline, {{"trim.body_rate", "[0, -inf, 0]"}}), "", "finite"));
}

TEST_CASE("scenario: --set replaces a key before validation, unknown keys and bad values name --set KEY") {
  const Scenario s = load_scenario_text(kInline, kScenarios + "test.toml",
                                        {{"controller.design", "\"bounds\""}, {"controller.margin", "1.5"}});
  CHECK(s.controller.design == DesignMethod::bounds);
  CHECK(*s.controller.margin == 1.5);
  const auto ds = problems(kInline, {{"controller.gama", "3"}, {"controller.rho_u", "'x'"}, {"vehicle", "1"}});
  REQUIRE(ds.size() == 3);
  for (const Diagnostic& d : ds) CHECK(d.where.line == 0);
  CHECK(mentions(ds, "", "unknown key (did you mean 'gamma'?)"));
  CHECK(mentions(ds, "", "expected a number > 0 (got string \"x\")"));
  CHECK(mentions(ds, "", "is a table"));
  CHECK_THROWS_AS(parse_override("controller.gamma"), Error);
  CHECK(parse_override("a.b = [1, 2]").value == "[1, 2]");
}

TEST_CASE("scenario: mode-specific requirements (Sec. III.B, III.C, design methods)") {
  CHECK(mentions(problems(kInline, {{"controller.mode", "\"velocity_attitude\""}}), "trim.body_rate",
                 "needs trim.body_rate = [0, 0, 0]"));
  const auto hover = problems(kInline, {{"controller.mode", "\"hover\""}});
  CHECK(mentions(hover, "trim.velocity", "needs trim.velocity = [0, 0, 0]"));
  CHECK(mentions(hover, "trim.body_rate", "needs trim.body_rate = [0, 0, 0]"));
  CHECK(mentions(hover, "controller.c_omega_eps", "required key is missing"));
  CHECK(mentions(problems(kInline, {{"controller.design", "\"bounds\""}}), "controller.margin", "required key"));
  CHECK(mentions(problems(kInline, {{"controller.design", "\"min_energy\""}}), "controller.beta", "required key"));
  CHECK(
      mentions(problems(kInline, {{"controller.design", "\"max_convergence\""}}), "controller.energy", "required key"));
  CHECK(mentions(problems(kInline, {{"controller.c_omega", "0"}}), "", "expected a number > 0 for mode"));
  // open_loop needs no weights or gains.
  const Scenario s = load_scenario_text(R"(schema = 1
[vehicle]
mass = 1
inertia = { xx = 1, yy = 1, zz = 1 }
[trim]
velocity = [1, 0, 0]
[controller]
mode = "open_loop"
)",
                                        kScenarios + "test.toml");
  CHECK(s.controller.mode == nlhinf::ModeId::of<nlhinf::OpenLoopMode>());
}

TEST_CASE("scenario: the docs/cli.md example scenario is valid and reads every section") {
  const Scenario s = load_scenario(std::string(NLHINF_CLI_TEST_DIR) + "/data/contract_example.toml");
  CHECK(s.initial.attitude_deg(0) == 30.0);
  CHECK(s.gust.model == GustModel::none);
  CHECK(*s.gust.scale_length == 1750.0);
  CHECK(*s.gust.seed == 1);
  CHECK(s.simulation.method == nlhinf::sim::Method::adams);
  CHECK(*s.simulation.rtol == 1e-8);
  REQUIRE(s.sweep);
  CHECK(s.sweep->parameter == "gust.scale_length");
  CHECK(s.sweep->values.size() == 3);
  CHECK(s.sweep->seeds == std::vector<std::int64_t>{1, 2, 3});
  CHECK(s.sweep->designs.size() == 3);
}

TEST_CASE("scenario: sweep.values are checked against the swept key") {
  const auto ds =
      problems(std::string(kInline) + "[sweep]\nparameter = \"gust.scale_length\"\nvalues = [1.0, -2.0, \"x\"]\n");
  CHECK(mentions(ds, "sweep.values", "element 2: expected a number > 0 (got -2), as gust.scale_length takes"));
  CHECK(mentions(ds, "sweep.values", "element 3: expected a number > 0 (got string \"x\")"));
  const Scenario s = load_scenario_text(
      std::string(kInline) + "[sweep]\nparameter = \"controller.mode\"\nvalues = [\"velocity_body_rate\"]\n",
      kScenarios + "test.toml");
  REQUIRE(s.sweep);
  CHECK(std::get<std::string>(s.sweep->values.front()) == "velocity_body_rate");
  CHECK(mentions(problems(std::string(kInline) + "[sweep]\nparameter = \"schema\"\nvalues = [1]\n"), "sweep.parameter",
                 "can be swept"));
}

TEST_CASE("scenario: malformed TOML is one diagnostic at toml++'s position") {
  const auto ds = problems("schema = 1\n[vehicle]\nmass = = 2\n");
  REQUIRE(ds.size() == 1);
  CHECK(ds.front().where.line == 3);
  CHECK(ds.front().where.column == 8);
  CHECK(ds.front().message.rfind("invalid TOML: ", 0) == 0);
}

TEST_CASE("scenario: unreadable files are file I/O errors (exit 6) naming the path") {
  try {
    (void)load_scenario(kScenarios);  // a folder
    FAIL("accepted a folder");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::file_io);
    CHECK_THAT(e.what(), Catch::Contains("is a directory"));
  }
  try {
    (void)load_scenario_text(std::string(kInline) + "", kScenarios + "test.toml",
                             {{"vehicle.file", "\"no_such_vehicle.toml\""}});
    FAIL("accepted a missing vehicle file");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::file_io);
    CHECK_THAT(e.what(), Catch::Contains("--set vehicle.file: cannot read vehicle file"));  // the key once
    CHECK_THAT(e.what(), Catch::Contains("no_such_vehicle.toml"));
  }
}

TEST_CASE("schema: unknown keys suggest the nearest key of the same table, else of any table") {
  CHECK(edit_distance("gama", "gamma") == 1);
  CHECK(edit_distance("rho_sgima", "rho_sigma") == 1);  // a transposition is one edit
  CHECK(edit_distance("", "abc") == 3);
  CHECK(unknown_key_hint("controller.gama") == "did you mean 'gamma'?");
  CHECK(unknown_key_hint("trim.gamma") == "did you mean 'controller.gamma'?");
  CHECK(unknown_key_hint("controller.zzzzzzzz").rfind("valid keys of [controller]: mode, gamma", 0) == 0);
  CHECK(unknown_key_hint("vehicel") == "did you mean 'vehicle'?");
  // Every key the contract lists is known.
  for (const char* key : {"schema",
                          "units",
                          "vehicle.name",
                          "vehicle.mass",
                          "vehicle.inertia.xz",
                          "vehicle.span",
                          "trim.velocity",
                          "trim.body_rate",
                          "trim.reference_speed",
                          "controller.mode",
                          "controller.gamma",
                          "controller.rho_sigma",
                          "controller.rho_omega",
                          "controller.rho_eta",
                          "controller.rho_u",
                          "controller.design",
                          "controller.gains",
                          "controller.c_sigma",
                          "controller.c_omega",
                          "controller.c_omega_eps",
                          "controller.margin",
                          "controller.beta",
                          "controller.energy",
                          "initial.velocity_error",
                          "initial.rate_error",
                          "initial.attitude_deg",
                          "gust.model",
                          "gust.scale_length",
                          "gust.intensity",
                          "gust.seed",
                          "gust.sample_time",
                          "simulation.duration",
                          "simulation.output_step",
                          "simulation.rtol",
                          "simulation.atol",
                          "simulation.method",
                          "simulation.substeps",
                          "sweep.parameter",
                          "sweep.values",
                          "sweep.seeds",
                          "sweep.designs",
                          "vehicle.file"})
    CHECK(find_key(key) != nullptr);
}

TEST_CASE("schema: suggestions stay cheap for absurd names, and mirror the lower triangle of I_M") {
  const std::string huge(1000000, 'k');
  CHECK(edit_distance(std::string(3000, 'a'), std::string(3000, 'b')) == 3000);  // three rows, not a matrix
  CHECK(unknown_key_hint("controller." + huge).rfind("valid keys of [controller]: mode, gamma", 0) == 0);
  CHECK(unknown_key_hint(huge).rfind("valid top-level keys: schema, units", 0) == 0);
  CHECK(unknown_key_hint("vehicle.inertia.zx") ==
        "did you mean 'xz'? I_M is symmetric: each product of inertia is given once, as xy, xz or yz");
  CHECK(unknown_key_hint("vehicle.inertia.yx", true, true).rfind("did you mean 'vehicle.inertia.xy'?", 0) == 0);
  CHECK(unknown_key_hint("nosuchtable.key") == "no table of the scenario has that name");
}

TEST_CASE("scenario: a table given as another type is reported once, not also as missing") {
  const auto ds =
      problems(std::string(kInline).replace(std::string(kInline).find("[vehicle]"), 9, "vehicle = 3\n[vehicle2]"));
  CHECK(mentions(ds, "vehicle", "expected a table (got integer 3)"));
  for (const Diagnostic& d : ds) CHECK_FALSE((d.key == "vehicle" && d.message.find("missing") != std::string::npos));
}

TEST_CASE("scenario: scales that overflow double precision are a scenario error, not a core assertion") {
  const std::string text = std::string(kInline).replace(std::string(kInline).find("mass = 636.6"), 12, "mass = 1e-308");
  const auto ds = problems(text);
  REQUIRE(ds.size() == 1);
  CHECK(ds.front().key == "vehicle.mass");
  CHECK_THAT(ds.front().message, Catch::StartsWith("the scales of Sec. VII.B overflow or underflow"));
  CHECK(ds.front().where.line == 3);
}

TEST_CASE("scenario: time grids are bounded (a 1e300 s run would never end)") {
  const auto ds = problems(std::string(kInline) + "[simulation]\nduration = 1e300\n");
  REQUIRE(ds.size() == 1);
  CHECK(ds.front().key == "simulation.duration");
  CHECK_THAT(ds.front().message, Catch::Contains("1e+302 output rows; at most 1e+09 are supported"));
  CHECK(ds.front().where.line == 15);
  CHECK(ds.front().where.column == 12);
}
