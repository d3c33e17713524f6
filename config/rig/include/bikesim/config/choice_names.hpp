#pragma once
// The config-file spellings of the choice keys, each in the order of its enum's values (index = value): the
// loader, the docs and the printers use these arrays (e.g. name_of(config.simulator.haptic_law)), nothing
// else spells them.
#include <array>
#include <string_view>

namespace bikesim::config {

inline constexpr std::array<std::string_view, 3> kProfileNames{"", "icsc2017", "phobos-2017-09"};
inline constexpr std::array<std::string_view, 2> kSpeedSourceNames{"fixed", "measured"};
inline constexpr std::array<std::string_view, 4> kHapticLawNames{"eq3", "torque-ratio", "kinematic-torque",
                                                                 "zero-input"};  // core::HapticLaw
inline constexpr std::array<std::string_view, 5> kLogLevelNames{"trace", "debug", "info", "warn", "error"};
inline constexpr std::array<std::string_view, 2> kRigBackendNames{"virtual", "can"};
inline constexpr std::array<std::string_view, 2> kCouplingNames{"spring", "rigid"};
inline constexpr std::array<std::string_view, 2> kEncoderLocationNames{"motor_side", "upper_assembly"};
inline constexpr std::array<std::string_view, 2> kEstimatorNames{"foaw", "difference"};
inline constexpr std::array<std::string_view, 2> kFoawFitNames{"end", "best"};  // false / true: best fit
inline constexpr std::array<std::string_view, 3> kSpeedProfileNames{"constant", "ramp", "table"};
inline constexpr std::array<std::string_view, 3> kRiderNames{"hands-off", "torque-script", "balance"};
inline constexpr std::array<std::string_view, 5> kDriveModeNames{"auto", "csv", "pv", "cst", "tq"};

}  // namespace bikesim::config
