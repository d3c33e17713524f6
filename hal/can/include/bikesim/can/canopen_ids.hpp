#pragma once
// CiA 301 predefined connection set: COB-IDs of the services this project uses, NMT commands and NMT states.
#include <cstdint>

namespace bikesim::can {

inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobEmcyBase = 0x080;                            // + node id (1..127)
inline constexpr std::uint32_t kCobTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};  // + node id
inline constexpr std::uint32_t kCobRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};  // + node id
inline constexpr std::uint32_t kCobSdoTxBase = 0x580;                           // server -> client, + node id
inline constexpr std::uint32_t kCobSdoRxBase = 0x600;                           // client -> server, + node id
inline constexpr std::uint32_t kCobHeartbeatBase = 0x700;                       // + node id

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

constexpr bool valid_node_id(unsigned id) { return id >= kMinNodeId && id <= kMaxNodeId; }
constexpr std::uint32_t emcy_cob(std::uint8_t node) { return kCobEmcyBase + node; }
// pdo_number 1..4
constexpr std::uint32_t tpdo_cob(int pdo_number, std::uint8_t node) {
  return kCobTpdoBase[pdo_number - 1] + node;
}
constexpr std::uint32_t rpdo_cob(int pdo_number, std::uint8_t node) {
  return kCobRpdoBase[pdo_number - 1] + node;
}
constexpr std::uint32_t sdo_tx_cob(std::uint8_t node) { return kCobSdoTxBase + node; }
constexpr std::uint32_t sdo_rx_cob(std::uint8_t node) { return kCobSdoRxBase + node; }
constexpr std::uint32_t heartbeat_cob(std::uint8_t node) { return kCobHeartbeatBase + node; }

// NMT node control commands (CiA 301 7.2.8.3.1), byte 0 of the NMT frame; byte 1 is the node id (0 = all).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// NMT states as carried by the heartbeat (CiA 301 7.2.8.3.2.1).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,  // no heartbeat seen yet (not on the wire)
};

const char* nmt_state_name(NmtState s);
const char* nmt_command_name(NmtCommand c);

}  // namespace bikesim::can
