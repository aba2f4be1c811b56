# `nlhinf linearize` end to end: runs the built binary and checks its CSV (Eq. 15) against central
# differences of Eq. (14). Needs the tool; nothing to test without it.
if(NOT TARGET nlhinf_app)
  return()
endif()

nlhinf_add_catch_test(linearize_cli SOURCES linearize_cli.test.cpp)
set(_work "${CMAKE_CURRENT_BINARY_DIR}/work")
file(MAKE_DIRECTORY "${_work}")
target_compile_definitions(linearize_cli PRIVATE
  NLHINF_APP="$<TARGET_FILE:nlhinf_app>"
  NLHINF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NLHINF_LINEARIZE_WORK="${_work}")
# The test runs the binary: building the test builds the tool too.
add_dependencies(linearize_cli nlhinf_app)
