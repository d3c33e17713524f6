#include "bikesim/can/can_rig.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::can {
namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr std::uint64_t kMs = 1'000'000;

bool drive_powered(Cia402State s) {
  return s == Cia402State::kOperationEnabled || s == Cia402State::kQuickStopActive ||
         s == Cia402State::kFaultReactionActive;
}
}  // namespace

CanRig::CanRig(CanBus& bus, Clock& clock, const CanRigConfig& config)
    : bus_(bus),
      clock_(clock),
      cfg_(config),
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
             config.speed_foaw_fit == "best"),
      speed_average_(static_cast<int>(config.speed_average_samples)) {}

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
  return {sdo_tx_cob(d), sdo_tx_cob(s), heartbeat_cob(d), heartbeat_cob(s), emcy_cob(d), emcy_cob(s),
          tpdo_cob(1, d), tpdo_cob(2, d), tpdo_cob(1, s)};
}

// --- conversions ---
std::int32_t CanRig::velocity_units_from_radps(double radps) const {
  if (!std::isfinite(radps)) return 0;
  const double units = radps / kTwoPi * cfg_.steer_encoder_counts_per_rev * cfg_.velocity_units_per_count_per_s;
  const double r = std::round(units);
  if (r > 2147483647.0) return 2147483647;
  if (r < -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(r);
}
std::int32_t CanRig::torque_units_from_Nm(double torque_Nm) const {
  if (!std::isfinite(torque_Nm)) return 0;
  // Never more than the rated torque (0x6071 is relative to it), and within int16.
  const double lim = cfg_.rated_torque_Nm;
  const double t = torque_Nm > lim ? lim : (torque_Nm < -lim ? -lim : torque_Nm);
  const double r = std::round(t / cfg_.rated_torque_Nm * cfg_.torque_actual_units_per_rated);
  return static_cast<std::int32_t>(r > 32767.0 ? 32767.0 : (r < -32768.0 ? -32768.0 : r));
}
double CanRig::radps_from_velocity_units(std::int64_t units) const {
  return static_cast<double>(units) / cfg_.velocity_units_per_count_per_s / cfg_.steer_encoder_counts_per_rev * kTwoPi;
}
double CanRig::rad_from_position_counts(std::int64_t counts) const {
  return static_cast<double>(counts - cfg_.steer_angle_zero_counts) / cfg_.steer_encoder_counts_per_rev * kTwoPi;
}
double CanRig::torque_Nm_from_units(std::int64_t units) const {
  return static_cast<double>(units) / cfg_.torque_actual_units_per_rated * cfg_.rated_torque_Nm;
}
double CanRig::steer_torque_Nm_from_counts(std::int64_t counts) const {
  return static_cast<double>(counts - cfg_.steer_torque_zero_counts) * cfg_.steer_torque_Nm_per_count;
}

bool CanRig::choose_drive_mode() {
  // The haptic law fixes the family: velocity (CSV 9, PV 3) or torque (CST 10, profile torque 4). "auto" prefers the
  // cyclic synchronous mode when 0x6502 lists it or is absent (the 0x6060 write then tells).
  const bool torque = cfg_.torque_mode;
  const Cia402Mode cyclic = torque ? Cia402Mode::kCyclicSyncTorque : Cia402Mode::kCyclicSyncVelocity;
  const Cia402Mode profile = torque ? Cia402Mode::kProfileTorque : Cia402Mode::kProfileVelocity;
  if (cfg_.drive_mode != "auto") {
    const bool want_cyclic = cfg_.drive_mode == "csv" || cfg_.drive_mode == "cst";
    mode_ = want_cyclic ? cyclic : profile;
    return true;
  }
  std::uint32_t modes = 0;
  bool missing = false;
  if (sdo_read(drive_sdo_, od402::kSupportedDriveModes, 0, modes, missing)) {
    const std::uint32_t cyclic_bit = torque ? kSupportsCst : kSupportsCsv;
    const std::uint32_t profile_bit = torque ? kSupportsTq : kSupportsPv;
    if (!(modes & (cyclic_bit | profile_bit))) {
      return fail("start: drive node %u supports neither %s (0x6502 supported drive modes = 0x%08X)%s",
                  cfg_.drive_node_id, torque ? "CST nor profile torque" : "CSV nor PV", modes,
                  torque ? "; haptic_law = kinematic-torque needs a torque mode" : "");
    }
    mode_ = (modes & cyclic_bit) ? cyclic : profile;
    return true;
  }
  if (!missing) return false;
  mode_ = cyclic;  // no 0x6502: assume the cyclic mode, the 0x6060 write tells
  return true;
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

// --- errors ---
bool CanRig::fail(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(error_, sizeof error_, fmt, ap);
  va_end(ap);
  return false;
}

void CanRig::enter_fault(const char* what) {
  if (status_ != hal::RigStatus::kFault) {
    std::snprintf(error_, sizeof error_, "%s", what);
    status_ = hal::RigStatus::kFault;
  }
  set_disabling();
}

void CanRig::set_disabling() {
  target_units_ = 0;
  if (!disabling_) {
    disabling_ = true;
    disable_since_ns_ = clock_.now_ns();
  }
}

// --- frames ---
void CanRig::drain(std::uint64_t now_ns) {
  CanFrame f;
  while (bus_.receive(f)) on_frame(f, now_ns);
}

void CanRig::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  ++counters_.frames_received;
  if (drive_sdo_.on_frame(f, now_ns) || sensor_sdo_.on_frame(f, now_ns)) return;
  const std::uint8_t d = cfg_.drive_node_id, s = cfg_.sensor_node_id;
  char buf[200];
  for (HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
    if (f.id != heartbeat_cob(hb->node_id())) continue;
    if (!hb->on_frame(f, now_ns)) {
      ++counters_.bad_dlc_frames;
      return;
    }
    if (hb->state() == NmtState::kBootUp && running_) {
      ++counters_.boot_ups_seen;
      // A rebooted drive has reset its application: its last statusword no longer holds.
      if (hb == &drive_hb_) statusword_ = 0;
      pending_health_ |= hal::kNodeLost;
      std::snprintf(buf, sizeof buf, "%s node %u rebooted (boot-up message while running)",
                    hb == &drive_hb_ ? "drive" : "sensor", hb->node_id());
      enter_fault(buf);
    } else if (running_ && hb->state() != NmtState::kOperational) {
      pending_health_ |= hal::kNodeLost;
      std::snprintf(buf, sizeof buf, "%s node %u left operational (heartbeat says %s)",
                    hb == &drive_hb_ ? "drive" : "sensor", hb->node_id(), nmt_state_name(hb->state()));
      enter_fault(buf);
    }
    return;
  }
  if (f.id == emcy_cob(d) || f.id == emcy_cob(s)) {
    EmcyMessage m;
    if (!decode_emcy(f, m)) {
      ++counters_.bad_dlc_frames;
      return;
    }
    ++counters_.emcy_received;
    last_emcy_ = m;
    if (m.error_code != 0 && running_) {
      fault_code_ = m.error_code;
      pending_health_ |= (m.node_id == d) ? hal::kDriveFault : hal::kSensorOutOfRange;
      char reg[96];
      std::snprintf(buf, sizeof buf, "EMCY from %s node %u: 0x%04X %s (error register 0x%02X: %s)",
                    m.node_id == d ? "drive" : "sensor", m.node_id, m.error_code, emcy_error_code_name(m.error_code),
                    m.error_register, emcy_error_register_names(m.error_register, reg, sizeof reg));
      enter_fault(buf);
    }
    return;
  }
  std::int64_t v[2];
  if (f.id == tpdo_cob(1, d)) {
    if (!pdo_decode(dtpdo1_, f, v)) {
      ++counters_.bad_dlc_frames;
      return;
    }
    statusword_ = static_cast<std::uint16_t>(v[0]);
    position_counts_ = v[1];
    fresh_d1_ = seen_d1_ = true;
    ++counters_.drive_tpdo1;
    return;
  }
  if (f.id == tpdo_cob(2, d)) {
    if (!pdo_decode(dtpdo2_, f, v)) {
      ++counters_.bad_dlc_frames;
      return;
    }
    velocity_units_ = v[0];
    torque_units_ = v[1];
    fresh_d2_ = true;
    ++counters_.drive_tpdo2;
    return;
  }
  if (f.id == tpdo_cob(1, s)) {
    if (!pdo_decode(stpdo1_, f, v)) {
      ++counters_.bad_dlc_frames;
      return;
    }
    torque_counts_ = v[0];
    wheel_counts_ = v[1];
    fresh_s1_ = seen_s1_ = true;
    ++counters_.sensor_tpdo1;
    return;
  }
  ++counters_.unexpected_frames;
}

void CanRig::send_cycle_frames(std::uint64_t now_ns) {
  if (disabling_) {
    const Cia402State st = drive_state();
    const bool in_time = now_ns - disable_since_ns_ < std::uint64_t{cfg_.disable_timeout_ms} * kMs;
    // Quick stop brakes the motor actively; once the drive has left the powered states (or the time is up),
    // disable voltage removes power (docs/design.md §5).
    controlword_ = (drive_powered(st) && in_time) ? cw::kQuickStop : cw::kDisableVoltage;
    target_units_ = 0;
  }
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
hal::RigMeasurement CanRig::read() {
  const std::uint64_t now = clock_.now_ns();
  drain(now);
  std::uint32_t health = pending_health_;
  pending_health_ = 0;
  if (!running_) {
    // Not started (or start failed): nothing measured is fresh and the drive is not enabled.
    health |= hal::kSteerAngleStale | hal::kSteerTorqueStale | hal::kSpeedStale | hal::kDriveNotEnabled;
  } else {
    char buf[160];
    for (HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
      if (hb->poll(now)) {
        health |= hal::kNodeLost;
        std::snprintf(buf, sizeof buf, "heartbeat of %s node %u lost (none for more than %u ms)",
                      hb == &drive_hb_ ? "drive" : "sensor", hb->node_id(), cfg_.node_heartbeat_timeout_ms);
        enter_fault(buf);
      }
    }
    const BusErrorCounters& e = bus_.errors();
    if (e.bus_off != last_bus_errors_.bus_off) {
      health |= hal::kBusError;
      enter_fault("CAN bus-off");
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
        std::snprintf(buf, sizeof buf, "no fresh PDO for %u cycles from %s%s%s", stale_run_,
                      fresh_d1_ ? "" : "drive TPDO1 ", fresh_d2_ ? "" : "drive TPDO2 ", fresh_s1_ ? "" : "sensor TPDO1");
        enter_fault(buf);
      }
    } else {
      stale_run_ = 0;
    }
    const Cia402State st = drive_state();
    if (st == Cia402State::kFault || st == Cia402State::kFaultReactionActive) {
      health |= hal::kDriveFault;
      char sw[64];
      std::snprintf(buf, sizeof buf, "drive reports a fault (%s)", describe_statusword(statusword_, sw, sizeof sw));
      enter_fault(buf);
    }
    if (st != Cia402State::kOperationEnabled) {
      health |= hal::kDriveNotEnabled;
      if (status_ == hal::RigStatus::kEnabled && !disabling_) {
        char sw[64];
        std::snprintf(buf, sizeof buf, "drive left Operation enabled (%s)",
                      describe_statusword(statusword_, sw, sizeof sw));
        enter_fault(buf);
      }
    }
  }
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
  last_ = m;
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

void CanRig::end_cycle(std::uint64_t /*period_ns*/) {
  if (!started_) return;
  ++counters_.cycles;
  send_cycle_frames(clock_.now_ns());
}

void CanRig::disable() {
  if (status_ != hal::RigStatus::kFault) status_ = hal::RigStatus::kDisabled;
  set_disabling();
  // Act now: exit paths may never call end_cycle() again.
  if (started_) send_cycle_frames(clock_.now_ns());
}

void CanRig::fault() {
  enter_fault("the loop declared a fault");
  if (started_) send_cycle_frames(clock_.now_ns());
}

// --- boot (not RT) ---
bool CanRig::run_cycle_blocking() {
  send_cycle_frames(clock_.now_ns());
  clock_.sleep_for_ns(std::uint64_t{cfg_.cycle_period_us} * 1000);
  drain(clock_.now_ns());
  return true;
}

bool CanRig::sdo_write(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::size_t size) {
  SdoBlockingOptions opt;
  opt.timeout_ns = std::uint64_t{cfg_.sdo_timeout_ms} * kMs;
  opt.other = this;
  const SdoStatus st = sdo_write_blocking(c, bus_, clock_, index, sub, value, size, opt);
  if (st == SdoStatus::kDone) return true;
  const char* who = c.node_id() == cfg_.drive_node_id ? "drive" : "sensor";
  if (st == SdoStatus::kAborted || st == SdoStatus::kTimedOut) {
    return fail("start: SDO write 0x%04X:%02X = 0x%X to %s node %u %s: 0x%08X %s", index, sub, value, who,
                c.node_id(), st == SdoStatus::kAborted ? "aborted" : "timed out", c.abort_code(),
                sdo_abort_name(c.abort_code()));
  }
  return fail("start: SDO write 0x%04X:%02X to %s node %u failed: %s", index, sub, who, c.node_id(),
              sdo_status_name(st));
}

bool CanRig::sdo_read(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t& value, bool& missing) {
  SdoBlockingOptions opt;
  opt.timeout_ns = std::uint64_t{cfg_.sdo_timeout_ms} * kMs;
  opt.other = this;
  missing = false;
  const SdoStatus st = sdo_upload_blocking(c, bus_, clock_, index, sub, opt);
  if (st == SdoStatus::kDone) {
    value = c.value_u32();
    return true;
  }
  const char* who = c.node_id() == cfg_.drive_node_id ? "drive" : "sensor";
  if (st == SdoStatus::kAborted && (c.abort_code() == kSdoAbortNoObject || c.abort_code() == kSdoAbortNoSubIndex)) {
    missing = true;
  }
  if (st == SdoStatus::kAborted || st == SdoStatus::kTimedOut) {
    return fail("start: SDO read 0x%04X:%02X from %s node %u %s: 0x%08X %s", index, sub, who, c.node_id(),
                st == SdoStatus::kAborted ? "aborted" : "timed out", c.abort_code(), sdo_abort_name(c.abort_code()));
  }
  return fail("start: SDO read 0x%04X:%02X from %s node %u failed: %s", index, sub, who, c.node_id(),
              sdo_status_name(st));
}

// CiA 301 7.4.8: disable the PDO (COB-ID bit 31), set the transmission type, clear the mapping count, write the
// entries, set the count, enable the PDO.
bool CanRig::configure_pdo(SdoClient& c, bool tpdo, int number, std::uint8_t node, const PdoMapping& m) {
  const auto comm = static_cast<std::uint16_t>((tpdo ? 0x1800 : 0x1400) + number - 1);
  const auto map = static_cast<std::uint16_t>((tpdo ? 0x1A00 : 0x1600) + number - 1);
  const std::uint32_t cob = tpdo ? tpdo_cob(number, node) : rpdo_cob(number, node);
  if (!sdo_write(c, comm, 1, 0x80000000u | cob, 4)) return false;
  if (!sdo_write(c, comm, 2, 1, 1)) return false;  // transmission type 1: synchronous, every SYNC
  if (!sdo_write(c, map, 0, 0, 1)) return false;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    if (!sdo_write(c, map, static_cast<std::uint8_t>(i + 1), m.entries[i].mapping_value(), 4)) return false;
  }
  if (!sdo_write(c, map, 0, m.count, 1)) return false;
  return sdo_write(c, comm, 1, cob, 4);
}

bool CanRig::wait_boot_up(std::uint8_t node, std::uint64_t deadline_ns) {
  HeartbeatConsumer& hb = node == cfg_.drive_node_id ? drive_hb_ : sensor_hb_;
  while (hb.state() != NmtState::kBootUp && hb.state() != NmtState::kPreOperational) {
    if (clock_.now_ns() > deadline_ns) {
      return fail("start: no boot-up message from %s node %u within %u ms after NMT reset communication",
                  node == cfg_.drive_node_id ? "drive" : "sensor", node, cfg_.boot_timeout_ms);
    }
    clock_.sleep_for_ns(100'000);
    drain(clock_.now_ns());
  }
  return true;
}

bool CanRig::start() {
  started_ = running_ = false;
  error_[0] = '\0';
  const std::string problem = validate_can_rig_config(cfg_);
  if (!problem.empty()) return fail("start: invalid configuration: %s", problem.c_str());
  status_ = hal::RigStatus::kDisabled;
  disabling_ = false;
  controlword_ = cw::kDisableVoltage;
  target_units_ = 0;
  fault_code_ = 0;
  stale_run_ = 0;
  seen_d1_ = seen_s1_ = false;
  statusword_ = 0;
  speed_.reset();
  speed_average_.reset();
  speed_mps_ = 0.0;
  last_speed_sample_ns_ = 0;
  drive_hb_.disarm();
  sensor_hb_.disarm();
  drain(clock_.now_ns());  // forget whatever was queued
  // Our heartbeat starts at once (pre-operational), so the drive's consumer sees it from its first enable.
  hb_producer_.set_state(NmtState::kPreOperational);
  drive_hb_.configure(cfg_.drive_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  sensor_hb_.configure(cfg_.sensor_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  // Forget the last heartbeat state so that the boot-up after the reset is what we wait for.
  drive_hb_ = HeartbeatConsumer(cfg_.drive_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  sensor_hb_ = HeartbeatConsumer(cfg_.sensor_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  for (std::uint8_t node : {cfg_.drive_node_id, cfg_.sensor_node_id}) {
    if (bus_.send(make_nmt_frame(NmtCommand::kResetCommunication, node)) != SendResult::kSent) {
      return fail("start: could not send NMT reset communication to node %u (tx queue full or bus error)", node);
    }
  }
  hb_producer_.poll(clock_.now_ns(), bus_);
  const std::uint64_t deadline = clock_.now_ns() + std::uint64_t{cfg_.boot_timeout_ms} * kMs;
  if (!wait_boot_up(cfg_.drive_node_id, deadline) || !wait_boot_up(cfg_.sensor_node_id, deadline)) return false;

  // Drive: mode of operation (docs/design.md §6).
  if (!choose_drive_mode()) return false;
  bool missing = false;
  if (!sdo_write(drive_sdo_, od402::kModesOfOperation, 0, static_cast<std::uint8_t>(mode_), 1)) return false;
  std::uint32_t display = 0;
  if (sdo_read(drive_sdo_, od402::kModesOfOperationDisplay, 0, display, missing)) {
    if (static_cast<std::int8_t>(display & 0xFF) != static_cast<std::int8_t>(mode_)) {
      return fail("start: drive node %u shows mode %d in 0x6061 after 0x6060 = %d was written", cfg_.drive_node_id,
                  static_cast<std::int8_t>(display & 0xFF), static_cast<int>(mode_));
    }
  } else if (!missing) {
    return false;
  }
  error_[0] = '\0';
  // Heartbeats: the drive produces its own and consumes ours (a dead daemon stops the motor).
  if (!sdo_write(drive_sdo_, 0x1017, 0, cfg_.node_heartbeat_period_ms, 2)) return false;
  if (!sdo_write(drive_sdo_, 0x1016, 1,
                 (std::uint32_t{cfg_.master_node_id} << 16) | (cfg_.drive_heartbeat_consumer_timeout_ms & 0xFFFF), 4)) {
    return false;
  }
  if (!configure_pdo(drive_sdo_, false, 1, cfg_.drive_node_id, rpdo1_)) return false;
  if (!configure_pdo(drive_sdo_, true, 1, cfg_.drive_node_id, dtpdo1_)) return false;
  if (!configure_pdo(drive_sdo_, true, 2, cfg_.drive_node_id, dtpdo2_)) return false;
  // Sensor node.
  if (!sdo_write(sensor_sdo_, 0x1017, 0, cfg_.node_heartbeat_period_ms, 2)) return false;
  if (cfg_.configure_sensor_pdo && !configure_pdo(sensor_sdo_, true, 1, cfg_.sensor_node_id, stpdo1_)) return false;

  for (std::uint8_t node : {cfg_.drive_node_id, cfg_.sensor_node_id}) {
    if (bus_.send(make_nmt_frame(NmtCommand::kStart, node)) != SendResult::kSent) {
      return fail("start: could not send NMT start to node %u", node);
    }
  }
  hb_producer_.set_state(NmtState::kOperational);
  started_ = true;
  const std::uint64_t now = clock_.now_ns();
  drive_hb_.arm(now);
  sensor_hb_.arm(now);
  // The first PDOs prove the mappings work end to end.
  const std::uint64_t pdo_deadline = now + std::uint64_t{cfg_.boot_timeout_ms} * kMs;
  bool have_d1 = false, have_d2 = false, have_s1 = false;
  while (!(have_d1 && have_d2 && have_s1)) {
    if (clock_.now_ns() > pdo_deadline) {
      started_ = false;
      return fail("start: no %s%s%swithin %u ms after NMT start", have_d1 ? "" : "TPDO1 from the drive, ",
                  have_d2 ? "" : "TPDO2 from the drive, ", have_s1 ? "" : "TPDO1 from the sensor node ",
                  cfg_.boot_timeout_ms);
    }
    run_cycle_blocking();
    have_d1 |= fresh_d1_;
    have_d2 |= fresh_d2_;
    have_s1 |= fresh_s1_;
  }
  running_ = true;
  last_bus_errors_ = bus_.errors();
  stale_run_ = 0;
  error_[0] = '\0';
  return true;
}

bool CanRig::enable() {
  if (!started_) return fail("enable: start() has not succeeded%s%s", error_[0] ? ": " : "", error_);
  if (drive_hb_.lost() || sensor_hb_.lost()) return fail("enable: a node's heartbeat is lost; call start() again");
  status_ = hal::RigStatus::kEnabling;
  disabling_ = false;
  target_units_ = 0;
  fault_code_ = 0;
  stale_run_ = 0;
  error_[0] = '\0';
  const std::uint64_t step_ns = std::uint64_t{cfg_.state_transition_timeout_ms} * kMs;
  Cia402State last = drive_state();
  std::uint64_t step_start = clock_.now_ns();
  controlword_ = cw::kDisableVoltage;
  while (true) {
    const Cia402State st = drive_state();
    if (status_ == hal::RigStatus::kFault) {
      char msg[sizeof error_];
      std::snprintf(msg, sizeof msg, "%s", error_);
      return fail("enable: %.240s", msg);
    }
    if (st == Cia402State::kOperationEnabled && controlword_ == cw::kEnableOperation) {
      status_ = hal::RigStatus::kEnabled;
      return true;
    }
    if (st != last) {
      last = st;
      step_start = clock_.now_ns();
    }
    if (clock_.now_ns() - step_start > step_ns) {
      char sw[64];
      const std::uint16_t sent = controlword_;
      status_ = hal::RigStatus::kDisabled;
      set_disabling();
      return fail("enable: drive node %u still in %s after %u ms of controlword 0x%04X (%s)", cfg_.drive_node_id,
                  cia402_state_name(st), cfg_.state_transition_timeout_ms, sent,
                  describe_statusword(statusword_, sw, sizeof sw));
    }
    std::uint16_t next = controlword_towards_enabled(st);
    if (next == cw::kFaultReset && !(controlword_ & cw::kFaultReset) && controlword_ != cw::kDisableVoltage) {
      next = cw::kDisableVoltage;  // the reset acts on the 0 -> 1 edge of bit 7
    }
    controlword_ = next;
    run_cycle_blocking();
    for (HeartbeatConsumer* hb : {&drive_hb_, &sensor_hb_}) {
      if (hb->poll(clock_.now_ns())) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "heartbeat of node %u lost", hb->node_id());
        enter_fault(buf);
      }
    }
  }
}

bool CanRig::disable_blocking() {
  if (!started_) return true;
  if (!disabling_) disable();
  const std::uint64_t deadline = clock_.now_ns() + 2 * std::uint64_t{cfg_.disable_timeout_ms} * kMs;
  while (clock_.now_ns() < deadline) {
    run_cycle_blocking();
    if (controlword_ == cw::kDisableVoltage && !drive_powered(drive_state())) return true;
  }
  char sw[64];
  return fail("disable: drive node %u did not confirm the disable within %u ms (%s)", cfg_.drive_node_id,
              2 * cfg_.disable_timeout_ms, describe_statusword(statusword_, sw, sizeof sw));
}

}  // namespace bikesim::can
