# The citation checker's own test: on a synthetic tree it must fail, naming each kind of problem
# at its file and line, and pass on the same tree once those are mended — so the check of the real
# tree (tests/CMakeLists.txt) can fail. The private file names are assembled from pieces here, as
# this file is itself scanned by the checker of the real tree.
#   cmake -DCHECKER=<check_citations.cmake> -DWORK=<empty folder> -P check_citations_negative.cmake
cmake_minimum_required(VERSION 3.25)

set(contract "CONTRACT" ".md")
string(CONCAT contract ${contract})
set(shared ".." "/shared")
string(CONCAT shared ${shared})
string(CONCAT missing "docs/" "missing.md")
string(CONCAT absent "docs/" "absent.md")
string(CONCAT errata99 "ERRATA" " 99")

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/docs" "${WORK}/include")
file(WRITE "${WORK}/docs/errata.md" "# Errata\n\n## ERRATA 1 — a reading\n\nText.\n")

function(check expect_failure)
  execute_process(COMMAND "${CMAKE_COMMAND}" -DSOURCE=${WORK} -P "${CHECKER}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(text "${out}${err}")
  if(expect_failure AND rc EQUAL 0)
    message(FATAL_ERROR "the checker passed a tree with broken citations:\n${text}")
  elseif(NOT expect_failure AND NOT rc EQUAL 0)
    message(FATAL_ERROR "the checker failed a clean tree:\n${text}")
  endif()
  set(text "${text}" PARENT_SCOPE)
endfunction()

# Broken: a private file named (twice, in two files), an ERRATA without heading, a link to a missing
# file, an anchor no heading has, a docs/ path that does not exist.
file(WRITE "${WORK}/README.md"
     "# Title\n\nThe rules are in ${contract}.\nSee ${errata99}.\n[gone](${missing})\n[bad](docs/errata.md#nope)\n")
file(WRITE "${WORK}/include/x.hpp" "// from ${shared}/paper\n// ${absent} explains\n")
check(TRUE)
foreach(expected
    "README.md:3: names ${contract}"
    "README.md:4: [^\n]*${errata99}"
    "README.md:5: links to ${missing}, which does not exist"
    "README.md:6: [^\n]*nope"
    "include/x.hpp:1: names ${shared}"
    "include/x.hpp:2: names ${absent}, which does not exist")
  string(REPLACE "." "[.]" pattern "${expected}")
  if(NOT text MATCHES "${pattern}")
    message(FATAL_ERROR "the checker did not report '${expected}':\n${text}")
  endif()
endforeach()

# Mended: the same tree passes.
file(WRITE "${WORK}/README.md" "# Title\n\nThe rules are in docs/errata.md.\nSee ERRATA 1.\n[ok](docs/errata.md#errata-1--a-reading)\n")
file(WRITE "${WORK}/include/x.hpp" "// from the paper\n// docs/errata.md explains\n")
check(FALSE)
