#include <nlhinf/core/matrix_exponential.hpp>

template struct nlhinf::HeldInputDiscretization<double, 8, 4>;
template struct nlhinf::PhiFunctions<double, 6, 3>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  (void)nlhinf::matrix_exponential(nlhinf::Matrix<S, 12, 12>::Identity().eval());
  (void)nlhinf::phi_functions<3>(nlhinf::Matrix<S, 6, 6>::Identity().eval()).finite;
  (void)nlhinf::phi_functions<0>(nlhinf::Matrix<S, 0, 0>()).finite;
  (void)nlhinf::discretize_held_input(nlhinf::Matrix<S, 8, 8>::Identity().eval(),
                                      nlhinf::Matrix<S, 8, 4>::Ones().eval(), S(0.01));
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
