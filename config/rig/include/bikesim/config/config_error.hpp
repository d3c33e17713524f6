#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

namespace bikesim::config {

// A configuration problem: names the key (dotted path, with the file), its value and what is allowed.
// bikesimd exits with EX_CONFIG (78) on it. The message is bounded (kMaxMessageBytes, then "... (message
// truncated)"): values are shortened where they are quoted, this is the backstop for anything else.
class ConfigError : public std::runtime_error {
 public:
  static constexpr std::size_t kMaxMessageBytes = 1024;
  explicit ConfigError(const std::string& message) : std::runtime_error(bounded(message)) {}

 private:
  static std::string bounded(const std::string& m) {
    if (m.size() <= kMaxMessageBytes) return m;
    return m.substr(0, kMaxMessageBytes) + "... (message truncated, " + std::to_string(m.size()) + " bytes)";
  }
};

inline constexpr int kExitConfig = 78;  // EX_CONFIG from <sysexits.h>

}  // namespace bikesim::config
