#pragma once
// What the no-heap cases share: the detector, the public headers and the paper's fixtures.
#include "no_heap_catch.hpp"

#include <nlhinf/nlhinf.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "proof_fixtures.hpp"

#ifndef NLHINF_PROOF_SCALAR
#error "define NLHINF_PROOF_SCALAR (float or double) before including the no-heap cases"
#endif

using namespace nlhinf;
namespace fx = nlhinf_proofs::fixtures;

namespace {

/// The normalized F-16 problem of Sec. VII.D (reference speed U0 = 500 ft/s).
template <class S>
struct NormalizedF16 {
  MassProperties<S> body;
  Trim<S> trim;
  NormalizedF16() {
    const auto n = Normalization<S>::create(fx::f16<S>(), S(500)).value();
    body = n.normalize(fx::f16<S>());
    trim = n.normalize(fx::f16_trim<S>());
  }
};

template <class S>
bool finite(S x) {
  return std::isfinite(x);
}

/// A Result to assign to inside an armed window (Result has no default constructor: it is a value
/// or a failure).
template <class T>
Result<T> unset() {
  return Status::non_finite_input;
}

}  // namespace
