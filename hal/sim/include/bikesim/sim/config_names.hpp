#pragma once
// The config-file spellings of the enums in virtual_rig_config.hpp (the arrays of
// bikesim/config/choice_names.hpp) for printers and command lines. from_name() returns nothing for an unknown
// spelling.
#include <optional>
#include <string_view>

#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

[[nodiscard]] std::string_view name_of(SteeringAssemblyConfig::Coupling v);
[[nodiscard]] std::string_view name_of(SteerEncoderConfig::Location v);
[[nodiscard]] std::string_view name_of(RearWheelEncoderConfig::Estimator v);
[[nodiscard]] std::string_view name_of(SpeedProfileConfig::Kind v);
[[nodiscard]] std::string_view name_of(RiderConfig::Kind v);

[[nodiscard]] std::optional<SteeringAssemblyConfig::Coupling> coupling_from_name(
    std::string_view s);  // "spring" | "rigid"
[[nodiscard]] std::optional<SteerEncoderConfig::Location> encoder_location_from_name(
    std::string_view s);  // "motor_side" | "upper_assembly"
[[nodiscard]] std::optional<RearWheelEncoderConfig::Estimator> estimator_from_name(
    std::string_view s);  // "foaw" | "difference"
[[nodiscard]] std::optional<SpeedProfileConfig::Kind> speed_profile_from_name(
    std::string_view s);  // "constant" | "ramp" | "table"
[[nodiscard]] std::optional<RiderConfig::Kind> rider_from_name(
    std::string_view s);  // "hands-off" | "torque-script" | "balance"

}  // namespace bikesim::sim
