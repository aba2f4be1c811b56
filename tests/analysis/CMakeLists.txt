# Tests of include/nlhinf/analysis: the stability margins of a linear(ized) loop (margins.hpp),
# each against an independent closed form or an eigenvalue test of the closed loop. One program,
# compiled with the no-heap detector of tests/proofs (Eigen's EIGEN_RUNTIME_NO_MALLOC and counting
# operator new/delete), so the same TU also proves that every margin computation is allocation-free.
nlhinf_add_catch_test(analysis_tests SOURCES
  margins.test.cpp
  loop_linearization.test.cpp
  "${PROJECT_SOURCE_DIR}/tests/proofs/no_heap_operator_new.cpp")
target_compile_definitions(analysis_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
