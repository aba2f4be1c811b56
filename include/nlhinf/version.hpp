#pragma once
/// @file
/// The one place the library version lives; CMake parses the three macros below.

#define NLHINF_VERSION_MAJOR 0
#define NLHINF_VERSION_MINOR 1
#define NLHINF_VERSION_PATCH 0

#define NLHINF_DETAIL_STRINGIFY2(x) #x
#define NLHINF_DETAIL_STRINGIFY(x) NLHINF_DETAIL_STRINGIFY2(x)

/// "X.Y.Z", as printed by `nlhinf --version`.
#define NLHINF_VERSION_STRING                   \
  NLHINF_DETAIL_STRINGIFY(NLHINF_VERSION_MAJOR) \
  "." NLHINF_DETAIL_STRINGIFY(NLHINF_VERSION_MINOR) "." NLHINF_DETAIL_STRINGIFY(NLHINF_VERSION_PATCH)

namespace nlhinf {
/// Library version as a number, e.g. 100 for 0.1.0 (major * 10000 + minor * 100 + patch).
inline constexpr int version_number = NLHINF_VERSION_MAJOR * 10000 + NLHINF_VERSION_MINOR * 100 + NLHINF_VERSION_PATCH;
}  // namespace nlhinf
