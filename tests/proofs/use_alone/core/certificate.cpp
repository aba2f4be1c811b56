#include <nlhinf/core/certificate.hpp>

template struct nlhinf::CertificateGroups<double>;
template struct nlhinf::Certificate<double, 6>;
template struct nlhinf::SchurComplementTest<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::Matrix<S, 6, 6> m6 = -nlhinf::Matrix<S, 6, 6>::Identity();
  const nlhinf::Matrix<S, 9, 9> m9 = -nlhinf::Matrix<S, 9, 9>::Identity();
  (void)nlhinf::make_certificate(m6).negative_definite();
  (void)nlhinf::make_certificate(m9).negative_definite();
  (void)nlhinf::schur_complement_test<3>(m6).negative_definite();
  (void)nlhinf::schur_complement_test<6>(m9).negative_definite();
  nlhinf::CertificateGroups<S> g;
  g.add(S(-1), S(1), S(2), S(3));
  g.add(S(-2), S(0), S(0), S(0), false);
  (void)g.lambda_max();
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
