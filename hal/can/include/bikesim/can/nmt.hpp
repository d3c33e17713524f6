#pragma once
// NMT master commands, SYNC, and heartbeat producer/consumer (CiA 301 7.2.8). Allocation-free, non-blocking.
#include <cstdint>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_frame.hpp"
#include "bikesim/can/canopen_ids.hpp"

namespace bikesim::can {

CanFrame make_nmt_frame(NmtCommand cmd, std::uint8_t node_id /*0 = all nodes*/);
CanFrame make_sync_frame();
CanFrame make_heartbeat_frame(std::uint8_t node_id, NmtState state);
// True for a 1-byte, non-RTR heartbeat/boot-up frame (0x701..0x77F); fills node and state.
bool decode_heartbeat(const CanFrame& f, std::uint8_t& node_id, NmtState& state);
// True for a 2-byte NMT frame; fills command and addressed node (0 = all).
bool decode_nmt(const CanFrame& f, NmtCommand& cmd, std::uint8_t& node_id);

// Sends our own heartbeat every `period_ns` (0 = disabled).
class HeartbeatProducer {
 public:
  HeartbeatProducer(std::uint8_t node_id, std::uint64_t period_ns)
      : node_id_(node_id), period_ns_(period_ns) {}
  void set_state(NmtState s) { state_ = s; }
  void set_period_ns(std::uint64_t p) { period_ns_ = p; }
  // Sends when due; returns the send result (kSent also when nothing was due).
  SendResult poll(std::uint64_t now_ns, CanBus& bus);
  [[nodiscard]] std::uint64_t period_ns() const { return period_ns_; }
  [[nodiscard]] std::uint8_t node_id() const { return node_id_; }
  // Stops producing until resume() (fault injection in the emulator).
  void stall(bool stalled) { stalled_ = stalled; }

 private:
  std::uint8_t node_id_;
  std::uint64_t period_ns_;
  NmtState state_ = NmtState::kOperational;
  std::uint64_t next_ns_ = 0;
  bool started_ = false;
  bool stalled_ = false;
};

// Watches one node's heartbeat. Armed at arm(now): from then on a gap longer than the timeout is "lost".
class HeartbeatConsumer {
 public:
  HeartbeatConsumer() = default;
  HeartbeatConsumer(std::uint8_t node_id, std::uint64_t timeout_ns)
      : node_id_(node_id), timeout_ns_(timeout_ns) {}
  void configure(std::uint8_t node_id, std::uint64_t timeout_ns) {
    node_id_ = node_id;
    timeout_ns_ = timeout_ns;
  }
  void arm(std::uint64_t now_ns) {
    armed_ = true;
    lost_ = false;
    last_ns_ = now_ns;
  }
  void disarm() {
    armed_ = false;
    lost_ = false;
  }
  // True if `f` is this node's heartbeat (consumed).
  bool on_frame(const CanFrame& f, std::uint64_t now_ns);
  // Latches `lost` when armed and the gap exceeds the timeout. Returns lost().
  bool poll(std::uint64_t now_ns);
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] NmtState state() const { return state_; }
  [[nodiscard]] std::uint64_t boot_ups() const { return boot_ups_; }  // boot-up messages seen (reboots)
  [[nodiscard]] std::uint64_t last_seen_ns() const { return last_ns_; }
  [[nodiscard]] std::uint8_t node_id() const { return node_id_; }
  [[nodiscard]] std::uint64_t timeout_ns() const { return timeout_ns_; }

 private:
  std::uint8_t node_id_ = 0;
  std::uint64_t timeout_ns_ = 0;
  std::uint64_t last_ns_ = 0;
  NmtState state_ = NmtState::kUnknown;
  std::uint64_t boot_ups_ = 0;
  bool armed_ = false;
  bool lost_ = false;
};

}  // namespace bikesim::can
