#pragma once
// A synthetic 1 kHz "loop" for the DDS tests, the test publisher and the benchmark: the record of cycle k is
// a pure function of k, so a subscriber can check every received pose against the source sample of its cycle.
#include <time.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::dds::testing {

inline std::uint64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

// Values of cycle k (t = k ms). pitch_rad is NaN: the publisher computes it (as for a daemon without pitch).
inline core::CycleRecord synthetic_record(std::uint64_t cycle) {
  core::CycleRecord r{};
  const double t = static_cast<double>(cycle) * 1e-3;
  r.cycle = cycle;
  r.t_s = t;
  r.v_mps = 4.5 + 0.5 * std::sin(0.7 * t);
  r.psi_rad = 0.05 * t + 0.1 * std::sin(0.3 * t);
  r.phi_rad = 0.08 * std::sin(2.1 * t);
  r.delta_rad = 0.05 * std::cos(3.3 * t);
  r.x_m = 4.5 * t;
  r.y_m = 0.25 * std::sin(0.2 * t);
  r.pitch_rad = std::numeric_limits<double>::quiet_NaN();
  r.rear_wheel_angle_rad = std::fmod(4.5 * t / 0.3, 2.0 * core::kPi);
  r.state = static_cast<std::uint64_t>(core::RunState::kRunning);
  r.fault_code = 0;
  r.overruns = cycle / 100'000;
  r.wake_latency_us = 12.0;
  return r;
}

// The pitch the publisher must send for cycle k's record: the lead's Newton solver on the benchmark geometry.
inline core::PitchSolver benchmark_pitch_solver() {
  return core::PitchSolver(core::MooreGeometry::from_benchmark(core::BicycleParameters::benchmark()));
}

}  // namespace bikesim::dds::testing
