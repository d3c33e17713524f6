#include "bikesim/can/canopen_ids.hpp"

namespace bikesim::can {

const char* nmt_state_name(NmtState s) {
  switch (s) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre-operational";
    case NmtState::kUnknown: return "unknown (no heartbeat yet)";
  }
  return "invalid NMT state";
}

const char* nmt_command_name(NmtCommand c) {
  switch (c) {
    case NmtCommand::kStart: return "start remote node";
    case NmtCommand::kStop: return "stop remote node";
    case NmtCommand::kEnterPreOperational: return "enter pre-operational";
    case NmtCommand::kResetNode: return "reset node";
    case NmtCommand::kResetCommunication: return "reset communication";
  }
  return "invalid NMT command";
}

}  // namespace bikesim::can
