#pragma once
// A CLI11 check for a number option that refuses NaN and the infinities. CLI::Range, NonNegativeNumber and
// PositiveNumber compare with < and >, which NaN passes: `--duration nan` used to run forever.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>

namespace bikesim::tools {

// A finite number in (lo, hi] or [lo, hi].
inline CLI::Validator finite_in_range(double lo, bool lo_inclusive, double hi) {
  const std::string allowed = (lo_inclusive ? "[" : "(") + fmt::format("{}, {}]", lo, hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        const bool parsed = CLI::detail::lexical_cast(text, v);
        if (!parsed || !std::isfinite(v) || v < lo || (!lo_inclusive && v == lo) || v > hi)
          return fmt::format("{} is not allowed; allowed: a finite number in {}", text, allowed);
        return {};
      },
      "NUMBER in " + allowed);
}

}  // namespace bikesim::tools
