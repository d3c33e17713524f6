#pragma once
// The paper's Fig. 3 initial state, as its caption gives it (2 decimals): x0 = (22.72 deg, 13.15 deg, 29.94
// deg/s, 42.86 deg/s), yaw 0; tests/reference/README.md has it at full precision, the first row of
// fig3a-rig-log.csv. Shared by the core and sim tests and bench/core, which start the simulator from it.
#include "bikesim/core/types.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::test {

inline core::Vector5 fig3_x0() {
  using core::kRadPerDeg;
  core::Vector5 x;
  x << 0.0, 22.72 * kRadPerDeg, 13.15 * kRadPerDeg, 29.94 * kRadPerDeg, 42.86 * kRadPerDeg;
  return x;
}

// The same x0 at full precision (tests/reference/README.md): roll 22.72302 deg, steer 13.15809 deg, roll rate
// 29.94748 deg/s, steer rate 42.86906 deg/s; for the comparisons with the rig's log.
inline core::Vector5 fig3_x0_full_precision() {
  using core::kRadPerDeg;
  core::Vector5 x;
  x << 0.0, 22.72302 * kRadPerDeg, 13.15809 * kRadPerDeg, 29.94748 * kRadPerDeg, 42.86906 * kRadPerDeg;
  return x;
}

}  // namespace bikesim::test
