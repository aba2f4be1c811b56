# One golden-file test: runs `nlhinf run` on a golden scenario and compares its CSV with the
# golden file (compare_csv). Invoked by ctest as
#   cmake -DNLHINF=<nlhinf> -DCOMPARE=<compare_csv> -DSOURCE_DIR=<tree> -DSCENARIO=<relative path>
#         -DGOLDEN=<relative path> -DWORK=<scratch folder> -DRTOL=r -DATOL=a -DPEAK_RTOL=p -DFACTOR=k
#         -P golden_check.cmake
# The run happens in SOURCE_DIR with the relative scenario path, exactly as scripts/regenerate-golden
# runs it, so even the metadata lines match.
cmake_minimum_required(VERSION 3.25)

set(max_bytes 200000)  # goldens stay small (docs/dev/golden-files.md)

# A golden must not move when a default does: every setting that shapes the numbers is written out.
file(READ "${SOURCE_DIR}/${SCENARIO}" scenario_text)
set(required duration output_step method rtol atol max_steps)
if(scenario_text MATCHES "\nmethod *= *\"rk4_hold\"")
  list(APPEND required substeps)
endif()
if(NOT scenario_text MATCHES "\nmodel *= *\"none\"")
  list(APPEND required seed sample_time)
endif()
set(missing "")
foreach(key IN LISTS required)
  if(NOT scenario_text MATCHES "\n${key} *=")
    list(APPEND missing "${key}")
  endif()
endforeach()
if(missing)
  list(JOIN missing ", " missing)
  message(FATAL_ERROR "${SCENARIO} must pin these keys: ${missing} (docs/dev/golden-files.md)")
endif()
if(NOT EXISTS "${SOURCE_DIR}/${GOLDEN}")
  message(FATAL_ERROR "golden file ${GOLDEN} is missing: create it with scripts/regenerate-golden "
                      "(docs/dev/golden-files.md)")
endif()
file(SIZE "${SOURCE_DIR}/${GOLDEN}" bytes)
if(bytes GREATER max_bytes)
  message(FATAL_ERROR "golden file ${GOLDEN} has ${bytes} bytes (> ${max_bytes}): shorten its scenario")
endif()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(fresh "${WORK}/fresh.csv")
execute_process(COMMAND "${NLHINF}" run "${SCENARIO}" -o "${fresh}"
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nlhinf run ${SCENARIO} exited ${rc}:\n${err}")
endif()

execute_process(COMMAND "${COMPARE}" --rtol ${RTOL} --atol ${ATOL} --peak-rtol ${PEAK_RTOL} --factor ${FACTOR}
                        "${GOLDEN}" "${fresh}"
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the run of ${SCENARIO} no longer matches ${GOLDEN} (fresh CSV kept: ${fresh}).\n"
                      "If the change is intended, regenerate with scripts/regenerate-golden and say why in the "
                      "commit (docs/dev/golden-files.md, \"When regenerating is legitimate\").")
endif()
