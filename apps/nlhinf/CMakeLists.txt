# The nlhinf command-line tool.
#
# nlhinf_cli: the tool as a small static library (scenario loading and validation, CSV and number
# formatting, atomic output, the commands), so tests can link the pieces; nlhinf: main.cpp, the
# CLI11 front end. toml++ is used only by cli/scenario.cpp and CLI11 only by main.cpp, to keep
# their headers out of every other translation unit.
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)  # sweep runs its points on a thread pool

add_library(nlhinf_cli STATIC
  cli/commands/commands.cpp
  cli/commands/design.cpp
  cli/commands/linearize.cpp
  cli/commands/run.cpp
  cli/commands/run_mode_hover.cpp
  cli/commands/run_mode_hover_velocity_only.cpp
  cli/commands/run_mode_open_loop.cpp
  cli/commands/run_mode_velocity_attitude.cpp
  cli/commands/run_mode_velocity_body_rate.cpp
  cli/commands/sweep.cpp
  cli/csv.cpp
  cli/errors.cpp
  cli/number_format.cpp
  cli/output.cpp
  cli/scenario.cpp
  cli/scenario_schema.cpp)
target_include_directories(nlhinf_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The tool needs every component: `run` and `sweep` simulate, `design` optimizes.
if(NOT TARGET nlhinf::sim OR NOT TARGET nlhinf::design)
  message(FATAL_ERROR "the nlhinf tool needs NLHINF_BUILD_SIM and NLHINF_BUILD_DESIGN (or set NLHINF_BUILD_APPS=OFF)")
endif()
target_link_libraries(nlhinf_cli
  PUBLIC nlhinf::nlhinf nlhinf::sim nlhinf::design
  PRIVATE tomlplusplus::tomlplusplus Threads::Threads nlhinf_warnings)
target_compile_features(nlhinf_cli PUBLIC cxx_std_17)

# The target cannot be called `nlhinf`: that name is the core INTERFACE library (nlhinf::nlhinf).
# The file is still `nlhinf` (apps/nlhinf/nlhinf in the build tree).
add_executable(nlhinf_app main.cpp)
set_target_properties(nlhinf_app PROPERTIES OUTPUT_NAME nlhinf)
target_link_libraries(nlhinf_app PRIVATE nlhinf_cli CLI11::CLI11 nlhinf_warnings)

if(NLHINF_INSTALL)
  install(TARGETS nlhinf_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
