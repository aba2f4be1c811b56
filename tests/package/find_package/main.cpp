// A downstream program of the installed (or add_subdirectory'd) nlhinf: the F-16 of Sec. VII, its
// mass properties, the certificate of the velocity + body-rate mode, and a cross product of two of
// the vectors it hands out (the umbrella header alone brings <Eigen/Geometry>: this must link).
// Exit status 0 when every value is the one docs/errata.md gives, 1 otherwise.
#include <nlhinf/nlhinf.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace {
int failures = 0;
void expect_near(double actual, double expected, double tolerance, const char* what) {
  const bool ok = std::abs(actual - expected) <= tolerance;
  std::printf("%-58s %.10g (expected %.10g) %s\n", what, actual, expected, ok ? "ok" : "WRONG");
  if (!ok) ++failures;
}
}  // namespace

int main() {
  using namespace nlhinf;
  std::printf("nlhinf %s (version_number %d)\n", NLHINF_VERSION_STRING, version_number);
#ifdef NLHINF_EXPECTED_VERSION
  // The version the package's version file reported to find_package() is the header's.
  if (std::strcmp(NLHINF_VERSION_STRING, NLHINF_EXPECTED_VERSION) != 0) {
    std::printf("find_package reported version %s, the headers say %s\n", NLHINF_EXPECTED_VERSION,
                NLHINF_VERSION_STRING);
    ++failures;
  }
#endif

  const auto f16 = MassPropertiesd::create(636.6, InertiaComponents<double>{9496, 55814, 63100, 0, -982, 0});
  if (!f16) {
    std::printf("F-16 mass properties refused: %s\n", describe(f16.status()));
    return 1;
  }
  expect_near(f16.value().inertia_norm(), 63117.98374, 1e-4, "F-16 |I_M|, spectral norm (ERRATA 8)");

  const Trim<double> trim{Vector3<double>(500, 20, 2), Vector3<double>(0.1, 0.1, 0.1)};
  const auto scale = Normalizationd::create(f16.value(), trim, 500.0);
  if (!scale) {
    std::printf("normalization refused: %s\n", describe(scale.status()));
    return 1;
  }
  const MassPropertiesd body = scale.value().normalize(f16.value());
  const Trim<double> unit_trim = scale.value().normalize(trim);
  const DesignWeightsd weights{};  // γ = 2, every ρ = 1
  const auto mode = VelocityBodyRateModed::create(body, unit_trim, weights, ControlGains<double>{0.0356, 0.0281, 0.0});
  if (!mode) {
    std::printf("VelocityBodyRateMode refused: %s\n", describe(mode.status()));
    return 1;
  }
  expect_near(mode.value().certificate().lambda_max, 0.2674248781, 1e-8, "lambda_max(M), Eq. (28), printed gains");
  expect_near(VelocityBodyRateModed::c_sigma_bound(body, weights), 0.8164965809, 1e-9, "Eq. (30a) bound on C_sigma");

  // Eigen's own cross product on nlhinf's vectors (Eigen/Geometry, through nlhinf.hpp alone) agrees
  // with the one the core uses: the angular momentum term Ω0 × I_M Ω0 of the trim moment.
  const Vector3<double> rate = trim.body_rate;
  const Vector3<double> momentum = f16.value().inertia() * rate;
  const Vector3<double> eigen_cross = rate.cross(momentum);
  expect_near((eigen_cross - cross(rate, momentum)).norm(), 0.0, 1e-9,
              "Vector3::cross = nlhinf::cross (Eigen/Geometry)");
  expect_near((trim_moment(f16.value(), trim) - eigen_cross).norm(), 0.0, 1e-6 * eigen_cross.norm(),
              "trim moment = Omega0 x I_M Omega0 (below Eq. 13)");
  return failures == 0 ? 0 : 1;
}
