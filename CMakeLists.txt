cmake_minimum_required(VERSION 3.25)

# The version lives in one header; parse it so CMake and C++ never disagree.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/nlhinf/version.hpp" _nlhinf_version_lines
     REGEX "^#define NLHINF_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*NLHINF_VERSION_${_part} ([0-9]+).*" "\\1" _nlhinf_${_part} "${_nlhinf_version_lines}")
endforeach()

project(nlhinf
  VERSION ${_nlhinf_MAJOR}.${_nlhinf_MINOR}.${_nlhinf_PATCH}
  DESCRIPTION "Nonlinear H-infinity flight control of general 6-DOF motion (Yang & Kung, JGCD 2000)"
  LANGUAGES CXX)

option(NLHINF_BUILD_TESTS "Build the regression suite" ${PROJECT_IS_TOP_LEVEL})
option(NLHINF_BUILD_APPS "Build the nlhinf command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(NLHINF_INSTALL "Generate the install target and package config" ${PROJECT_IS_TOP_LEVEL})
option(NLHINF_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (in-tree targets only)" OFF)
option(NLHINF_BUILD_SIM "Build nlhinf::sim: closed-loop simulation (SUNDIALS CVODE)" ON)
option(NLHINF_BUILD_DESIGN "Build nlhinf::design: gain design with NLopt" ON)
option(NLHINF_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(NLHINF_LINT "Add the clang-format and clang-tidy checks to ctest (label lint; on in the clang preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- the real-time core: header-only, Eigen only --------------------------------------------
add_library(nlhinf INTERFACE)
add_library(nlhinf::nlhinf ALIAS nlhinf)
target_include_directories(nlhinf INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nlhinf INTERFACE Eigen3::Eigen)
target_compile_features(nlhinf INTERFACE cxx_std_17)

# ---- optional components: each adds one dependency ------------------------------------------
# nlhinf::sim: closed-loop simulation (include/nlhinf/sim), SUNDIALS CVODE.
if(NLHINF_BUILD_SIM)
  find_package(SUNDIALS 6 REQUIRED CONFIG)
  add_library(nlhinf_sim INTERFACE)
  add_library(nlhinf::sim ALIAS nlhinf_sim)
  set_target_properties(nlhinf_sim PROPERTIES EXPORT_NAME sim)
  target_link_libraries(nlhinf_sim INTERFACE nlhinf SUNDIALS::cvode SUNDIALS::nvecserial
                                             SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
endif()

# nlhinf::design: gain design (include/nlhinf/design), NLopt's C++ build. Debian ships a C-only
# NLoptConfig.cmake too (cmake/nlopt): look in nlopt_cxx first and insist on its target.
if(NLHINF_BUILD_DESIGN)
  find_package(NLopt 2.7 REQUIRED CONFIG
               HINTS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx" "${CMAKE_INSTALL_FULL_LIBDIR}/cmake/nlopt_cxx")
  if(NOT TARGET NLopt::nlopt_cxx)
    message(FATAL_ERROR "nlhinf::design needs NLopt's C++ build (target NLopt::nlopt_cxx, nlopt.hpp); "
                        "found ${NLopt_DIR}. On Debian: apt-get install libnlopt-cxx-dev")
  endif()
  add_library(nlhinf_design INTERFACE)
  add_library(nlhinf::design ALIAS nlhinf_design)
  set_target_properties(nlhinf_design PROPERTIES EXPORT_NAME design)
  target_link_libraries(nlhinf_design INTERFACE nlhinf NLopt::nlopt_cxx)
endif()

# Warnings for in-tree targets; never exported to consumers.
include(NlhinfWarnings)

# libFuzzer targets (fuzz/): on by default when the compiler links -fsanitize=fuzzer (clang with
# libclang-rt-14-dev on Debian 12) and both the tool and the tests are built.
include(NlhinfFuzzing)
option(NLHINF_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" ${NLHINF_FUZZING_SUPPORTED})
if(NLHINF_BUILD_FUZZERS AND NOT NLHINF_FUZZING_SUPPORTED)
  message(FATAL_ERROR "NLHINF_BUILD_FUZZERS needs a compiler that links -fsanitize=fuzzer,address,undefined "
                      "(clang; on Debian 12: apt-get install libclang-rt-14-dev)")
endif()

if(NLHINF_BUILD_APPS)
  add_subdirectory(apps/nlhinf)
endif()

if(NLHINF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(NLHINF_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(NLHINF_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(NLHINF_INSTALL)
  include(NlhinfInstall)
endif()
