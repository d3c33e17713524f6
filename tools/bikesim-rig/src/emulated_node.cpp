#include "bikesim/rig/emulated_node.hpp"

#include <cstdio>

#include "bikesim/can/emcy.hpp"
#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::rig {

using namespace bikesim::can;

EmulatedNode::EmulatedNode(CanBus& bus, std::uint8_t node_id, std::string name, LogSink log)
    : bus_(bus),
      id_(node_id),
      name_(std::move(name)),
      log_(std::move(log)),
      sdo_(bus, node_id, od_),
      hb_(node_id, 0) {
  add_communication_objects();
}

void EmulatedNode::send(const CanFrame& f) {
  if (!silent_) bus_.send(f);
}

void EmulatedNode::add_communication_objects() {
  od_.add_u32(0x1000, 0, OdAccess::kRo, 0x00000192);  // device type (CiA 402 drive / generic)
  od_.add_u8(0x1001, 0, OdAccess::kRo, 0);            // error register
  od_.add_string(0x1008, 0, OdAccess::kConst, ("bikesim-rig " + name_).c_str());
  od_.add(0x2100, 0, OdAccess::kRw, {}, true);  // manufacturer-specific scratch domain (segmented SDO tests)
  od_.add_u8(0x1016, 0, OdAccess::kRo, 1);
  od_.add_u32(0x1016, 1, OdAccess::kRw, 0);
  od_.add_u16(0x1017, 0, OdAccess::kRw, 0);
  od_.find(0x1017, 0)->after_write = [this](const std::vector<std::uint8_t>& v) {
    hb_.set_period_ns(std::uint64_t(v[0] | (v[1] << 8)) * 1'000'000ull);
  };
  od_.find(0x1016, 1)->after_write = [this](const std::vector<std::uint8_t>&) {
    consumer_armed_ = false;
    consumer_lost_ = false;
  };
  for (int n = 0; n < 4; ++n) {
    const auto rc = static_cast<std::uint16_t>(0x1400 + n), rm = static_cast<std::uint16_t>(0x1600 + n);
    const auto tc = static_cast<std::uint16_t>(0x1800 + n), tm = static_cast<std::uint16_t>(0x1A00 + n);
    od_.add_u8(rc, 0, OdAccess::kRo, 2);
    od_.add_u32(rc, 1, OdAccess::kRw, 0x80000000u | rpdo_cob(n + 1, id_));
    od_.add_u8(rc, 2, OdAccess::kRw, 255);
    od_.add_u8(tc, 0, OdAccess::kRo, 2);
    od_.add_u32(tc, 1, OdAccess::kRw, 0x80000000u | tpdo_cob(n + 1, id_));
    od_.add_u8(tc, 2, OdAccess::kRw, 255);
    for (std::uint16_t map : {rm, tm}) {
      od_.add_u8(map, 0, OdAccess::kRw, 0);
      for (std::uint8_t s = 1; s <= 8; ++s) {
        od_.add_u32(map, s, OdAccess::kRw, 0);
        // CiA 301 7.4.8: entries may only change while sub 0 is 0; they must name a mappable object.
        od_.find(map, s)->on_write = [this, map](const std::vector<std::uint8_t>& v) -> std::uint32_t {
          if (od_.get_u32(map, 0) != 0) return kSdoAbortUnsupportedAccess;
          const std::uint32_t value = v[0] | (v[1] << 8) | (v[2] << 16) | (std::uint32_t(v[3]) << 24);
          const PdoEntry e = pdo_entry_from_mapping_value(value);
          if (value == 0) return 0;
          OdEntry* target = od_.find(e.index, e.sub);
          if (!target || e.bits == 0 || e.bits > 32 || e.bits != target->value.size() * 8)
            return kSdoAbortNotMappable;
          return 0;
        };
      }
      od_.find(map, 0)->on_write = [this, map](const std::vector<std::uint8_t>& v) -> std::uint32_t {
        if (v[0] > 8) return kSdoAbortValueTooHigh;
        unsigned bits = 0;
        for (std::uint8_t s = 1; s <= v[0]; ++s) {
          const std::uint32_t value = od_.get_u32(map, s);
          if (value == 0) return kSdoAbortParamIncompatible;
          bits += value & 0xFF;
        }
        return bits > 64 ? std::uint32_t{kSdoAbortPdoLength} : 0u;
      };
    }
  }
}

void EmulatedNode::power_on(std::uint64_t now_ns) {
  on_reset_application();
  reset_communication(now_ns);
}

void EmulatedNode::reset_communication(std::uint64_t now_ns) {
  // Communication objects back to their defaults.
  od_.set_u32(0x1016, 1, 0);
  od_.set_u32(0x1017, 0, 0);
  hb_.set_period_ns(0);
  for (int n = 0; n < 4; ++n) {
    od_.set_u32(static_cast<std::uint16_t>(0x1400 + n), 1, 0x80000000u | rpdo_cob(n + 1, id_));
    od_.set_u32(static_cast<std::uint16_t>(0x1800 + n), 1, 0x80000000u | tpdo_cob(n + 1, id_));
    od_.set_u32(static_cast<std::uint16_t>(0x1400 + n), 2, 255);
    od_.set_u32(static_cast<std::uint16_t>(0x1800 + n), 2, 255);
    for (std::uint16_t map :
         {static_cast<std::uint16_t>(0x1600 + n), static_cast<std::uint16_t>(0x1A00 + n)}) {
      for (std::uint8_t s = 0; s <= 8; ++s) od_.set_u32(map, s, 0);
    }
    rpdo_pending_[n] = false;
  }
  consumer_armed_ = consumer_lost_ = false;
  set_nmt(NmtState::kBootUp, now_ns);
  send(make_heartbeat_frame(id_, NmtState::kBootUp));
  set_nmt(NmtState::kPreOperational, now_ns);
}

void EmulatedNode::set_nmt(NmtState s, std::uint64_t now_ns) {
  if (s == nmt_) return;
  const NmtState from = nmt_;
  nmt_ = s;
  hb_.set_state(s);
  if (s != NmtState::kBootUp) log(std::string("NMT ") + nmt_state_name(from) + " -> " + nmt_state_name(s));
  on_nmt_change(from, s, now_ns);
}

bool EmulatedNode::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  NmtCommand cmd{};
  std::uint8_t target = 0;
  if (decode_nmt(f, cmd, target)) {
    if (target != 0 && target != id_) return true;
    switch (cmd) {
      case NmtCommand::kStart: set_nmt(NmtState::kOperational, now_ns); break;
      case NmtCommand::kStop: set_nmt(NmtState::kStopped, now_ns); break;
      case NmtCommand::kEnterPreOperational: set_nmt(NmtState::kPreOperational, now_ns); break;
      case NmtCommand::kResetNode: power_on(now_ns); break;
      case NmtCommand::kResetCommunication: reset_communication(now_ns); break;
    }
    return true;
  }
  if (silent_) return false;
  if (f.id == sdo_rx_cob(id_)) {
    if (nmt_ == NmtState::kStopped) return true;  // SDO is not available in stopped
    return sdo_.on_frame(f, now_ns);
  }
  // Heartbeat of the producer our consumer watches.
  const std::uint32_t consumer = od_.get_u32(0x1016, 1);
  std::uint8_t node = 0;
  NmtState st{};
  if (consumer && decode_heartbeat(f, node, st) && node == ((consumer >> 16) & 0x7F)) {
    consumer_last_ns_ = now_ns;
    if (!consumer_armed_)
      log("heartbeat consumer armed by the first heartbeat of node " + std::to_string(node));
    consumer_armed_ = true;
    return true;
  }
  if (nmt_ == NmtState::kOperational) {
    for (int n = 0; n < 4; ++n) {
      const std::uint32_t cob = od_.get_u32(static_cast<std::uint16_t>(0x1400 + n), 1);
      if (!(cob & 0x80000000u) && f.id == (cob & 0x7FF)) {
        latched_rpdo_[n] = f;
        rpdo_pending_[n] = true;
        // Asynchronous RPDOs (254/255) act at once.
        if (od_.get_u32(static_cast<std::uint16_t>(0x1400 + n), 2) >= 254) {
          apply_rpdo(n, f);
          rpdo_pending_[n] = false;
          after_rpdos(now_ns);
        }
        return true;
      }
    }
  }
  return false;
}

bool EmulatedNode::mapping_from_od(std::uint16_t map_index, PdoMapping& m) {
  m = PdoMapping{};
  const std::uint32_t count = od_.get_u32(map_index, 0);
  for (std::uint8_t s = 1; s <= count && s <= 8; ++s)
    m.add(pdo_entry_from_mapping_value(od_.get_u32(map_index, s)));
  return m.valid();
}

void EmulatedNode::apply_rpdo(int n, const CanFrame& f) {
  PdoMapping m;
  if (!mapping_from_od(static_cast<std::uint16_t>(0x1600 + n), m)) return;
  if (f.dlc < m.dlc()) {
    send_emcy(0x8210, 0x10, 0);  // PDO not processed due to length error
    return;
  }
  std::int64_t values[8];
  CanFrame g = f;
  g.dlc = m.dlc();  // extra bytes are ignored (CiA 301)
  if (!pdo_decode(m, g, values)) return;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    OdEntry* e = od_.find(m.entries[i].index, m.entries[i].sub);
    if (!e) continue;
    for (std::size_t b = 0; b < e->value.size(); ++b)
      e->value[b] = static_cast<std::uint8_t>(values[i] >> (8 * b));
  }
}

void EmulatedNode::sync_receive(std::uint64_t now_ns) {
  if (nmt_ != NmtState::kOperational) return;
  ++sync_count_;
  bool any = false;
  for (int n = 0; n < 4; ++n) {
    if (rpdo_pending_[n]) {
      apply_rpdo(n, latched_rpdo_[n]);
      rpdo_pending_[n] = false;
      any = true;
    }
  }
  if (any) after_rpdos(now_ns);
}

void EmulatedNode::sync_transmit(std::uint64_t now_ns) {
  if (nmt_ != NmtState::kOperational) return;
  before_tpdos(now_ns);
  for (int n = 0; n < 4; ++n) {
    const auto comm = static_cast<std::uint16_t>(0x1800 + n);
    const std::uint32_t cob = od_.get_u32(comm, 1);
    const std::uint32_t type = od_.get_u32(comm, 2);
    if (cob & 0x80000000u || type == 0 || type > 240 || sync_count_ % type != 0) continue;
    PdoMapping m;
    if (!mapping_from_od(static_cast<std::uint16_t>(0x1A00 + n), m)) continue;
    std::int64_t values[8];
    for (std::uint8_t i = 0; i < m.count; ++i) {
      const OdEntry* e = od_.find(m.entries[i].index, m.entries[i].sub);
      std::int64_t v = 0;
      for (std::size_t b = 0; e && b < e->value.size(); ++b) v |= std::int64_t{e->value[b]} << (8 * b);
      values[i] = v;
    }
    CanFrame f;
    f.id = cob & 0x7FF;
    pdo_encode(m, values, f);
    if (drop_tpdo_) continue;
    if (wrong_dlc_ && f.dlc > 0) f.dlc = static_cast<std::uint8_t>(f.dlc - 1);
    send(f);
    ++tpdos_sent_;
  }
}

void EmulatedNode::poll(std::uint64_t now_ns) {
  if (nmt_ != NmtState::kBootUp && !silent_) hb_.poll(now_ns, bus_);
  sdo_.poll(now_ns);
  const std::uint32_t consumer = od_.get_u32(0x1016, 1);
  const std::uint64_t timeout_ns = std::uint64_t(consumer & 0xFFFF) * 1'000'000ull;
  if (consumer_armed_ && !consumer_lost_ && timeout_ns > 0 && now_ns > consumer_last_ns_ &&
      now_ns - consumer_last_ns_ > timeout_ns) {
    consumer_lost_ = true;
    char buf[160];
    std::snprintf(buf, sizeof buf, "heartbeat of node %u lost: none for %.1f ms (> 0x1016 timeout %u ms)",
                  (consumer >> 16) & 0x7F, double(now_ns - consumer_last_ns_) / 1e6, consumer & 0xFFFF);
    log(buf);
    on_heartbeat_lost(static_cast<std::uint8_t>((consumer >> 16) & 0x7F), now_ns);
  }
}

void EmulatedNode::send_emcy(std::uint16_t code, std::uint8_t error_register, std::uint64_t /*now_ns*/) {
  EmcyMessage m;
  m.node_id = id_;
  m.error_code = code;
  m.error_register = error_register;
  od_.set_u32(0x1001, 0, error_register);
  send(encode_emcy(m));
  char buf[160];
  std::snprintf(buf, sizeof buf, "EMCY 0x%04X (%s), error register 0x%02X", code, emcy_error_code_name(code),
                error_register);
  log(buf);
}

}  // namespace bikesim::rig
