#pragma once
// candump -L log lines ("(1702345.123456) vcan0 181#3702000000FF", RTR "701#R") to frames and back, and a
// CANopen decoder naming each frame of this project's bus (NMT, SYNC, EMCY, PDOs, SDO, heartbeat).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "bikesim/can/can_frame.hpp"
#include "bikesim/can/can_rig_config.hpp"

namespace bikesim::rig {

// One candump line: the frame (timestamp_ns from its seconds) and the interface it was logged on.
struct CandumpEntry {
  can::CanFrame frame;
  std::string interface;
};

// A parsed line, or the message naming the line, what is wrong and what is allowed (the interface of
// ipc::Result: ok(), value(), error(); a tool's input, not set-up, so no exception).
class [[nodiscard]] CandumpParse {
 public:
  CandumpParse(CandumpEntry entry) : entry_(std::move(entry)) {}  // NOLINT(google-explicit-constructor)
  static CandumpParse failure(std::string message) { return CandumpParse(std::move(message)); }
  [[nodiscard]] bool ok() const { return entry_.has_value(); }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] const CandumpEntry& value() const { return *entry_; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  explicit CandumpParse(std::string message) : error_(std::move(message)) {}
  std::optional<CandumpEntry> entry_;
  std::string error_;
};

CandumpParse parse_candump_line(std::string_view line);
std::string format_candump_line(const can::CanFrame& f, std::string_view interface);

// "SYNC", "RPDO1 drive controlword=0x000F target_velocity=24192", "SDO drive -> master abort 0x06020000
// (...)".
std::string describe_canopen_frame(const can::CanFrame& f, const can::CanRigConfig& cfg);

}  // namespace bikesim::rig
