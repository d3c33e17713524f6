#pragma once
// A trial protocol (docs/protocols.md): phases with a speed set-point or profile and a schedule of torque
// pulses, plus named markers. expand_protocol() turns it into the exact list of timed actions of one run:
// every command with the cycle (counted from the trial's first cycle) at which the loop must apply it. Pure:
// no I/O, deterministic for a given seed on every platform (own uniform draw from std::mt19937_64, not
// std::uniform_*_distribution).
#include <array>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/core/pulse_shape.hpp"

namespace bikesim::core {

enum class PulseAxis : std::uint8_t { kRoll = 0, kSteer = 1 };

[[nodiscard]] constexpr const char* to_string(PulseAxis a) {
  return a == PulseAxis::kRoll ? "roll" : "steer";
}

// One [[phase.pulse]] table: pulses of one axis, amplitude, duration and shape, at fixed or random times.
struct PulseSchedule {
  PulseAxis axis = PulseAxis::kRoll;
  PulseShape shape = PulseShape::kRectangular;
  double amplitude_Nm = 0.0;  // signed; with random_sign the sign of each pulse is drawn
  double duration_s = 0.1;
  std::vector<double> times_s;                // fixed start times, relative to the phase start
  int count = 0;                              // random: this many pulses (times_s empty)
  std::array<double, 2> window_s{0.0, -1.0};  // random: starts within [a, b] s of the phase; b < 0: phase end
  double min_gap_s = 0.0;                     // random: end of one pulse to the start of the next, at least
  bool random_sign = false;
};

struct Phase {
  std::string name;
  std::optional<double> start_s;  // default: the end of the previous phase (trial time)
  double duration_s = 0.0;
  std::optional<double> speed_mps;                    // a set-point at the phase start, or
  std::vector<std::array<double, 2>> speed_profile;   // [t_s relative to the phase, v_mps], linear in between
  double speed_update_s = 0.1;                        // profile: one set_speed per this interval
  bool reset = false;                                 // reset the virtual bicycle at the phase start
  std::optional<std::array<double, 4>> reset_x0_deg;  // ... to this state (deg, deg/s)
  std::vector<PulseSchedule> pulses;
};

struct Marker {
  std::string name;
  double time_s = 0.0;  // trial time
};

struct TrialProtocol {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  std::vector<Phase> phases;
  std::vector<Marker> markers;
};

enum class TrialActionKind : std::uint8_t { kSetSpeed, kReset, kPerturb };

[[nodiscard]] constexpr const char* to_string(TrialActionKind k) {
  switch (k) {
    case TrialActionKind::kSetSpeed: return "set_speed";
    case TrialActionKind::kReset: return "reset";
    case TrialActionKind::kPerturb: return "perturb";
  }
  return "unknown";
}

// One command of a run, at `offset_cycle` cycles after the trial's first cycle.
struct TrialAction {
  std::uint64_t offset_cycle = 0;
  TrialActionKind kind = TrialActionKind::kSetSpeed;
  std::size_t phase = 0;
  double speed_mps = 0.0;  // kSetSpeed
  bool has_x0 = false;     // kReset
  std::array<double, 4> x0_deg{};
  PulseAxis axis = PulseAxis::kRoll;  // kPerturb
  PulseShape shape = PulseShape::kRectangular;
  double amplitude_Nm = 0.0;  // signed (after the random sign)
  std::uint64_t duration_cycles = 0;
};

struct TrialMarker {
  std::uint64_t offset_cycle = 0;
  std::string name;  // phase starts are markers too: "phase NAME"
};

struct TrialSchedule {
  std::uint64_t total_cycles = 0;    // the trial's length; cycles [0, total_cycles)
  std::vector<TrialAction> actions;  // sorted by offset_cycle (stable: the protocol's order within a cycle)
  std::vector<TrialMarker> markers;  // sorted by offset_cycle
  std::vector<std::uint64_t> phase_start_cycles;  // one per phase
};

struct TrialLimits {
  double speed_min_mps = 0.0, speed_max_mps = 10.0;
  double roll_max_Nm = 100.0, steer_max_Nm = 10.0, pulse_duration_max_s = 2.0;
};

class ProtocolError : public std::exception {
 public:
  ProtocolError(std::string key, std::string value, std::string allowed)
      : key_(std::move(key)),
        value_(std::move(value)),
        allowed_(std::move(allowed)),
        what_(key_ + " = " + value_ + ": " + allowed_) {}
  [[nodiscard]] const char* what() const noexcept override { return what_.c_str(); }
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  std::string key_, value_, allowed_, what_;
};

// Throws ProtocolError naming the key (e.g. "phase[1].pulse[0].count") and what is allowed when the protocol
// cannot run: overlapping phases or pulses, pulses outside their phase or beyond `limits`, random pulses that
// do not fit.
[[nodiscard]] TrialSchedule expand_protocol(const TrialProtocol& protocol, double dt_s,
                                            const TrialLimits& limits);

}  // namespace bikesim::core
