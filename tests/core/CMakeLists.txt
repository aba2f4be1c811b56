nlhinf_add_catch_test(core_tests SOURCES
  cross_product.test.cpp
  mass_properties.test.cpp
  normalization.test.cpp
  rigid_body.test.cpp
  attitude.test.cpp
  weights.test.cpp
  certificate.test.cpp
  matrix_exponential.test.cpp
  result.test.cpp
  constants.test.cpp
  gains.test.cpp)
