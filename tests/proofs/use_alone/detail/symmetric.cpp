#include <nlhinf/detail/symmetric.hpp>

template struct nlhinf::detail::SymmetricEigenSystem<double, 5>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  (void)nlhinf::detail::symmetric_eigenvalues(Eigen::Matrix<S, 3, 3>::Identity());
  (void)nlhinf::detail::largest_eigenvalue(Eigen::Matrix<S, 6, 6>::Identity().eval());
  (void)nlhinf::detail::largest_eigenvalue(Eigen::Matrix<S, 9, 9>::Identity().eval());
  (void)nlhinf::detail::symmetric_eigen_system(Eigen::Matrix<S, 3, 3>::Identity().eval());
  (void)nlhinf::detail::symmetric_eigen_system(Eigen::Matrix<S, 5, 5>::Identity().eval());
  (void)nlhinf::detail::jacobi_eigen<true>(Eigen::Matrix<S, 6, 6>::Identity().eval());
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
