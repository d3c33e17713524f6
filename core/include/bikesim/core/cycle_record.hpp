#pragma once
// One 1 kHz cycle's sample: the payload of a state-ring slot, one CSV row of a recording, the source of a DDS
// pose. Every field is one 8-byte word (double or uint64) so the ring can copy it as relaxed atomic words.
// The first 19 columns are the CSV schema of docs/design.md §10; more follow. The field list is the single
// source of truth for the struct, the CSV header and the ring's schema hash (X-macro).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace bikesim::core {

// X(type, name, csv_column)
#define BIKESIM_CYCLE_RECORD_FIELDS(X)                    \
  X(double, t_s, "t_s")                                   \
  X(std::uint64_t, cycle, "cycle")                        \
  X(double, v_mps, "v_mps")                               \
  X(double, psi_rad, "psi_rad")                           \
  X(double, phi_rad, "phi_rad")                           \
  X(double, delta_rad, "delta_rad")                       \
  X(double, phidot_radps, "phidot_radps")                 \
  X(double, deltadot_radps, "deltadot_radps")             \
  X(double, x_m, "x_m")                                   \
  X(double, y_m, "y_m")                                   \
  X(double, pitch_rad, "pitch_rad")                       \
  X(double, T_phi_Nm, "T_phi_Nm")                         \
  X(double, T_delta_Nm, "T_delta_Nm")                     \
  X(double, T_sensor_Nm, "T_sensor_Nm")                   \
  X(double, delta_meas_rad, "delta_meas_rad")             \
  X(double, deltadot_cmd_radps, "deltadot_cmd_radps")     \
  X(std::uint64_t, state, "state")                        \
  X(double, wake_latency_us, "wake_latency_us")           \
  X(double, compute_us, "compute_us")                     \
  X(double, v_meas_mps, "v_meas_mps")                     \
  X(double, motor_torque_Nm, "motor_torque_Nm")           \
  X(double, rear_wheel_angle_rad, "rear_wheel_angle_rad") \
  X(std::uint64_t, rig_health, "rig_health")              \
  X(std::uint64_t, fault_code, "fault_code")              \
  X(std::uint64_t, command_ack, "command_ack")            \
  X(std::uint64_t, overruns, "overruns")                  \
  X(std::uint64_t, stamp_ns, "stamp_ns")

struct CycleRecord {
#define BIKESIM_DECLARE_FIELD(type, name, column) type name = 0;
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_DECLARE_FIELD)
#undef BIKESIM_DECLARE_FIELD
};

inline constexpr std::size_t kCycleRecordWords = sizeof(CycleRecord) / sizeof(std::uint64_t);
static_assert(sizeof(CycleRecord) % sizeof(std::uint64_t) == 0, "CycleRecord must be whole 8-byte words");
static_assert(std::is_trivially_copyable_v<CycleRecord>);
static_assert(std::is_standard_layout_v<CycleRecord>);

// `stamp_ns` is CLOCK_REALTIME at the end of the cycle's computation (for cross-process latency);
// `t_s` is seconds since the run started (cycle * dt, see cycle_time_s).

// t_s of a cycle: the double nearest to the exact decimal cycle * dt when dt is a whole number of
// nanoseconds, so the shortest round-trip form of t_s is that decimal (cycle 1 at 1 kHz is written 0.001, not
// 0.0010000000000000002).
[[nodiscard]] inline double cycle_time_s(std::uint64_t cycle, double dt_s) {
  const double dt_ns = dt_s * 1e9;
  const double whole_ns = std::round(dt_ns);
  if (std::abs(dt_ns - whole_ns) > 1e-6 || whole_ns <= 0.0) return static_cast<double>(cycle) * dt_s;
  // Both operands exact (below 2^53), so the quotient is correctly rounded.
  return static_cast<double>(cycle * static_cast<std::uint64_t>(whole_ns)) / 1e9;
}

}  // namespace bikesim::core
