// docs/codes.md is the one table of named codes: every state, fault and rig-health code of the code base has
// its row with the same name, and the rig-health names have the bit values of hal::RigHealth.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "bikesim/core/rig_health_names.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/hal/rig.hpp"
#include "bikesim/ipc/command_outcome.hpp"

using namespace bikesim;

namespace {

std::string codes_doc() {
  std::ifstream in(std::string(BIKESIM_SOURCE_DIR) + "/docs/codes.md");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("docs/codes.md names every state and fault code as the code does") {
  const std::string doc = codes_doc();
  REQUIRE(!doc.empty());
  for (int s = 0; s <= static_cast<int>(core::RunState::kStopped); ++s) {
    const std::string row = "| `state` | " + std::to_string(s) + " | `" +
                            std::string(core::to_string(static_cast<core::RunState>(s))) + "` |";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
  for (int f = 0; f < 256; ++f) {
    const auto name = core::to_string(static_cast<core::FaultCode>(f));
    if (name == "unknown") continue;
    const std::string row = "| `fault_code` | " + std::to_string(f) + " | `" + std::string(name) + "` |";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
}

TEST_CASE("rig-health names: the bits of hal::RigHealth, each in docs/codes.md") {
  const std::string doc = codes_doc();
  CHECK(core::kRigHealthBits[0].first == hal::kSteerAngleStale);
  CHECK(core::kRigHealthBits[1].first == hal::kSteerTorqueStale);
  CHECK(core::kRigHealthBits[2].first == hal::kSpeedStale);
  CHECK(core::kRigHealthBits[3].first == hal::kDriveFault);
  CHECK(core::kRigHealthBits[4].first == hal::kDriveNotEnabled);
  CHECK(core::kRigHealthBits[5].first == hal::kBusError);
  CHECK(core::kRigHealthBits[6].first == hal::kTxOverflow);
  CHECK(core::kRigHealthBits[7].first == hal::kNodeLost);
  CHECK(core::kRigHealthBits[8].first == hal::kSensorOutOfRange);
  for (std::size_t i = 0; i < core::kRigHealthBits.size(); ++i) {
    const auto& [bit, name] = core::kRigHealthBits[i];
    const std::string row = "| `rig_health` | bit " + std::to_string(i) + " (" + std::to_string(bit) +
                            ") | `" + std::string(name) + "` |";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
  CHECK(core::rig_health_names(0) == "ok");
  CHECK(core::rig_health_names(hal::kSteerAngleStale | hal::kSpeedStale) == "steer_angle_stale|speed_stale");
  CHECK(core::rig_health_names(std::uint64_t{1} << 40) == "bit_40");
}

TEST_CASE("control replies: every reject reason in docs/codes.md with its name and text, as the code says") {
  const std::string doc = codes_doc();
  for (int r = 1; r < 256; ++r) {
    const auto reason = static_cast<ipc::RejectReason>(r);
    const std::string_view name = ipc::reason_name(reason);
    if (name == "unknown") continue;
    const std::string row = "| `reason_code` | " + std::to_string(r) + " | `" + std::string(name) + "` | " +
                            std::string(ipc::to_string(reason)) + " |";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
}
