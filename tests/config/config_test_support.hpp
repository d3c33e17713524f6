#pragma once
// Helpers shared by the config tests (test_config.cpp, test_profiles.cpp).
#include <doctest/doctest.h>

#include <string>

#include "bikesim/config/config.hpp"
#include "contains.hpp"

namespace bikesim::config::testing {

// The error message for a config text (fails the test when the text is accepted).
inline std::string error_of(const std::string& text) {
  try {
    (void)parse_config(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("accepted: " << text);
  return {};
}

using bikesim::test::contains;

}  // namespace bikesim::config::testing
