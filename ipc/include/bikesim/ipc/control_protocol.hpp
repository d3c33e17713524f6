#pragma once
// The control protocol (docs/design.md §8): one JSON object per line, e.g.
//   {"cmd":"set_speed","speed_mps":4.5}
//   {"cmd":"reset"}                      {"cmd":"reset","x0_deg":[5,0,0,0]}   (phi, delta [deg], phidot,
//   deltadot [deg/s])
//   {"cmd":"perturb","kind":"roll","amplitude_Nm":20,"duration_s":0.1}
//   {"cmd":"pause"} {"cmd":"resume"} {"cmd":"clear_fault"} {"cmd":"shutdown"} {"cmd":"status"}
// Every command may also carry "id" (an integer or short string, echoed in its reply), "deadline_ns"
// (CLOCK_MONOTONIC of the host: the loop drops the command if it takes it later) and "at_cycle" (applied
// before that cycle's sample); docs/design.md §14. The reply comes when the loop has decided
// (outcome_response):
//   {"ok":true,"cmd":"pause","seq":7,"outcome":"applied","cycle":1234}   ("no change" likewise)
//   {"ok":false,"cmd":"resume","seq":8,"outcome":"rejected","reason_code":"fault_latched","error":"..."}
// A request that cannot be parsed: {"ok":false,"error":"..."} naming the field and allowed range.
// Unknown fields are errors (never silently ignored).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"
#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"
#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

// Allowed ranges of the command parameters (the daemon fills these from its config).
struct ControlLimits {
  double min_speed_mps = 0.0;
  double max_speed_mps = 10.0;
  double max_roll_perturbation_Nm = 50.0;    // |amplitude_Nm| of a roll-torque pulse
  double max_steer_perturbation_Nm = 10.0;   // |amplitude_Nm| of a steer-torque pulse
  double max_perturbation_duration_s = 2.0;  // duration_s in (0, max]
  double max_reset_angle_deg = 45.0;         // |phi|, |delta| of x0_deg
  double max_reset_rate_degps = 180.0;       // |phidot|, |deltadot| of x0_deg
};

inline constexpr std::size_t kMaxControlLineBytes = 4096;

struct ControlRequest {
  bool is_status = false;  // answered by the socket thread, not queued
  ControlCommand command;  // kind != kNone unless is_status; seq still 0 (the server assigns it)
  nlohmann::json id;       // the request's "id" (null if none), echoed in its reply
};

// Parses and validates one line (without its '\n'). Errors are ready to send as {"ok":false,"error":message}.
[[nodiscard]] Result<ControlRequest> parse_control_request(std::string_view line,
                                                           const ControlLimits& limits);

// The request line for a command (what bikesimctl sends); x0 is converted back to degrees.
[[nodiscard]] nlohmann::json command_to_json(const ControlCommand& command);

// {"ok":false,"error":message}
[[nodiscard]] std::string error_response(std::string_view message);

// The reply to a command once the loop decided it (see the top of this file); `id` null: none.
[[nodiscard]] nlohmann::json outcome_response(CommandKind kind, const CommandOutcome& outcome,
                                              const nlohmann::json& id);

// --- status

// What a status answer needs besides the newest sample and the counters.
struct StatusContext {
  bool has_sample = false;  // false: the loop has not published anything yet
  std::uint64_t generation = 0;
  std::uint64_t writer_pid = 0;
  std::uint64_t heartbeat_age_ns = 0;
  std::uint64_t period_ns = 0;
  std::uint64_t now_realtime_ns = 0;  // for uptime = now - counters.start_realtime_ns
  std::uint64_t published = 0;        // ring head
};

// Wake-up latency percentile [us] from the 1-us histogram: the upper edge of the bin where the cumulative
// count reaches q * total (q in [0, 1]); 0 if the histogram is empty.
[[nodiscard]] double latency_percentile_us(const core::LoopCounters& counters, double q);
[[nodiscard]] std::uint64_t latency_sample_count(const core::LoopCounters& counters);

// The status object (without "ok"): state, speed, roll/steer [deg], fault, loop statistics, uptime. Used by
// the socket's `status` answer and by `bikesimctl status --json`.
[[nodiscard]] nlohmann::json status_json(const core::CycleRecord& latest, const core::LoopCounters& counters,
                                         const StatusContext& context);

}  // namespace bikesim::ipc
