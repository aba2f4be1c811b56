#pragma once
// Catch2 glue of the no-heap proof: NLHINF_CHECK_NO_HEAP(statements) runs the statements with the
// detector armed and checks, outside the armed window, that nothing was allocated or freed.
// Results are assigned to variables declared outside, so the optimizer cannot drop the calls and
// the values can be checked afterwards.
#include "no_heap.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace Catch {
template <>
struct StringMaker<nlhinf_proofs::HeapReport> {
  static std::string convert(const nlhinf_proofs::HeapReport& r) {
    return "{ operator new: " + std::to_string(r.operator_new_calls) + " (" + std::to_string(r.bytes) +
           " bytes), operator delete: " + std::to_string(r.operator_delete_calls) +
           ", Eigen heap: " + std::to_string(r.eigen_heap_allocations) + " }";
  }
};
}  // namespace Catch

namespace nlhinf_proofs {
/// The Catch2 side of NLHINF_CHECK_NO_HEAP, out of line so that each use of the macro costs one
/// lambda and one call, not a Catch2 assertion expansion.
inline void check_no_heap(const HeapReport& report, const char* statements, int line) {
  INFO("line " << line << ": " << statements);
  CHECK(report == HeapReport{});
}
}  // namespace nlhinf_proofs

#define NLHINF_CHECK_NO_HEAP(...) \
  ::nlhinf_proofs::check_no_heap(::nlhinf_proofs::measure([&] { __VA_ARGS__; }), #__VA_ARGS__, __LINE__)
