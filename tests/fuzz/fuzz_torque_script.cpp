// Fuzz target: the rider torque-script CSV parser (hal/sim/src/torque_script.cpp). The first byte picks the
// torque column option (default choice, `T_delta_Nm`, `T_Nm`), the rest is the file. Either a script comes
// out whose invariants hold (equal lengths, at least one row, t_s strictly increasing, every value finite) or
// an error that names the input and stays bounded.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bikesim/sim/torque_script.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr std::string_view kColumns[] = {"", "T_delta_Nm", "T_Nm"};
  const std::string_view column = kColumns[data[0] % 3];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const bikesim::sim::TorqueScriptResult r = bikesim::sim::parse_torque_script(text, "fuzz.csv", column);
  if (r.script) {
    const auto& s = *r.script;
    FUZZ_CHECK(!s.t_s.empty() && s.t_s.size() == s.torque_Nm.size());
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      FUZZ_CHECK(std::isfinite(s.t_s[i]) && std::isfinite(s.torque_Nm[i]));
      if (i > 0) FUZZ_CHECK(s.t_s[i] > s.t_s[i - 1]);
    }
  } else {
    FUZZ_CHECK(r.error.rfind("fuzz.csv", 0) == 0);
    FUZZ_CHECK(r.error.size() <= 4096);
  }
  return 0;
}
