# Google Benchmark programs (measured by hand, never timed in the test run): cmake --workflow
# --preset bench, then build/bench/bench/<name>; docs/dev/performance.md. Every bench/*.bench.cpp
# becomes one program linking every component.
find_package(benchmark 1.7 REQUIRED CONFIG)
file(GLOB nlhinf_benchmarks CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.bench.cpp")
# Smoke runs (only when the tests are built too): every program under ctest, label `bench`, each
# selected benchmark for one iteration (--benchmark_min_time=0: Google Benchmark 1.7 takes seconds
# as a plain number), so a program that crashes, throws or reports an error fails the test. Times
# are meaningless there (the test build is usually Debug, 100-300x slower than Release for the
# simulations). Programs whose benchmarks simulate minutes run a cheap subset:
#   sim      one hold, the right-hand side, a CSV row (the run's code path: scaling's 10-s run)
#   sweep    the 10-point slice on 2 threads (Fig5Sweep itself is 3 repetitions of 600 points);
#            the slowest smoke run, ~1 min in Debug
#   scaling  the 10-s run and the sweep overhead benchmark (10 points of 0.1 s)
set(nlhinf_bench_smoke_filter_sim "BM_Rk4HoldOneHold|BM_ClosedLoopRhs|BM_CsvRowFormatting")
set(nlhinf_bench_smoke_filter_sweep "Fig5SweepTenPoints/2")
set(nlhinf_bench_smoke_filter_scaling "BM_RunDuration/seconds:10/|BM_SweepOverhead")

foreach(source IN LISTS nlhinf_benchmarks)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(bench_${name} "${source}")
  set_target_properties(bench_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(bench_${name} PRIVATE nlhinf::nlhinf benchmark::benchmark nlhinf_warnings)
  foreach(component IN ITEMS sim design)
    if(TARGET nlhinf::${component})
      target_link_libraries(bench_${name} PRIVATE nlhinf::${component})
    endif()
  endforeach()
  if(TARGET nlhinf_cli)
    target_link_libraries(bench_${name} PRIVATE nlhinf_cli)
  endif()
  if(NLHINF_BUILD_TESTS)
    set(smoke_args --benchmark_min_time=0 --benchmark_repetitions=1)
    if(DEFINED nlhinf_bench_smoke_filter_${name})
      list(APPEND smoke_args "--benchmark_filter=${nlhinf_bench_smoke_filter_${name}}")
    endif()
    add_test(NAME "bench.${name}: smoke run" COMMAND bench_${name} ${smoke_args})
    # Google Benchmark 1.7 exits 0 when a benchmark calls SkipWithError and when the filter matches
    # nothing (a renamed benchmark): catch both reports too.
    set_tests_properties("bench.${name}: smoke run" PROPERTIES
                         LABELS bench TIMEOUT 600
                         FAIL_REGULAR_EXPRESSION "ERROR OCCURRED;Failed to match any benchmarks")
  endif()
endforeach()
