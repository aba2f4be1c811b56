# ctest -P script: the real-time headers (everything under include/nlhinf except sim/ and design/,
# which may use SUNDIALS and NLopt) include only <Eigen/Core>, the C++ standard library and other
# real-time nlhinf headers, and none of the standard headers whose use means heap, exceptions or I/O
# (STYLE.md point 3). One exception: the umbrella nlhinf/nlhinf.hpp also includes <Eigen/Geometry>,
# on purpose, so that the vectors it hands out have .cross() and the members embedders reach for;
# the core itself never needs it (core/cross_product.hpp). Any other Eigen module (LU, Dense,
# Eigenvalues, ...) in a real-time header is refused.
# Usage: cmake -DINCLUDE_DIR=<repo>/include -P check_core_includes.cmake
if(NOT IS_DIRECTORY "${INCLUDE_DIR}/nlhinf")
  message(FATAL_ERROR "INCLUDE_DIR=${INCLUDE_DIR} does not hold nlhinf/")
endif()

# Standard headers a real-time header has no business with (heap-bound containers, std::function,
# smart pointers, exceptions, streams, threads, locale).
set(forbidden
  any deque exception filesystem forward_list fstream functional future iomanip iostream istream
  list locale map memory memory_resource mutex ostream queue regex set shared_mutex sstream stack
  stdexcept streambuf string thread unordered_map unordered_set valarray vector)

# Eigen modules a real-time header may include: Core everywhere, Geometry in the umbrella only.
set(umbrella "nlhinf/nlhinf.hpp")

# check_include(<header> <include line> <out: problem text or "">): the rule above for one line.
# `exists` is a directory in which nlhinf/... include targets must exist ("" skips that test).
function(check_include header line exists out)
  set(problem "")
  if(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
    set(name "${CMAKE_MATCH_1}")
    if(name MATCHES "^Eigen/([A-Za-z]+)$")
      set(module "${CMAKE_MATCH_1}")
      if(module STREQUAL "Geometry" AND header STREQUAL umbrella)
        # The umbrella's <Eigen/Geometry>: on purpose (see the file comment).
      elseif(NOT module STREQUAL "Core")
        set(problem "${header}: includes <${name}> (the real-time core needs only <Eigen/Core>)")
      endif()
    elseif(name MATCHES "^nlhinf/")
      if(name MATCHES "^nlhinf/(sim|design)(/|\\.hpp$)")
        set(problem "${header}: includes <${name}> (not real-time)")
      elseif(exists AND NOT EXISTS "${exists}/${name}")
        set(problem "${header}: includes <${name}>, which does not exist")
      endif()
    elseif(name MATCHES "^[a-z_]+$")
      list(FIND forbidden "${name}" index)
      if(NOT index EQUAL -1)
        set(problem "${header}: includes <${name}> (heap, exceptions or I/O)")
      endif()
    else()
      set(problem "${header}: includes <${name}>, neither Eigen nor the standard library")
    endif()
  elseif(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
    set(name "${CMAKE_MATCH_1}")
    if(NOT name MATCHES "^nlhinf/")
      set(problem "${header}: includes \"${name}\"; spell nlhinf headers \"nlhinf/...\"")
    elseif(name MATCHES "^nlhinf/(sim|design)(/|\\.hpp$)")
      set(problem "${header}: includes \"${name}\" (not real-time)")
    elseif(exists AND NOT EXISTS "${exists}/${name}")
      set(problem "${header}: includes \"${name}\", which does not exist")
    endif()
  else()
    set(problem "${header}: cannot parse '${line}'")
  endif()
  set(${out} "${problem}" PARENT_SCOPE)
endfunction()

# Negative controls: a check that cannot fail proves nothing. Each line must be refused (or
# accepted) as stated, or the checker itself is broken.
set(self_test_problems "")
foreach(case IN ITEMS
        "refuse|nlhinf/core/x.hpp|#include <Eigen/Dense>"
        "refuse|nlhinf/core/x.hpp|#include <Eigen/LU>"
        "refuse|nlhinf/control/x.hpp|#include <Eigen/Geometry>"
        "refuse|nlhinf/core/x.hpp|#include <vector>"
        "refuse|nlhinf/core/x.hpp|#include <functional>"
        "refuse|nlhinf/core/x.hpp|#include <nlopt.h>"
        "refuse|nlhinf/core/x.hpp|#include <nlhinf/sim/closed_loop.hpp>"
        "refuse|nlhinf/gust/x.hpp|#include \"nlhinf/design/problem.hpp\""
        "refuse|nlhinf/core/x.hpp|#include \"types.hpp\""
        "accept|nlhinf/core/x.hpp|#include <Eigen/Core>"
        "accept|nlhinf/nlhinf.hpp|#include <Eigen/Geometry>"
        "accept|nlhinf/core/x.hpp|#include <cmath>"
        "accept|nlhinf/core/x.hpp|#include \"nlhinf/core/types.hpp\"")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 expected)
  list(GET parts 1 header)
  list(GET parts 2 line)
  check_include("${header}" "${line}" "" problem)
  if(expected STREQUAL "refuse" AND NOT problem)
    string(APPEND self_test_problems "  accepted '${line}' in ${header}\n")
  elseif(expected STREQUAL "accept" AND problem)
    string(APPEND self_test_problems "  refused '${line}' in ${header}: ${problem}\n")
  endif()
endforeach()
if(self_test_problems)
  message(FATAL_ERROR "check_core_includes.cmake is broken (its negative controls):\n${self_test_problems}")
endif()

file(GLOB_RECURSE headers RELATIVE "${INCLUDE_DIR}" "${INCLUDE_DIR}/nlhinf/*.hpp")
set(problems "")
set(checked 0)
set(umbrella_found FALSE)
foreach(header IN LISTS headers)
  if(header MATCHES "^nlhinf/(sim|design)(/|\\.hpp$)")
    continue()
  endif()
  if(header STREQUAL umbrella)
    set(umbrella_found TRUE)
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS "${INCLUDE_DIR}/${header}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    check_include("${header}" "${line}" "${INCLUDE_DIR}" problem)
    if(problem)
      string(APPEND problems "  ${problem}\n")
    endif()
  endforeach()
endforeach()

if(checked EQUAL 0 OR NOT umbrella_found)
  message(FATAL_ERROR "no real-time headers (or no ${umbrella}) found under ${INCLUDE_DIR}/nlhinf")
endif()
if(problems)
  message(FATAL_ERROR "real-time headers with includes outside Eigen/Core + the standard library:\n${problems}")
endif()
message(STATUS "${checked} real-time headers include only <Eigen/Core> (and the umbrella <Eigen/Geometry>), "
               "the standard library and nlhinf")
