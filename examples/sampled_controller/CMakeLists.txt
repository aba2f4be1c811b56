# Flight software with nlhinf: the sampled-data controller of the velocity + body-rate mode in a
# fixed-rate loop, against a plant model, linking only nlhinf::nlhinf (Eigen, header-only).
#   cmake -S examples/sampled_controller -B build-example -DCMAKE_PREFIX_PATH=<nlhinf prefix>
#   cmake --build build-example && build-example/sampled_controller
# Built and run by ctest as a consumer of the installed package (tests/package).
cmake_minimum_required(VERSION 3.25)
project(nlhinf_sampled_controller_example LANGUAGES CXX)

find_package(nlhinf 0.1 REQUIRED)

# The tests pass NLHINF_EXPECTED_PREFIX: the package must come from there, not from the system.
if(NLHINF_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX NLHINF_EXPECTED_PREFIX "${nlhinf_DIR}" NORMALIZE _from_prefix)
  if(NOT _from_prefix)
    message(FATAL_ERROR "nlhinf was found in ${nlhinf_DIR}, not under ${NLHINF_EXPECTED_PREFIX}")
  endif()
endif()

add_executable(sampled_controller main.cpp)
target_link_libraries(sampled_controller PRIVATE nlhinf::nlhinf)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # What flight software builds with: no exceptions, no RTTI, every warning an error.
  target_compile_options(sampled_controller PRIVATE -Wall -Wextra -Wpedantic -Werror -fno-exceptions -fno-rtti)
endif()
