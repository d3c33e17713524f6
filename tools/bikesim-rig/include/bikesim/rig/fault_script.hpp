#pragma once
// Fault injection for the rig emulator, from the command line (--fault "AT_MS ACTION [ARGS]") or a script
// file (one such line per row; '#' comments and blank lines ignored). AT_MS is emulated time since the first
// SYNC the drive answered (SYNC count x cycle period), so a script is deterministic; durations are emulated
// time too.
//   drop-tpdo DURATION_MS       the drive sends no TPDOs
//   wrong-dlc DURATION_MS       the drive's TPDOs are one byte short
//   stop-sensor                 the sensor node goes silent for good (no PDOs, no heartbeat)
//   emcy CODE [REGISTER]        the drive sends EMCY CODE (hex ok) and goes to Fault (quick stop)
//   sdo-abort INDEX CODE        the drive answers the next SDO request touching INDEX (0xFFFF: any) with
//   abort CODE stall-heartbeat DURATION_MS the drive produces no heartbeat reboot                      the
//   drive resets (boot-up message, pre-operational, power stage off)
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bikesim::rig {

enum class FaultAction : std::uint8_t {
  kDropTpdo,
  kWrongDlc,
  kStopSensor,
  kEmcy,
  kSdoAbort,
  kStallHeartbeat,
  kReboot
};

struct FaultEvent {
  double at_ms = 0.0;
  FaultAction action = FaultAction::kReboot;
  double duration_ms = 0.0;  // drop-tpdo, wrong-dlc, stall-heartbeat
  std::uint32_t code = 0;    // emcy error code / SDO abort code
  std::uint32_t arg = 0;     // emcy error register / SDO index
};

const char* fault_action_name(FaultAction a);

// One line; std::nullopt and `error` = "<what is wrong>; allowed: ..." on bad input.
std::optional<FaultEvent> parse_fault_line(std::string_view line, std::string& error);
// A whole script; errors name "<source>:<line>: ...".
std::optional<std::vector<FaultEvent>> parse_fault_script(std::string_view text, std::string_view source,
                                                          std::string& error);

}  // namespace bikesim::rig
