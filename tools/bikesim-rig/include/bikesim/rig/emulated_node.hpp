#pragma once
// A CANopen slave as the emulator needs it (CiA 301 subset): NMT state machine with boot-up, SDO server over
// an object dictionary, heartbeat producer (0x1017), heartbeat consumer (0x1016:01), PDOs driven by the
// communication/mapping objects the master writes (0x1400/0x1600 RPDO, 0x1800/0x1A00 TPDO), EMCY.
// Not RT: the emulator is a test tool (it may allocate).
#include <cstdint>
#include <functional>
#include <string>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/drive/sdo_server.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/pdo.hpp"

namespace bikesim::rig {

using LogSink = std::function<void(const std::string&)>;

class EmulatedNode {
 public:
  EmulatedNode(can::CanBus& bus, std::uint8_t node_id, std::string name, LogSink log);
  virtual ~EmulatedNode() = default;

  // Power-on: application + communication reset, boot-up message, pre-operational.
  void power_on(std::uint64_t now_ns);
  // NMT and SDO requests; true if consumed. RPDOs are latched and applied at the next SYNC (type 0..240).
  bool on_frame(const can::CanFrame& f, std::uint64_t now_ns);
  // Heartbeat production and consumption (may call on_heartbeat_lost()).
  void poll(std::uint64_t now_ns);
  // At a SYNC: applies latched RPDOs (after_rpdos), then sends the synchronous TPDOs from the dictionary.
  // Split in two so that the emulator can advance the plant in between.
  void on_sync(std::uint64_t now_ns) {
    sync_receive(now_ns);
    sync_transmit(now_ns);
  }
  void sync_receive(std::uint64_t now_ns);
  void sync_transmit(std::uint64_t now_ns);

  void send_emcy(std::uint16_t code, std::uint8_t error_register, std::uint64_t now_ns);

  [[nodiscard]] can::NmtState nmt_state() const { return nmt_; }
  [[nodiscard]] std::uint8_t node_id() const { return id_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  can::ObjectDictionary& od() { return od_; }
  [[nodiscard]] const can::ObjectDictionary& od() const { return od_; }
  can::SdoServer& sdo() { return sdo_; }

  // --- fault injection ---
  void set_silent(bool s) { silent_ = s; }              // sends nothing at all (node dead / unplugged)
  void set_heartbeat_stalled(bool s) { hb_.stall(s); }  // no heartbeats
  void set_tpdo_dropped(bool d) { drop_tpdo_ = d; }     // no TPDOs
  void set_tpdo_wrong_dlc(bool w) { wrong_dlc_ = w; }   // TPDOs one byte short
  [[nodiscard]] std::uint64_t tpdos_sent() const { return tpdos_sent_; }
  [[nodiscard]] bool consumer_lost() const { return consumer_lost_; }

 protected:
  virtual void on_reset_application() {}
  // Before the TPDOs are built: refresh the process values in the dictionary.
  virtual void before_tpdos(std::uint64_t /*now_ns*/) {}
  // After the RPDOs of a SYNC were written into the dictionary.
  virtual void after_rpdos(std::uint64_t /*now_ns*/) {}
  // The consumer's producer went silent for longer than 0x1016:01 allows.
  virtual void on_heartbeat_lost(std::uint8_t /*producer*/, std::uint64_t /*now_ns*/) {}
  virtual void on_nmt_change(can::NmtState /*from*/, can::NmtState /*to*/, std::uint64_t /*now_ns*/) {}

  void log(const std::string& s) const {
    if (log_) log_(name_ + ": " + s);
  }
  void send(const can::CanFrame& f);

 private:
  void add_communication_objects();
  void reset_communication(std::uint64_t now_ns);
  void set_nmt(can::NmtState s, std::uint64_t now_ns);
  bool mapping_from_od(std::uint16_t map_index, can::PdoMapping& m);
  void apply_rpdo(int n, const can::CanFrame& f);

  can::CanBus& bus_;
  std::uint8_t id_;
  std::string name_;
  LogSink log_;
  can::ObjectDictionary od_;
  can::SdoServer sdo_;
  can::HeartbeatProducer hb_;
  can::NmtState nmt_ = can::NmtState::kBootUp;
  can::CanFrame latched_rpdo_[4]{};
  bool rpdo_pending_[4] = {false, false, false, false};
  std::uint64_t sync_count_ = 0;
  // Heartbeat consumer (one entry, 0x1016:01): armed by the first heartbeat of the producer (CiA
  // 301 7.2.8.3.2.3).
  bool consumer_armed_ = false;
  bool consumer_lost_ = false;
  std::uint64_t consumer_last_ns_ = 0;
  bool silent_ = false;
  bool drop_tpdo_ = false;
  bool wrong_dlc_ = false;
  std::uint64_t tpdos_sent_ = 0;
};

}  // namespace bikesim::rig
