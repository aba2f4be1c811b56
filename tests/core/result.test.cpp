// core/status.hpp: Result<T> holds a value or the Status that says why there is none; describe().
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <utility>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#endif

#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/status.hpp"

using namespace nlhinf;

namespace {
// A value type without a default constructor (like every mode): Result must not need one.
class NoDefault {
 public:
  explicit NoDefault(int v) : v_(v) {}
  int get() const { return v_; }

 private:
  int v_;
};

Result<NoDefault> make(int v) {
  if (v < 0) return Status::non_positive_gain;
  return NoDefault(v);
}
}  // namespace

TEST_CASE("Result: a success holds its value and says ok, a failure holds its status and no value") {
  const Result<NoDefault> good = make(7);
  CHECK(good.ok());
  CHECK(static_cast<bool>(good));
  CHECK(good.status() == Status::ok);
  CHECK(good.value().get() == 7);

  const Result<NoDefault> bad = make(-1);
  CHECK_FALSE(bad.ok());
  CHECK_FALSE(static_cast<bool>(bad));
  CHECK(!bad);
  CHECK(bad.status() == Status::non_positive_gain);

  // value() by reference on an lvalue (mutable and const), by move on an rvalue.
  Result<std::string> text = std::string("eq. 14");
  text.value() += " regrouped";
  CHECK(std::as_const(text).value() == "eq. 14 regrouped");
  const std::string moved = std::move(text).value();
  CHECK(moved == "eq. 14 regrouped");
  Result<std::unique_ptr<int>> owner = std::make_unique<int>(3);  // move-only T
  const std::unique_ptr<int> p = std::move(owner).value();
  CHECK(*p == 3);

  // The library's own results: success and failure.
  const auto body = MassPropertiesd::create(2.0, Matrix3<double>(Matrix3<double>::Identity()));
  REQUIRE(body);
  CHECK(body.value().mass() == 2.0);
  const auto refused = MassPropertiesd::create(-2.0, Matrix3<double>(Matrix3<double>::Identity()));
  CHECK(refused.status() == Status::non_positive_mass);
  CHECK_FALSE(refused);
}

#if defined(__unix__) || defined(__APPLE__)
TEST_CASE("Result: reading the value of a failed Result stops the program (NLHINF_ENSURE), even in release builds") {
  // In a child process: value() of a failure must abort (SIGABRT), never return a default.
  std::fflush(nullptr);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGABRT, SIG_DFL);                          // not Catch's fatal-condition handler: the child just dies
    if (!std::freopen("/dev/null", "w", stderr)) _exit(4);  // the check's message
    const Result<NoDefault> bad = make(-1);
    const int v = bad.value().get();  // must not return
    _exit(v == 12345 ? 3 : 2);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  if (WIFSIGNALED(status)) CHECK(WTERMSIG(status) == SIGABRT);
}
#endif

TEST_CASE("describe(Status): every status has its own non-empty description") {
  std::set<std::string> seen;
  const int last = static_cast<int>(Status::mode_without_certificate);
  for (int i = 0; i <= last; ++i) {
    const std::string text = describe(static_cast<Status>(i));
    INFO("status " << i << ": " << text);
    CHECK_FALSE(text.empty());
    CHECK(text != "unknown status");
    CHECK(seen.insert(text).second);
  }
  CHECK(std::string(describe(Status::ok)) == "ok");
  CHECK(std::string(describe(static_cast<Status>(last + 1))) == "unknown status");
}
