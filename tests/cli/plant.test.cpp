// [plant] (the true vehicle) and `nlhinf margins`: the keys and their errors, the model error
// the simulation flies, and the margins of loops whose transfer functions are known in closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cli/commands/margins.hpp"
#include "cli/commands/run.hpp"
#include "cli/errors.hpp"
#include "cli/scenario.hpp"

using namespace nlhinf::cli;

namespace {

const std::string kScenarios = std::string(NLHINF_SOURCE_DIR) + "/data/scenarios/";
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180 / kPi;

// Mode 1 with physical gains, a diagonal inertia and Ω0 = 0: σ does not feed ω back and the law
// (Eq. 31, u = −(1/ρu²) diag(Cσ, Cω) x) is diagonal, so every loop broken at one channel, the others
// closed, is the integrator L_j = k_j/s (times the actuator and the delay): k = Cσ/m for a force
// channel, Cω/I_jj for a moment channel (ρu = 1).
const char* const kBase = R"(schema = 1
[vehicle]
mass = 100.0
inertia = { xx = 20.0, yy = 50.0, zz = 80.0 }
[trim]
velocity = [200, 0, 0]
body_rate = [0, 0, 0]
[controller]
mode = "velocity_body_rate"
gamma = 2
rho_u = 1
gains = "physical"
c_sigma = 500
c_omega = 400
[simulation]
duration = 1.0
output_step = 0.01
method = "bdf"
rtol = 1e-10
atol = 1e-12
)";
constexpr double kForceGain = 500.0 / 100.0;  // Cσ/m: the σ channels' crossover without actuators (1/s)
constexpr double kRollGain = 400.0 / 20.0;    // Cω/Ixx

Scenario scenario(const std::string& extra, const std::vector<Override>& overrides = {}) {
  return load_scenario_text(std::string(kBase) + extra, kScenarios + "plant_test.toml", overrides);
}

std::vector<Diagnostic> problems(const std::string& extra) {
  try {
    (void)scenario(extra);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  FAIL("the scenario was accepted");
  return {};
}

bool mentions(const std::vector<Diagnostic>& ds, const std::string& key, const std::string& text) {
  for (const Diagnostic& d : ds)
    if (d.key == key && d.message.find(text) != std::string::npos && d.where.line > 0) return true;
  return false;
}

/// The margins row of `loop` (fx, fy, fz, l, m, n, all) as numbers (NaN for an empty field).
std::vector<double> margins_row(const MarginsResult& r, const std::string& loop) {
  for (const auto& row : r.table.rows()) {
    if (row[0] != loop) continue;
    std::vector<double> out;
    for (std::size_t i = 1; i < row.size(); ++i)
      out.push_back(row[i].empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(row[i]));
    return out;
  }
  FAIL("no row " + loop);
  return {};
}
enum Column { crossover, phase, gain, gain_low, delay, alpha, disk_gain, disk_phase };

}  // namespace

TEST_CASE("plant: absent, the plant is the model with ideal actuators and no delay") {
  const Scenario s = scenario("");
  CHECK_FALSE(s.plant.given);
  CHECK_FALSE(s.plant.model_error);
  CHECK_FALSE(s.plant.dynamic());
  CHECK(s.plant.plant.body.mass() == s.vehicle.body.mass());
  CHECK(s.plant.plant.body.inertia() == s.vehicle.body.inertia());
}

TEST_CASE("plant: mass_scale and inertia_scale scale the model, mass and inertia replace it") {
  const Scenario scaled = scenario("[plant]\nmass_scale = 1.25\ninertia_scale = 0.9\n");
  CHECK(scaled.plant.model_error);
  CHECK(scaled.plant.plant.body.mass() == 125.0);
  CHECK(scaled.plant.plant.body.inertia()(1, 1) == Approx(45.0).epsilon(1e-15));
  CHECK(scaled.vehicle.body.mass() == 100.0);  // the controller keeps its model
  const Scenario full = scenario("[plant]\nmass = 90.0\ninertia = { xx = 22.0, yy = 50.0, zz = 80.0, xz = -3.0 }\n");
  CHECK(full.plant.plant.body.mass() == 90.0);
  CHECK(full.plant.plant.body.inertia()(0, 2) == 3.0);  // products with a minus sign, as [vehicle] (ERRATA 9)
  const Scenario same = scenario("[plant]\nmass_scale = 1.0\ninertia_scale = 1\ndelay = 0\n");
  CHECK(same.plant.given);
  CHECK_FALSE(same.plant.model_error);  // the model itself: the run is today's, bit for bit
  CHECK_FALSE(same.plant.dynamic());
}

TEST_CASE("plant: actuator keys take one number for all six channels or six values") {
  const Scenario one = scenario("[plant]\nactuator_time_constant = 0.02\n");
  CHECK(one.plant.plant.actuators.time_constant == nlhinf::Vector6<double>::Constant(0.02));
  CHECK(one.plant.plant.actuators.state_count() == 6);
  const Scenario six = scenario("[plant]\nactuator_time_constant = [0.01, 0, 0, 0.03, 0, 0]\n");
  CHECK(six.plant.plant.actuators.state_count() == 2);
  CHECK(six.plant.plant.actuators.order(1) == nlhinf::ActuatorOrder::ideal);
  const Scenario second =
      scenario("[plant]\nactuator_natural_frequency = 60\nactuator_damping = [0.7, 0.7, 0.7, 0.5, 0.5, 0.5]\n");
  CHECK(second.plant.plant.actuators.state_count() == 12);
  CHECK(second.plant.plant.actuators.order(4) == nlhinf::ActuatorOrder::second);
}

TEST_CASE("plant: bad values are refused naming the key and its position") {
  CHECK(mentions(problems("[plant]\nmass_scale = -1\n"), "plant.mass_scale", "> 0"));
  CHECK(mentions(problems("[plant]\nmass_scale = nan\n"), "plant.mass_scale", "> 0"));
  CHECK(mentions(problems("[plant]\nmass = 0\n"), "plant.mass", "> 0"));
  CHECK(mentions(problems("[plant]\nmass = 90\nmass_scale = 0.9\n"), "plant.mass_scale", "not both"));
  CHECK(mentions(problems("[plant]\ninertia = { xx = 1, yy = 1, zz = 1, xy = 5 }\n"), "plant.inertia",
                 "not positive definite"));
  CHECK(mentions(problems("[plant]\ninertia = { xx = 1, zz = 1 }\n"), "plant.inertia.yy", "missing"));
  CHECK(mentions(problems("[plant]\nactuator_time_constant = -0.1\n"), "plant.actuator_time_constant", ">= 0"));
  CHECK(mentions(problems("[plant]\nactuator_time_constant = [0.1, 0.1]\n"), "plant.actuator_time_constant",
                 "an array of 2"));
  CHECK(mentions(problems("[plant]\nactuator_time_constant = [0.1, 0.1, 0.1, 0.1, 0.1, \"x\"]\n"),
                 "plant.actuator_time_constant", "element 6"));
  CHECK(mentions(problems("[plant]\nactuator_natural_frequency = 50\n"), "plant.actuator_natural_frequency",
                 "needs both"));
  CHECK(mentions(problems("[plant]\nactuator_natural_frequency = 50\nactuator_damping = 0\n"), "plant.actuator_damping",
                 "> 0"));
  CHECK(mentions(problems("[plant]\ndelay = -0.01\n"), "plant.delay", ">= 0"));
  CHECK(mentions(problems("[plant]\ndelya = 0.01\n"), "plant.delya", "did you mean 'delay'?"));
}

TEST_CASE("margins: ideal actuators, every channel an integrator k/s: crossover k, 90 deg, delay pi/(2k), disk 2") {
  const MarginsResult r = compute_margins(scenario(""));
  CHECK(r.stable);
  CHECK(r.states == 6);
  REQUIRE(r.table.rows().size() == 7);
  const std::vector<double> fx = margins_row(r, "fx"), l = margins_row(r, "l");
  // The refinement is to 1e-10 relative in ω; the entries of K are central differences of a linear
  // law (exact but for rounding, 1e-10 relative): 1e-8 leaves a margin of 100.
  CHECK(fx[crossover] == Approx(kForceGain).epsilon(1e-8));
  CHECK(fx[phase] == Approx(90).epsilon(1e-8));
  CHECK(fx[delay] == Approx(kPi / 2 / kForceGain).epsilon(1e-8));
  CHECK(fx[gain] == std::numeric_limits<double>::infinity());
  CHECK(fx[gain_low] == -std::numeric_limits<double>::infinity());
  CHECK(fx[alpha] == Approx(2).epsilon(1e-8));  // |S − 1/2| = 1/2 at every ω for k/s
  CHECK(l[crossover] == Approx(kRollGain).epsilon(1e-8));
  CHECK(l[delay] == Approx(kPi / 2 / kRollGain).epsilon(1e-8));
  const std::vector<double> all = margins_row(r, "all");
  CHECK(std::isnan(all[crossover]));
  CHECK(std::isnan(all[phase]));
  CHECK(std::isnan(all[gain]));
  // The same delay everywhere: the fastest loop (roll, k = 20 /s) sets it.
  CHECK(all[delay] == Approx(kPi / 2 / kRollGain).epsilon(1e-8));
  CHECK(all[alpha] <= 2 + 1e-12);
}

TEST_CASE("margins: a first-order actuator tau: k/(s (tau s + 1)), crossover and phase margin in closed form") {
  const double tau = 0.05;
  const MarginsResult r = compute_margins(scenario("[plant]\nactuator_time_constant = 0.05\n"));
  CHECK(r.states == 12);
  CHECK(r.stable);
  for (const auto& [channel, k] : {std::pair<std::string, double>{"fx", kForceGain}, {"l", kRollGain}}) {
    CAPTURE(channel);
    // |L| = 1: k² = ω² (1 + τ² ω²).
    const double wc = std::sqrt((std::sqrt(1 + 4 * k * k * tau * tau) - 1) / (2 * tau * tau));
    const double pm = 90 - std::atan(tau * wc) * kDeg;
    const std::vector<double> m = margins_row(r, channel);
    CHECK(m[crossover] == Approx(wc).epsilon(1e-8));
    CHECK(m[phase] == Approx(pm).epsilon(1e-8));
    CHECK(m[delay] == Approx(pm / kDeg / wc).epsilon(1e-8));
    CHECK(m[gain] == std::numeric_limits<double>::infinity());  // the phase tends to −180° only as ω → ∞
    // SISO disk margin bounds the classical ones (Seiler et al. 2020).
    CHECK(m[disk_phase] <= m[phase] + 1e-9);
  }
}

TEST_CASE("margins: a second-order actuator puts the phase crossover at its natural frequency: GM = 2 zeta wn / k") {
  const double wn = 30, zeta = 0.4;
  const MarginsResult r =
      compute_margins(scenario("[plant]\nactuator_natural_frequency = 30\nactuator_damping = 0.4\n"));
  CHECK(r.states == 18);
  const std::vector<double> l = margins_row(r, "l");  // k = 20: L = k wn²/(s (s² + 2 zeta wn s + wn²))
  CHECK(l[gain] == Approx(20 * std::log10(2 * zeta * wn / kRollGain)).epsilon(1e-8));
  const std::vector<double> fx = margins_row(r, "fx");
  CHECK(fx[gain] == Approx(20 * std::log10(2 * zeta * wn / kForceGain)).epsilon(1e-8));
  CHECK(fx[gain_low] == -std::numeric_limits<double>::infinity());
}

TEST_CASE("margins: a transport delay is exact: k e^(-s tau)/s loses k tau rad of phase, GM = pi/(2 k tau)") {
  const double tau = 0.01;
  const MarginsResult r = compute_margins(scenario("[plant]\ndelay = 0.01\n"));
  CHECK(r.stable);
  const std::vector<double> l = margins_row(r, "l");
  CHECK(l[crossover] == Approx(kRollGain).epsilon(1e-8));
  CHECK(l[phase] == Approx(90 - kRollGain * tau * kDeg).epsilon(1e-8));
  CHECK(l[delay] == Approx(kPi / 2 / kRollGain - tau).epsilon(1e-8));  // the delay still to spare
  CHECK(l[gain] == Approx(20 * std::log10(kPi / (2 * kRollGain * tau))).epsilon(1e-8));
  const std::vector<double> all = margins_row(r, "all");
  CHECK(all[delay] == Approx(kPi / 2 / kRollGain - tau).epsilon(1e-8));
  // Past the delay margin of the delay-free loop the closed loop is unstable.
  CHECK_FALSE(compute_margins(scenario("[plant]\ndelay = 0.08\n")).stable);  // > pi/40 = 0.0785 s
}

TEST_CASE("margins: model error moves the crossovers: twice the mass halves the force loops' k") {
  const MarginsResult r = compute_margins(scenario("[plant]\nmass_scale = 2\ninertia_scale = 0.5\n"));
  CHECK(margins_row(r, "fx")[crossover] == Approx(kForceGain / 2).epsilon(1e-8));
  CHECK(margins_row(r, "l")[crossover] == Approx(kRollGain * 2).epsilon(1e-8));
}

TEST_CASE("run: a plant equal to the model is today's run bit for bit, model error changes it") {
  RunRequest request;
  request.open_loop_twin = false;
  const std::string initial = "[initial]\nvelocity_error = [5, -2, 1]\n";
  const RunResult model = compute_run(scenario(initial), {}, request);
  const RunResult same = compute_run(scenario(initial + "[plant]\nmass_scale = 1\ninertia_scale = 1.0\n"), {}, request);
  CHECK(same.csv == model.csv);
  const RunResult heavy = compute_run(scenario(initial + "[plant]\nmass_scale = 1.5\n"), {}, request);
  CHECK(heavy.csv != model.csv);
  // With ω(0) = 0 and Ω0 = 0, ω stays 0 and Eq. (14a) is σ̇ = u_σ/m_plant = −(Cσ/m_plant) σ: σ(T) =
  // σ(0) e^{−Cσ T/m_plant}, the model's law on the true mass (no trim excess with Ω0 = 0). rtol 1e-10:
  // 1e-7 relative is a margin of 1000 on the integrator's error.
  const double s0 = std::sqrt(30.0);
  CHECK(model.metrics.final_sigma == Approx(s0 * std::exp(-kForceGain * 1.0)).epsilon(1e-7));
  CHECK(heavy.metrics.final_sigma == Approx(s0 * std::exp(-kForceGain / 1.5 * 1.0)).epsilon(1e-7));
  // Peak demand: at t = 0, u_σ = −Cσ σ(0) (the law is the model's).
  CHECK(model.metrics.peak_force == Approx(500 * s0).epsilon(1e-12));
  CHECK(heavy.metrics.peak_force == model.metrics.peak_force);
  CHECK(model.metrics.peak_moment == 0);
  CHECK(model.weight == Approx(100 * 9.80665 / 0.3048).epsilon(1e-15));
  CHECK(heavy.weight == Approx(1.5 * model.weight).epsilon(1e-15));  // the load factor is the true vehicle's
}

namespace {

/// ‖σ(T)‖ of a run of the base scenario (σ(0) = [5, −2, 1], T = 1 s) with `extra` appended.
double final_sigma(const std::string& extra, const std::vector<Override>& overrides = {}) {
  RunRequest request;
  request.open_loop_twin = false;
  return compute_run(scenario("[initial]\nvelocity_error = [5, -2, 1]\n" + extra, overrides), {}, request)
      .metrics.final_sigma;
}

}  // namespace

// Each force channel of the base scenario is σ̇ = −k σ (k = Cσ/m = 5 /s, see kBase), to which the
// plant adds its actuator or delay: closed forms. BDF at rtol 1e-10: 1e-7 relative is a margin of
// 1000 on its error.
TEST_CASE("run: a first-order actuator makes each force channel tau s^2 + s + k (closed form at T)") {
  const double tau = 0.02, disc = std::sqrt(1 - 4 * tau * kForceGain);
  const double r1 = (-1 + disc) / (2 * tau), r2 = (-1 - disc) / (2 * tau);
  const double ratio = (r2 * std::exp(r1) - r1 * std::exp(r2)) / (r2 - r1);  // σ̇(0) = 0: a(0) = 0
  CHECK(final_sigma("[plant]\nactuator_time_constant = 0.02\n") == Approx(std::sqrt(30.0) * ratio).epsilon(1e-7));
}

TEST_CASE("run: a delay of the continuous law is the delay equation's series solution at T") {
  // σ̇(t) = −k σ(t − τ), σ = σ(0) before 0: σ(T)/σ(0) = Σ_{n ≤ ⌊T/τ⌋+1} (−k)^n (T − (n−1)τ)^n / n!.
  const double tau = 0.05;
  double ratio = 0, factorial = 1;
  for (int n = 0; n <= 21; ++n) {
    if (n > 0) factorial *= n;
    const double base = 1.0 - (n - 1) * tau;
    if (base > 0) ratio += std::pow(-kForceGain * base, n) / factorial;
  }
  CHECK(final_sigma("[plant]\ndelay = 0.05\n") == Approx(std::sqrt(30.0) * ratio).epsilon(1e-7));
}

TEST_CASE("run: the sampled controller's command arrives a delay later (recursion at the samples)") {
  // 100 Hz, τ = 3.5 samples: σ_{n+1} = σ_n − kT (σ_{n−4} + σ_{n−3})/2, σ_j = σ_0 for j < 0.
  const double period = 0.01;
  std::vector<double> s(101);
  s[0] = 1;
  const auto at = [&](int j) { return j < 0 ? 1.0 : s[static_cast<std::size_t>(j)]; };
  for (int n = 0; n < 100; ++n)
    s[static_cast<std::size_t>(n + 1)] = at(n) - kForceGain * period * 0.5 * (at(n - 4) + at(n - 3));
  CHECK(final_sigma("[plant]\ndelay = 0.035\n", {Override{"controller.sample_rate", "100"}}) ==
        Approx(std::sqrt(30.0) * s[100]).epsilon(1e-7));
}

TEST_CASE("run: an exponential integrator with actuators or a delay is refused naming simulation.method") {
  const Scenario s = scenario("[plant]\ndelay = 0.01\n", {Override{"simulation.method", "\"exponential_rk4\""}});
  try {
    (void)compute_run(s, {});
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].key == "simulation.method");
    CHECK(e.diagnostics()[0].message.find("rk4_hold, adams or bdf") != std::string::npos);
  }
}

TEST_CASE("run: a velocity sensor bias b settles the loop at sigma = -b (closed form at T)") {
  // The law reads σ + b: σ(T) = −b + (σ(0) + b) e^{−kT}.
  const Eigen::Vector3d b(1, 0, 0), s0(5, -2, 1);
  const double norm = (-b + (s0 + b) * std::exp(-kForceGain)).norm();
  CHECK(final_sigma("[sensor]\nvelocity_bias = [1.0, 0.0, 0.0]\n") == Approx(norm).epsilon(1e-7));
}

TEST_CASE("run: sensor noise needs the sampled controller, and its keys are validated") {
  const auto problem = [](const std::string& extra, const std::vector<Override>& overrides = {}) {
    try {
      (void)scenario(extra, overrides);
    } catch (const ScenarioError& e) {
      REQUIRE(!e.diagnostics().empty());
      return e.diagnostics()[0];
    }
    return Diagnostic{};
  };
  const Diagnostic d = problem("[sensor]\nvelocity_noise = [0.1, 0.1, 0.1]\n");
  CHECK(d.key == "sensor.velocity_noise");
  CHECK(d.message.find("controller.sample_rate") != std::string::npos);
  CHECK(problem("[sensor]\nrate_noise = [0.1, -0.1, 0.1]\n", {Override{"controller.sample_rate", "100"}}).key ==
        "sensor.rate_noise");
  CHECK(problem("[sensor]\nvelocity_bias = [0.1, 0.1]\n").key == "sensor.velocity_bias");
  CHECK(problem("[sensor]\nattitude_bias = [0.1, 0.1, 0.1]\n").key == "sensor.attitude_bias");  // unknown: _deg
  // With the sampled controller: accepted, simulated, and the same seed gives the same bytes.
  RunRequest request;
  request.open_loop_twin = false;
  const std::string noisy = "[sensor]\nvelocity_noise = [0.1, 0.1, 0.1]\nseed = 3\n";
  const std::vector<Override> sampled{Override{"controller.sample_rate", "200"}};
  const RunResult a = compute_run(scenario(noisy, sampled), {}, request);
  const RunResult b = compute_run(scenario(noisy, sampled), {}, request);
  CHECK(a.csv == b.csv);
  CHECK(a.csv.find("# plant: the model, ideal actuators, delay 0 s; sensors: bias velocity [0, 0, 0]") !=
        std::string::npos);
  const RunResult c =
      compute_run(scenario("[sensor]\nvelocity_noise = [0.1, 0.1, 0.1]\nseed = 4\n", sampled), {}, request);
  CHECK(c.csv != a.csv);
}

TEST_CASE("plant: actuator_rate_limit needs an actuator on every limited channel, and 0 is no limit") {
  const std::vector<Diagnostic> d = problems("[plant]\nactuator_rate_limit = 100\n");
  REQUIRE(d.size() == 1);
  CHECK(d[0].key == "plant.actuator_rate_limit");
  CHECK(d[0].message.find("no actuator to limit") != std::string::npos);
  const Scenario s = scenario(
      "[plant]\nactuator_time_constant = [0.01, 0.01, 0.01, 0, 0, 0]\nactuator_rate_limit = [50, 50, 50, 0, 0, 0]\n");
  CHECK(s.plant.plant.actuators.rate_limit(0) == 50);
  CHECK_FALSE(s.plant.plant.actuators.rate_limited(3));
  CHECK(problems("[plant]\nactuator_time_constant = 0.01\nactuator_rate_limit = -1\n")[0].key ==
        "plant.actuator_rate_limit");
  // The run says it on its plant line.
  RunRequest request;
  request.open_loop_twin = false;
  const RunResult r = compute_run(scenario("[plant]\nactuator_time_constant = [0.01, 0.01, 0.01, 0, 0, "
                                           "0]\nactuator_rate_limit = [50, 50, 50, 0, 0, 0]\n"),
                                  {}, request);
  CHECK(r.csv.find("fx: tau = 0.01 s, rate <= 50/s;") != std::string::npos);
  CHECK(r.csv.find("l: ideal;") != std::string::npos);
}
