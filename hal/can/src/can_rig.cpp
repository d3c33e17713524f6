#include "bikesim/can/can_rig.hpp"

#include <cmath>

#include "bikesim/core/units.hpp"

namespace bikesim::can {
namespace {
using core::kTwoPi;
constexpr std::uint64_t kMs = 1'000'000;
}  // namespace

CanRig::CanRig(CanBus& bus, Clock& clock, const CanRigConfig& config)
    : bus_(bus),
      clock_(clock),
      cfg_(config),
      scaling_(DriveScaling::from(config)),
      torque_scaling_(SteerTorqueScaling::from(config)),
      drive_sdo_(bus, config.drive_node_id),
      sensor_sdo_(bus, config.sensor_node_id),
      hb_producer_(config.master_node_id, std::uint64_t{config.master_heartbeat_period_ms} * kMs),
      drive_hb_(config.drive_node_id, std::uint64_t{config.node_heartbeat_timeout_ms} * kMs),
      sensor_hb_(config.sensor_node_id, std::uint64_t{config.node_heartbeat_timeout_ms} * kMs),
      rpdo1_(drive_rpdo1_mapping(config.torque_mode)),
      dtpdo1_(drive_tpdo1_mapping()),
      dtpdo2_(drive_tpdo2_mapping()),
      stpdo1_(sensor_tpdo1_mapping()),
      speed_(static_cast<int>(config.speed_window_cycles), config.speed_foaw_error_counts,
             config.speed_foaw_best_fit),
      speed_average_(static_cast<int>(config.speed_average_samples)),
      period_ns_(std::uint64_t{config.cycle_period_us} * 1000) {}

CanRig::~CanRig() = default;

PdoMapping CanRig::drive_rpdo1_mapping(bool torque_mode) {
  PdoMapping m;
  m.add({od402::kControlword, 0, 16, false});
  if (torque_mode) {
    m.add({od402::kTargetTorque, 0, 16, true});  // CST / TQ: the motor torque, per mille of rated
  } else {
    m.add({od402::kTargetVelocity, 0, 32, true});
  }
  return m;
}
PdoMapping CanRig::drive_tpdo1_mapping() {
  PdoMapping m;
  m.add({od402::kStatusword, 0, 16, false});
  m.add({od402::kPositionActual, 0, 32, true});
  return m;
}
PdoMapping CanRig::drive_tpdo2_mapping() {
  PdoMapping m;
  m.add({od402::kVelocityActual, 0, 32, true});
  m.add({od402::kTorqueActual, 0, 16, true});
  return m;
}
PdoMapping CanRig::sensor_tpdo1_mapping() const {
  PdoMapping m;
  m.add({cfg_.sensor_torque_index, cfg_.sensor_torque_sub, 16, true});
  m.add({cfg_.sensor_wheel_count_index, cfg_.sensor_wheel_count_sub, 32, true});
  return m;
}

std::array<std::uint32_t, CanRig::kReceiveIdCount> CanRig::receive_ids() const {
  const std::uint8_t d = cfg_.drive_node_id, s = cfg_.sensor_node_id;
  return {sdo_tx_cob(d), sdo_tx_cob(s),  heartbeat_cob(d), heartbeat_cob(s), emcy_cob(d),
          emcy_cob(s),   tpdo_cob(1, d), tpdo_cob(2, d),   tpdo_cob(1, s)};
}

// --- conversions (DriveScaling and SteerTorqueScaling, shared with the emulator) ---
std::int32_t CanRig::velocity_units_from_radps(double radps) const {
  return scaling_.velocity_units_from_radps(radps);
}
std::int32_t CanRig::torque_units_from_Nm(double torque_Nm) const {
  if (!std::isfinite(torque_Nm)) return 0;
  // Never more than the rated torque (0x6071 is relative to it).
  const double lim = cfg_.rated_torque_Nm;
  return scaling_.torque_units_from_Nm(torque_Nm > lim ? lim : (torque_Nm < -lim ? -lim : torque_Nm));
}
double CanRig::radps_from_velocity_units(std::int64_t units) const {
  return scaling_.radps_from_velocity_units(units);
}
double CanRig::rad_from_position_counts(std::int64_t counts) const {
  return scaling_.rad_from_position_counts(counts);
}
double CanRig::torque_Nm_from_units(std::int64_t units) const { return scaling_.torque_Nm_from_units(units); }
double CanRig::steer_torque_Nm_from_counts(std::int64_t counts) const {
  return torque_scaling_.Nm_from_counts(counts);
}

BusLoad CanRig::bus_load(double period_s) const {
  BusLoadCalculator c;
  c.add_frame(rpdo1_.dlc());
  c.add_frame(0);  // SYNC
  c.add_frame(dtpdo1_.dlc());
  c.add_frame(dtpdo2_.dlc());
  c.add_frame(stpdo1_.dlc());
  // Heartbeats (1 byte) of the master and both nodes, as their share of one cycle.
  c.add_frame(1, period_s / (cfg_.master_heartbeat_period_ms * 1e-3));
  c.add_frame(1, 2.0 * period_s / (cfg_.node_heartbeat_period_ms * 1e-3));
  return c.result(cfg_.bitrate_bps, period_s);
}

// --- faults and the enable/disable machine (RT) ---
void CanRig::latch_fault(const hal::RigFault& fault) {
  if (status_ != hal::RigStatus::kFault) {
    fault_ = fault;
    status_ = hal::RigStatus::kFault;
  }
  set_disabling();
}

void CanRig::set_disabling() {
  target_units_ = 0;
  if (!disabling_) {
    disabling_ = true;
    disable_cycles_ = 0;
  }
}

std::uint32_t CanRig::cycles_for_ms(std::uint32_t ms) const {
  const std::uint64_t period = period_ns_ ? period_ns_ : kMs;
  return static_cast<std::uint32_t>((std::uint64_t{ms} * kMs + period - 1) / period);
}

void CanRig::request_enable() {
  if (status_ == hal::RigStatus::kEnabled || status_ == hal::RigStatus::kEnabling) return;
  if (!started_) {
    latch_fault({hal::RigFaultKind::kNotStarted});
    return;
  }
  for (const HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
    if (hb->lost()) {
      latch_fault({hal::RigFaultKind::kHeartbeatLost, hb->node_id()});
      return;
    }
  }
  status_ = hal::RigStatus::kEnabling;
  fault_ = {};
  disabling_ = false;
  target_units_ = 0;
  fault_code_ = 0;
  stale_run_ = 0;
  controlword_ = cw::kDisableVoltage;
  enable_last_state_ = drive_state();
  enable_step_cycles_ = 0;
}

void CanRig::request_disable(bool fault) {
  if (fault) {
    latch_fault({});  // kind kNone: the loop knows its own reason
    return;
  }
  if (status_ != hal::RigStatus::kFault) status_ = hal::RigStatus::kDisabling;
  set_disabling();
}

// One CiA 402 step per cycle towards "operation enabled" (cia402.hpp); each state may last
// state_transition_timeout_ms, counted in cycles of the loop's period.
void CanRig::step_enable() {
  const Cia402State st = drive_state();
  // Only a statusword answered to the last SYNC confirms the enable: a stale one (the drive fell silent)
  // never does.
  if (fresh_d1_ && st == Cia402State::kOperationEnabled && controlword_ == cw::kEnableOperation) {
    status_ = hal::RigStatus::kEnabled;
    return;
  }
  if (st != enable_last_state_) {
    enable_last_state_ = st;
    enable_step_cycles_ = 0;
  }
  if (++enable_step_cycles_ > cycles_for_ms(cfg_.state_transition_timeout_ms)) {
    latch_fault({hal::RigFaultKind::kEnableTimeout, cfg_.drive_node_id, static_cast<std::uint32_t>(st),
                 (std::uint32_t{statusword_} << 16) | controlword_});
    return;
  }
  std::uint16_t next = controlword_towards_enabled(st);
  if (next == cw::kFaultReset && !(controlword_ & cw::kFaultReset) && controlword_ != cw::kDisableVoltage) {
    next = cw::kDisableVoltage;  // the reset acts on the 0 -> 1 edge of bit 7
  }
  controlword_ = next;
}

// Quick stop brakes the motor actively; once the drive has left the powered states (or disable_timeout_ms is
// up), disable voltage removes power (docs/design.md §5).
void CanRig::step_disable() {
  const Cia402State st = drive_state();
  const bool in_time = disable_cycles_ < cycles_for_ms(cfg_.disable_timeout_ms);
  controlword_ = (cia402_powered(st) && in_time) ? cw::kQuickStop : cw::kDisableVoltage;
  target_units_ = 0;
  if (disable_cycles_ < 0xFFFFFFFFu) ++disable_cycles_;
  if (status_ == hal::RigStatus::kDisabling && controlword_ == cw::kDisableVoltage && !cia402_powered(st)) {
    status_ = hal::RigStatus::kDisabled;
  }
}

// --- frames ---
void CanRig::drain(std::uint64_t now_ns) {
  CanFrame f;
  while (bus_.receive(f)) on_frame(f, now_ns);
}

void CanRig::on_heartbeat(HeartbeatConsumer& hb) {
  if (hb.state() == NmtState::kBootUp && running_) {
    ++counters_.boot_ups_seen;
    // A rebooted drive has reset its application: its last statusword no longer holds.
    if (&hb == &drive_hb_) statusword_ = 0;
    pending_health_ |= hal::kNodeLost;
    latch_fault({hal::RigFaultKind::kNodeRebooted, hb.node_id()});
  } else if (running_ && hb.state() != NmtState::kOperational) {
    pending_health_ |= hal::kNodeLost;
    latch_fault(
        {hal::RigFaultKind::kNodeLeftOperational, hb.node_id(), static_cast<std::uint32_t>(hb.state())});
  }
}

void CanRig::on_emcy(const CanFrame& f) {
  EmcyMessage m;
  if (!decode_emcy(f, m)) {
    ++counters_.bad_dlc_frames;
    return;
  }
  ++counters_.emcy_received;
  last_emcy_ = m;
  if (m.error_code != 0 && running_) {
    fault_code_ = m.error_code;
    pending_health_ |= (m.node_id == cfg_.drive_node_id) ? hal::kDriveFault : hal::kSensorOutOfRange;
    latch_fault({hal::RigFaultKind::kEmcy, m.node_id, m.error_code, m.error_register});
  }
}

void CanRig::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  ++counters_.frames_received;
  if (drive_sdo_.on_frame(f, now_ns) || sensor_sdo_.on_frame(f, now_ns)) return;
  const std::uint8_t d = cfg_.drive_node_id, s = cfg_.sensor_node_id;
  for (HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
    if (f.id != heartbeat_cob(hb->node_id())) continue;
    if (hb->on_frame(f, now_ns)) {
      on_heartbeat(*hb);
    } else {
      ++counters_.bad_dlc_frames;
    }
    return;
  }
  if (f.id == emcy_cob(d) || f.id == emcy_cob(s)) {
    on_emcy(f);
    return;
  }
  std::int64_t v[2];
  const PdoMapping* mapping = f.id == tpdo_cob(1, d)   ? &dtpdo1_
                              : f.id == tpdo_cob(2, d) ? &dtpdo2_
                              : f.id == tpdo_cob(1, s) ? &stpdo1_
                                                       : nullptr;
  if (mapping == nullptr) {
    ++counters_.unexpected_frames;
    return;
  }
  if (!pdo_decode(*mapping, f, v)) {
    ++counters_.bad_dlc_frames;
    return;
  }
  if (mapping == &dtpdo1_) {
    statusword_ = static_cast<std::uint16_t>(v[0]);
    position_counts_ = v[1];
    fresh_d1_ = true;
    ++counters_.drive_tpdo1;
  } else if (mapping == &dtpdo2_) {
    velocity_units_ = v[0];
    torque_units_ = v[1];
    fresh_d2_ = true;
    ++counters_.drive_tpdo2;
  } else {
    torque_counts_ = v[0];
    wheel_counts_ = v[1];
    fresh_s1_ = true;
    ++counters_.sensor_tpdo1;
  }
}

void CanRig::send_cycle_frames(std::uint64_t now_ns) {
  fresh_d1_ = fresh_d2_ = fresh_s1_ = false;
  std::int64_t v[2] = {controlword_, target_units_};
  CanFrame rpdo;
  rpdo.id = rpdo_cob(1, cfg_.drive_node_id);
  pdo_encode(rpdo1_, v, rpdo);
  bool ok = bus_.send(rpdo) == SendResult::kSent;
  ok = (bus_.send(make_sync_frame()) == SendResult::kSent) && ok;
  ok = (hb_producer_.poll(now_ns, bus_) == SendResult::kSent) && ok;
  if (!ok) {
    ++counters_.tx_failures;
    pending_health_ |= hal::kTxOverflow;
  }
}

// --- RT path ---
void CanRig::check_cycle(std::uint64_t now, std::uint32_t& health) {
  for (HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
    if (hb->poll(now)) {
      health |= hal::kNodeLost;
      latch_fault({hal::RigFaultKind::kHeartbeatLost, hb->node_id(), cfg_.node_heartbeat_timeout_ms});
    }
  }
  const BusErrorCounters& e = bus_.errors();
  if (e.bus_off != last_bus_errors_.bus_off) {
    health |= hal::kBusError;
    latch_fault({hal::RigFaultKind::kBusOff});
  }
  if (e.error_passive != last_bus_errors_.error_passive || e.rx_overflow != last_bus_errors_.rx_overflow ||
      e.controller_restarted != last_bus_errors_.controller_restarted) {
    health |= hal::kBusError;
  }
  if (e.tx_queue_full != last_bus_errors_.tx_queue_full) health |= hal::kTxOverflow;
  last_bus_errors_ = e;

  if (!fresh_d1_) health |= hal::kSteerAngleStale;
  if (!fresh_s1_) health |= hal::kSteerTorqueStale | hal::kSpeedStale;
  if (!fresh_d1_ || !fresh_d2_ || !fresh_s1_) {
    ++counters_.stale_cycles;
    if (++stale_run_ >= cfg_.stale_cycles_to_fault) {
      const std::uint32_t missing = (fresh_d1_ ? 0u : 1u) | (fresh_d2_ ? 0u : 2u) | (fresh_s1_ ? 0u : 4u);
      latch_fault({hal::RigFaultKind::kStalePdo, stale_run_, missing});
    }
  } else {
    stale_run_ = 0;
  }
  const Cia402State st = drive_state();
  // While enabling, a drive in Fault is what the machine's fault reset is for.
  if ((st == Cia402State::kFault || st == Cia402State::kFaultReactionActive)) {
    health |= hal::kDriveFault;
    if (status_ != hal::RigStatus::kEnabling) {
      latch_fault({hal::RigFaultKind::kDriveReportsFault, cfg_.drive_node_id, statusword_});
    }
  }
  if (st != Cia402State::kOperationEnabled) {
    health |= hal::kDriveNotEnabled;
    if (status_ == hal::RigStatus::kEnabled && !disabling_) {
      latch_fault({hal::RigFaultKind::kDriveLeftEnabled, cfg_.drive_node_id, statusword_});
    }
  }
}

hal::RigMeasurement CanRig::read() {
  const std::uint64_t now = clock_.now_ns();
  drain(now);
  std::uint32_t health = pending_health_;
  pending_health_ = 0;
  if (!running_) {
    // Not started (or start failed): nothing measured is fresh and the drive is not enabled.
    health |= hal::kSteerAngleStale | hal::kSteerTorqueStale | hal::kSpeedStale | hal::kDriveNotEnabled;
  } else {
    check_cycle(now, health);
  }
  if (status_ == hal::RigStatus::kEnabling) step_enable();
  return measurement(now, health);
}

hal::RigMeasurement CanRig::measurement(std::uint64_t now, std::uint32_t health) {
  hal::RigMeasurement m;
  m.steer_angle_rad = rad_from_position_counts(position_counts_);
  m.steer_rate_radps = radps_from_velocity_units(velocity_units_);
  m.motor_torque_Nm = torque_Nm_from_units(torque_units_);
  m.steer_torque_Nm = steer_torque_Nm_from_counts(torque_counts_);
  const std::int64_t dev = torque_counts_ - cfg_.steer_torque_zero_counts;
  if (dev >= cfg_.steer_torque_max_abs_counts || -dev >= cfg_.steer_torque_max_abs_counts) {
    health |= hal::kSensorOutOfRange;
  }
  m.rear_wheel_angle_rad = static_cast<double>(wheel_counts_) / cfg_.rear_wheel_counts_per_rev * kTwoPi;
  if (fresh_s1_) {
    const double dt = last_speed_sample_ns_ ? static_cast<double>(now - last_speed_sample_ns_) * 1e-9 : 0.0;
    speed_mps_ = speed_average_.update(speed_.update(static_cast<double>(wheel_counts_), dt) /
                                       cfg_.rear_wheel_counts_per_rev * kTwoPi * cfg_.rear_wheel_radius_m);
    last_speed_sample_ns_ = now;
  }
  m.speed_mps = speed_mps_;
  m.sample_time_ns = now;
  m.health = health;
  m.fault_code = fault_code_;
  return m;
}

void CanRig::command_torque(double motor_torque_Nm) {
  if (!cfg_.torque_mode) return;  // a velocity mode: 0x6071 is not mapped
  if (status_ != hal::RigStatus::kEnabled || disabling_ || !std::isfinite(motor_torque_Nm)) {
    target_units_ = 0;
    return;
  }
  target_units_ = torque_units_from_Nm(motor_torque_Nm);
}

void CanRig::command(double steer_rate_radps) {
  if (cfg_.torque_mode) return;  // the target is a torque (command_torque)
  if (status_ != hal::RigStatus::kEnabled || disabling_ || !std::isfinite(steer_rate_radps)) {
    target_units_ = 0;
    return;
  }
  const double lim = cfg_.max_steer_rate_radps;
  const double r = steer_rate_radps > lim ? lim : (steer_rate_radps < -lim ? -lim : steer_rate_radps);
  target_units_ = velocity_units_from_radps(r);
}

void CanRig::end_cycle(std::uint64_t period_ns) {
  if (period_ns != 0) period_ns_ = period_ns;
  if (!started_) return;
  ++counters_.cycles;
  if (disabling_) step_disable();
  send_cycle_frames(clock_.now_ns());
}

}  // namespace bikesim::can
