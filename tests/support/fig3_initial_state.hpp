#pragma once
// The paper's Fig. 3 initial state, as its caption gives it (2 decimals): x0 = (22.72 deg, 13.15 deg, 29.94
// deg/s, 42.86 deg/s), yaw 0; tests/reference/README.md has it at full precision, the first row of
// fig3a-rig-log.csv. Shared by the core tests and bench/core, which start the simulator from it.
#include "bikesim/core/types.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::test {

inline core::Vector5 fig3_x0() {
  using core::kRadPerDeg;
  core::Vector5 x;
  x << 0.0, 22.72 * kRadPerDeg, 13.15 * kRadPerDeg, 29.94 * kRadPerDeg, 42.86 * kRadPerDeg;
  return x;
}

}  // namespace bikesim::test
