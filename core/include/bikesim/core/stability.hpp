#pragma once
// Eigenvalues of the 4x4 roll/steer system and the critical speeds of the self-stable range
// (Meijaard et al. 2007, section 5: weave speed v_w, capsize speed v_c).
#include <array>
#include <complex>
#include <optional>

#include "bikesim/core/state_space.hpp"

namespace bikesim::core {

// Sorted by real part, then imaginary part (descending), so the output is deterministic.
[[nodiscard]] std::array<std::complex<double>, 4> roll_steer_eigenvalues(const StateSpace& ss, double v);

// Largest real part over the four eigenvalues: > 0 unstable, < 0 asymptotically stable.
[[nodiscard]] double max_real_eigenvalue(const StateSpace& ss, double v);

struct CriticalSpeeds {
  double weave_mps;    // lower end of the self-stable range (weave mode turns stable)
  double capsize_mps;  // upper end (capsize mode turns unstable)
};

// Scans [v_min, v_max] in steps of `scan_step` for sign changes of max_real_eigenvalue and refines
// each by bisection to `tolerance`. Nothing when the bicycle has no self-stable range there.
[[nodiscard]] std::optional<CriticalSpeeds> critical_speeds(const StateSpace& ss, double v_min = 0.0,
                                                            double v_max = 10.0, double scan_step = 0.05,
                                                            double tolerance = 1e-13);

}  // namespace bikesim::core
