#pragma once
/// @file
/// Where a command's CSV goes (docs/cli.md): standard output, or a file written atomically.

#include <string>
#include <string_view>

namespace nlhinf::cli {

/// True when `destination` means standard output: empty or "-".
[[nodiscard]] bool is_standard_output(std::string_view destination) noexcept;

/// Writes `content` to standard output (destination "" or "-") or to the file `destination`.
///
/// A file is written atomically: the bytes go to a new temporary file in the destination's folder
/// (".NAME.tmp.XXXXXX"), which is flushed to disk and then renamed over the destination. On any
/// failure (or exception) the temporary file is removed, and while it exists SIGINT, SIGTERM,
/// SIGHUP and SIGQUIT remove it too — the handler unlinks it and re-raises the signal with its
/// default action, so the process still dies of that signal; signals the process ignores stay
/// ignored. The destination is either untouched or complete — never partial. A new file gets the
/// usual 0666 & ~umask permissions; an existing one keeps its own.
///
/// Throws Error(ExitCode::file_io) naming the path (and the system's reason) when the file cannot
/// be written, or when standard output fails.
void write_output(const std::string& destination, std::string_view content);

/// For tests: called with the temporary file's path right after it is created (and the signal
/// cleanup armed), before any byte is written, so a test can interrupt a write at a known point.
/// nullptr (the default) disables it.
using TemporaryHook = void (*)(const std::string& temporary);
void set_temporary_file_hook(TemporaryHook hook) noexcept;

}  // namespace nlhinf::cli
