#pragma once
/// @file
/// Checks of the real-time core, which never throws:
/// - NLHINF_ASSERT(expr): a precondition, compiled out with NDEBUG; routed to a user handler when
///   NLHINF_ASSERT_HANDLER is defined before any nlhinf header (void handler(const char* expr,
///   const char* file, int line) noexcept), else `assert`.
/// - NLHINF_ENSURE(expr): a check that stays in release builds, for misuse that must never go on
///   silently (reading the value of a failed Result): the handler (when defined) is called, then
///   std::abort.

#include <cstdio>
#include <cstdlib>

#ifndef NDEBUG
#ifdef NLHINF_ASSERT_HANDLER
#define NLHINF_ASSERT(expr) ((expr) ? void(0) : NLHINF_ASSERT_HANDLER(#expr, __FILE__, __LINE__))
#else
#include <cassert>
#define NLHINF_ASSERT(expr) assert(expr)
#endif
#else
// Unevaluated, but it still names expr, so a variable used only in an assertion is not "unused".
#define NLHINF_ASSERT(expr) static_cast<void>(sizeof(!(expr)))
#endif

namespace nlhinf::detail {
/// NLHINF_ENSURE's failure: the user's handler if there is one, a message on stderr, then abort.
[[noreturn]] inline void ensure_failed(const char* expr, const char* file, int line) noexcept {
#ifdef NLHINF_ASSERT_HANDLER
  NLHINF_ASSERT_HANDLER(expr, file, line);
#endif
  std::fprintf(stderr, "%s:%d: nlhinf: check failed: %s\n", file, line, expr);
  std::abort();
}
}  // namespace nlhinf::detail

#define NLHINF_ENSURE(expr) ((expr) ? void(0) : ::nlhinf::detail::ensure_failed(#expr, __FILE__, __LINE__))
