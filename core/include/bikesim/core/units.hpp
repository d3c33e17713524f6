#pragma once
// The one definition of pi in bikesim, and the degree conversions derived from it. Inside bikesim everything
// is SI and radians (docs/design.md §3); degrees appear only at the edges, where a name says `_deg`.
#include <numbers>

namespace bikesim::core {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * kPi;  // one revolution [rad]
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace bikesim::core
