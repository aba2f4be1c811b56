# The regression suite. Each sub-folder mirrors a part of the tree; every Catch2 test case becomes
# its own ctest entry (catch_discover_tests), named after what it proves.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# nlhinf_add_catch_test(<target> SOURCES <files...> [LIBRARIES <libs...>])
function(nlhinf_add_catch_test target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE nlhinf::nlhinf nlhinf_warnings Catch2::Catch2WithMain ${ARG_LIBRARIES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # --warn NoTests: a ctest entry whose name matches no Catch test case fails instead of passing.
  catch_discover_tests(${target} TEST_PREFIX "${target}." EXTRA_ARGS --warn NoTests)
endfunction()

add_subdirectory(core)
add_subdirectory(control)
add_subdirectory(gust)
add_subdirectory(analysis)
if(NLHINF_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(NLHINF_BUILD_DESIGN)
  add_subdirectory(design)
endif()
add_subdirectory(proofs)
if(NLHINF_BUILD_APPS)
  add_subdirectory(cli)
  add_subdirectory(linearize)
  add_subdirectory(golden)
  add_subdirectory(sweep)
endif()
add_subdirectory(package)
if(NLHINF_LINT)
  add_subdirectory(lint)
endif()

# The README's embedding example, extracted from README.md at configure time, compiled with the
# project's warnings and run: the documentation cannot drift from the API.
file(READ "${PROJECT_SOURCE_DIR}/README.md" _readme)
string(FIND "${_readme}" "```cpp\n" _begin)
if(_begin EQUAL -1)
  message(FATAL_ERROR "README.md has no ```cpp example to test")
endif()
math(EXPR _begin "${_begin} + 7")
string(SUBSTRING "${_readme}" ${_begin} -1 _rest)
string(FIND "${_rest}" "```" _end)
string(SUBSTRING "${_rest}" 0 ${_end} _example)
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp" CONTENT "${_example}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/README.md")
add_executable(readme_example "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp")
target_link_libraries(readme_example PRIVATE nlhinf::nlhinf nlhinf_warnings)
add_test(NAME "README: the embedding example compiles and certifies the F-16 design" COMMAND readme_example)

# Every citation in the tree resolves inside it: ERRATA n has its heading in docs/errata.md, no file
# outside the repository is named, every docs link and anchor exists, and every test docs/errata.md
# says pins an entry is a test of this build.
add_test(NAME "docs: every citation, link and pinning test named in the tree exists"
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCTEST_COMMAND=${CMAKE_CTEST_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations.cmake)
add_test(NAME "docs: the citation checker fails a tree with each kind of broken citation, naming file and line, and passes it mended"
         COMMAND ${CMAKE_COMMAND} -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/citations_negative
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations_negative.cmake)
