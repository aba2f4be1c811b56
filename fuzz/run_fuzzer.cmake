# Runs a libFuzzer target for a bounded number of inputs from a freshly seeded corpus:
#   cmake -DFUZZER=<binary> -DSOURCE_DIR=<repository> -DWORK=<folder> [-DRUNS=<n>] -P run_fuzzer.cmake
# Fails (non-zero exit) when the fuzzer finds a crash, a leak, a sanitizer report or a timeout;
# the crashing input is left in <folder>/artifacts/ and its path printed.
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED RUNS)
  set(RUNS 20000)
endif()

set(corpus "${WORK}/corpus")
set(artifacts "${WORK}/artifacts")
file(REMOVE_RECURSE "${corpus}" "${artifacts}")
file(MAKE_DIRECTORY "${corpus}" "${artifacts}")

# Seeds, copied (not committed): names keep their origin, e.g. data_scenarios_f16_gust_L1750.toml.
file(GLOB_RECURSE seeds RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/data/*.toml")
file(GLOB bad_seeds RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/tests/data/bad/*.toml")
list(APPEND seeds ${bad_seeds})
foreach(seed IN LISTS seeds)
  string(REPLACE "/" "_" name "${seed}")
  file(COPY_FILE "${SOURCE_DIR}/${seed}" "${corpus}/${name}")
endforeach()
list(LENGTH seeds seed_count)
message(STATUS "fuzz: ${seed_count} seeds, ${RUNS} runs")

set(regressions "")
if(IS_DIRECTORY "${SOURCE_DIR}/fuzz/regressions")
  set(regressions "${SOURCE_DIR}/fuzz/regressions")
endif()

execute_process(
  COMMAND "${FUZZER}" -runs=${RUNS} -max_len=65536 -timeout=10 -rss_limit_mb=2048 -seed=1
          -print_final_stats=1 "-artifact_prefix=${artifacts}/"
          "${corpus}" ${regressions}
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  file(GLOB found "${artifacts}/*")
  message(FATAL_ERROR "fuzz: ${FUZZER} failed (exit status ${status}); input(s): ${found}")
endif()
