#pragma once
// Helpers of the control-protocol tests (test_control.cpp, test_control_outcomes.cpp): a request line parsed
// with the default limits, and the parser's message for a line it refuses.
#include <string>

#include "bikesim/ipc/control_protocol.hpp"
#include "contains.hpp"

namespace bikesim::ipc::test {

inline Result<ControlRequest> parse(const std::string& line) {
  return parse_control_request(line, ControlLimits{});
}

// The parser's error message, or "<accepted>" when it accepts the line.
inline std::string error_of(const std::string& line) {
  auto r = parse(line);
  return r.ok() ? std::string("<accepted>") : r.error().message;
}

using bikesim::test::contains;

}  // namespace bikesim::ipc::test
