// The plant with actuators and a transport delay (sim/plant_loop.hpp, sim/delay_history.hpp) in the
// simulation: ideal actuators and no delay fly exactly the inner loop; first- and second-order
// actuators and the delay of the continuous law and of the sampled controller against closed forms
// of a loop that is linear and decoupled; and the linear delay margin of every mode (analysis/)
// against the nonlinear simulation: 20 % below it the loop settles, 20 % above it diverges.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "nlhinf/analysis/loop_linearization.hpp"
#include "nlhinf/analysis/margins.hpp"
#include "nlhinf/control/sampled_controller.hpp"
#include "nlhinf/sim/plant_loop.hpp"
#include "sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;

namespace {

// A vehicle on which mode 1 is linear and decoupled: Ω0 = 0, ω(0) = 0 keeps ω = 0, and Eq. (14a) is
// m σ̇ = u_σ = −Cσ σ (ρu = 1): each force channel is σ̇ = −k σ, k = Cσ/m = 5 /s, to which the
// actuator and the delay are added.
constexpr double kMass = 100, kCSigma = 500, kRate = kCSigma / kMass;

Mode1 linear_mode() {
  Matrix3<double> inertia = Vector3<double>(20, 50, 80).asDiagonal();
  Trim<double> trim;
  trim.velocity << 200, 0, 0;
  return Mode1::create(MassPropertiesd::create(kMass, inertia).value(), trim, paper_weights(), {kCSigma, 400, 0})
      .value();
}

using LinearLoop = sim::ClosedLoop<Mode1, sim::NoGust<double>>;
using LinearPlant = sim::PlantLoop<LinearLoop>;
using SampledLinear = sim::SampledLoop<Mode1, sim::NoGust<double>>;
using SampledPlant = sim::PlantLoop<SampledLinear>;

LinearLoop linear_loop() {
  const Mode1 m = linear_mode();
  return LinearLoop(m, Normalizationd::create(m.body(), 200.0).value(), sim::NoGust<double>());
}

SampledLinear sampled_linear(double rate) {
  const LinearLoop loop = linear_loop();
  return SampledLinear(loop, SampledController<Mode1>::create(loop.mode()).value(), rate);
}

Actuatorsd first_order(double tau) {
  Actuatorsd a;
  a.time_constant.setConstant(tau);
  return a;
}

const Vector3<double> kSigma0(3, -2, 1);

/// σ_x(t) / σ_x(0) along a trajectory's outputs.
template <class Loop>
std::vector<double> sigma_ratio(const Trajectory<Loop>& tr) {
  std::vector<double> r;
  for (const auto& x : tr.x) r.push_back(x(0) / kSigma0(0));
  return r;
}

/// The most a computed σ ratio departs from the closed form f(t) over the outputs.
template <class Loop, class F>
double worst(const Trajectory<Loop>& tr, F&& f) {
  double e = 0;
  const std::vector<double> r = sigma_ratio(tr);
  for (std::size_t i = 0; i < r.size(); ++i) e = std::max(e, std::abs(r[i] - f(tr.t[i])));
  return e;
}

/// Simulates `loop` from x0 under `o`: it must finish, its σ_x/σ_x(0) within `tolerance` of f(t).
template <class Loop, class F>
void check_closed_form(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o, F&& f,
                       double tolerance) {
  INFO(sim::name_of(o.method));
  const auto tr = simulate(loop, x0, o);
  REQUIRE(tr.report.ok());
  CHECK(worst(tr, f) < tolerance);
}

/// exp(A t) x0 of a small linear system, by its eigenvectors (distinct eigenvalues).
Eigen::VectorXd linear_response(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0, double t) {
  const Eigen::EigenSolver<Eigen::MatrixXd> e(a);
  const Eigen::MatrixXcd v = e.eigenvectors();
  Eigen::VectorXcd exp_lambda(a.rows());
  for (int i = 0; i < a.rows(); ++i) exp_lambda(i) = std::exp(e.eigenvalues()(i) * t);
  const Eigen::VectorXcd y = v * exp_lambda.asDiagonal() * v.partialPivLu().solve(x0.cast<std::complex<double>>());
  return y.real();
}

}  // namespace

TEST_CASE("delay history: the Hermite interpolant is exact on cubics and keeps only 2 delays of records") {
  sim::DelayHistory<double> h(0.1);
  const auto y = [](double t) {
    sim::DelayHistory<double>::Point p;
    for (int i = 0; i < 10; ++i) p(i) = 1 + i * t - 0.5 * t * t + (0.1 * i) * t * t * t;
    return p;
  };
  const auto dy = [](double t) {
    sim::DelayHistory<double>::Point p;
    for (int i = 0; i < 10; ++i) p(i) = i - t + (0.3 * i) * t * t;
    return p;
  };
  sim::DelayHistory<double>::Point newest_y;  // the last record's value, as recorded
  for (int k = 0; k <= 100; ++k) {
    newest_y = y(0.013 * k);
    h.record(0.013 * k, newest_y, dy(0.013 * k));
  }
  // Queries reach back 2τ from the newest record (1.3): records before 1.1 (but one) are gone.
  CHECK(h.kept() <= std::size_t(2 * 0.1 / 0.013) + 3);
  for (double s : {1.1, 1.1234, 1.2, 1.2999})
    CHECK((h.at(s) - y(s)).cwiseAbs().maxCoeff() <= 1e-13 * y(s).cwiseAbs().maxCoeff());
  // Beyond the newest record: the newest; the same time again replaces it.
  const double newest = 0.013 * 100;  // the time of the last record, as computed there
  CHECK((h.at(2.0) - newest_y).norm() == 0);
  const sim::DelayHistory<double>::Point replacement = y(0.0);
  h.record(newest, replacement, dy(0.0));
  CHECK((h.at(newest) - replacement).norm() == 0);
  h.clear();
  CHECK(h.empty());
}

TEST_CASE("plant loop: ideal actuators and no delay fly exactly the inner loop (continuous and sampled)") {
  const Design d = f16_design();
  const auto gust = f16_dryden(d, 1750);
  const auto loop = make_loop<Mode1>(d, gust);
  const sim::PlantLoop<decltype(loop)> plant(loop, Actuatorsd{}, 0.0);
  const auto o = rk4_options(8, 2.0, 0.01, 0.01);
  const auto a = rk4(loop, initial(loop, {5, -3, 2}, {0.02, 0, -0.01}), o);
  const auto b = rk4(plant, initial(plant, {5, -3, 2}, {0.02, 0, -0.01}), o);
  REQUIRE(a.report.ok());
  REQUIRE(b.report.ok());
  REQUIRE(a.x.size() == b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) CHECK(b.x[i].head(a.x[i].size()) == a.x[i]);
  CHECK(b.x.back()(decltype(plant)::clock_index) == Approx(2.0).epsilon(1e-12));  // 1600 additions of h

  // The printed gains: slow enough for a 50 Hz controller (the bounds design needs kHz).
  using Sampled = sim::SampledLoop<Mode1, sim::DrydenGust<double>>;
  const Design paper = f16_design(Gains::paper);
  const auto paper_loop = make_loop<Mode1>(paper, f16_dryden(paper, 1750));
  const Sampled sampled(paper_loop, SampledController<Mode1>::create(paper_loop.mode()).value(), 50.0);
  const sim::PlantLoop<Sampled> sampled_plant(sampled, Actuatorsd{}, 0.0);
  const auto c = rk4(sampled, initial(sampled, {5, -3, 2}, {0.02, 0, -0.01}), o);
  REQUIRE(c.report.ok());
  const auto e = rk4(sampled_plant, initial(sampled_plant, {5, -3, 2}, {0.02, 0, -0.01}), o);
  INFO(e.report.message << " at " << e.report.time);
  REQUIRE(e.report.ok());
  for (std::size_t i = 0; i < c.x.size(); ++i) CHECK(e.x[i].head(c.x[i].size()) == c.x[i]);
}

TEST_CASE("plant loop: a first-order actuator makes each force channel tau s^2 + s + k, in closed form") {
  // τ σ̈ + σ̇ + k σ = 0 with σ̇(0) = 0 (the actuator starts at rest: a(0) = 0): two real roots.
  const double tau = 0.02;
  const double disc = std::sqrt(1 - 4 * tau * kRate);
  const double r1 = (-1 + disc) / (2 * tau), r2 = (-1 - disc) / (2 * tau);
  const auto f = [&](double t) { return (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1); };
  const LinearPlant plant(linear_loop(), first_order(tau), 0.0);
  const auto x0 = initial(plant, kSigma0, Vector3<double>::Zero());
  // BDF at rtol 1e-10: 1e-8 is a margin of 100 on its global error; RK4 at h = 1.25 ms (h/τ = 1/16):
  // error ~ (h r2)^4 / 120 per unit of time, ~2e-7 over 1 s.
  check_closed_form(plant, x0, cvode_options(sim::Method::bdf, 1.0, 0.01, 0, 1e-10, 1e-12), f, 1e-8);
  check_closed_form(plant, x0, rk4_options(8, 1.0, 0.01, 0), f, 1e-6);
  // The applied force is the actuator's state, not the command: 0 at t = 0.
  CHECK(plant.control(x0).norm() == 0);
  CHECK(plant.command(x0).head<3>().isApprox(-kCSigma * kSigma0, 1e-15));
}

TEST_CASE("plant loop: a second-order actuator against the 3-state linear system's exponential") {
  // x = [σ, a, ȧ]: σ̇ = a/m, ȧ = r, ṙ = ω²(−Cσ σ − a) − 2ζω r.
  const double w = 40, zeta = 0.5;
  Actuatorsd act;
  act.natural_frequency.setConstant(w);
  act.damping.setConstant(zeta);
  const LinearPlant plant(linear_loop(), act, 0.0);
  Eigen::MatrixXd a(3, 3);
  a << 0, 1 / kMass, 0, 0, 0, 1, -w * w * kCSigma, -w * w, -2 * zeta * w;
  Eigen::VectorXd z0(3);
  z0 << 1, 0, 0;
  const auto f = [&](double t) { return linear_response(a, z0, t)(0); };
  check_closed_form(plant, initial(plant, kSigma0, Vector3<double>::Zero()),
                    cvode_options(sim::Method::bdf, 1.0, 0.01, 0, 1e-10, 1e-12), f, 1e-8);
}

TEST_CASE("plant loop: a rate-limited actuator ramps at its limit (closed form) and never exceeds it") {
  // First order, τ = 0.02 s, R = 50 lbf/s: the command −Cσ σ(0) = [−1500, 1000, −500] lbf is far
  // beyond what a ramp reaches in 1 s, so a = −R t sign(σ(0)) and σ(t) = σ(0) − sign(σ(0)) R t²/(2m).
  Actuatorsd act = first_order(0.02);
  act.rate_limit.head<3>().setConstant(50);
  const LinearPlant plant(linear_loop(), act, 0.0);
  const auto tr = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()), rk4_options(4, 1.0, 0.01, 0));
  REQUIRE(tr.report.ok());
  double e = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double t = tr.t[i];
    for (int c = 0; c < 3; ++c) {
      const double sign = kSigma0(c) > 0 ? 1 : -1;
      e = std::max(e, std::abs(tr.x[i](c) - (kSigma0(c) - sign * 50 * t * t / (2 * kMass))));
    }
  }
  CHECK(e < 1e-12);  // a held slope: RK4 is exact

  // Second order (ωn = 40 rad/s, ζ = 0.5), R = 2000 lbf/s: |ȧ| <= R at every output, and it settles.
  Actuatorsd second;
  second.natural_frequency.setConstant(40);
  second.damping.setConstant(0.5);
  second.rate_limit.setConstant(2000);
  const LinearPlant limited(linear_loop(), second, 0.0);
  const auto tr2 = simulate(limited, initial(limited, kSigma0, Vector3<double>::Zero()),
                            cvode_options(sim::Method::bdf, 5.0, 0.01, 0, 1e-9, 1e-12));
  INFO(tr2.report.message << " at " << tr2.report.time);
  REQUIRE(tr2.report.ok());
  double fastest = 0;
  for (const auto& x : tr2.x) {
    const auto dx = limited.derivative(x, sim::NoGust<double>::Noise());
    fastest = std::max(fastest, dx.segment<6>(LinearPlant::actuator_index).cwiseAbs().maxCoeff());
  }
  CHECK(fastest <= 2000);
  CHECK(fastest > 1999);  // the limit is reached: −Cσ σ(0) is 1500 lbf away
  CHECK(tr2.x.back().head<3>().norm() < 1e-3 * kSigma0.norm());
}

TEST_CASE("plant loop: the continuous law delayed by tau is the delay equation's series solution") {
  // σ̇(t) = −k σ(t − τ), σ = σ(0) before t = 0: σ(t)/σ(0) = Σ_{n=0}^{⌊t/τ⌋+1} (−k)^n (t − (n−1)τ)^n / n!
  // (method of steps: a polynomial of degree n + 1 on [nτ, (n+1)τ]). kτ = 0.25 < π/2: it settles.
  const double tau = 0.05;
  const auto f = [&](double t) {
    double sum = 0, term_factorial = 1;
    const int last = static_cast<int>(std::floor(t / tau + 1e-12)) + 1;
    for (int n = 0; n <= last; ++n) {
      if (n > 0) term_factorial *= n;
      const double base = t - (n - 1) * tau;
      if (base <= 0) continue;
      sum += std::pow(-kRate * base, n) / term_factorial;
    }
    return sum;
  };
  const LinearPlant plant(linear_loop(), Actuatorsd{}, tau);
  REQUIRE(plant.history() != nullptr);
  const auto x0 = initial(plant, kSigma0, Vector3<double>::Zero());
  // Before the delay has passed the law still applies the command of x(0).
  CHECK(plant.control(x0).head<3>().isApprox(-kCSigma * kSigma0, 1e-15));
  // BDF at rtol 1e-10 (its steps, and the history's, a few ms: Hermite error ~1e-12).
  check_closed_form(plant, x0, cvode_options(sim::Method::bdf, 1.0, 0.01, 0, 1e-10, 1e-12), f, 1e-8);
  check_closed_form(plant, x0, cvode_options(sim::Method::adams, 1.0, 0.01, 0, 1e-10, 1e-12), f, 1e-8);
  // RK4 at h = 2.5 ms (4 substeps per 10 ms output; τ = 50 ms asks no more): its O(h^4) error on the
  // smooth pieces of the solution is below 1e-6.
  check_closed_form(plant, x0, rk4_options(4, 1.0, 0.01, 0), f, 1e-6);
  // The step limit is what makes it work: the effective options say so.
  const sim::SimulationOptions e =
      sim::effective_options(plant, cvode_options(sim::Method::bdf, 1, 0.01, 0, 1e-8, 1e-10));
  CHECK(e.cvode.max_step == tau);
}

TEST_CASE("plant loop: the sampled controller's delayed command arrives t_k + tau later, exactly") {
  // Between samples σ̇ = u/m with u held: σ at the sample instants t_n = nT obeys, for τ = (d + φ)T,
  // σ_{n+1} = σ_n − kT [φ σ_{n−d−1} + (1 − φ) σ_{n−d}], σ_j = σ_0 for j < 0 (the command of x(0)
  // until the first arrival).
  const double rate = 100, period = 1 / rate;
  for (const double delays : {3.0, 3.5}) {
    const double tau = delays * period;
    const int d = static_cast<int>(std::floor(delays));
    const double phi = delays - d;
    const int steps = 100;
    std::vector<double> s(steps + 1);
    s[0] = 1;
    const auto at = [&](int j) { return j < 0 ? 1.0 : s[static_cast<std::size_t>(j)]; };
    for (int n = 0; n < steps; ++n)
      s[static_cast<std::size_t>(n + 1)] = at(n) - kRate * period * (phi * at(n - d - 1) + (1 - phi) * at(n - d));
    const SampledPlant plant(sampled_linear(rate), Actuatorsd{}, tau);
    const auto tr = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()),
                             cvode_options(sim::Method::bdf, 1.0, 0.01, 0, 1e-11, 1e-13));
    REQUIRE(tr.report.ok());
    double e = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) e = std::max(e, std::abs(tr.x[i](0) / kSigma0(0) - s[i]));
    CHECK(e < 1e-9);  // piecewise linear in t: CVODE is exact up to its tolerance
    const auto rk = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()), rk4_options(1, 1.0, 0.01, 0));
    REQUIRE(rk.report.ok());
    e = 0;
    for (std::size_t i = 0; i < rk.t.size(); ++i) e = std::max(e, std::abs(rk.x[i](0) / kSigma0(0) - s[i]));
    CHECK(e < 1e-12);  // RK4 integrates a held input exactly
  }
}

TEST_CASE("plant loop: a velocity sensor bias b moves the settled state to sigma = -b (closed form)") {
  // The law reads σ + b: σ̇ = −k (σ + b), σ(t) = −b + (σ(0) + b) e^{−kt}.
  Sensorsd sensors;
  sensors.velocity_bias << 1.5, -0.5, 0.25;
  const LinearPlant plant(linear_loop(), Actuatorsd{}, 0.0, sensors);
  const auto tr = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()),
                           cvode_options(sim::Method::bdf, 1.0, 0.01, 0, 1e-10, 1e-12));
  REQUIRE(tr.report.ok());
  double e = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const Vector3<double> expected =
        -sensors.velocity_bias + (kSigma0 + sensors.velocity_bias) * std::exp(-kRate * tr.t[i]);
    e = std::max(e, (tr.x[i].head<3>() - expected).cwiseAbs().maxCoeff() / kSigma0.norm());
  }
  CHECK(e < 1e-8);
}

TEST_CASE("plant loop: an attitude sensor bias makes mode 2 settle turned by it (the law nulls what it reads)") {
  // Mode 2 at Ω0 = 0 settles where the reading q ⊗ q(b) is the identity: q = q(b)⁻¹, angle |b|.
  const Design d = f16_design(Gains::bounds, true);
  const auto loop = make_loop<Mode2>(d, sim::NoGust<double>());
  Sensorsd sensors;
  sensors.attitude_bias << 0.02, -0.01, 0.015;  // rad
  const sim::PlantLoop<decltype(loop)> plant(loop, Actuatorsd{}, 0.0, sensors);
  const auto tr = simulate(plant, initial(plant, Vector3<double>::Zero(), Vector3<double>::Zero()),
                           cvode_options(sim::Method::bdf, 2.0, 0.01, 0, 1e-10, 1e-12));
  REQUIRE(tr.report.ok());
  const Quaternion<double> q = decltype(plant)::attitude(tr.x.back());
  const Quaternion<double> reading = quaternion_product(q, quaternion_from_rotation_vector(sensors.attitude_bias));
  CHECK(reading.tail<3>().norm() < 1e-7);  // the slow attitude pole (17.5 /s) has decayed by e^-35
  CHECK(geodesic_distance(q) == Approx(sensors.attitude_bias.norm()).epsilon(1e-6));
}

TEST_CASE("plant loop: sampled sensor noise is white with its rms, reproducible, and follows its own seed") {
  Sensorsd sensors;
  sensors.velocity_noise << 0.5, 1.0, 2.0;
  sensors.seed = 11;
  const SampledPlant plant(sampled_linear(100), Actuatorsd{}, 0.0, sensors);
  // At the trim the command of sample k is −Cσ n_k: the noise itself, sample after sample.
  const int n = 4000;
  auto noise_of = [&](const SampledPlant& p) {
    std::vector<Vector3<double>> out;
    auto x = p.trim_state();
    for (int k = 0; k < n; ++k) {
      (void)p.hold(x);
      out.push_back(-SampledPlant::InnerLoop::control(SampledPlant::inner_state(x)).head<3>() / kCSigma);
    }
    return out;
  };
  const auto draws = noise_of(plant);
  Vector3<double> mean = Vector3<double>::Zero(), square = Vector3<double>::Zero();
  double xy = 0;
  for (const auto& v : draws) {
    mean += v;
    square += v.cwiseProduct(v);
    xy += v(0) * v(1);
  }
  mean /= n;
  const Vector3<double> sd = (square / n - mean.cwiseProduct(mean)).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    const double rms = sensors.velocity_noise(i);
    CHECK(std::abs(mean(i)) < 4 * rms / std::sqrt(double(n)));          // 4 standard errors
    CHECK(std::abs(sd(i) / rms - 1) < 4 / std::sqrt(2.0 * double(n)));  // sd's standard error 1/sqrt(2n)
  }
  CHECK(std::abs(xy / n / (sd(0) * sd(1))) < 4 / std::sqrt(double(n)));  // independent axes
  double lag1 = 0;                                                       // white: successive samples uncorrelated
  for (int k = 1; k < n; ++k) lag1 += draws[std::size_t(k)](2) * draws[std::size_t(k - 1)](2);
  CHECK(std::abs(lag1 / (n - 1) / (sd(2) * sd(2))) < 4 / std::sqrt(double(n)));
  // The same seed gives the same draws; another seed others.
  CHECK(noise_of(plant)[123] == draws[123]);
  sensors.seed = 12;
  CHECK(noise_of(SampledPlant(sampled_linear(100), Actuatorsd{}, 0.0, sensors))[123] != draws[123]);
}

TEST_CASE("plant loop: the saturated sampled controller behind an actuator and a delay never applies more") {
  // |v_j| <= 100 (saturation), a first-order actuator's output stays within its input's range.
  SaturationLimits<double> limits;
  limits.force.setConstant(100);
  const LinearLoop loop = linear_loop();
  const SampledLinear sampled(loop, SampledController<Mode1>::create(loop.mode(), limits).value(), 100);
  const SampledPlant plant(sampled, first_order(0.02), 0.015);
  // 6 s: at the limit σ_x(0) = 3 ft/s takes 3 s to undo (100 lbf on 100 slug), then e^(−5 t).
  const auto tr = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()), rk4_options(4, 6.0, 0.01, 0));
  REQUIRE(tr.report.ok());
  double peak = 0;
  for (const auto& x : tr.x) peak = std::max(peak, plant.control(x).head<3>().cwiseAbs().maxCoeff());
  CHECK(peak <= 100);
  CHECK(peak > 90);  // −Cσ σ(0) = 2500 at the start: the limit is what is applied
  CHECK(SampledPlant::counts(tr.x.back()).saturated > 0);
  CHECK(std::abs(tr.x.back()(0)) < 1e-3 * std::abs(kSigma0(0)));  // and it still converges
}

TEST_CASE("plant loop: exponential_rk4 refuses a plant with actuators or a delay") {
  const LinearPlant plant(linear_loop(), first_order(0.01), 0.0);
  const auto tr = simulate(plant, initial(plant, kSigma0, Vector3<double>::Zero()), etd_options(4, 1.0, 0.01, 0));
  CHECK(tr.report.status == sim::IntegrationStatus::setup_failure);
}

namespace {

/// ‖[σ/U0, ω]‖ (the deviation, velocity per reference speed) at each output.
template <class Loop>
std::vector<double> deviation_size(const Trajectory<Loop>& tr, double speed) {
  std::vector<double> r;
  for (const auto& x : tr.x) {
    const Deviationd dev = Loop::deviation(x);
    r.push_back(std::hypot((dev.sigma / speed).norm(), dev.omega.norm()));
  }
  return r;
}

/// The linear all-channel delay margin τ_m of `mode` (ideal actuators), then the nonlinear loop with
/// delays 0.8 τ_m and 1.2 τ_m from a small error: the first settles (its deviation over the last tenth
/// below a tenth of the start), the second grows past 10× its start. The error excites the fastest
/// loop, which sets the margin: a rate error, or (`velocity_only`, ω uncontrolled) a velocity error.
template <class Mode>
void check_delay_margin(const Mode& mode, double speed, bool velocity_only = false) {
  const auto linear = analysis::linearize_loop(mode, Plantd::of(mode.body()));
  const double margin = analysis::all_channel_delay_margin(linear).seconds;
  INFO("delay margin " << margin << " s");
  REQUIRE(std::isfinite(margin));
  using Loop = sim::ClosedLoop<Mode, sim::NoGust<double>>;
  const Loop loop(mode, Normalizationd::create(mode.body(), speed).value(), sim::NoGust<double>());
  // Long enough for the unstable oscillation at 1.2 τ_m to grow 10× (measured on the F-16: about
  // 10× per 30 margins) and short enough that it stays small (the nonlinear loop then needs tiny
  // steps): 80 margins, outputs every margin.
  const double duration = 80 * margin;
  for (const double factor : {0.8, 1.2}) {
    INFO("delay " << factor << " x margin");
    const sim::PlantLoop<Loop> plant(loop, Actuatorsd{}, factor * margin);
    const Vector3<double> small(1e-4, -1e-4, 1e-4);
    const auto x0 = velocity_only ? initial(plant, small * speed, Vector3<double>::Zero())
                                  : initial(plant, Vector3<double>::Zero(), small);
    const auto tr = simulate(plant, x0, cvode_options(sim::Method::bdf, duration, margin, 0, 1e-8, 1e-12));
    INFO(tr.report.message << " at " << tr.report.time << ", " << tr.report.statistics.steps << " steps");
    REQUIRE(tr.report.ok());
    const std::vector<double> size = deviation_size(tr, speed);
    double late = 0;
    for (std::size_t i = size.size() * 9 / 10; i < size.size(); ++i) late = std::max(late, size[i]);
    if (factor < 1) {
      CHECK(late < 0.1 * size.front());
    } else {
      CHECK(late > 10 * size.front());
    }
  }
}

}  // namespace

TEST_CASE("plant loop: the linear delay margin holds in the nonlinear simulation, F-16 mode 1 and mode 2") {
  const Design m1 = f16_design();
  check_delay_margin(make_mode<Mode1>(m1), 500.0);
  const Design m2 = f16_design(Gains::bounds, true);
  check_delay_margin(make_mode<Mode2>(m2), 500.0);
}

TEST_CASE("plant loop: the linear delay margin holds in the nonlinear simulation, Lynx hover modes") {
  const Design d = lynx_design();
  check_delay_margin(make_mode<Hover>(d), 715.0);
  check_delay_margin(make_mode<HoverVelocity>(d), 715.0, true);
}
