#include "cli/output.hpp"

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli/errors.hpp"

#if defined(_WIN32)
#include <fstream>
#include <random>
#else
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace nlhinf::cli {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw Error(ExitCode::file_io, "cannot write output file '" + path + "': " + reason);
}

void write_standard_output(std::string_view content) {
  if (!content.empty() && std::fwrite(content.data(), 1, content.size(), stdout) != content.size())
    throw Error(ExitCode::file_io, "cannot write to standard output: " + std::string(std::strerror(errno)));
  if (std::fflush(stdout) != 0)
    throw Error(ExitCode::file_io, "cannot write to standard output: " + std::string(std::strerror(errno)));
}

#if !defined(_WIN32)

// The temporary file to remove if a signal ends the process mid-write. A fixed buffer and a
// sig_atomic_t flag, because the handler may only use async-signal-safe calls (unlink, sigaction,
// raise) and must not read a std::string that the main thread may be changing.
char g_temporary[4096];
volatile std::sig_atomic_t g_temporary_armed = 0;
TemporaryHook g_hook = nullptr;

constexpr std::array<int, 4> kSignals{SIGINT, SIGTERM, SIGHUP, SIGQUIT};

sigset_t cleanup_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : kSignals) sigaddset(&set, s);
  return set;
}

extern "C" void remove_temporary_and_reraise(int signal_number) {
  if (g_temporary_armed != 0) ::unlink(g_temporary);
  // Die of the same signal, so the parent sees "killed by SIGINT" and not an exit status: restore
  // the default action and re-raise; the signal is blocked in this handler, so it is delivered
  // (and ends the process) as the handler returns.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  ::raise(signal_number);
}

/// Blocks the cleanup signals for its lifetime (creating the temporary file and arming the
/// handler must not be interrupted in between, or a signal there would leave the file behind).
class SignalBlock {
 public:
  SignalBlock() noexcept {
    const sigset_t set = cleanup_signals();
    ::pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t previous_{};
};

/// The temporary file: created in the destination's folder, removed unless renamed — on a failure,
/// an exception, and (while armed) SIGINT, SIGTERM, SIGHUP and SIGQUIT. Restores the old handlers.
class TemporaryFile {
 public:
  /// Throws Error(file_io) when the file cannot be created.
  TemporaryFile(const std::string& pattern, const std::string& destination) {
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const SignalBlock block;  // pending signals arrive after the handlers are armed
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0) fail(destination, std::strerror(errno));
    path_.assign(name.data());
    if (path_.size() < sizeof g_temporary) {  // else no signal cleanup (a path of 4 kB)
      std::memcpy(g_temporary, path_.c_str(), path_.size() + 1);
      struct sigaction action {};
      action.sa_handler = remove_temporary_and_reraise;
      action.sa_mask = cleanup_signals();  // one cleanup at a time
      for (std::size_t i = 0; i < kSignals.size(); ++i) {
        ::sigaction(kSignals[i], nullptr, &previous_[i]);
        // A signal the caller ignores (nohup, a background job of a non-interactive shell) stays
        // ignored: the write then finishes, as it would have without us.
        if (previous_[i].sa_handler == SIG_IGN) continue;
        ::sigaction(kSignals[i], &action, nullptr);
        installed_[i] = true;
      }
      g_temporary_armed = 1;
    }
  }
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
    g_temporary_armed = 0;
    for (std::size_t i = 0; i < kSignals.size(); ++i)
      if (installed_[i]) ::sigaction(kSignals[i], &previous_[i], nullptr);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  [[nodiscard]] int fd() const noexcept { return fd_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  /// close(2); the error number, or 0.
  int close() noexcept {
    const int r = ::close(fd_);
    fd_ = -1;
    return r == 0 ? 0 : errno;
  }
  /// rename(2) over `destination`; the error number, or 0. Disarms the signal cleanup first
  /// thing after it succeeds: the temporary name is gone, the destination complete.
  int rename_to(const std::string& destination) noexcept {
    if (std::rename(path_.c_str(), destination.c_str()) != 0) return errno;
    g_temporary_armed = 0;
    renamed_ = true;
    return 0;
  }

 private:
  int fd_ = -1;
  std::string path_;
  bool renamed_ = false;
  std::array<struct sigaction, kSignals.size()> previous_{};
  std::array<bool, kSignals.size()> installed_{};
};

/// Permissions for the new file: the existing destination's, or 0666 & ~umask.
mode_t permissions_for(const std::string& destination) {
  struct stat st {};
  if (::stat(destination.c_str(), &st) == 0) return st.st_mode & 07777;
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

void write_file_atomically(const std::string& destination, std::string_view content) {
  const fs::path dest(destination);
  std::error_code ec;
  if (fs::is_directory(dest, ec)) fail(destination, "is a directory");
  if (dest.filename().empty()) fail(destination, "not a file name");
  fs::path folder = dest.parent_path();
  if (folder.empty()) folder = ".";

  TemporaryFile temporary((folder / ("." + dest.filename().string() + ".tmp.XXXXXX")).string(), destination);
  if (g_hook != nullptr) g_hook(temporary.path());

  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(temporary.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(destination, std::strerror(errno));  // ~TemporaryFile removes it
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fchmod(temporary.fd(), permissions_for(destination)) != 0) fail(destination, std::strerror(errno));
  if (::fsync(temporary.fd()) != 0) fail(destination, std::strerror(errno));
  if (const int e = temporary.close(); e != 0) fail(destination, std::strerror(e));
  if (const int e = temporary.rename_to(destination); e != 0) fail(destination, std::strerror(e));
}

#else  // _WIN32: same protocol with the standard library (no signal cleanup).

TemporaryHook g_hook = nullptr;

void write_file_atomically(const std::string& destination, std::string_view content) {
  const fs::path dest(destination);
  std::error_code ec;
  if (fs::is_directory(dest, ec)) fail(destination, "is a directory");
  fs::path folder = dest.parent_path();
  if (folder.empty()) folder = ".";
  std::random_device random;
  const fs::path temporary = folder / ("." + dest.filename().string() + ".tmp." + std::to_string(random()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) fail(destination, "cannot create a temporary file in its folder");
    if (g_hook != nullptr) g_hook(temporary.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, ec);
      fail(destination, "write failed");
    }
  }
  fs::rename(temporary, dest, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    fail(destination, ec.message());
  }
}

#endif

}  // namespace

void set_temporary_file_hook(TemporaryHook hook) noexcept { g_hook = hook; }

bool is_standard_output(std::string_view destination) noexcept { return destination.empty() || destination == "-"; }

void write_output(const std::string& destination, std::string_view content) {
  if (is_standard_output(destination)) {
    write_standard_output(content);
  } else {
    write_file_atomically(destination, content);
  }
}

}  // namespace nlhinf::cli
