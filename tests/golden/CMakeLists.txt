# Golden-file regression tests (docs/dev/golden-files.md): every scenario in scenarios/ is run with the
# built nlhinf and its CSV compared, column by column, with data/golden/<name>.csv by compare_csv,
# within 100 x the error level of the integrator the scenario pins.
if(NOT TARGET nlhinf_app)
  return()
endif()

add_executable(compare_csv compare_csv.cpp)
target_link_libraries(compare_csv PRIVATE nlhinf_warnings)
target_compile_features(compare_csv PRIVATE cxx_std_17)

set(_golden_factor 100)
# rk4_hold has no error control: its level is that of rounding in a fixed sequence of operations
# (measured sensitivity to a one-ulp input change <= 1e-15 of a column's peak), see the doc.
set(_rk4_level_rtol 1e-12)
set(_rk4_level_atol 1e-14)

# The value of `key = value` in a scenario file (first match), quotes removed; "" if absent.
function(_golden_key file key out)
  file(STRINGS "${file}" lines REGEX "^${key} *=")
  set(value "")
  if(lines)
    list(GET lines 0 line)
    string(REGEX REPLACE "^${key} *= *\"?([^\" #]*)\"?.*$" "\\1" value "${line}")
  endif()
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

file(GLOB _golden_scenarios CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.toml")
set(_golden_names "")
foreach(scenario IN LISTS _golden_scenarios)
  get_filename_component(name "${scenario}" NAME_WE)
  list(APPEND _golden_names "${name}")
  foreach(key mode model method rtol atol substeps)
    _golden_key("${scenario}" ${key} _${key})
  endforeach()
  if(_method STREQUAL "rk4_hold")
    set(level_rtol ${_rk4_level_rtol})
    set(level_atol ${_rk4_level_atol})
    set(integrator "rk4_hold ${_substeps} substeps")
  else()
    set(level_rtol ${_rtol})
    set(level_atol ${_atol})
    set(integrator "${_method} rtol ${_rtol}")
  endif()
  string(CONCAT test_name "golden: ${name} (${_mode}, gust ${_model}, ${integrator}) matches data/golden/${name}.csv"
                " within ${_golden_factor} x (${level_rtol}, ${level_atol})")
  add_test(NAME "${test_name}"
           COMMAND ${CMAKE_COMMAND}
             "-DNLHINF=$<TARGET_FILE:nlhinf_app>" "-DCOMPARE=$<TARGET_FILE:compare_csv>"
             "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DSCENARIO=tests/golden/scenarios/${name}.toml"
             "-DGOLDEN=data/golden/${name}.csv" "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}"
             "-DRTOL=${level_rtol}" "-DATOL=${level_atol}" "-DPEAK_RTOL=${level_rtol}" "-DFACTOR=${_golden_factor}"
             -P "${CMAKE_CURRENT_SOURCE_DIR}/golden_check.cmake")
endforeach()

# A golden file without its scenario would never be checked.
file(GLOB _golden_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/golden/*.csv")
foreach(file IN LISTS _golden_files)
  get_filename_component(name "${file}" NAME_WE)
  if(NOT name IN_LIST _golden_names)
    add_test(NAME "golden: data/golden/${name}.csv has a scenario tests/golden/scenarios/${name}.toml"
             COMMAND ${CMAKE_COMMAND} -E false)
  endif()
endforeach()

# The comparer can fail: modified copies of one golden file (compare_csv_negative.cmake), compared
# with the tolerances of that golden's own test (rk4_hold).
set(_negative_golden "${PROJECT_SOURCE_DIR}/data/golden/f16_velocity_body_rate_dryden.csv")
foreach(case identical last_digit decimal_9 decimal_6 value time header rows metadata empty)
  if(case STREQUAL "identical")
    set(what "matches an identical copy")
  elseif(case STREQUAL "last_digit")
    set(what "matches a copy with one value changed in its last digit (rounding is no regression)")
  elseif(case STREQUAL "decimal_9")
    set(what "matches a copy with one value changed by 1e-9 (0.01 x its tolerance)")
  elseif(case STREQUAL "decimal_6")
    set(what "fails on a copy with one value changed by 1e-6 (10 x its tolerance)")
  elseif(case STREQUAL "value")
    set(what "fails on a copy with one value's sign flipped and names its row, column and both values")
  elseif(case STREQUAL "time")
    set(what "fails on a copy with one time changed by 1e-14 (t is compared exactly)")
  elseif(case STREQUAL "header")
    set(what "fails on a copy with one column renamed")
  elseif(case STREQUAL "rows")
    set(what "fails on a copy with the last row dropped")
  elseif(case STREQUAL "metadata")
    set(what "fails on a copy without the # metadata lines")
  else()
    set(what "fails on a copy with one value emptied")
  endif()
  add_test(NAME "golden: compare_csv ${what}"
           COMMAND ${CMAKE_COMMAND} "-DCOMPARE=$<TARGET_FILE:compare_csv>" "-DGOLDEN=${_negative_golden}"
                   "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/negative_${case}" "-DCASE=${case}"
                   "-DRTOL=${_rk4_level_rtol}" "-DATOL=${_rk4_level_atol}" "-DPEAK_RTOL=${_rk4_level_rtol}"
                   "-DFACTOR=${_golden_factor}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/compare_csv_negative.cmake")
endforeach()
