#pragma once
// Bounded reading of an input file given by the user (the config, a torque script): only a regular file,
// opened without blocking (a FIFO or a device never makes the caller wait), at most `max_bytes` read, never
// more memory than that. Errors name the file and say what is allowed.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace bikesim::platform {

struct InputFileResult {
  std::optional<std::string> text;
  std::string error;  // "<path>: <what is wrong>; allowed: a regular file of at most N bytes" when !text
};

// `what` names the input in errors ("config file", "torque script").
[[nodiscard]] InputFileResult read_input_file(const std::string& path, std::size_t max_bytes,
                                              std::string_view what);

// The longest start of `text` of at most `max_bytes` bytes that does not end inside a UTF-8 sequence, so that
// a shortened value stays valid text (and valid JSON) when `text` was.
[[nodiscard]] std::string_view utf8_prefix(std::string_view text, std::size_t max_bytes);

// A value from an input file as it may appear in an error message: at most `max_chars` bytes (then "..." and
// the full size; never cut inside a UTF-8 sequence), control characters as \xNN, so a huge or binary value is
// never echoed whole.
[[nodiscard]] std::string excerpt_for_message(std::string_view value, std::size_t max_chars = 80);

}  // namespace bikesim::platform
