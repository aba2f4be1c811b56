#pragma once
/// @file
/// Mathematical constants, written once for every scalar type (Sophus' Constants<Scalar>).

namespace nlhinf {

/// π and the other constants the equations use (double literals, converted to `Scalar`).
template <class Scalar>
struct Constants {
  /// π.
  [[nodiscard]] static constexpr Scalar pi() noexcept { return Scalar(3.14159265358979323846); }
  /// π/2.
  [[nodiscard]] static constexpr Scalar half_pi() noexcept { return Scalar(1.57079632679489661923); }
  /// √3 (MIL-F-8785C's Dryden v and w filters, Eq. 54).
  [[nodiscard]] static constexpr Scalar sqrt3() noexcept { return Scalar(1.73205080756887729353); }
  /// Degrees per radian, 180/π.
  [[nodiscard]] static constexpr Scalar degrees_per_radian() noexcept { return Scalar(57.2957795130823208768); }
  /// Radians per degree, π/180.
  [[nodiscard]] static constexpr Scalar radians_per_degree() noexcept { return Scalar(0.0174532925199432957692); }
};

using Constantsd = Constants<double>;
using Constantsf = Constants<float>;

}  // namespace nlhinf
