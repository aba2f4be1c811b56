# The package as downstream projects see it (Sophus, fmt and CLI11 do the same): install the build
# tree into a prefix inside it, then configure small consumer projects against that prefix with
# the same generator, compiler and flags. Each consumer is a project of its own, so these tests
# need a built tree (they run after the build, like every ctest entry).
if(NOT NLHINF_INSTALL)
  message(STATUS "nlhinf: package tests need NLHINF_INSTALL=ON; skipped")
  return()
endif()

set(package_prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")
set(package_work "${CMAKE_CURRENT_BINARY_DIR}/work")

# What a consumer build inherits from this one.
set(consumer_options
  "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
  "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
  "-DEigen3_DIR=${Eigen3_DIR}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
get_property(multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(multi_config)
  set(build_config --build-config $<CONFIG>)
else()
  list(APPEND consumer_options "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}")
  set(build_config "")
endif()
# ctest --build-and-test <source> <build> ${build_options} --build-options <cmake args> --test-command ...
set(build_options
  --build-generator "${CMAKE_GENERATOR}"
  --build-makeprogram "${CMAKE_MAKE_PROGRAM}"
  ${build_config})

# ---- install (fixture) and what it installed ----------------------------------------------------
add_test(NAME "package: install the build tree into a prefix"
         COMMAND "${CMAKE_COMMAND}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}" "-DPREFIX=${package_prefix}"
                 "-DCONFIG=$<CONFIG>" -P "${CMAKE_CURRENT_SOURCE_DIR}/install.cmake")
set_tests_properties("package: install the build tree into a prefix" PROPERTIES
                     FIXTURES_SETUP nlhinf_installed LABELS package)

add_test(NAME "package: installed files are an Eigen-only INTERFACE nlhinf::nlhinf, version from version.hpp"
         COMMAND "${CMAKE_COMMAND}" "-DPREFIX=${package_prefix}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "-DBUILD_DIR=${PROJECT_BINARY_DIR}" -P "${CMAKE_CURRENT_SOURCE_DIR}/check_installed_files.cmake")
set_tests_properties("package: installed files are an Eigen-only INTERFACE nlhinf::nlhinf, version from version.hpp"
                     PROPERTIES FIXTURES_REQUIRED nlhinf_installed LABELS package)

# ---- find_package() behaviour: probes without a compiler (fractions of a second each) -----------
# nlhinf_add_probe(<test name> <probe>): passes when the probe project configures.
function(nlhinf_add_probe name probe)
  add_test(NAME "${name}"
           COMMAND "${CMAKE_COMMAND}" --fresh -S "${CMAKE_CURRENT_SOURCE_DIR}/probe" -B "${package_work}/probe-${probe}"
                   -G "${CMAKE_GENERATOR}" "-DPROBE=${probe}" "-DCMAKE_PREFIX_PATH=${package_prefix}"
                   "-DNLHINF_EXPECTED_PREFIX=${package_prefix}" "-DNLHINF_EXPECTED_VERSION=${PROJECT_VERSION}"
                   "-DEigen3_DIR=${Eigen3_DIR}"
                   -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
  set_tests_properties("${name}" PROPERTIES FIXTURES_REQUIRED nlhinf_installed LABELS package ${ARGN})
endfunction()

nlhinf_add_probe("package: find_package(nlhinf 0.1 REQUIRED) gives nlhinf::nlhinf, Eigen3 only" core)
nlhinf_add_probe("package: find_package(nlhinf COMPONENTS sim design) gives nlhinf::sim (SUNDIALS) and nlhinf::design (NLopt C++)"
                 components)
nlhinf_add_probe("package: a component that was not installed fails find_package cleanly, the core stays usable"
                 component-not-installed)
# REQUIRED: configuring stops, and the message says which component and why.
nlhinf_add_probe("package: find_package(nlhinf REQUIRED COMPONENTS sim) without sim installed stops naming sim"
                 component-not-installed-required
                 PASS_REGULAR_EXPRESSION "nlhinf component 'sim' is not installed"
                 FAIL_REGULAR_EXPRESSION "succeeded")
nlhinf_add_probe("package: find_package(nlhinf COMPONENTS <unknown>) is rejected" component-unknown)
nlhinf_add_probe("package: find_package(nlhinf 9.0) is rejected by the version file" version)

# ---- consumers: configure, build and run -----------------------------------------------------
add_test(NAME "package: a find_package(nlhinf) consumer builds and computes the F-16 certificate"
         COMMAND "${CMAKE_CTEST_COMMAND}" --build-and-test
                 "${CMAKE_CURRENT_SOURCE_DIR}/find_package" "${package_work}/find_package" ${build_options}
                 --build-options --fresh ${consumer_options}
                   "-DCMAKE_PREFIX_PATH=${package_prefix}" "-DNLHINF_EXPECTED_PREFIX=${package_prefix}"
                 --test-command consumer)
set_tests_properties("package: a find_package(nlhinf) consumer builds and computes the F-16 certificate"
                     PROPERTIES FIXTURES_REQUIRED nlhinf_installed LABELS package)

# The flight-software example (examples/sampled_controller): nlhinf::nlhinf only, -fno-exceptions
# -fno-rtti, the sampled-data controller in a fixed-rate 400 Hz loop; it checks its own results.
add_test(NAME "package: examples/sampled_controller builds against the installed package and its 400 Hz loop (a certified design the hold can fly) converges"
         COMMAND "${CMAKE_CTEST_COMMAND}" --build-and-test
                 "${PROJECT_SOURCE_DIR}/examples/sampled_controller" "${package_work}/sampled_controller" ${build_options}
                 --build-options --fresh ${consumer_options}
                   "-DCMAKE_PREFIX_PATH=${package_prefix}" "-DNLHINF_EXPECTED_PREFIX=${package_prefix}"
                 --test-command sampled_controller)
set_tests_properties("package: examples/sampled_controller builds against the installed package and its 400 Hz loop (a certified design the hold can fly) converges"
                     PROPERTIES FIXTURES_REQUIRED nlhinf_installed LABELS package)

add_test(NAME "package: an add_subdirectory(nlhinf) consumer builds and computes the F-16 certificate"
         COMMAND "${CMAKE_CTEST_COMMAND}" --build-and-test
                 "${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory" "${package_work}/add_subdirectory" ${build_options}
                 --build-options --fresh ${consumer_options} "-DNLHINF_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 --test-command consumer)
set_tests_properties("package: an add_subdirectory(nlhinf) consumer builds and computes the F-16 certificate"
                     PROPERTIES LABELS package)
