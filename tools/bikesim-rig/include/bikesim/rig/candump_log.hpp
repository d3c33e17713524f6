#pragma once
// candump -L log lines ("(1702345.123456) vcan0 181#3702000000FF", RTR "701#R") to frames and back, and a
// CANopen decoder naming each frame of this project's bus (NMT, SYNC, EMCY, PDOs, SDO, heartbeat).
#include <cstdint>
#include <string>
#include <string_view>

#include "bikesim/can/can_frame.hpp"
#include "bikesim/can/can_rig_config.hpp"

namespace bikesim::rig {

// False with `error` naming what is wrong (and what is allowed) for a malformed line.
bool parse_candump_line(std::string_view line, can::CanFrame& out, std::string& interface, std::string& error);
std::string format_candump_line(const can::CanFrame& f, std::string_view interface);

// "SYNC", "RPDO1 drive controlword=0x000F target_velocity=24192", "SDO drive -> master abort 0x06020000 (...)".
std::string describe_canopen_frame(const can::CanFrame& f, const can::CanRigConfig& cfg);

}  // namespace bikesim::rig
