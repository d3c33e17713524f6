#pragma once
// A rider torque script: (t, T) rows read from a CSV file before the loop starts (the only I/O of hal/sim).
//
// Format: a header row naming the columns, then one row per sample, comma separated. The time column is `t_s`
// [s, strictly increasing]; the torque column is chosen by name (default: `T_Nm` if present, else
// `T_delta_Nm`, the column of the fig3a log format `t_s,yaw_deg,phi_deg,...,T_phi_Nm,T_delta_Nm`). Every row
// must have as many fields as the header and every field must be a finite number. Empty lines at the end are
// ignored; '#' lines are comments. A leading UTF-8 byte order mark is skipped. Values quoted in errors are
// shortened (never echoed whole).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bikesim::sim {

struct TorqueScript {
  std::vector<double> t_s;
  std::vector<double> torque_Nm;
  std::string source;  // file name, for messages
  std::string column;  // the torque column used
};

struct TorqueScriptResult {
  std::optional<TorqueScript> script;
  std::string error;  // "<file>:<line>:<column>: <what>; allowed: <what is allowed>" when !script
};

// Parses CSV text; `source` names it in errors; `column` empty = default choice (see above).
[[nodiscard]] TorqueScriptResult parse_torque_script(std::string_view text, std::string_view source,
                                                     std::string_view column = {});
// The largest torque script read: 256 MiB (an hour at 1 kHz of a 27-column recording is about 1.4 GB, of two
// columns about 70 MB; a script is normally seconds to minutes long).
inline constexpr std::size_t kTorqueScriptMaxBytes = std::size_t{256} << 20;

// Reads (a regular file only, without blocking, at most kTorqueScriptMaxBytes; see
// bikesim/platform/input_file.hpp) and parses a file.
[[nodiscard]] TorqueScriptResult load_torque_script(const std::string& path, std::string_view column = {});

}  // namespace bikesim::sim
