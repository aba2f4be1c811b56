// `nlhinf linearize` end to end: the real binary's CSV of A, B1, B2 (Eq. 15) against central
// differences of the nonlinear perturbation model Eq. (14), written out here as the paper prints it
// and evaluated from the vehicle and trim numbers of each scenario.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "nlhinf/core/rigid_body.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using V6 = Vector6<double>;
using M3 = Matrix3<double>;
using M6 = Matrix6<double>;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// One `nlhinf linearize` call and the numbers it must have used, copied from the files it reads.
struct Case {
  std::string name;                   // also the output file's name
  std::string scenario;               // relative to the source tree
  std::vector<std::string> sets;      // --set KEY=VALUE
  double mass;                        // slug
  InertiaComponents<double> inertia;  // slug ft^2, as printed in the vehicle file
  V3 velocity, body_rate;             // Sigma0 (ft/s), Omega0 (rad/s)
};

// data/vehicles/f16.toml: mass 636.6 slug; Ixx 9496, Iyy 55814, Izz 63100, Ixz -982 (paper Sec. VII.C).
constexpr double kF16Mass = 636.6;
constexpr InertiaComponents<double> kF16Inertia{9496.0, 55814.0, 63100.0, 0.0, -982.0, 0.0};
// data/vehicles/lynx.toml: mass 295.6 slug; Ixx 2041.1, Iyy 10256.42, Izz 9005.61, Ixz -1500.9 (Fig. 7 text).
constexpr double kLynxMass = 295.6;
constexpr InertiaComponents<double> kLynxInertia{2041.1, 10256.42, 9005.61, 0.0, -1500.9, 0.0};

/// I_M of Eq. (13) written out here, independently of core/mass_properties.hpp: the products of
/// inertia enter with a minus sign (ERRATA 9).
M3 inertia_matrix_from_file(const InertiaComponents<double>& c) {
  M3 m;
  m << c.xx, -c.xy, -c.xz, -c.xy, c.yy, -c.yz, -c.xz, -c.yz, c.zz;
  return m;
}

// POSIX shell quoting for std::system; the paths and --set values here contain no single quote.
std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Runs the binary with -o into the work folder and returns the file's lines.
std::vector<std::string> run_linearize(const Case& c) {
  const std::string out = std::string(NLHINF_LINEARIZE_WORK) + "/" + c.name + ".csv";
  std::remove(out.c_str());
  std::string command = quoted(NLHINF_APP) + " linearize " + quoted(std::string(NLHINF_SOURCE_DIR) + "/" + c.scenario);
  for (const std::string& s : c.sets) command += " --set " + quoted(s);
  command += " -o " + quoted(out);
  INFO("command: " << command);
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(out);
  REQUIRE(in);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct Entry {
  std::string matrix;
  int row, col;
};

/// The CSV of docs/cli.md ("matrix,row,col,value"): leading # metadata, the header, then exactly
/// one row per entry of the three 6x6 matrices, each value a finite number in full.
std::array<M6, 3> parse_linearize_csv(const std::vector<std::string>& lines) {
  std::size_t i = 0;
  while (i < lines.size() && !lines[i].empty() && lines[i][0] == '#') ++i;
  CHECK(i >= 1);  // "# nlhinf X.Y.Z", "# scenario: ..."
  REQUIRE(i < lines.size());
  REQUIRE(lines[i] == "matrix,row,col,value");
  ++i;
  const std::map<std::string, int> index{{"A", 0}, {"B1", 1}, {"B2", 2}};
  std::array<M6, 3> m;
  for (M6& x : m) x.setConstant(std::numeric_limits<double>::quiet_NaN());
  std::set<std::string> seen;
  std::size_t rows = 0;
  for (; i < lines.size(); ++i, ++rows) {
    const std::string& line = lines[i];
    INFO("line: " << line);
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
    REQUIRE(f.size() == 4);
    const auto it = index.find(f[0]);
    REQUIRE(it != index.end());
    // Row and column: one digit 0-5, nothing else (no "1.0", no " 1").
    REQUIRE(f[1].size() == 1);
    REQUIRE(f[2].size() == 1);
    const int r = f[1][0] - '0', c = f[2][0] - '0';
    REQUIRE((r >= 0 && r < 6 && c >= 0 && c < 6));
    CHECK(seen.insert(f[0] + "," + f[1] + "," + f[2]).second);  // each entry once
    char* end = nullptr;
    const double v = std::strtod(f[3].c_str(), &end);
    REQUIRE(!f[3].empty());
    REQUIRE(end == f[3].c_str() + f[3].size());
    REQUIRE(std::isfinite(v));
    CHECK(f[3] != "-0");  // CONTRACT: -0 prints as 0
    m[static_cast<std::size_t>(it->second)](r, c) = v;
  }
  CHECK(rows == 108);
  CHECK(seen.size() == 108);  // so all 3 x 36 entries are present
  return m;
}

M3 abs_cross_matrix(const V3& k) { return cross_product_matrix(k).cwiseAbs(); }

/// Eq. (14) with every quantity replaced by its absolute value and every difference by a sum:
/// the standard bound |fl(f) - f| <= gamma_n f_abs for sums of products (Higham, Accuracy and
/// Stability, Sec. 3.1). Mirrors Eq. (14) as the test writes it, term by term.
V6 f_abs(const M3& im, const M3& im_inv, double mass, const V3& v0, const V3& w0, const V6& x, const V6& load) {
  const M3 aim = im.cwiseAbs(), aiv = im_inv.cwiseAbs();
  const V3 s = x.head<3>().cwiseAbs(), w = x.tail<3>().cwiseAbs();
  V6 r;
  r.head<3>() = abs_cross_matrix(w) * s + abs_cross_matrix(w0) * s + abs_cross_matrix(w) * v0.cwiseAbs() +
                load.head<3>().cwiseAbs() / mass;
  r.tail<3>() = aiv * (load.tail<3>().cwiseAbs() + abs_cross_matrix(w) * (aim * w) +
                       abs_cross_matrix(w) * (aim * w0.cwiseAbs()) + abs_cross_matrix(w0) * (aim * w));
  return r;
}

void check_against_central_differences(const Case& c) {
  // ---- the binary's matrices ----
  const std::array<M6, 3> csv = parse_linearize_csv(run_linearize(c));
  const M6& a = csv[0];
  const M6& b1 = csv[1];
  const M6& b2 = csv[2];

  // ---- Eq. (14) from the file numbers ----
  const M3 im = inertia_matrix_from_file(c.inertia);
  const auto body = MassPropertiesd::create(c.mass, im);
  REQUIRE(body.ok());
  const Trim<double> trim{c.velocity, c.body_rate};
  const M3& im_inv = body.value().inertia_inverse();
  // f(x, d, u) = [dsigma/dt; domega/dt] of Eq. (14), with u + d the force and moment.
  const auto f = [&](const V6& x, const V6& d, const V6& u) {
    const V6 load = u + d;
    // Eq. (14) as printed, written out here (not the library's regrouped form, whose rounding near
    // the trim is an absolute eps |Omega0|^2 |I_M| that f_abs's model of these five products does
    // not cover): the reference is independent of the code under test.
    const V3 s = x.head<3>(), w = x.tail<3>();
    const V3& v0 = trim.velocity;
    const V3& w0 = trim.body_rate;
    V6 out;
    out.head<3>() = -w.cross(s) - w0.cross(s) - w.cross(v0) + V3(load.head<3>()) / c.mass;  // Eq. (14a)
    out.tail<3>() =
        im_inv * (V3(load.tail<3>()) - w.cross(V3(im * w)) - w.cross(V3(im * w0)) - w0.cross(V3(im * w)));  // Eq. (14b)
    return out;
  };

  // Central differences D_h = (f(+h e_j) - f(-h e_j)) / 2h about the trim (x = d = u = 0).
  //   Truncation: D_h - df/dx_j = (h^2/6) d3f/dx_j3 = 0 for every h: Eq. (14) is a polynomial of
  //   degree 2 in x = [sigma; omega] (S(omega) sigma, S(omega) I_M omega) and of degree 1 in u, d.
  //   (Checked below: D_h and D_2h agree to the rounding bound, as they must with no h^2 term.)
  //   Rounding: each f carries |error| <= gamma_n f_abs, n <= 12 operations in a chain (I_M w: 3,
  //   the cross product: 2, the sum of four terms: 3, I_M^-1 times: 3, one more), gamma_n ~ n eps/2,
  //   so |D_h - df/dx_j| <= gamma_12 (f_abs(+h e_j) + f_abs(-h e_j)) / 2h -- the usual O(eps/h).
  //   Here f(0) = 0 exactly (the trim), so f_abs(+-h e_j) = h L_j + h^2 Q_j and the bound is
  //   gamma_12 (L_j + h Q_j): O(eps), with the h Q_j part (the quadratic terms) below 1e-3 of it.
  //   h = 2^-10 (1e-3 ft/s, rad/s, lbf, ft lbf): a power of two, so +-h, 2h and the division are
  //   exact and fl(h/m) = h fl(1/m).
  //   The CSV's value (linearize(), the closed form of Eq. 15) has its own rounding <= gamma_10 L_ij
  //   with L the same formula in absolute values (computed below as l_abs).
  //   Tolerance: 32 eps (f_abs(h e_j)/h + l_abs_ij) >= (gamma_12 + gamma_10) (...) with a margin of
  //   about 3; an entry whose terms are all zero (structural zero) must be exactly 0 in both.
  const double h = std::ldexp(1.0, -10);
  const V6 zero = V6::Zero();
  M6 l_abs_a = M6::Zero(), l_abs_b = M6::Zero();
  l_abs_a.topLeftCorner<3, 3>() = abs_cross_matrix(trim.body_rate);
  l_abs_a.topRightCorner<3, 3>() = abs_cross_matrix(trim.velocity);
  l_abs_a.bottomRightCorner<3, 3>() = im_inv.cwiseAbs() * abs_cross_matrix(im.cwiseAbs() * trim.body_rate.cwiseAbs()) +
                                      im_inv.cwiseAbs() * abs_cross_matrix(trim.body_rate) * im.cwiseAbs();
  l_abs_b.topLeftCorner<3, 3>() = M3::Identity() / c.mass;
  l_abs_b.bottomRightCorner<3, 3>() = im_inv.cwiseAbs();

  enum class Wrt { x, d, u };
  const auto differences = [&](Wrt wrt, double step, M6& jac, M6& tol) {
    for (int j = 0; j < 6; ++j) {
      V6 e = V6::Zero();
      e(j) = step;
      const V6 plus = wrt == Wrt::x ? f(e, zero, zero) : wrt == Wrt::d ? f(zero, e, zero) : f(zero, zero, e);
      const V6 minus = wrt == Wrt::x ? f(-e, zero, zero) : wrt == Wrt::d ? f(zero, -e, zero) : f(zero, zero, -e);
      jac.col(j) = (plus - minus) / (2 * step);
      const V6 fa = wrt == Wrt::x ? f_abs(im, im_inv, c.mass, trim.velocity, trim.body_rate, e, zero)
                                  : f_abs(im, im_inv, c.mass, trim.velocity, trim.body_rate, zero, e);
      tol.col(j) = 32 * kEps * (fa / step + (wrt == Wrt::x ? l_abs_a : l_abs_b).col(j));
    }
  };

  const std::array<std::pair<const char*, Wrt>, 3> blocks{{{"A", Wrt::x}, {"B1", Wrt::d}, {"B2", Wrt::u}}};
  double worst = 0;  // largest |csv - D_h| / tolerance, reported: the bound's margin
  for (std::size_t k = 0; k < 3; ++k) {
    M6 jac, tol, jac2, tol2;
    differences(blocks[k].second, h, jac, tol);
    differences(blocks[k].second, 2 * h, jac2, tol2);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        INFO(blocks[k].first << "(" << i << "," << j << "): csv = " << csv[k](i, j)
                             << ", central difference = " << jac(i, j) << ", tolerance = " << tol(i, j));
        const double diff = std::fabs(csv[k](i, j) - jac(i, j));
        CHECK(diff <= tol(i, j));
        if (diff > 0) worst = std::max(worst, diff / tol(i, j));
        // No truncation term: halving h changes nothing beyond rounding.
        CHECK(std::fabs(jac2(i, j) - jac(i, j)) <= tol(i, j) + tol2(i, j));
      }
    }
  }

  WARN(c.name << ": largest |csv - central difference| / tolerance = " << worst);

  // Eq. (15) beyond the differences: B1 = B2 exactly, the blocks diag(I3/m, I_M^-1), and
  // I_M B_omega = I3 with I_M from the file numbers (the ERRATA 9 signs, independently of the
  // inverse both sides above share). Residual of a computed inverse: <= c eps cond(I_M) |I_M||X|.
  CHECK(b1 == b2);
  CHECK(b1.topRightCorner<3, 3>().isZero(0));
  CHECK(b1.bottomLeftCorner<3, 3>().isZero(0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(b1(i, j) == (i == j ? 1 / c.mass : 0.0));
  const Eigen::SelfAdjointEigenSolver<M3> eig(im);
  const double cond = eig.eigenvalues()(2) / eig.eigenvalues()(0);
  const M3 x = b1.bottomRightCorner<3, 3>();
  const M3 residual = im * x - M3::Identity();
  const M3 bound = 16 * kEps * cond * (im.cwiseAbs() * x.cwiseAbs());
  INFO("I_M B_omega - I = \n" << residual << "\nbound\n" << bound);
  CHECK((residual.cwiseAbs().array() <= bound.array()).all());
  // The velocity block of A is the kinematics alone: exactly -S(Omega0), S(Sigma0) (Eq. 15).
  CHECK(a.topLeftCorner<3, 3>() == M3(-cross_product_matrix(c.body_rate)));
  CHECK(a.topRightCorner<3, 3>() == cross_product_matrix(c.velocity));
  CHECK(a.bottomLeftCorner<3, 3>().isZero(0));
}

}  // namespace

TEST_CASE(
    "linearize F-16: the CSV has 108 entries, A, B1, B2 of Eq. (15) equal central differences of Eq. (14) "
    "(f16_velocity_body_rate.toml)") {
  check_against_central_differences({"f16",
                                     "data/scenarios/f16_velocity_body_rate.toml",
                                     {},
                                     kF16Mass,
                                     kF16Inertia,
                                     V3(500.0, 20.0, 2.0),
                                     V3(0.1, 0.1, 0.1)});  // trim: the scenario file
}

TEST_CASE(
    "linearize Lynx hover: A = 0, B1 = B2 = diag(I3/m, I_M^-1) with I_xz, equal to central differences of "
    "Eq. (14) (lynx_hover.toml)") {
  check_against_central_differences(
      {"lynx_hover", "data/scenarios/lynx_hover.toml", {}, kLynxMass, kLynxInertia, V3::Zero(), V3::Zero()});
}

TEST_CASE(
    "linearize Lynx in a turn: Omega0 != 0 and I_xz, A, B1, B2 equal central differences of Eq. (14) "
    "(lynx_turning_flight.toml)") {
  check_against_central_differences({"lynx_turning_flight",
                                     "tests/linearize/data/lynx_turning_flight.toml",
                                     {},
                                     kLynxMass,
                                     kLynxInertia,
                                     V3(120.0, 8.0, -6.0),
                                     V3(0.05, 0.03, 0.2)});
}

TEST_CASE(
    "linearize Lynx, all products of inertia: --set I_xy, I_yz, A, B1, B2 equal central differences of Eq. (14) "
    "(ERRATA 9 signs)") {
  // I_xy, I_yz are invented (the Lynx is symmetric): they make every entry of I_M non-zero, so a
  // sign slip in any product of inertia shows.
  InertiaComponents<double> inertia = kLynxInertia;
  inertia.xy = 150.0;
  inertia.yz = -80.0;
  check_against_central_differences({"lynx_turning_flight_full_inertia",
                                     "tests/linearize/data/lynx_turning_flight.toml",
                                     {"vehicle.inertia.xy=150", "vehicle.inertia.yz=-80"},
                                     kLynxMass,
                                     inertia,
                                     V3(120.0, 8.0, -6.0),
                                     V3(0.05, 0.03, 0.2)});
}
