#include "bikesim/sim/config_names.hpp"

#include <cstddef>

#include "bikesim/config/choice_names.hpp"

namespace bikesim::sim {
namespace {

template <typename E, std::size_t N>
std::string_view name(E v, const std::array<std::string_view, N>& names) {
  return names[static_cast<std::size_t>(v)];
}
template <typename E, std::size_t N>
std::optional<E> from_name(std::string_view s, const std::array<std::string_view, N>& names) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == s) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace

std::string_view name_of(SteeringAssemblyConfig::Coupling v) { return name(v, config::kCouplingNames); }
std::string_view name_of(SteerEncoderConfig::Location v) { return name(v, config::kEncoderLocationNames); }
std::string_view name_of(RearWheelEncoderConfig::Estimator v) { return name(v, config::kEstimatorNames); }
std::string_view name_of(SpeedProfileConfig::Kind v) { return name(v, config::kSpeedProfileNames); }
std::string_view name_of(RiderConfig::Kind v) { return name(v, config::kRiderNames); }

std::optional<SteeringAssemblyConfig::Coupling> coupling_from_name(std::string_view s) {
  return from_name<SteeringAssemblyConfig::Coupling>(s, config::kCouplingNames);
}
std::optional<SteerEncoderConfig::Location> encoder_location_from_name(std::string_view s) {
  return from_name<SteerEncoderConfig::Location>(s, config::kEncoderLocationNames);
}
std::optional<RearWheelEncoderConfig::Estimator> estimator_from_name(std::string_view s) {
  return from_name<RearWheelEncoderConfig::Estimator>(s, config::kEstimatorNames);
}
std::optional<SpeedProfileConfig::Kind> speed_profile_from_name(std::string_view s) {
  return from_name<SpeedProfileConfig::Kind>(s, config::kSpeedProfileNames);
}
std::optional<RiderConfig::Kind> rider_from_name(std::string_view s) {
  return from_name<RiderConfig::Kind>(s, config::kRiderNames);
}

}  // namespace bikesim::sim
