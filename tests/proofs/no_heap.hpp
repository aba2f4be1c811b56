#pragma once
// The heap detector of the no-heap proof (STYLE.md point 5; Eigen's test/nomalloc.cpp).
//
// Two independent witnesses, both armed only inside HeapWatch::measure():
//   1. Eigen's own check: with EIGEN_RUNTIME_NO_MALLOC, every Eigen heap allocation calls
//      eigen_assert(is_malloc_allowed() && "heap allocation is forbidden ..."). eigen_assert is
//      routed below to a recorder, so the check also works under NDEBUG (where Eigen's default
//      eigen_assert is a no-op) and a failure becomes a Catch2 message instead of an abort.
//   2. Global replacements of every operator new / operator delete (no_heap_operator_new.cpp),
//      which count the calls made while armed: std containers, std::function, exceptions, ...
// Catch2 allocates, so assertions are made outside the armed window.
//
// Include this header before anything else in every TU of the no-heap test, so that every TU sees
// the same eigen_assert (anything else would be an ODR violation in Eigen's inline functions).

#if defined(EIGEN_WORLD_VERSION)
#error "no_heap.hpp must be included before any Eigen header"
#endif
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "the no-heap proof must be compiled with EIGEN_RUNTIME_NO_MALLOC (see tests/proofs/CMakeLists.txt)"
#endif

#include <cstddef>

namespace nlhinf_proofs {

/// Called for a failed eigen_assert: records Eigen's no-malloc check, aborts on any other assertion.
void eigen_assertion_failed(const char* expression, const char* file, int line) noexcept;

/// What happened while the detector was armed.
struct HeapReport {
  long operator_new_calls = 0;      ///< any operator new / new[] overload
  long operator_delete_calls = 0;   ///< any operator delete / delete[] overload (non-null pointer)
  long eigen_heap_allocations = 0;  ///< Eigen's aligned_malloc/realloc/conditional_aligned_malloc
  std::size_t bytes = 0;            ///< bytes requested from operator new

  [[nodiscard]] bool clean() const noexcept {
    return operator_new_calls == 0 && operator_delete_calls == 0 && eigen_heap_allocations == 0;
  }
  friend bool operator==(const HeapReport& a, const HeapReport& b) noexcept {
    return a.operator_new_calls == b.operator_new_calls && a.operator_delete_calls == b.operator_delete_calls &&
           a.eigen_heap_allocations == b.eigen_heap_allocations && a.bytes == b.bytes;
  }
};

namespace detail {
void arm() noexcept;           // reset the counters, forbid Eigen's heap, start counting
HeapReport disarm() noexcept;  // stop counting, allow Eigen's heap again
}  // namespace detail

/// Makes p visible to the outside world (defined in another TU), so the optimizer cannot elide
/// the allocation that produced it.
void escape(const void* p) noexcept;

/// Runs f() with both witnesses armed and returns what they saw. f must not use Catch2.
template <class F>
HeapReport measure(F&& f) {
  detail::arm();
  f();
  return detail::disarm();
}

}  // namespace nlhinf_proofs

#define eigen_assert(x) ((x) ? static_cast<void>(0) : ::nlhinf_proofs::eigen_assertion_failed(#x, __FILE__, __LINE__))
