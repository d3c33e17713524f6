#pragma once
#include <stdexcept>
#include <string>

namespace bikesim::config {

// A configuration problem: names the key (dotted path, with the file), its value and what is allowed.
// bikesimd exits with EX_CONFIG (78) on it.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitConfig = 78;  // EX_CONFIG from <sysexits.h>

}  // namespace bikesim::config
