#pragma once
// The shape of a torque pulse over its n cycles (docs/protocols.md). Evaluated by the RT loop once per cycle:
// no allocation, no branches beyond the switch.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "bikesim/core/units.hpp"

namespace bikesim::core {

enum class PulseShape : std::uint8_t {
  kRectangular = 0,  // the amplitude in every cycle
  kHalfSine = 1,     // amplitude * sin(pi * (i + 0.5) / n): smooth on and off, non-zero in all n cycles
};

[[nodiscard]] constexpr std::string_view to_string(PulseShape s) {
  return s == PulseShape::kHalfSine ? "half-sine" : "rectangular";
}

[[nodiscard]] constexpr std::optional<PulseShape> pulse_shape_from(std::string_view name) {
  if (name == "rectangular") return PulseShape::kRectangular;
  if (name == "half-sine") return PulseShape::kHalfSine;
  return std::nullopt;
}

// Factor of cycle i in [0, n) of an n-cycle pulse.
[[nodiscard]] inline double pulse_factor(PulseShape s, std::uint64_t i, std::uint64_t n) {
  if (s == PulseShape::kHalfSine && n > 0) {
    return std::sin(kPi * (static_cast<double>(i) + 0.5) / static_cast<double>(n));
  }
  return 1.0;
}

}  // namespace bikesim::core
