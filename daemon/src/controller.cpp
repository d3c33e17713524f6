#include "bikesim/daemon/controller.hpp"

#include <cmath>
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::daemon {

namespace {
constexpr std::uint32_t kStaleBits = hal::kSteerAngleStale | hal::kSteerTorqueStale | hal::kSpeedStale;
}  // namespace

Controller::Controller(const config::Config& cfg, hal::Rig& rig)
    : cfg_(cfg),
      rig_(rig),
      step_(cfg.parameters, cfg.simulator),
      pitch_solver_(core::MooreGeometry::from_benchmark(cfg.parameters), 3, 1e-12),
      speed_mps_(cfg.run.speed_mps),
      speed_measured_(cfg.run.speed_source == "measured"),
      pitch_rad_(cfg.parameters.lambda),
      torque_law_(core::needs_torque_mode(cfg.simulator.haptic_law)),
      waiting_for_bars_(cfg.run.start_from_measured_steer) {
  x0_ << 0.0, cfg.run.initial_state_deg[0] * kRadPerDeg, cfg.run.initial_state_deg[1] * kRadPerDeg,
      cfg.run.initial_state_deg[2] * kRadPerDeg, cfg.run.initial_state_deg[3] * kRadPerDeg;
  // Priming the covariance (3 s of the Riccati recursion) happens here, before the loop, never in it.
  step_.reset(x0_, speed_mps_);
  state_ = core::RunState::kConfiguring;
}

void Controller::begin() {
  // With run.enable_drive = false the drive stays disabled (bars free, for calibration) and the run never starts.
  const bool run = cfg_.run.autostart && cfg_.run.enable_drive;
  state_ = run ? core::RunState::kRunning : core::RunState::kReady;
}

void Controller::start_from_bars(const hal::RigMeasurement& m) {
  // The firmware starts from x0 = [0, 0, delta_measured, 0, 0] (rig-facts.md): x0's steer becomes the handlebars'
  // angle, at rest, at the first fresh steer reading (RT-safe: the primed covariance is kept).
  if (!waiting_for_bars_ || (m.health & hal::kSteerAngleStale) || !std::isfinite(m.steer_angle_rad)) return;
  waiting_for_bars_ = false;
  x0_(core::kSteer) = m.steer_angle_rad;
  x0_(core::kSteerRate) = 0.0;
  step_.reset_state(x0_, speed_mps_);
}

void Controller::command_rig(double steer_rate_radps, double motor_torque_Nm) {
  if (torque_law_) {
    rig_.command_torque(motor_torque_Nm);
  } else {
    rig_.command(steer_rate_radps);
  }
}

void Controller::reset_model(const core::Vector5& x0_requested) {
  // The steer is physical: the virtual bicycle restarts with the handlebars where they are (held still), roll and
  // roll rate from x0. (At start-up the virtual rig puts its bars at x0 instead.)
  core::Vector5 x0 = x0_requested;
  x0(core::kSteer) = last_measured_steer_rad_;
  x0(core::kSteerRate) = 0.0;
  step_.reset_state(x0, speed_mps_);
  pitch_rad_ = cfg_.parameters.lambda;
  perturb_cycles_left_ = 0;
}

void Controller::enter_fault(core::FaultCode code) {
  if (state_ == core::RunState::kFault) return;
  state_ = core::RunState::kFault;
  fault_ = code;
  rig_.fault();  // quick stop, then disable the drive
}

core::FaultCode Controller::check_faults(const hal::RigMeasurement& m) {
  stale_cycles_ = (m.health & kStaleBits) ? stale_cycles_ + 1 : 0;
  if (stale_cycles_ >= cfg_.safety.stale_cycles_max) return core::FaultCode::kStaleRigData;
  if (m.health & hal::kDriveFault) return core::FaultCode::kDriveFault;
  if (m.health & (hal::kBusError | hal::kNodeLost)) return core::FaultCode::kRigFault;
  if (rig_.status() == hal::RigStatus::kFault) return core::FaultCode::kRigFault;
  if (!std::isfinite(m.steer_angle_rad) || !std::isfinite(m.steer_torque_Nm) || !std::isfinite(m.speed_mps))
    return core::FaultCode::kNonFiniteState;
  if (std::abs(m.steer_angle_rad) > cfg_.safety.steer_angle_max_deg * kRadPerDeg) return core::FaultCode::kSteerEndStop;
  return core::FaultCode::kNone;
}

const core::CycleRecord& Controller::cycle(const CycleTiming& timing) {
  const hal::RigMeasurement m = rig_.read();
  if (std::isfinite(m.steer_angle_rad)) last_measured_steer_rad_ = m.steer_angle_rad;
  start_from_bars(m);
  // Every state but RUNNING holds the handlebars still (velocity 0), or applies no torque in torque mode.
  double command = 0.0, motor_torque = 0.0;

  if (state_ != core::RunState::kFault) {
    if (const auto fault = check_faults(m); fault != core::FaultCode::kNone) enter_fault(fault);
  }

  if (state_ == core::RunState::kRunning) {
    core::StepInput in;
    in.sensor_torque_Nm = m.steer_torque_Nm;
    in.steer_angle_rad = m.steer_angle_rad;
    in.speed_mps = speed_measured_ ? m.speed_mps : speed_mps_;
    in.motor_torque_Nm = m.motor_torque_Nm;
    if (perturb_cycles_left_ > 0) {
      const double f = core::pulse_factor(perturb_shape_, perturb_cycles_ - perturb_cycles_left_, perturb_cycles_);
      in.roll_torque_Nm = roll_torque_Nm_ * f;
      in.steer_torque_offset_Nm = steer_torque_Nm_ * f;
      --perturb_cycles_left_;
    }
    const core::StepOutput& out = step_.step(in);
    if (!out.x.allFinite()) {
      enter_fault(core::FaultCode::kNonFiniteState);
      step_.reset_state(x0_, speed_mps_);  // never carry NaN into the next cycle
    } else if (std::abs(out.x(core::kRoll)) > cfg_.safety.fall_roll_deg * kRadPerDeg) {
      state_ = core::RunState::kFallen;  // handlebars held still until `reset`
    } else {
      command = out.steer_rate_command_radps;
      motor_torque = out.motor_torque_command_Nm;
    }
  }

  if (state_ != core::RunState::kFault) command_rig(command, motor_torque);
  const core::Vector5& x = step_.last().x;
  rig_.present({x(core::kRoll), x(core::kRollRate), x(core::kSteer), x(core::kSteerRate), x(core::kYaw),
                step_.last().speed_mps});
  rig_.end_cycle(static_cast<std::uint64_t>(std::llround(cfg_.simulator.dt_s * 1e9)));
  fill_record(timing, m, command);
  return record_;
}

void Controller::fill_record(const CycleTiming& t, const hal::RigMeasurement& m, double command) {
  const core::StepOutput& out = step_.last();
  const auto pitch = pitch_solver_.solve(out.x(core::kRoll), out.x(core::kSteer), pitch_rad_);
  if (pitch.converged) pitch_rad_ = pitch.pitch_rad;

  core::CycleRecord& r = record_;
  r.t_s = core::cycle_time_s(t.cycle, cfg_.simulator.dt_s);
  r.cycle = t.cycle;
  r.v_mps = out.speed_mps;
  r.psi_rad = out.x(core::kYaw);
  r.phi_rad = out.x(core::kRoll);
  r.delta_rad = out.x(core::kSteer);
  r.phidot_radps = out.x(core::kRollRate);
  r.deltadot_radps = out.x(core::kSteerRate);
  r.x_m = out.rear_contact.x_m;
  r.y_m = out.rear_contact.y_m;
  r.pitch_rad = pitch_rad_;
  r.T_phi_Nm = out.u(core::kRollTorque);
  r.T_delta_Nm = out.u(core::kSteerTorque);
  r.T_sensor_Nm = m.steer_torque_Nm;
  r.delta_meas_rad = m.steer_angle_rad;
  r.deltadot_cmd_radps = command;
  r.state = static_cast<std::uint64_t>(state_);
  r.wake_latency_us = t.wake_latency_us;
  r.compute_us = 0.0;  // filled by the loop just before publishing
  r.v_meas_mps = m.speed_mps;
  r.motor_torque_Nm = m.motor_torque_Nm;
  r.rear_wheel_angle_rad = m.rear_wheel_angle_rad;
  r.rig_health = m.health;
  r.fault_code = static_cast<std::uint64_t>(fault_);
  r.command_ack = command_ack_;
  r.overruns = t.overruns_total;
  r.stamp_ns = t.stamp_realtime_ns;
}

void Controller::apply(const ipc::ControlCommand& c) {
  using ipc::CommandKind;
  using core::RunState;
  switch (c.kind) {
    case CommandKind::kSetSpeed:
      speed_mps_ = c.speed_mps;
      speed_measured_ = false;  // an explicit speed overrides the rear-wheel measurement
      break;
    case CommandKind::kReset:
      if (state_ != RunState::kFault) {
        core::Vector5 x0 = x0_;
        if (c.has_x0) x0 << 0.0, c.x0[0], c.x0[1], c.x0[2], c.x0[3];
        reset_model(x0);
        state_ = cfg_.run.autostart && cfg_.run.enable_drive ? RunState::kRunning : RunState::kReady;
      }
      break;
    case CommandKind::kPause:
      if (state_ == RunState::kRunning) state_ = RunState::kPaused;
      break;
    case CommandKind::kResume:
      if ((state_ == RunState::kPaused || state_ == RunState::kReady) && cfg_.run.enable_drive)
        state_ = RunState::kRunning;
      break;
    case CommandKind::kPerturb:
      roll_torque_Nm_ = c.perturb_axis == ipc::PerturbAxis::kRoll ? c.amplitude_Nm : 0.0;
      steer_torque_Nm_ = c.perturb_axis == ipc::PerturbAxis::kSteer ? c.amplitude_Nm : 0.0;
      perturb_cycles_left_ = static_cast<std::uint64_t>(std::llround(c.duration_s / cfg_.simulator.dt_s));
      perturb_cycles_ = perturb_cycles_left_;
      perturb_shape_ = c.perturb_shape;
      break;
    case CommandKind::kClearFault:
      if (state_ == RunState::kFault) {
        if (!cfg_.run.enable_drive || rig_.enable()) {  // run.enable_drive = false: the drive stays disabled
          fault_ = core::FaultCode::kNone;
          stale_cycles_ = 0;
          reset_model(x0_);
          state_ = cfg_.run.autostart ? RunState::kRunning : RunState::kReady;
        } else {
          fault_ = core::FaultCode::kEnableFailed;
        }
      }
      break;
    case CommandKind::kShutdown:
      shutdown_ = true;
      break;
    case CommandKind::kNone:
      break;
  }
  command_ack_ = c.seq;
}

}  // namespace bikesim::daemon
