# Lint as ctest entries (label `lint`), with NLHINF_LINT=ON (the clang preset, so the gcc builds
# stay as fast as they were): the clang-format check of every C++ file and clang-tidy over the
# public headers. Each is added when its tool is found (scripts/install-deps installs both); see
# docs/static-analysis.md.
find_program(NLHINF_CLANG_FORMAT NAMES clang-format clang-format-14 DOC "clang-format for the lint tests")
if(NLHINF_CLANG_FORMAT)
  add_test(NAME "lint: every C++ file is formatted as .clang-format says (scripts/check-format)"
           COMMAND "${CMAKE_COMMAND}" -E env "CLANG_FORMAT=${NLHINF_CLANG_FORMAT}"
                   "${PROJECT_SOURCE_DIR}/scripts/check-format")
  set_tests_properties("lint: every C++ file is formatted as .clang-format says (scripts/check-format)"
                       PROPERTIES LABELS lint)
else()
  message(STATUS "nlhinf: clang-format not found: no format check (apt-get install clang-format)")
endif()

find_program(NLHINF_CLANG_TIDY NAMES clang-tidy clang-tidy-14 DOC "clang-tidy for the lint tests")
if(NOT NLHINF_CLANG_TIDY)
  message(STATUS "nlhinf: clang-tidy not found: no clang-tidy check (apt-get install clang-tidy)")
elseif(NOT CMAKE_EXPORT_COMPILE_COMMANDS)
  message(STATUS "nlhinf: CMAKE_EXPORT_COMPILE_COMMANDS is OFF: no clang-tidy check")
else()
  # Two clang-tidy processes (PROCESSORS 2: ctest runs nothing else meanwhile at -j2).
  add_test(NAME "lint: clang-tidy finds nothing in include/nlhinf (scripts/check-tidy, every header instantiated)"
           COMMAND "${CMAKE_COMMAND}" -E env "CLANG_TIDY=${NLHINF_CLANG_TIDY}" JOBS=2
                   "${PROJECT_SOURCE_DIR}/scripts/check-tidy" "${PROJECT_BINARY_DIR}")
  set_tests_properties("lint: clang-tidy finds nothing in include/nlhinf (scripts/check-tidy, every header instantiated)"
                       PROPERTIES LABELS lint PROCESSORS 2 TIMEOUT 900)
endif()
