#include "bikesim/can/can_error_decoder.hpp"

#include <linux/can/error.h>

namespace bikesim::can {

const char* to_string(BusState state) {
  switch (state) {
    case BusState::kErrorActive: return "error active";
    case BusState::kErrorWarning: return "error warning";
    case BusState::kErrorPassive: return "error passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

std::optional<ErrorFrameInfo> decode_error_frame(const struct can_frame& frame) {
  if ((frame.can_id & CAN_ERR_FLAG) == 0) return std::nullopt;
  // A short error frame is malformed; read what is there and treat the rest as "unspecified" (zero).
  std::uint8_t data[CAN_ERR_DLC] = {};
  const unsigned len = frame.len < CAN_ERR_DLC ? frame.len : CAN_ERR_DLC;
  for (unsigned i = 0; i < len; ++i) data[i] = frame.data[i];

  ErrorFrameInfo info;
  info.classes = frame.can_id & CAN_ERR_MASK;
  const std::uint32_t c = info.classes;
  info.tx_timeout = (c & CAN_ERR_TX_TIMEOUT) != 0;
  info.lost_arbitration = (c & CAN_ERR_LOSTARB) != 0;
  if (info.lost_arbitration) info.lost_arbitration_bit = data[0];
  info.controller_problem = (c & CAN_ERR_CRTL) != 0;
  if (info.controller_problem) {
    const std::uint8_t crtl = data[1];
    info.rx_overflow = (crtl & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    info.tx_overflow = (crtl & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    info.error_warning = (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    info.error_passive = (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    info.back_to_error_active = (crtl & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  info.protocol_violation = (c & CAN_ERR_PROT) != 0;
  if (info.protocol_violation) {
    info.protocol_type = data[2];
    info.protocol_location = data[3];
  }
  info.transceiver = (c & CAN_ERR_TRX) != 0;
  if (info.transceiver) info.transceiver_status = data[4];
  info.no_ack = (c & CAN_ERR_ACK) != 0;
  info.bus_off = (c & CAN_ERR_BUSOFF) != 0;
  info.bus_error = (c & CAN_ERR_BUSERROR) != 0;
  info.restarted = (c & CAN_ERR_RESTARTED) != 0;
  info.has_error_counters = (c & CAN_ERR_CNT) != 0;
  if (info.has_error_counters) {
    info.tx_error_counter = data[6];
    info.rx_error_counter = data[7];
  }
  return info;
}

void count_error_frame(const ErrorFrameInfo& info, BusErrorCounters& counters) {
  ++counters.error_frames;
  if (info.bus_off) ++counters.bus_off;
  if (info.error_passive) ++counters.error_passive;
  if (info.error_warning) ++counters.error_warning;
  if (info.lost_arbitration) ++counters.lost_arbitration;
  if (info.restarted) ++counters.controller_restarted;
  if (info.protocol_violation || info.bus_error || info.no_ack) ++counters.protocol_violations;
  if (info.rx_overflow) ++counters.rx_overflow;
  if (info.tx_overflow) ++counters.tx_queue_full;
}

BusState next_bus_state(BusState current, const ErrorFrameInfo& info) {
  if (info.bus_off) return BusState::kBusOff;
  if (info.error_passive) return BusState::kErrorPassive;
  if (info.error_warning) return BusState::kErrorWarning;
  if (info.restarted || info.back_to_error_active) return BusState::kErrorActive;
  return current;
}

std::string describe_error_frame(const ErrorFrameInfo& info) {
  std::string text;
  const auto add = [&text](const std::string& part) {
    if (!text.empty()) text += "; ";
    text += part;
  };
  if (info.bus_off) add("bus-off");
  if (info.restarted) add("controller restarted");
  if (info.tx_timeout) add("tx timeout");
  if (info.lost_arbitration) add("lost arbitration at bit " + std::to_string(info.lost_arbitration_bit));
  if (info.controller_problem) {
    std::string crtl = "controller:";
    if (info.rx_overflow) crtl += " rx overflow";
    if (info.tx_overflow) crtl += " tx overflow";
    if (info.error_warning) crtl += " error warning";
    if (info.error_passive) crtl += " error passive";
    if (info.back_to_error_active) crtl += " back to error active";
    if (crtl == "controller:") crtl += " unspecified";
    add(crtl);
  }
  if (info.protocol_violation) {
    static constexpr struct {
      std::uint8_t bit;
      const char* name;
    } kTypes[] = {{CAN_ERR_PROT_BIT, "bit"},
                  {CAN_ERR_PROT_FORM, "form"},
                  {CAN_ERR_PROT_STUFF, "stuff"},
                  {CAN_ERR_PROT_BIT0, "dominant bit"},
                  {CAN_ERR_PROT_BIT1, "recessive bit"},
                  {CAN_ERR_PROT_OVERLOAD, "overload"},
                  {CAN_ERR_PROT_ACTIVE, "active error"},
                  {CAN_ERR_PROT_TX, "on transmission"}};
    std::string prot = "protocol violation:";
    for (const auto& t : kTypes)
      if ((info.protocol_type & t.bit) != 0) prot += std::string(" ") + t.name;
    if (info.protocol_type == 0) prot += " unspecified";
    prot += " (location 0x";
    static constexpr char kHex[] = "0123456789abcdef";
    prot += kHex[info.protocol_location >> 4];
    prot += kHex[info.protocol_location & 0xF];
    prot += ")";
    add(prot);
  }
  if (info.transceiver) add("transceiver status " + std::to_string(info.transceiver_status));
  if (info.no_ack) add("no ACK (no other node on the bus?)");
  if (info.bus_error) add("bus error");
  if (info.has_error_counters)
    add("tec=" + std::to_string(info.tx_error_counter) + " rec=" + std::to_string(info.rx_error_counter));
  if (text.empty()) add("error frame without class bits");
  return text;
}

}  // namespace bikesim::can
