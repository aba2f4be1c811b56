# Tests of include/nlhinf/sim: the closed loop, the integrators and the trajectories the paper
# proves things about. Eigen unoptimized (-O0) is ~50x slower than -O1 on these fixed-size
# kernels, and the trajectory tests integrate tens of thousands of holds: the simulation tests are
# built with -O1 in Debug (assertions stay on), so the suite runs in seconds.
set(_sim_debug_optimization $<$<CONFIG:Debug>:-O1>)

nlhinf_add_catch_test(sim_tests
  SOURCES closed_loop.test.cpp schedule.test.cpp trajectories.test.cpp integrators.test.cpp exponential_rk4.test.cpp
  LIBRARIES nlhinf::sim)
target_compile_options(sim_tests PRIVATE ${_sim_debug_optimization})

# The sampled-data loop (sim/sampled_loop.hpp): a target of its own, so the flight-software
# controller's tests build without the whole simulation suite.
nlhinf_add_catch_test(sim_sampled_tests SOURCES sampled_loop.test.cpp LIBRARIES nlhinf::sim)
target_compile_options(sim_sampled_tests PRIVATE ${_sim_debug_optimization})

# The plant with actuators and a delay (sim/plant_loop.hpp): closed forms, and the linear delay
# margins of analysis/ checked by the nonlinear simulation.
nlhinf_add_catch_test(sim_plant_tests SOURCES plant_loop.test.cpp LIBRARIES nlhinf::sim)
target_compile_options(sim_plant_tests PRIVATE ${_sim_debug_optimization})

# The no-heap proof of the real-time part (closed_loop.hpp, gust_models.hpp, rk4_hold.hpp), with
# the detector of tests/proofs (it replaces operator new, so it is a program of its own).
nlhinf_add_catch_test(sim_no_heap
  SOURCES no_heap.test.cpp ${PROJECT_SOURCE_DIR}/tests/proofs/no_heap_operator_new.cpp
  LIBRARIES nlhinf::sim)
target_compile_definitions(sim_no_heap PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sim_no_heap PRIVATE ${_sim_debug_optimization})
