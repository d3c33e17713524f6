#include "bikesim/sim/config_names.hpp"

namespace bikesim::sim {

std::string_view name_of(SteeringAssemblyConfig::Coupling v) {
  return v == SteeringAssemblyConfig::Coupling::kRigid ? "rigid" : "spring";
}
std::string_view name_of(SteerEncoderConfig::Location v) {
  return v == SteerEncoderConfig::Location::kUpperAssembly ? "upper_assembly" : "motor_side";
}
std::string_view name_of(RearWheelEncoderConfig::Estimator v) {
  return v == RearWheelEncoderConfig::Estimator::kDifference ? "difference" : "foaw";
}
std::string_view name_of(SpeedProfileConfig::Kind v) {
  switch (v) {
    case SpeedProfileConfig::Kind::kRamp: return "ramp";
    case SpeedProfileConfig::Kind::kTable: return "table";
    case SpeedProfileConfig::Kind::kConstant: break;
  }
  return "constant";
}
std::string_view name_of(RiderConfig::Kind v) {
  switch (v) {
    case RiderConfig::Kind::kTorqueScript: return "torque-script";
    case RiderConfig::Kind::kBalance: return "balance";
    case RiderConfig::Kind::kHandsOff: break;
  }
  return "hands-off";
}

std::optional<SteeringAssemblyConfig::Coupling> coupling_from_name(std::string_view s) {
  if (s == "spring") return SteeringAssemblyConfig::Coupling::kSpring;
  if (s == "rigid") return SteeringAssemblyConfig::Coupling::kRigid;
  return std::nullopt;
}
std::optional<SteerEncoderConfig::Location> encoder_location_from_name(std::string_view s) {
  if (s == "motor_side") return SteerEncoderConfig::Location::kMotorSide;
  if (s == "upper_assembly") return SteerEncoderConfig::Location::kUpperAssembly;
  return std::nullopt;
}
std::optional<RearWheelEncoderConfig::Estimator> estimator_from_name(std::string_view s) {
  if (s == "foaw") return RearWheelEncoderConfig::Estimator::kFoaw;
  if (s == "difference") return RearWheelEncoderConfig::Estimator::kDifference;
  return std::nullopt;
}
std::optional<SpeedProfileConfig::Kind> speed_profile_from_name(std::string_view s) {
  if (s == "constant") return SpeedProfileConfig::Kind::kConstant;
  if (s == "ramp") return SpeedProfileConfig::Kind::kRamp;
  if (s == "table") return SpeedProfileConfig::Kind::kTable;
  return std::nullopt;
}
std::optional<RiderConfig::Kind> rider_from_name(std::string_view s) {
  if (s == "hands-off") return RiderConfig::Kind::kHandsOff;
  if (s == "torque-script") return RiderConfig::Kind::kTorqueScript;
  if (s == "balance") return RiderConfig::Kind::kBalance;
  return std::nullopt;
}

}  // namespace bikesim::sim
