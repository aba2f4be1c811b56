# NLHINF_FUZZING_SUPPORTED: whether the compiler builds and links a libFuzzer target with
# -fsanitize=fuzzer,address,undefined (clang only: gcc has no libFuzzer), and the build has the tool
# whose scenario loader is fuzzed and the tests (which run the fuzzer; the `app` preset, clang
# without tests, stays a plain build). The default of NLHINF_BUILD_FUZZERS.
set(NLHINF_FUZZING_SUPPORTED OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND NLHINF_BUILD_APPS AND NLHINF_BUILD_TESTS)
  include(CheckCXXSourceCompiles)
  include(CMakePushCheckState)
  cmake_push_check_state(RESET)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,address,undefined")
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] NLHINF_HAVE_LIBFUZZER)
  cmake_pop_check_state()
  if(NLHINF_HAVE_LIBFUZZER)
    set(NLHINF_FUZZING_SUPPORTED ON)
  else()
    message(STATUS "nlhinf: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer (libclang-rt-14-dev missing?): "
                   "no fuzz targets")
  endif()
endif()
