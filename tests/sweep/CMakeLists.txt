# `nlhinf sweep`: determinism across --jobs and shards (a run of the tool), and the shard arithmetic
# and the sweep's point semantics (Catch2 over nlhinf_cli).
add_test(NAME "sweep: the bytes do not depend on --jobs and the shards concatenate to the whole sweep"
         COMMAND ${CMAKE_COMMAND} -DNLHINF=$<TARGET_FILE:nlhinf_app>
                 -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/f16_sweep.toml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/determinism -DPOINTS=12
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_determinism.cmake)

nlhinf_add_catch_test(sweep_unit SOURCES sweep.test.cpp LIBRARIES nlhinf_cli)
target_compile_definitions(sweep_unit PRIVATE NLHINF_SWEEP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}" NLHINF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
