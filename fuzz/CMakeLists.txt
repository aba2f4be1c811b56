# libFuzzer targets (clang only; NLHINF_BUILD_FUZZERS, see the top-level CMakeLists.txt and
# docs/dev/static-analysis.md).
#
# fuzz_scenario_loader: the scenario loader (cli/scenario.cpp and what it needs) compiled into the
# fuzzer itself with -fsanitize=fuzzer,address,undefined, so the code under test is instrumented
# for coverage and checked by the sanitizers whatever the rest of the build uses. toml++ is
# compiled header-only into it (TOML_HEADER_ONLY=1) instead of linking Debian's shared
# libtomlplusplus: the TOML parser is where most of the input's paths are, and an uninstrumented
# library would be invisible to the fuzzer.
find_package(tomlplusplus 3.3 REQUIRED)  # imported in apps/nlhinf, a sibling folder: not visible here
set(cli_dir "${PROJECT_SOURCE_DIR}/apps/nlhinf")
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# Assertions on whatever the build type (the clang preset is NDEBUG): a failed assert is a finding.
# One known toml++ 3.3.0 bug is left out of UBSan's `unreachable` check (the file says which).
set(fuzz_compile_flags ${fuzz_flags} -UNDEBUG "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/ubsan-ignorelist.txt")

add_executable(fuzz_scenario_loader
  scenario_loader.fuzz.cpp
  "${cli_dir}/cli/errors.cpp"
  "${cli_dir}/cli/number_format.cpp"
  "${cli_dir}/cli/scenario.cpp"
  "${cli_dir}/cli/scenario_schema.cpp"
  "${cli_dir}/cli/settings.cpp")
target_include_directories(fuzz_scenario_loader PRIVATE "${cli_dir}")
get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(fuzz_scenario_loader SYSTEM PRIVATE ${toml_includes})
# toml++'s own internal assertions stay off, as in the Debian library the tool links (built with
# NDEBUG, by gcc, where its TOML_ASSERT_ASSUME is a no-op): with them on, "[&" fails one in
# parser::parse_key (upstream marzer/tomlplusplus#294) although the shipped parser reports a clean
# error there (tests/data/bad/toml_table_header_ampersand.toml). The loader's and Eigen's assertions
# are on (-UNDEBUG below).
target_compile_definitions(fuzz_scenario_loader PRIVATE
  TOML_HEADER_ONLY=1
  "NLHINF_FUZZ_SCENARIO_DIR=\"${PROJECT_SOURCE_DIR}/data/scenarios\"")
target_compile_options(fuzz_scenario_loader PRIVATE ${fuzz_compile_flags} "-DTOML_ASSERT(expr)=static_assert(true)")
set_property(SOURCE scenario_loader.fuzz.cpp "${cli_dir}/cli/scenario.cpp" APPEND PROPERTY
             OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/ubsan-ignorelist.txt")
target_link_options(fuzz_scenario_loader PRIVATE ${fuzz_flags})
target_link_libraries(fuzz_scenario_loader PRIVATE nlhinf::nlhinf nlhinf_warnings)

# ---- ctest: a bounded run from the seed corpus, plus every regression input ---------------------
# The seeds are the repository's scenarios and vehicles (data/**/*.toml) and the bad-input corpus
# (tests/data/bad/*.toml), copied into a fresh folder of the build tree when the test runs (the
# fuzzer adds the inputs it finds there). fuzz/regressions/ holds inputs that once crashed: they
# are read-only seeds here, so each one is run again first.
if(NLHINF_BUILD_TESTS)
  add_test(NAME "fuzz: scenario loader survives 20000 libFuzzer inputs from the seed corpus (ASan+UBSan)"
           COMMAND "${CMAKE_COMMAND}"
                   "-DFUZZER=$<TARGET_FILE:fuzz_scenario_loader>"
                   "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/scenario_loader"
                   -DRUNS=20000
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake")
  set_tests_properties("fuzz: scenario loader survives 20000 libFuzzer inputs from the seed corpus (ASan+UBSan)"
                       PROPERTIES LABELS fuzz TIMEOUT 600)
endif()
