// Fuzz target: the TOML config loader (config/src). Any input either loads into a configuration whose values
// lie in their documented ranges or is refused with a ConfigError; anything else (another exception, a crash,
// a sanitizer report, an unbounded error message) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "bikesim/config/config.hpp"
#include "bikesim/config/config_error.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const bikesim::config::Config c = bikesim::config::parse_config(text, "fuzz.toml");
    FUZZ_CHECK(c.loop.rate_hz >= 100.0 && c.loop.rate_hz <= 10000.0);
    FUZZ_CHECK(c.loop.priority >= 1 && c.loop.priority <= 99);
    FUZZ_CHECK(std::isfinite(c.run.speed_mps) && c.run.speed_mps >= 0.0 &&
               c.run.speed_mps <= c.safety.speed_max_mps);
    for (double x : c.run.initial_state_deg) FUZZ_CHECK(std::isfinite(x));
    FUZZ_CHECK(c.ipc.ring_slots >= 1024 && (c.ipc.ring_slots & (c.ipc.ring_slots - 1)) == 0);
    FUZZ_CHECK(c.ipc.ring_path.find('\0') == std::string::npos);
    FUZZ_CHECK(c.ipc.control_socket.find('\0') == std::string::npos);
    FUZZ_CHECK(c.dds.profile_file.find('\0') == std::string::npos);
  } catch (const bikesim::config::ConfigError& e) {
    // The message names the input, and is bounded: a huge value is never echoed whole.
    const std::string_view what = e.what();
    FUZZ_CHECK(what.rfind("fuzz.toml", 0) == 0);
    FUZZ_CHECK(what.size() <= 4096);
  }
  return 0;
}
