nlhinf_add_catch_test(control_tests SOURCES
  velocity_body_rate.test.cpp
  velocity_attitude.test.cpp
  hover.test.cpp
  paper_numbers.test.cpp
  sampled_controller.test.cpp
  mode_concept.test.cpp
  modes.test.cpp
  hover_velocity_only.test.cpp
  open_loop.test.cpp)
