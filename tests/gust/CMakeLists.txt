# Tests of include/nlhinf/gust: the Dryden and Gauss–Markov gust models, Philox random streams,
# Eq. (56) (the matrix exponential they use is tested in tests/core). Random123 (librandom123-dev)
# is the reference Philox here only.
find_path(NLHINF_RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT NLHINF_RANDOM123_INCLUDE_DIR)
  message(FATAL_ERROR "tests/gust need Random123 (Debian: apt-get install librandom123-dev) as the reference Philox")
endif()

# Analytic and exact checks: cheap in any build.
nlhinf_add_catch_test(gust_tests SOURCES
  philox.test.cpp
  dryden.test.cpp
  gauss_markov.test.cpp
  held_noise.test.cpp
  disturbance.test.cpp)
target_include_directories(gust_tests SYSTEM PRIVATE "${NLHINF_RANDOM123_INCLUDE_DIR}")

# Long simulated runs (10⁶–10⁷ filter steps per case): optimized even in Debug builds, where
# unoptimized Eigen would take ~2.5 µs a step (~25 s for the longest case) instead of ~0.13 µs.
# Assertions stay on (no NDEBUG).
nlhinf_add_catch_test(gust_statistics SOURCES statistics.test.cpp)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gust_statistics PRIVATE $<$<CONFIG:Debug>:-O2>)
endif()

# No heap in any gust entry point, float and double (the detector of tests/proofs).
nlhinf_add_catch_test(gust_no_heap SOURCES
  no_heap.test.cpp
  "${PROJECT_SOURCE_DIR}/tests/proofs/no_heap_operator_new.cpp")
target_compile_definitions(gust_no_heap PRIVATE EIGEN_RUNTIME_NO_MALLOC)
