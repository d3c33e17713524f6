#include "bikesim/sim/virtual_rig.hpp"

#include <cmath>
#include <cstdio>

#include "bikesim/config/rig_checks.hpp"

namespace bikesim::sim {

VirtualRig::VirtualRig(const VirtualRigConfig& cfg, std::unique_ptr<Rider> rider)
    : cfg_(cfg), physics_(cfg), rider_(rider ? std::move(rider) : std::make_unique<HandsOffRider>()) {
  last_.sample_time_ns = physics_.time_ns();
}

bool VirtualRig::start() {
  try {
    config::check_virtual_rig(cfg_);
  } catch (const config::ConfigError& e) {
    error_ = std::string("virtual rig config: ") + e.what();
    return false;
  }
  if (faults_.fail_start) {
    error_ = "virtual rig: start failed (injected)";
    return false;
  }
  physics_.reset();
  rider_->reset();
  view_ = VirtualView{};
  end_stop_cycles_ = 0;
  status_ = hal::RigStatus::kDisabled;
  fault_ = {};
  started_ = true;
  last_ = hal::RigMeasurement{};
  (void)read();  // prime the values that stale channels repeat
  error_.clear();
  return true;
}

void VirtualRig::stop() {
  physics_.drive().quick_stop();  // brakes to zero, then disables itself
  if (status_ != hal::RigStatus::kFault) status_ = hal::RigStatus::kDisabled;
}

std::string VirtualRig::describe(const hal::RigFault& f) const {
  switch (f.kind) {
    case hal::RigFaultKind::kNone: return "virtual rig: fault declared by the loop";
    case hal::RigFaultKind::kNotStarted: return "virtual rig: enable requested before start()";
    case hal::RigFaultKind::kInjectedDriveFault: {
      char code[16];
      (void)std::snprintf(code, sizeof code, "0x%04X", f.a);  // at most 10 characters: always fits
      return std::string("virtual rig: the drive reports a fault (injected, code ") + code + ")";
    }
    case hal::RigFaultKind::kInjectedEnableFailure: return "virtual rig: enable failed (injected)";
    default: return "virtual rig: fault kind " + std::to_string(static_cast<int>(f.kind));
  }
}

void VirtualRig::latch(const hal::RigFault& fault) {
  physics_.drive().quick_stop();
  if (status_ != hal::RigStatus::kFault) fault_ = fault;
  status_ = hal::RigStatus::kFault;
}

void VirtualRig::request_enable() {
  if (status_ == hal::RigStatus::kEnabled || status_ == hal::RigStatus::kEnabling) return;
  if (!started_) {
    latch({hal::RigFaultKind::kNotStarted});
    return;
  }
  fault_ = {};  // the CiA 402 fault reset acknowledges the latched fault
  status_ = hal::RigStatus::kEnabling;
}

void VirtualRig::request_disable(bool fault) {
  if (fault) {
    latch({});  // kind kNone: the loop knows its own reason
    return;
  }
  physics_.drive().quick_stop();
  if (status_ != hal::RigStatus::kFault) status_ = hal::RigStatus::kDisabling;
}

// The emulated drive answers a request within one cycle: enabling completes (or fails) at the next read(), a
// disable when the quick stop has ended.
void VirtualRig::step_drive_state() {
  if (status_ == hal::RigStatus::kEnabling) {
    if (faults_.drive_fault) {
      latch({hal::RigFaultKind::kInjectedDriveFault, faults_.drive_fault_code});
    } else if (faults_.fail_enable) {
      latch({hal::RigFaultKind::kInjectedEnableFailure});
    } else {
      physics_.drive().enable(physics_.truth().steering.motor_rate_radps);
      status_ = hal::RigStatus::kEnabled;
    }
  } else if (status_ == hal::RigStatus::kDisabling && !physics_.drive().enabled() &&
             physics_.drive().mode() == DriveVelocityLoop::Mode::kDisabled) {
    status_ = hal::RigStatus::kDisabled;
  }
}

hal::RigMeasurement VirtualRig::read() {
  step_drive_state();
  const SensorSample& s = physics_.sensors();
  hal::RigMeasurement m = last_;
  std::uint32_t health = hal::kHealthOk;
  if (faults_.torque_sensor_stale) {
    health |= hal::kSteerTorqueStale;
  } else {
    m.steer_torque_Nm = s.steer_torque_Nm;
  }
  if (faults_.steer_encoder_stale) {
    health |= hal::kSteerAngleStale;
  } else {
    m.steer_angle_rad = s.steer_angle_rad;
  }
  if (faults_.speed_stale) {
    health |= hal::kSpeedStale;
  } else {
    m.speed_mps = s.speed_mps;
    m.rear_wheel_angle_rad = s.rear_wheel_angle_rad;
  }
  m.steer_rate_radps = s.drive_rate_radps;
  m.motor_torque_Nm = s.drive_torque_Nm;
  m.sample_time_ns = s.time_ns;
  if (s.torque_saturated) health |= hal::kSensorOutOfRange;
  if (faults_.drive_fault) health |= hal::kDriveFault;
  if (!physics_.drive().enabled()) health |= hal::kDriveNotEnabled;
  m.health = health;
  m.fault_code =
      faults_.drive_fault ? faults_.drive_fault_code : (beyond_end_stop() ? kFaultCodeEndStop : 0U);
  last_ = m;
  return m;
}

void VirtualRig::command(double steer_rate_radps) {
  if (status_ != hal::RigStatus::kEnabled || cfg_.drive.torque_mode) return;
  physics_.drive().set_command(steer_rate_radps);
}

void VirtualRig::command_torque(double motor_torque_Nm) {
  if (status_ != hal::RigStatus::kEnabled) return;
  physics_.drive().set_torque_command(motor_torque_Nm);
}

void VirtualRig::end_cycle(std::uint64_t period_ns) {
  if (faults_.drive_fault && status_ != hal::RigStatus::kFault) {
    latch({hal::RigFaultKind::kInjectedDriveFault, faults_.drive_fault_code});
  }
  const auto& steering = physics_.truth().steering;
  RiderView rv;
  rv.bicycle = view_;
  rv.handlebar_angle_rad = steering.upper_angle_rad;
  rv.handlebar_rate_radps = steering.upper_rate_radps;
  const double rider_torque = rider_->torque(physics_.elapsed_s(), rv);
  physics_.advance(period_ns, rider_torque);
  if (physics_.truth().beyond_end_stop) ++end_stop_cycles_;
}

void VirtualRig::present(const VirtualView& view) { view_ = view; }

void VirtualRig::inject(const FaultInjection& faults) { faults_ = faults; }

void VirtualRig::set_steer_state(double angle_rad, double rate_radps) {
  physics_.set_steer_state(angle_rad, rate_radps);
}

}  // namespace bikesim::sim
