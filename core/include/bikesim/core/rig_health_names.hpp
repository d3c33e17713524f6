#pragma once
// Names of the rig-health bits of CycleRecord::rig_health (the values of hal::RigHealth, checked against it
// in tests/tools/test_codes_doc.cpp) for status, watch, CSV metadata and run.json; one table in
// docs/codes.md.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace bikesim::core {

inline constexpr std::array<std::pair<std::uint64_t, std::string_view>, 9> kRigHealthBits{{
    {1u << 0, "steer_angle_stale"},
    {1u << 1, "steer_torque_stale"},
    {1u << 2, "speed_stale"},
    {1u << 3, "drive_fault"},
    {1u << 4, "drive_not_enabled"},
    {1u << 5, "bus_error"},
    {1u << 6, "tx_overflow"},
    {1u << 7, "node_lost"},
    {1u << 8, "sensor_out_of_range"},
}};

// "ok" for 0, else the set bits' names joined by '|' (unknown bits as "bit_N").
[[nodiscard]] inline std::string rig_health_names(std::uint64_t bits) {
  if (bits == 0) return "ok";
  std::string out;
  for (int i = 0; i < 64; ++i) {
    const std::uint64_t bit = std::uint64_t{1} << i;
    if (!(bits & bit)) continue;
    if (!out.empty()) out += '|';
    std::string_view name;
    for (const auto& [b, n] : kRigHealthBits)
      if (b == bit) name = n;
    out += name.empty() ? "bit_" + std::to_string(i) : std::string(name);
  }
  return out;
}

}  // namespace bikesim::core
