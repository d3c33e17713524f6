#pragma once
// What a SocketCanBus set-up call threw, so that a test can check its kind and its text.
#include <optional>
#include <string>

#include "bikesim/can/socketcan_error.hpp"

namespace bikesim::can::testing {

// The SocketCanSetupError `call` threw; nullopt when it returned.
template <class Call>
std::optional<SocketCanSetupError> setup_error_of(Call&& call) {
  try {
    call();
  } catch (const SocketCanSetupError& e) {
    return e;
  }
  return std::nullopt;
}

// Whether the text of `error` contains `part` (false without an error).
inline bool says(const std::optional<SocketCanSetupError>& error, const std::string& part) {
  return error && std::string(error->what()).find(part) != std::string::npos;
}

}  // namespace bikesim::can::testing
