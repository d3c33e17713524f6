#pragma once
// `bikesim model`: matrices, eigenvalues per speed, weave and capsize speeds of a parameter set.
#include <string>

#include "bikesim/core/bicycle_parameters.hpp"

namespace bikesim::tools {

struct ModelOptions {
  std::string config_path;  // empty: the benchmark parameters
  std::string speeds = "0:10:0.5";
  bool json = false;
};

int run_model(const ModelOptions& options);

// "A:B:STEP" -> start, stop, step; throws std::invalid_argument naming the input and the expected form.
struct SpeedRange {
  double start, stop, step;
};
SpeedRange parse_speed_range(const std::string& text);

}  // namespace bikesim::tools
