// Interrupted output (docs/cli.md: "a failed or interrupted run leaves no partial file at the
// destination"). write_output's temporary file must go away on a write error, on an exception, and
// on SIGINT/SIGTERM — also when the signal arrives in the middle of the write — and the process
// must still die of the signal. Signals end processes, so each case runs in a forked child (the
// in-process cases) or as a real `nlhinf run` (the end-to-end cases) and the parent inspects the
// folder afterwards.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/errors.hpp"
#include "cli/output.hpp"

namespace fs = std::filesystem;
using nlhinf::cli::Error;
using nlhinf::cli::ExitCode;
using nlhinf::cli::set_temporary_file_hook;
using nlhinf::cli::write_output;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kSource = NLHINF_SOURCE_DIR;
const std::string kNlhinf = NLHINF_BINARY;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("nlhinf_cli_interrupt_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

bool is_temporary(const std::string& name, const std::string& destination) {
  return name.rfind("." + destination + ".tmp.", 0) == 0;
}

/// How a child ended: "exit N" or "signal N".
struct Ending {
  bool signaled = false;
  int code = 0;  ///< the exit status, or the signal number
  [[nodiscard]] std::string str() const { return (signaled ? "signal " : "exit ") + std::to_string(code); }
};

Ending ending_of(int status) {
  if (WIFSIGNALED(status)) return {true, WTERMSIG(status)};
  return {false, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

/// Waits up to `limit` for `pid`; kills it (and fails) when it does not end.
Ending wait_for(pid_t pid, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      FAIL("the child did not end within " << limit.count() << " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return ending_of(status);
}

/// Runs `body` in a forked child with default signal dispositions; its return value is the exit
/// status. The child never returns into Catch.
Ending in_child(const std::function<int()>& body) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);  // Catch installs its own handlers; the tool runs without them
    std::signal(SIGTERM, SIG_DFL);
    int code = 100;
    try {
      code = body();
    } catch (...) {
      code = 101;
    }
    ::_exit(code);
  }
  return wait_for(pid, std::chrono::seconds(120));
}

int g_signal = 0;
void raise_signal(const std::string&) { std::raise(g_signal); }
void throw_from_hook(const std::string&) { throw std::runtime_error("interrupted by the test"); }

/// From the hook: a thread that sends SIGTERM to the process once the temporary file holds bytes,
/// i.e. while write(2) is under way.
void signal_once_written(const std::string& temporary) {
  std::thread([temporary] {
    struct stat st {};
    while (::stat(temporary.c_str(), &st) != 0 || st.st_size == 0) std::this_thread::yield();
    ::kill(::getpid(), SIGTERM);
  }).detach();
}

}  // namespace

TEST_CASE(
    "write_output: SIGTERM or SIGINT while the temporary file exists removes it, and the process dies of that signal") {
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path dir = scratch("signal_" + std::to_string(sig));
    const std::string destination = (dir / "out.csv").string();
    const Ending e = in_child([&] {
      g_signal = sig;
      set_temporary_file_hook(raise_signal);
      write_output(destination, std::string(1 << 20, 'x'));
      return 0;  // not reached: the signal ends the child
    });
    INFO("signal " << sig << ", child ended by " << e.str());
    CHECK(e.signaled);
    CHECK(e.code == sig);
    CHECK(entries(dir).empty());
    fs::remove_all(dir);
  }
}

TEST_CASE("write_output: a signal arriving in the middle of write(2) removes the partial temporary file") {
  // The hook's thread signals once the temporary file has bytes; 256 MB keep write + fsync busy
  // long enough (if the rename still wins the race, the attempt is repeated with twice the bytes).
  const fs::path dir = scratch("mid_write");
  const std::string destination = (dir / "out.csv").string();
  bool interrupted = false;
  for (std::size_t bytes = std::size_t{256} << 20; !interrupted && bytes <= (std::size_t{1} << 30); bytes *= 2) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Ending e = in_child([&] {
      set_temporary_file_hook(signal_once_written);
      write_output(destination, std::string(bytes, 'x'));
      return 0;
    });
    if (!e.signaled && e.code == 0 && fs::exists(destination)) continue;  // the write won the race: retry
    INFO("child ended by " << e.str() << ", folder " << joined(entries(dir)));
    CHECK(e.signaled);
    CHECK(e.code == SIGTERM);
    CHECK(entries(dir).empty());
    interrupted = true;
  }
  CHECK(interrupted);
  fs::remove_all(dir);
}

TEST_CASE("write_output: a signal the process ignores stays ignored: the write completes") {
  const fs::path dir = scratch("ignored");
  const std::string destination = (dir / "out.csv").string();
  const Ending e = in_child([&] {
    std::signal(SIGINT, SIG_IGN);  // e.g. a background job of a non-interactive shell
    g_signal = SIGINT;
    set_temporary_file_hook(raise_signal);
    write_output(destination, "a,b\n1,2\n");
    struct sigaction now {};
    ::sigaction(SIGINT, nullptr, &now);
    return now.sa_handler == SIG_IGN ? 0 : 2;  // and it is still ignored afterwards
  });
  INFO("child ended by " << e.str());
  CHECK(!e.signaled);
  CHECK(e.code == 0);
  CHECK(entries(dir) == std::vector<std::string>{"out.csv"});
  fs::remove_all(dir);
}

TEST_CASE("write_output: an exception while the temporary file exists removes it and restores the signal handlers") {
  const fs::path dir = scratch("exception");
  struct sigaction before {};
  ::sigaction(SIGTERM, nullptr, &before);
  set_temporary_file_hook(throw_from_hook);
  CHECK_THROWS_WITH(write_output((dir / "out.csv").string(), "x\n"), "interrupted by the test");
  set_temporary_file_hook(nullptr);
  CHECK(entries(dir).empty());
  struct sigaction after {};
  ::sigaction(SIGTERM, nullptr, &after);
  CHECK(after.sa_handler == before.sa_handler);
  fs::remove_all(dir);
}

TEST_CASE("write_output: a write error (file size limit) is a file I/O error and removes the temporary file") {
  const fs::path dir = scratch("write_error");
  const std::string destination = (dir / "out.csv").string();
  const Ending e = in_child([&] {
    std::signal(SIGXFSZ, SIG_IGN);  // write(2) then fails with EFBIG instead of killing the process
    const struct rlimit limit { 4096, 4096 };
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) return 3;
    try {
      write_output(destination, std::string(1 << 20, 'x'));
    } catch (const Error& error) {
      const std::string what = error.what();
      return error.code() == ExitCode::file_io && what.find(destination) != std::string::npos ? 0 : 4;
    }
    return 5;  // no error
  });
  INFO("child ended by " << e.str());
  CHECK(e.code == 0);
  CHECK(entries(dir).empty());
  fs::remove_all(dir);
}

// ---- the real tool -------------------------------------------------------------------------------

namespace {

/// Starts nlhinf with `args` in `work` (stdout and stderr to `logs`), default signal dispositions.
pid_t start_nlhinf(const std::vector<std::string>& args, const fs::path& work, const fs::path& logs) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const int out = ::open((logs / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((logs / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || ::chdir(work.c_str()) != 0) ::_exit(126);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv{const_cast<char*>(kNlhinf.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(kNlhinf.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE(
    "nlhinf run interrupted after 0.5 s by SIGINT or SIGTERM dies of the signal and leaves neither OUT nor a temporary "
    "file") {
  // f16_gust_L1750 for 2000 s: seconds of work even in an optimized build, so the signal arrives
  // while it computes (or, on a fast machine, while it writes: the result must be the same).
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path root = scratch("run_" + std::to_string(sig));
    const fs::path work = root / "work", logs = root / "logs";
    fs::create_directories(work);
    fs::create_directories(logs);
    const pid_t pid = start_nlhinf({"run", kSource + "/data/scenarios/f16_gust_L1750.toml", "--set",
                                    "simulation.duration=2000", "-o", (work / "out.csv").string()},
                                   work, logs);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    int status = 0;
    const bool still_running = ::waitpid(pid, &status, WNOHANG) == 0;
    ::kill(pid, sig);
    const Ending e = still_running ? wait_for(pid, std::chrono::seconds(60)) : ending_of(status);
    INFO("signal " << sig << ", nlhinf ended by " << e.str() << ", folder " << joined(entries(work))
                   << ", stderr: " << slurp(logs / "stderr"));
    CHECK(still_running);
    CHECK(e.signaled);
    CHECK(e.code == sig);
    CHECK(entries(work).empty());
    fs::remove_all(root);
  }
}

TEST_CASE("nlhinf run interrupted by SIGTERM while it writes OUT removes the temporary file and dies of SIGTERM") {
  // A cheap run with a large CSV: the parent watches the folder and signals as soon as the
  // temporary file appears, i.e. during write + fsync. If the rename still wins the race, the
  // attempt is repeated with a longer run (a bigger file).
  const fs::path root = scratch("run_writing");
  const fs::path work = root / "work", logs = root / "logs";
  fs::create_directories(logs);
  bool caught = false;
  for (int duration = 200; !caught && duration <= 800; duration *= 2) {
    fs::remove_all(work);
    fs::create_directories(work);
    const pid_t pid = start_nlhinf({"run", kSource + "/tests/data/bad/open_loop_design.toml", "--set",
                                    "simulation.duration=" + std::to_string(duration), "--set",
                                    "simulation.output_step=0.001", "-o", (work / "out.csv").string()},
                                   work, logs);
    const auto deadline = Clock::now() + std::chrono::seconds(300);
    bool seen = false;
    int status = 0;
    bool ended = false;
    while (!seen && !ended && Clock::now() < deadline) {
      std::error_code ec;
      for (const auto& entry : fs::directory_iterator(work, ec))
        if (is_temporary(entry.path().filename().string(), "out.csv")) seen = true;
      if (seen) {
        ::kill(pid, SIGTERM);
      } else {
        ended = ::waitpid(pid, &status, WNOHANG) != 0;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    if (!seen && !ended) ::kill(pid, SIGKILL);
    const Ending e = ended ? ending_of(status) : wait_for(pid, std::chrono::seconds(60));
    const std::vector<std::string> left = entries(work);
    if (!e.signaled && e.code == 0) continue;  // finished before the temporary file was seen: retry
    if (e.signaled && left == std::vector<std::string>{"out.csv"}) continue;  // renamed first: retry
    INFO("duration " << duration << " s, temporary file seen: " << seen << ", nlhinf ended by " << e.str()
                     << ", folder " << joined(left) << ", stderr: " << slurp(logs / "stderr"));
    CHECK(seen);
    CHECK(e.signaled);
    CHECK(e.code == SIGTERM);
    CHECK(left.empty());
    caught = true;
  }
  CHECK(caught);
  fs::remove_all(root);
}
