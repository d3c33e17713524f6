#include "bikesim/rig/rig_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::rig {

using namespace bikesim::can;

// ---------------- drive ----------------
DriveNode::DriveNode(CanBus& bus, RigEmulator& rig, LogSink log)
    : EmulatedNode(bus, rig.config().can.drive_node_id,
                   "drive node " + std::to_string(rig.config().can.drive_node_id), std::move(log)),
      rig_(rig),
      scaling_(DriveScaling::from(rig.config().can)) {
  ObjectDictionary& o = od();
  o.add_u16(od402::kControlword, 0, OdAccess::kRw, 0);
  o.add_u16(od402::kStatusword, 0, OdAccess::kRo, 0);
  o.add_u16(od402::kQuickStopOptionCode, 0, OdAccess::kRw,
            2);  // slow down on quick-stop ramp, then switch on disabled
  o.add_u8(od402::kModesOfOperation, 0, OdAccess::kRw, 0);
  o.add_u8(od402::kModesOfOperationDisplay, 0, OdAccess::kRo, 0);
  o.add_u32(od402::kPositionActual, 0, OdAccess::kRo, 0);
  o.add_u32(od402::kVelocityActual, 0, OdAccess::kRo, 0);
  o.add_u16(od402::kTorqueActual, 0, OdAccess::kRo, 0);
  o.add_u32(od402::kTargetVelocity, 0, OdAccess::kRw, 0);
  o.add_u16(od402::kTargetTorque, 0, OdAccess::kRw, 0);
  const RigEmulatorConfig& c = rig.config();
  o.add_u32(od402::kSupportedDriveModes, 0, OdAccess::kConst,
            (c.supports_csv ? kSupportsCsv : 0u) | (c.supports_pv ? kSupportsPv : 0u) |
                (c.supports_cst ? kSupportsCst : 0u) | (c.supports_tq ? kSupportsTq : 0u));
  o.find(od402::kModesOfOperation, 0)->on_write =
      [this](const std::vector<std::uint8_t>& v) -> std::uint32_t {
    const auto mode = static_cast<std::int8_t>(v[0]);
    const RigEmulatorConfig& cfg = rig_.config();
    const bool ok = (mode == 9 && cfg.supports_csv) || (mode == 3 && cfg.supports_pv) ||
                    (mode == 10 && cfg.supports_cst) || (mode == 4 && cfg.supports_tq);
    if (!ok) return kSdoAbortInvalidValue;
    if (device_.state() == Cia402State::kOperationEnabled) return kSdoAbortDeviceState;
    return 0;
  };
  o.find(od402::kModesOfOperation, 0)->after_write = [this](const std::vector<std::uint8_t>& v) {
    od().set_u32(od402::kModesOfOperationDisplay, 0, v[0]);
    const bool torque = v[0] == 10 || v[0] == 4;
    rig_.plant().drive().set_torque_mode(torque);
    const char* name = v[0] == 9    ? "9 (cyclic synchronous velocity)"
                       : v[0] == 3  ? "3 (profile velocity)"
                       : v[0] == 10 ? "10 (cyclic synchronous torque)"
                                    : "4 (profile torque)";
    this->log(std::string("mode of operation ") + name);
  };
}

void DriveNode::on_reset_application() {
  device_.reset();
  od().set_u32(od402::kControlword, 0, 0);
  od().set_u32(od402::kTargetVelocity, 0, 0);
  od().set_u32(od402::kTargetTorque, 0, 0);
  od().set_u32(od402::kModesOfOperation, 0, 0);
  rig_.plant().drive().set_torque_mode(false);
  od().set_u32(od402::kModesOfOperationDisplay, 0, 0);
  od().set_u32(0x1001, 0, 0);
  rig_.plant().drive().disable();
  logged_state_ = device_.state();
}

double DriveNode::target_velocity_radps() const {
  const auto units = static_cast<std::int32_t>(od().get_u32(od402::kTargetVelocity, 0));
  return scaling_.radps_from_velocity_units(units);
}

double DriveNode::target_torque_Nm() const {
  const auto units = static_cast<std::int16_t>(od().get_u32(od402::kTargetTorque, 0) & 0xFFFF);
  return scaling_.torque_Nm_from_units(units);
}

void DriveNode::apply_power() {
  auto& drive = rig_.plant().drive();
  if (device_.state() != logged_state_) {
    log(std::string("CiA 402 ") + cia402_state_name(logged_state_) + " -> " +
        cia402_state_name(device_.state()));
    logged_state_ = device_.state();
  }
  if (device_.operation_enabled()) {
    if (!drive.enabled()) drive.enable(rig_.plant().sensors().drive_rate_radps);
    if (drive.config().torque_mode) {
      drive.set_torque_command(target_torque_Nm());
    } else {
      drive.set_command(target_velocity_radps());
    }
  } else if (device_.braking()) {
    if (drive.enabled()) drive.quick_stop();
  } else {
    drive.disable();
  }
}

void DriveNode::after_rpdos(std::uint64_t /*now_ns*/) {
  device_.apply_controlword(static_cast<std::uint16_t>(od().get_u32(od402::kControlword, 0)));
  apply_power();
}

void DriveNode::after_plant_step(std::uint64_t /*now_ns*/) {
  device_.update(rig_.plant().drive().mode() == sim::DriveVelocityLoop::Mode::kDisabled);
  apply_power();
}

void DriveNode::inject_fault(std::uint16_t emcy_code, std::uint8_t error_register, std::uint64_t now_ns) {
  send_emcy(emcy_code, error_register, now_ns);
  device_.set_fault();
  apply_power();
}

void DriveNode::on_heartbeat_lost(std::uint8_t /*producer*/, std::uint64_t now_ns) {
  // CiA 301 0x8130 life guard / heartbeat error; the drive's communication-error reaction is a fault (quick
  // stop).
  inject_fault(0x8130, 0x11, now_ns);
}

void DriveNode::before_tpdos(std::uint64_t /*now_ns*/) {
  const sim::SensorSample& s = rig_.plant().sensors();
  ObjectDictionary& o = od();
  o.set_u32(od402::kStatusword, 0, device_.statusword());
  o.set_u32(od402::kPositionActual, 0,
            static_cast<std::uint32_t>(scaling_.position_counts_from_encoder_counts(s.steer_counts)));
  o.set_u32(od402::kVelocityActual, 0,
            static_cast<std::uint32_t>(scaling_.velocity_units_from_radps(s.drive_rate_radps)));
  o.set_u32(od402::kTorqueActual, 0,
            static_cast<std::uint32_t>(scaling_.torque_units_from_Nm(s.drive_torque_Nm)));
}

// ---------------- sensor ----------------
SensorNode::SensorNode(CanBus& bus, RigEmulator& rig, LogSink log)
    : EmulatedNode(bus, rig.config().can.sensor_node_id,
                   "sensor node " + std::to_string(rig.config().can.sensor_node_id), std::move(log)),
      rig_(rig),
      torque_scaling_(SteerTorqueScaling::from(rig.config().can)) {
  const auto& c = rig.config().can;
  od().add_u16(c.sensor_torque_index, c.sensor_torque_sub, OdAccess::kRo, 0);
  od().add_u32(c.sensor_wheel_count_index, c.sensor_wheel_count_sub, OdAccess::kRo, 0);
}

void SensorNode::before_tpdos(std::uint64_t /*now_ns*/) {
  const auto& c = rig_.config().can;
  const sim::SensorSample& s = rig_.plant().sensors();
  // The sensor node sends the averaged reading (rig-facts.md: 5-sample mean of the 10 kHz ADC) in the counts
  // the master converts back (SteerTorqueScaling).
  od().set_u32(c.sensor_torque_index, c.sensor_torque_sub,
               static_cast<std::uint32_t>(torque_scaling_.counts_from_Nm(s.steer_torque_Nm)));
  od().set_u32(c.sensor_wheel_count_index, c.sensor_wheel_count_sub,
               static_cast<std::uint32_t>(s.rear_wheel_counts));
}

// ---------------- rig ----------------
RigEmulator::RigEmulator(CanBus& bus, const RigEmulatorConfig& cfg, std::unique_ptr<sim::Rider> rider,
                         LogSink log)
    : bus_(bus),
      cfg_(cfg),
      log_(log),
      plant_(cfg.plant),
      rider_(rider ? std::move(rider) : std::make_unique<sim::HandsOffRider>()),
      drive_(bus, *this, log),
      sensor_(bus, *this, log) {}

void RigEmulator::power_on(std::uint64_t now_ns) {
  plant_.reset();
  rider_->reset();
  drive_.power_on(now_ns);
  sensor_.power_on(now_ns);
  last_sync_ns_ = now_ns;
  for (auto& f : faults_) {
    if (f.event.at_ms == 0.0 && !f.started) start_fault(f.event, now_ns), f.started = true;
  }
}

void RigEmulator::add_faults(const std::vector<FaultEvent>& events) {
  for (const auto& e : events) faults_.push_back({e, false, false});
}

double RigEmulator::emulated_ms() const {
  return static_cast<double>(syncs_) * cfg_.can.cycle_period_us / 1000.0;
}

void RigEmulator::step_plant(std::uint64_t period_ns, std::uint64_t now_ns) {
  sim::RiderView view;
  view.handlebar_angle_rad = plant_.truth().steering.upper_angle_rad;
  view.handlebar_rate_radps = plant_.truth().steering.upper_rate_radps;
  const double t = rider_->torque(plant_.elapsed_s(), view);
  plant_.advance(period_ns, t);
  drive_.after_plant_step(now_ns);
  const bool powered = motor_powered();
  if (motor_was_powered_ && !powered) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "motor at rest and unpowered: rate %.4f rad/s, drive state %s",
                  plant_.sensors().drive_rate_radps, cia402_state_name(drive_state()));
    log(buf);
  }
  motor_was_powered_ = powered;
}

void RigEmulator::on_sync(std::uint64_t now_ns) {
  if (free_running_) {
    log("SYNC again: back in lock-step with the master");
    free_running_ = false;
  }
  last_sync_ns_ = now_ns;
  drive_.sync_receive(now_ns);
  sensor_.sync_receive(now_ns);
  step_plant(std::uint64_t{cfg_.can.cycle_period_us} * 1000, now_ns);
  ++syncs_;
  run_faults(now_ns);
  drive_.sync_transmit(now_ns);
  sensor_.sync_transmit(now_ns);
}

void RigEmulator::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  if (f.id == kCobSync && !f.rtr) {
    if (f.dlc == 0 || f.dlc == 1) {
      on_sync(now_ns);
    } else {
      ++unexpected_;  // CiA 301: a SYNC with an unexpected length is an error (EMCY 0x8240)
      drive_.send_emcy(0x8240, 0x10, now_ns);
    }
    return;
  }
  const bool a = drive_.on_frame(f, now_ns);
  const bool b = sensor_.on_frame(f, now_ns);
  if (!a && !b && (f.id & 0x780) != kCobHeartbeatBase) ++unexpected_;
}

void RigEmulator::poll(std::uint64_t now_ns) {
  CanFrame f;
  while (bus_.receive(f)) on_frame(f, now_ns);
  drive_.poll(now_ns);
  sensor_.poll(now_ns);
  // Free run when the master is gone, so that a quick stop brakes the motor to rest.
  // At least 5 periods, so a slow master (or a loaded machine) is not mistaken for a dead one.
  const auto limit_ns = std::max(static_cast<std::uint64_t>(cfg_.free_run_after_ms * 1e6),
                                 5 * std::uint64_t{cfg_.can.cycle_period_us} * 1000);
  if (now_ns - last_sync_ns_ > limit_ns && motor_powered()) {
    if (!free_running_) {
      free_running_ = true;
      last_free_run_ns_ = now_ns;
      char buf[96];
      std::snprintf(buf, sizeof buf, "no SYNC for %.1f ms: the plant runs on the wall clock",
                    static_cast<double>(limit_ns) / 1e6);
      log(buf);
    }
    const std::uint64_t period = std::uint64_t{cfg_.can.cycle_period_us} * 1000;
    while (now_ns - last_free_run_ns_ >= period) {
      step_plant(period, now_ns);
      last_free_run_ns_ += period;
    }
  }
}

void RigEmulator::start_fault(const FaultEvent& e, std::uint64_t now_ns) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "fault injection at %.1f ms: %s", emulated_ms(),
                fault_action_name(e.action));
  log(buf);
  switch (e.action) {
    case FaultAction::kDropTpdo: drive_.set_tpdo_dropped(true); break;
    case FaultAction::kWrongDlc: drive_.set_tpdo_wrong_dlc(true); break;
    case FaultAction::kStopSensor: sensor_.set_silent(true); break;
    case FaultAction::kEmcy:
      drive_.inject_fault(static_cast<std::uint16_t>(e.code), static_cast<std::uint8_t>(e.arg), now_ns);
      break;
    case FaultAction::kSdoAbort: drive_.sdo().inject_abort(static_cast<std::uint16_t>(e.arg), e.code); break;
    case FaultAction::kStallHeartbeat: drive_.set_heartbeat_stalled(true); break;
    case FaultAction::kReboot: drive_.power_on(now_ns); break;
  }
}

void RigEmulator::run_faults(std::uint64_t now_ns) {
  const double t = emulated_ms();
  for (auto& f : faults_) {
    if (!f.started && t >= f.event.at_ms) {
      f.started = true;
      start_fault(f.event, now_ns);
    }
    if (f.started && !f.ended && f.event.duration_ms > 0 && t >= f.event.at_ms + f.event.duration_ms) {
      f.ended = true;
      log(std::string("fault injection ends: ") + fault_action_name(f.event.action));
      if (f.event.action == FaultAction::kDropTpdo) drive_.set_tpdo_dropped(false);
      if (f.event.action == FaultAction::kWrongDlc) drive_.set_tpdo_wrong_dlc(false);
      if (f.event.action == FaultAction::kStallHeartbeat) drive_.set_heartbeat_stalled(false);
    }
  }
}

}  // namespace bikesim::rig
