#include "bikesim/can/nmt.hpp"

namespace bikesim::can {

CanFrame make_nmt_frame(NmtCommand cmd, std::uint8_t node_id) {
  CanFrame f;
  f.id = kCobNmt;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(cmd);
  f.data[1] = node_id;
  return f;
}

CanFrame make_sync_frame() {
  CanFrame f;
  f.id = kCobSync;
  f.dlc = 0;
  return f;
}

CanFrame make_heartbeat_frame(std::uint8_t node_id, NmtState state) {
  CanFrame f;
  f.id = heartbeat_cob(node_id);
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

bool decode_heartbeat(const CanFrame& f, std::uint8_t& node_id, NmtState& state) {
  if (f.rtr || f.dlc != 1 || f.id <= kCobHeartbeatBase || f.id > kCobHeartbeatBase + kMaxNodeId) return false;
  const std::uint8_t s = f.data[0] & 0x7F;  // bit 7 is the (legacy) node-guarding toggle
  switch (s) {
    case 0x00: state = NmtState::kBootUp; break;
    case 0x04: state = NmtState::kStopped; break;
    case 0x05: state = NmtState::kOperational; break;
    case 0x7F: state = NmtState::kPreOperational; break;
    default: return false;
  }
  node_id = static_cast<std::uint8_t>(f.id - kCobHeartbeatBase);
  return true;
}

bool decode_nmt(const CanFrame& f, NmtCommand& cmd, std::uint8_t& node_id) {
  if (f.id != kCobNmt || f.rtr || f.dlc != 2) return false;
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82: cmd = static_cast<NmtCommand>(f.data[0]); break;
    default: return false;
  }
  node_id = f.data[1];
  return true;
}

SendResult HeartbeatProducer::poll(std::uint64_t now_ns, CanBus& bus) {
  if (period_ns_ == 0 || stalled_) return SendResult::kSent;
  if (started_ && now_ns < next_ns_) return SendResult::kSent;
  // Keep the phase; after a long gap restart from now instead of sending a burst.
  next_ns_ = (started_ && now_ns - next_ns_ < period_ns_) ? next_ns_ + period_ns_ : now_ns + period_ns_;
  started_ = true;
  return bus.send(make_heartbeat_frame(node_id_, state_));
}

bool HeartbeatConsumer::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  std::uint8_t node = 0;
  NmtState s{};
  if (!decode_heartbeat(f, node, s) || node != node_id_) return false;
  state_ = s;
  last_ns_ = now_ns;
  if (s == NmtState::kBootUp) ++boot_ups_;
  return true;
}

bool HeartbeatConsumer::poll(std::uint64_t now_ns) {
  if (armed_ && timeout_ns_ > 0 && now_ns > last_ns_ && now_ns - last_ns_ > timeout_ns_) lost_ = true;
  return lost_;
}

}  // namespace bikesim::can
