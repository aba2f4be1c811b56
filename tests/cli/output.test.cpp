// Atomic output (docs/cli.md): a file is written to a temporary in its folder and renamed; a
// failure leaves the destination untouched and no temporary behind.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/errors.hpp"
#include "cli/output.hpp"

namespace fs = std::filesystem;
using nlhinf::cli::Error;
using nlhinf::cli::ExitCode;
using nlhinf::cli::write_output;

namespace {

/// A fresh, empty folder for one test case.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("nlhinf_cli_output_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("write_output: a new file holds exactly the bytes, and no temporary file is left") {
  const fs::path dir = scratch("new");
  const fs::path file = dir / "out.csv";
  write_output(file.string(), "a,b\n1,2\n");
  CHECK(slurp(file) == "a,b\n1,2\n");
  CHECK(entries(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("write_output: an existing file is replaced whole") {
  const fs::path dir = scratch("replace");
  const fs::path file = dir / "out.csv";
  std::ofstream(file) << "a much longer previous content that must not survive\n";
  write_output(file.string(), "new\n");
  CHECK(slurp(file) == "new\n");
  CHECK(entries(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("write_output: an unwritable destination is a file I/O error naming the path, and creates nothing") {
  const fs::path dir = scratch("missing");
  const fs::path file = dir / "no_such_folder" / "out.csv";
  try {
    write_output(file.string(), "x\n");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::file_io);
    CHECK_THAT(e.what(), Catch::Contains(file.string()));
  }
  CHECK(entries(dir) == 0);
  fs::remove_all(dir);
}

TEST_CASE("write_output: a folder as destination is refused and left alone") {
  const fs::path dir = scratch("folder");
  try {
    write_output(dir.string(), "x\n");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::file_io);
    CHECK_THAT(e.what(), Catch::Contains("is a directory"));
  }
  CHECK(fs::is_directory(dir));
  CHECK(entries(dir) == 0);
  fs::remove_all(dir);
}
