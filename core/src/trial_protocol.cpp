#include "bikesim/core/trial_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace bikesim::core {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::uint64_t to_cycles(double t_s, double dt_s) {
  return static_cast<std::uint64_t>(std::llround(t_s / dt_s));
}

// splitmix64 (Steele, Lea, Flood 2014): decorrelates the seeds of the pulse tables, so adding a phase does
// not reshuffle the pulses of the others.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform integer in [0, n] from 53 random bits; the same on every platform.
std::uint64_t draw(std::mt19937_64& rng, std::uint64_t n) {
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::min(n, static_cast<std::uint64_t>(unit * static_cast<double>(n + 1)));
}

struct Pulse {
  std::uint64_t start, cycles;
  std::size_t table;
};

struct PhaseContext {
  const Phase& phase;
  std::string key;  // "phase[i]"
  std::size_t index;
  std::uint64_t start_cycle, cycles;
  double dt_s;
  const TrialLimits& limits;
  std::uint64_t seed;
};

void check_speed(const std::string& key, double v, const TrialLimits& limits) {
  if (!std::isfinite(v) || v < limits.speed_min_mps || v > limits.speed_max_mps) {
    throw ProtocolError(key, num(v),
                        "must be a speed in [" + num(limits.speed_min_mps) + ", " +
                            num(limits.speed_max_mps) + "] m/s (safety.speed_max_mps)");
  }
}

void add_speed_actions(const PhaseContext& c, std::vector<TrialAction>& out) {
  const Phase& p = c.phase;
  TrialAction a;
  a.kind = TrialActionKind::kSetSpeed;
  a.phase = c.index;
  if (p.speed_mps) {
    check_speed(c.key + ".speed_mps", *p.speed_mps, c.limits);
    a.offset_cycle = c.start_cycle;
    a.speed_mps = *p.speed_mps;
    out.push_back(a);
    return;
  }
  if (p.speed_profile.empty()) return;  // keeps the speed it had
  for (std::size_t i = 0; i < p.speed_profile.size(); ++i) {
    const std::string key = c.key + ".speed_profile[" + std::to_string(i) + "]";
    const auto& [t, v] = p.speed_profile[i];
    check_speed(key, v, c.limits);
    if (!(t >= 0.0 && t <= p.duration_s) || (i > 0 && !(t > p.speed_profile[i - 1][0]))) {
      throw ProtocolError(
          key, "[" + num(t) + ", " + num(v) + "]",
          "times must increase strictly and lie within the phase, [0, " + num(p.duration_s) + "] s");
    }
  }
  const std::uint64_t step = std::max<std::uint64_t>(1, to_cycles(p.speed_update_s, c.dt_s));
  for (std::uint64_t k = 0; k < c.cycles; k += step) {
    const double t = static_cast<double>(k) * c.dt_s;
    const auto& pts = p.speed_profile;
    double v = t <= pts.front()[0] ? pts.front()[1] : pts.back()[1];
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (t >= pts[i - 1][0] && t <= pts[i][0]) {
        v = pts[i - 1][1] + (pts[i][1] - pts[i - 1][1]) * (t - pts[i - 1][0]) / (pts[i][0] - pts[i - 1][0]);
        break;
      }
    }
    if (!out.empty() && out.back().kind == TrialActionKind::kSetSpeed && out.back().phase == c.index &&
        out.back().speed_mps == v)
      continue;  // no change: no command
    a.offset_cycle = c.start_cycle + k;
    a.speed_mps = v;
    out.push_back(a);
  }
}

// Start cycles (relative to the phase) of one pulse table; checks amplitude, duration, times and fit.
std::vector<std::uint64_t> pulse_starts(const PhaseContext& c, const PulseSchedule& s, const std::string& key,
                                        std::uint64_t pulse_cycles, std::mt19937_64& rng) {
  const std::uint64_t last_start = c.cycles - pulse_cycles;  // the pulse ends within the phase
  const double last_start_s = static_cast<double>(last_start) * c.dt_s;
  std::vector<std::uint64_t> starts;
  if (!s.times_s.empty()) {
    for (std::size_t i = 0; i < s.times_s.size(); ++i) {
      const double t = s.times_s[i];
      if (!(t >= 0.0) || to_cycles(t, c.dt_s) > last_start) {
        throw ProtocolError(
            key + ".times_s[" + std::to_string(i) + "]", num(t),
            "a pulse must start and end within its phase: start in [0, " + num(last_start_s) + "] s");
      }
      starts.push_back(to_cycles(t, c.dt_s));
    }
    return starts;
  }
  const double b_s = s.window_s[1] < 0.0 ? last_start_s : s.window_s[1];
  if (!(s.window_s[0] >= 0.0) || !(b_s >= s.window_s[0]) || to_cycles(b_s, c.dt_s) > last_start) {
    throw ProtocolError(
        key + ".window_s", "[" + num(s.window_s[0]) + ", " + num(s.window_s[1]) + "]",
        "pulse starts must lie within [0, " + num(last_start_s) + "] s of the phase, as [a, b] with a <= b");
  }
  const std::uint64_t a = to_cycles(s.window_s[0], c.dt_s), b = to_cycles(b_s, c.dt_s);
  const auto gap = static_cast<std::uint64_t>(std::ceil(s.min_gap_s / c.dt_s - 1e-9));
  const std::uint64_t pitch = pulse_cycles + gap;
  const auto n = static_cast<std::uint64_t>(s.count);
  const std::uint64_t fit = (b - a) / pitch + 1;
  if (n > fit) {
    throw ProtocolError(key + ".count", std::to_string(n),
                        "at most " + std::to_string(fit) + " pulses of " + num(s.duration_s) +
                            " s with min_gap_s = " + num(s.min_gap_s) + " fit into the window [" +
                            num(static_cast<double>(a) * c.dt_s) + ", " + num(b_s) + "] s");
  }
  // Uniform over all admissible placements: n sorted draws in [0, slack], then spread by the pitch.
  const std::uint64_t slack = (b - a) - (n - 1) * pitch;
  for (std::uint64_t i = 0; i < n; ++i) starts.push_back(draw(rng, slack));
  std::sort(starts.begin(), starts.end());
  for (std::uint64_t i = 0; i < n; ++i) starts[i] += a + i * pitch;
  return starts;
}

void add_pulse_actions(const PhaseContext& c, std::vector<TrialAction>& out) {
  std::vector<Pulse> all;
  for (std::size_t j = 0; j < c.phase.pulses.size(); ++j) {
    const PulseSchedule& s = c.phase.pulses[j];
    const std::string key = c.key + ".pulse[" + std::to_string(j) + "]";
    const double max_Nm = s.axis == PulseAxis::kRoll ? c.limits.roll_max_Nm : c.limits.steer_max_Nm;
    if (!std::isfinite(s.amplitude_Nm) || s.amplitude_Nm == 0.0 || std::abs(s.amplitude_Nm) > max_Nm) {
      throw ProtocolError(key + ".amplitude_Nm", num(s.amplitude_Nm),
                          std::string("must be non-zero with |amplitude| <= ") + num(max_Nm) +
                              " N m (safety.perturb_" + to_string(s.axis) + "_max_Nm)");
    }
    const std::uint64_t pulse_cycles = to_cycles(s.duration_s, c.dt_s);
    if (!(s.duration_s <= c.limits.pulse_duration_max_s) || pulse_cycles < 1 || pulse_cycles > c.cycles) {
      throw ProtocolError(key + ".duration_s", num(s.duration_s),
                          "must be in [" + num(c.dt_s) + ", " +
                              num(std::min(c.limits.pulse_duration_max_s, c.phase.duration_s)) +
                              "] s (one cycle .. safety.perturb_duration_max_s, within the phase)");
    }
    std::mt19937_64 rng(mix(c.seed ^ mix((c.index << 20) + j)));
    const auto starts = pulse_starts(c, s, key, pulse_cycles, rng);
    for (const std::uint64_t start : starts) {
      TrialAction a;
      a.kind = TrialActionKind::kPerturb;
      a.phase = c.index;
      a.offset_cycle = c.start_cycle + start;
      a.axis = s.axis;
      a.shape = s.shape;
      a.duration_cycles = pulse_cycles;
      a.amplitude_Nm = s.random_sign && (rng() >> 63) ? -s.amplitude_Nm : s.amplitude_Nm;
      out.push_back(a);
      all.push_back({start, pulse_cycles, j});
    }
  }
  std::sort(all.begin(), all.end(), [](const Pulse& x, const Pulse& y) { return x.start < y.start; });
  for (std::size_t i = 1; i < all.size(); ++i) {
    if (all[i].start < all[i - 1].start + all[i - 1].cycles) {
      throw ProtocolError(c.key + ".pulse[" + std::to_string(all[i].table) + "]",
                          "a pulse at " + num(static_cast<double>(all[i].start) * c.dt_s) + " s",
                          "overlaps the pulse of " + c.key + ".pulse[" + std::to_string(all[i - 1].table) +
                              "] at " + num(static_cast<double>(all[i - 1].start) * c.dt_s) +
                              " s; the loop applies one pulse at a time (separate the windows or times)");
    }
  }
}

}  // namespace

TrialSchedule expand_protocol(const TrialProtocol& protocol, double dt_s, const TrialLimits& limits) {
  if (protocol.phases.empty())
    throw ProtocolError("phase", "none", "a protocol needs at least one [[phase]]");
  TrialSchedule out;
  double end_s = 0.0;
  for (std::size_t i = 0; i < protocol.phases.size(); ++i) {
    const Phase& p = protocol.phases[i];
    const std::string key = "phase[" + std::to_string(i) + "]";
    const double start_s = p.start_s.value_or(end_s);
    if (start_s < end_s - 1e-9) {
      throw ProtocolError(key + ".start_s", num(start_s),
                          "overlaps phase[" + std::to_string(i - 1) + "] '" + protocol.phases[i - 1].name +
                              "', which ends at " + num(end_s) + " s; must be >= " + num(end_s));
    }
    if (!(p.duration_s > 0.0) || to_cycles(p.duration_s, dt_s) < 1) {
      throw ProtocolError(key + ".duration_s", num(p.duration_s), "must be positive (at least one cycle)");
    }
    const PhaseContext c{
        p, key, i, to_cycles(start_s, dt_s), to_cycles(p.duration_s, dt_s), dt_s, limits, protocol.seed};
    out.markers.push_back({c.start_cycle, "phase " + p.name});
    out.phase_start_cycles.push_back(c.start_cycle);
    if (p.reset) {
      TrialAction a;
      a.kind = TrialActionKind::kReset;
      a.phase = i;
      a.offset_cycle = c.start_cycle;
      a.has_x0 = p.reset_x0_deg.has_value();
      if (a.has_x0) a.x0_deg = *p.reset_x0_deg;
      out.actions.push_back(a);
    }
    add_speed_actions(c, out.actions);
    add_pulse_actions(c, out.actions);
    end_s = start_s + p.duration_s;
    out.total_cycles = c.start_cycle + c.cycles;
  }
  for (std::size_t i = 0; i < protocol.markers.size(); ++i) {
    const Marker& m = protocol.markers[i];
    if (!(m.time_s >= 0.0) || to_cycles(m.time_s, dt_s) > out.total_cycles) {
      throw ProtocolError(
          "marker[" + std::to_string(i) + "].time_s", num(m.time_s),
          "must be within the trial, [0, " + num(static_cast<double>(out.total_cycles) * dt_s) + "] s");
    }
    out.markers.push_back({to_cycles(m.time_s, dt_s), m.name});
  }
  const auto by_cycle = [](const auto& x, const auto& y) { return x.offset_cycle < y.offset_cycle; };
  std::stable_sort(out.actions.begin(), out.actions.end(), by_cycle);
  std::stable_sort(out.markers.begin(), out.markers.end(), by_cycle);
  return out;
}

}  // namespace bikesim::core
