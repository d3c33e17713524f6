#pragma once
// Trial protocol files (TOML, documented key by key in docs/protocols.md): read, validate against the safety
// limits of a configuration, and expand into the run's schedule. Every problem is a ConfigError naming the
// file, the key and what is allowed, raised before anything starts.
#include <cstddef>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/core/trial_protocol.hpp"

namespace bikesim::config {

// A problem of a protocol file (a ConfigError: names the file, the key and what is allowed). Tools exit 2 on
// it.
class ProtocolFileError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

struct ProtocolFile {
  std::string path;
  std::string text;  // the file as read (for run.json)
  core::TrialProtocol protocol;
};

inline constexpr std::size_t kProtocolMaxBytes = std::size_t{1} << 20;

// Reads (a regular file only, without blocking, at most kProtocolMaxBytes) and type-checks a protocol file
// (unknown keys, wrong types, missing keys).
[[nodiscard]] ProtocolFile load_protocol(const std::string& path);
// Same from a text (tests); `source` names it in errors.
[[nodiscard]] ProtocolFile parse_protocol(std::string_view toml_text, const std::string& source);

// The limits a protocol must respect: speeds in [0, safety.speed_max_mps], pulses within the safety.perturb_*
// limits.
[[nodiscard]] core::TrialLimits trial_limits(const Config& cfg);

// Expands the protocol at the loop period of `cfg`; a ProtocolError becomes a ConfigError naming the file.
[[nodiscard]] core::TrialSchedule schedule_protocol(const ProtocolFile& file, const Config& cfg);

}  // namespace bikesim::config
