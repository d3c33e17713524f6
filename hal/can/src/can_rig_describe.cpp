// The text of a fault CanRig latched (off the RT thread: the cycle calls only store a hal::RigFault).
#include <cstdarg>

#include "bikesim/can/can_rig.hpp"
#include "printf_text.hpp"

namespace bikesim::can {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::string text = detail::vprintf_text(fmt, ap);
  va_end(ap);
  return text;
}

std::string statusword_text(std::uint32_t statusword) {
  char sw[64];
  return describe_statusword(static_cast<std::uint16_t>(statusword), sw, sizeof sw);
}

std::string stale_text(const hal::RigFault& f) {
  return format("no fresh PDO for %u cycles from %s%s%s", f.a, (f.b & 1u) ? "drive TPDO1 " : "",
                (f.b & 2u) ? "drive TPDO2 " : "", (f.b & 4u) ? "sensor TPDO1" : "");
}

}  // namespace

std::string CanRig::describe(const hal::RigFault& f) const {
  using K = hal::RigFaultKind;
  const auto node = static_cast<std::uint8_t>(f.a);
  const char* who = node == cfg_.drive_node_id ? "drive" : "sensor";
  switch (f.kind) {
    case K::kNone: return "the loop declared a fault";
    case K::kNotStarted: return "enable requested before start() succeeded";
    case K::kEnableTimeout:
      return format("drive node %u still in %s after %u ms of controlword 0x%04X (%s)", f.a,
                    cia402_state_name(static_cast<Cia402State>(f.b)), cfg_.state_transition_timeout_ms,
                    f.c & 0xFFFFu, statusword_text(f.c >> 16).c_str());
    case K::kHeartbeatLost:
      return format("heartbeat of %s node %u lost (none for more than %u ms)", who, f.a,
                    cfg_.node_heartbeat_timeout_ms);
    case K::kNodeRebooted: return format("%s node %u rebooted (boot-up message while running)", who, f.a);
    case K::kNodeLeftOperational:
      return format("%s node %u left operational (heartbeat says %s)", who, f.a,
                    nmt_state_name(static_cast<NmtState>(f.b)));
    case K::kEmcy: {
      char reg[96];
      return format("EMCY from %s node %u: 0x%04X %s (error register 0x%02X: %s)", who, f.a, f.b,
                    emcy_error_code_name(static_cast<std::uint16_t>(f.b)), f.c,
                    emcy_error_register_names(static_cast<std::uint8_t>(f.c), reg, sizeof reg));
    }
    case K::kStalePdo: return stale_text(f);
    case K::kDriveReportsFault: return "drive reports a fault (" + statusword_text(f.b) + ")";
    case K::kDriveLeftEnabled: return "drive left Operation enabled (" + statusword_text(f.b) + ")";
    case K::kBusOff: return "CAN bus-off";
    case K::kInjectedDriveFault:
    case K::kInjectedEnableFailure: break;
  }
  return format("rig fault kind %u", static_cast<unsigned>(f.kind));
}

}  // namespace bikesim::can
