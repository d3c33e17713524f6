#include "bikesim/sim/virtual_rig.hpp"

#include <cmath>

#include "bikesim/sim/config_validation.hpp"

namespace bikesim::sim {

VirtualRig::VirtualRig(const VirtualRigConfig& cfg, std::unique_ptr<Rider> rider)
    : cfg_(cfg), physics_(cfg), rider_(rider ? std::move(rider) : std::make_unique<HandsOffRider>()) {
  last_.sample_time_ns = physics_.time_ns();
}

void VirtualRig::set_error(const char* what) {
  error_.clear();
  error_literal_ = what;
}

bool VirtualRig::start() {
  if (auto bad = validate(cfg_)) {
    error_ = "virtual rig config: " + *bad;
    return false;
  }
  if (faults_.fail_start) {
    set_error("virtual rig: start failed (injected)");
    return false;
  }
  physics_.reset();
  rider_->reset();
  view_ = VirtualView{};
  loop_fault_ = false;
  end_stop_cycles_ = 0;
  status_ = hal::RigStatus::kDisabled;
  started_ = true;
  last_ = hal::RigMeasurement{};
  (void)read();  // prime the values that stale channels repeat
  set_error("");
  return true;
}

bool VirtualRig::enable() {
  if (!started_) {
    set_error("virtual rig: enable() before start()");
    return false;
  }
  if (faults_.drive_fault) {
    set_error("virtual rig: the drive reports a fault (injected); clear it before enabling");
    status_ = hal::RigStatus::kFault;
    return false;
  }
  if (faults_.fail_enable) {
    set_error("virtual rig: enable failed (injected)");
    return false;
  }
  loop_fault_ = false;  // enabling acknowledges a loop-declared fault (CiA 402 fault reset + enable)
  physics_.drive().enable(physics_.truth().steering.motor_rate_radps);
  status_ = hal::RigStatus::kEnabled;
  set_error("");
  return true;
}

void VirtualRig::disable() {
  physics_.drive().quick_stop();  // brakes to zero, then disables itself
  if (status_ != hal::RigStatus::kFault) status_ = hal::RigStatus::kDisabled;
}

void VirtualRig::fault() {
  physics_.drive().quick_stop();
  loop_fault_ = true;
  status_ = hal::RigStatus::kFault;
  set_error("virtual rig: fault declared by the loop");
}

hal::RigMeasurement VirtualRig::read() {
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
  m.fault_code = faults_.drive_fault ? faults_.drive_fault_code : (beyond_end_stop() ? kFaultCodeEndStop : 0U);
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
    physics_.drive().quick_stop();
    status_ = hal::RigStatus::kFault;
    set_error("virtual rig: the drive reports a fault (injected)");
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

hal::RigStatus VirtualRig::status() const { return status_; }

const char* VirtualRig::error() const { return error_.empty() ? error_literal_ : error_.c_str(); }

void VirtualRig::inject(const FaultInjection& faults) { faults_ = faults; }

void VirtualRig::set_steer_state(double angle_rad, double rate_radps) { physics_.set_steer_state(angle_rad, rate_radps); }

}  // namespace bikesim::sim
