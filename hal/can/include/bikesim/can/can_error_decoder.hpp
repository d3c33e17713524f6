#pragma once
// Pure decoding of SocketCAN error frames (linux/can/error.h, CAN_ERR_*) into bus conditions and counters.
// No I/O, no allocation (except describe_error_frame, which is for logs off the RT path): testable on any
// host.
#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <string>

#include "bikesim/can/can_bus.hpp"

namespace bikesim::can {

// ISO 11898-1 fault confinement states as the controller reports them.
enum class BusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

[[nodiscard]] const char* to_string(BusState state);

struct ErrorFrameInfo {
  std::uint32_t classes = 0;              // CAN_ERR_* class bits of can_id (CAN_ERR_MASK part)
  bool tx_timeout = false;                // CAN_ERR_TX_TIMEOUT
  bool lost_arbitration = false;          // CAN_ERR_LOSTARB
  std::uint8_t lost_arbitration_bit = 0;  // data[0]: bit position (0 = unspecified)
  bool controller_problem = false;        // CAN_ERR_CRTL, detail below (data[1])
  bool rx_overflow = false;               // CAN_ERR_CRTL_RX_OVERFLOW
  bool tx_overflow = false;               // CAN_ERR_CRTL_TX_OVERFLOW
  bool error_warning = false;             // CAN_ERR_CRTL_{RX,TX}_WARNING
  bool error_passive = false;             // CAN_ERR_CRTL_{RX,TX}_PASSIVE
  bool back_to_error_active = false;      // CAN_ERR_CRTL_ACTIVE
  bool protocol_violation = false;        // CAN_ERR_PROT
  std::uint8_t protocol_type = 0;         // data[2]: CAN_ERR_PROT_* bits
  std::uint8_t protocol_location = 0;     // data[3]: CAN_ERR_PROT_LOC_*
  bool transceiver = false;               // CAN_ERR_TRX (data[4])
  std::uint8_t transceiver_status = 0;
  bool no_ack = false;                // CAN_ERR_ACK: nobody acknowledged our frame (no other node on the bus)
  bool bus_off = false;               // CAN_ERR_BUSOFF
  bool bus_error = false;             // CAN_ERR_BUSERROR
  bool restarted = false;             // CAN_ERR_RESTARTED
  bool has_error_counters = false;    // CAN_ERR_CNT
  std::uint8_t tx_error_counter = 0;  // data[6]
  std::uint8_t rx_error_counter = 0;  // data[7]
};

// nullopt when `frame` is not an error frame (CAN_ERR_FLAG clear). Bytes beyond frame.len read as zero.
[[nodiscard]] std::optional<ErrorFrameInfo> decode_error_frame(const struct can_frame& frame);

// Adds one decoded error frame to the counters: error_frames always; bus_off, error_passive, error_warning,
// lost_arbitration, controller_restarted; protocol_violations for CAN_ERR_PROT, CAN_ERR_BUSERROR and
// CAN_ERR_ACK; rx_overflow for a controller rx overflow; tx_queue_full for a controller tx overflow (a frame
// lost on transmit).
void count_error_frame(const ErrorFrameInfo& info, BusErrorCounters& counters);

// The bus state after `info` (bus-off dominates; a restart or CAN_ERR_CRTL_ACTIVE returns to error active).
[[nodiscard]] BusState next_bus_state(BusState current, const ErrorFrameInfo& info);

// One line for logs, e.g. "bus-off; controller: rx error passive; tec=128 rec=0". Not RT (allocates).
[[nodiscard]] std::string describe_error_frame(const ErrorFrameInfo& info);

}  // namespace bikesim::can
