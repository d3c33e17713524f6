#include "bikesim/loop/controller.hpp"

#include <algorithm>
#include <cmath>

#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

#include "bikesim/ipc/command_table.hpp"

namespace bikesim::loop {

namespace {
constexpr double kHomingGain_per_s = 5.0;  // P gain of the move to x0 (rate = gain x error, clamped)
constexpr double kHomingBandwidth_radps =
    2.0 * core::kPi * 5.0;                                 // torque mode: the homing velocity loop, 5 Hz
constexpr double kHomingTolerance_rad = 0.5 * kRadPerDeg;  // arrived: |delta_meas - delta0| below this
constexpr std::uint32_t kStaleBits = hal::kSteerAngleStale | hal::kSteerTorqueStale | hal::kSpeedStale;
}  // namespace

Controller::Controller(const ControllerConfig& cfg, hal::Rig& rig)
    : cfg_(cfg),
      rig_(rig),
      step_(cfg.parameters, cfg.simulator),
      pitch_solver_(core::MooreGeometry::from_benchmark(cfg.parameters), 3, 1e-12),
      speed_mps_(cfg.run.speed_mps),
      speed_measured_(cfg.run.speed_measured),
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
  // With run.enable_drive = false the drive stays disabled (bars free, for calibration) and the run never
  // starts.
  if (!cfg_.run.enable_drive) {
    state_ = core::RunState::kReady;
    return;
  }
  state_ = core::RunState::kConfiguring;
  rig_.request_enable();
}

// reset / clear_fault: hold the state READY and move the handlebars to x0's steer angle at a bounded rate;
// the model restarts exactly at x0 when they arrive (docs/design.md §15). The end-stop check pauses while
// they move towards x0, a timeout counted in cycles bounds the move.
void Controller::start_homing(const core::Vector5& x0) {
  homing_ = true;
  homing_x0_ = x0;
  const double max_travel_rad = 4.0 * cfg_.limits.steer_angle_max_deg * kRadPerDeg;
  const double seconds = max_travel_rad / (cfg_.limits.homing_rate_deg_s * kRadPerDeg) + 1.0;
  homing_cycles_left_ = static_cast<std::uint64_t>(std::llround(seconds / cfg_.simulator.dt_s));
  reset_model(x0);
  state_ = core::RunState::kReady;
}

double Controller::homing_command(const hal::RigMeasurement& m) {
  const double error_rad = homing_x0_(core::kSteer) - m.steer_angle_rad;
  if (std::abs(error_rad) < kHomingTolerance_rad) {
    homing_ = false;
    reset_model(homing_x0_);  // the steer from the handlebars, now at delta0
    state_ = after_restart();
    return 0.0;
  }
  if (homing_cycles_left_-- == 0) {
    homing_ = false;
    enter_fault(core::FaultCode::kSteerEndStop);
    return 0.0;
  }
  const double max_rate = cfg_.limits.homing_rate_deg_s * kRadPerDeg;
  return std::clamp(kHomingGain_per_s * error_rad, -max_rate, max_rate);
}

// Torque mode (kinematic-torque): the drive takes torques, so the homing rate becomes a velocity loop on the
// measured steer rate, T = I_full * bandwidth * (rate_wanted - rate_measured), within the motor's clamp.
double Controller::homing_torque(double rate_radps, const hal::RigMeasurement& m) const {
  const double measured_radps = std::isfinite(m.steer_rate_radps) ? m.steer_rate_radps : 0.0;
  const double gain_Nms_per_rad = cfg_.simulator.full_assembly_inertia_kgm2 * kHomingBandwidth_radps;
  const double max_Nm = cfg_.simulator.max_motor_torque_Nm;
  return std::clamp(gain_Nms_per_rad * (rate_radps - measured_radps), -max_Nm, max_Nm);
}

core::RunState Controller::after_restart() const {
  return cfg_.run.autostart && cfg_.run.enable_drive ? core::RunState::kRunning : core::RunState::kReady;
}

void Controller::start_from_bars(const hal::RigMeasurement& m) {
  // The firmware starts from x0 = [0, 0, delta_measured, 0, 0] (rig-facts.md): x0's steer becomes the
  // handlebars' angle, at rest, at the first fresh steer reading (RT-safe: the primed covariance is kept).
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
  // The steer is physical: the virtual bicycle restarts with the handlebars where they are (held still), roll
  // and roll rate from x0. (At start-up the virtual rig puts its bars at x0 instead.)
  core::Vector5 x0 = x0_requested;
  x0(core::kSteer) = last_measured_steer_rad_;
  x0(core::kSteerRate) = 0.0;
  step_.reset_state(x0, speed_mps_);
  pitch_rad_ = cfg_.parameters.lambda;
  perturb_cycles_left_ = 0;
}

void Controller::enter_fault(core::FaultCode code) {
  if (state_ == core::RunState::kFault && clear_seq_ == 0) return;
  if (clear_seq_ != 0) resolve_clear(ipc::OutcomeKind::kRejected, ipc::RejectReason::kEnableFailed);
  state_ = core::RunState::kFault;
  fault_ = code;
  // Quick stop, then disable the drive. With run.enable_drive = false the drive was never enabled: it is only
  // kept disabled, so that clear_fault (which may not enable it) can clear a fault of the loop's own.
  rig_.request_disable(cfg_.run.enable_drive);
}

// The drive's enable is a per-cycle machine in the rig: follow it (boot: CONFIGURING; clear_fault: pending).
void Controller::advance_enabling() {
  const hal::RigStatus rig = rig_.status();
  if (state_ == core::RunState::kConfiguring) {
    if (rig == hal::RigStatus::kEnabled) state_ = after_restart();
    if (rig == hal::RigStatus::kFault) enter_fault(core::FaultCode::kEnableFailed);
    return;
  }
  if (clear_seq_ == 0 || rig == hal::RigStatus::kEnabling) return;
  if (rig == hal::RigStatus::kEnabled) {
    fault_ = core::FaultCode::kNone;
    stale_cycles_ = 0;
    start_homing(x0_);
    resolve_clear(ipc::OutcomeKind::kApplied, ipc::RejectReason::kNone);
  } else {
    fault_ = core::FaultCode::kEnableFailed;
    resolve_clear(ipc::OutcomeKind::kRejected, ipc::RejectReason::kEnableFailed);
  }
}

void Controller::resolve_clear(ipc::OutcomeKind kind, ipc::RejectReason reason) {
  resolved_ = {clear_seq_, next_cycle_, kind, reason};
  has_resolved_ = true;
  command_ack_ = std::max(command_ack_, clear_seq_);
  clear_seq_ = 0;
}

bool Controller::take_resolved(ipc::CommandOutcome& outcome) {
  if (!has_resolved_) return false;
  outcome = resolved_;
  has_resolved_ = false;
  return true;
}

core::FaultCode Controller::check_faults(const hal::RigMeasurement& m) {
  stale_cycles_ = (m.health & kStaleBits) ? stale_cycles_ + 1 : 0;
  if (stale_cycles_ >= cfg_.limits.stale_cycles_max) return core::FaultCode::kStaleRigData;
  if (m.health & hal::kDriveFault) return core::FaultCode::kDriveFault;
  if (m.health & (hal::kBusError | hal::kNodeLost)) return core::FaultCode::kRigFault;
  if (rig_.status() == hal::RigStatus::kFault) return core::FaultCode::kRigFault;
  if (!std::isfinite(m.steer_angle_rad) || !std::isfinite(m.steer_torque_Nm) || !std::isfinite(m.speed_mps))
    return core::FaultCode::kNonFiniteState;
  // While homing the bars move towards x0 (from beyond the limit, after an end-stop fault); the move's own
  // timeout guards it.
  if (!homing_ && std::abs(m.steer_angle_rad) > cfg_.limits.steer_angle_max_deg * kRadPerDeg) {
    return core::FaultCode::kSteerEndStop;
  }
  return core::FaultCode::kNone;
}

const core::CycleRecord& Controller::cycle(const CycleTiming& timing) {
  next_cycle_ = timing.cycle;
  const hal::RigMeasurement m = rig_.read();
  last_measurement_ = m;
  if (std::isfinite(m.steer_angle_rad)) last_measured_steer_rad_ = m.steer_angle_rad;
  start_from_bars(m);
  // Every state but RUNNING holds the handlebars still: velocity 0, or in torque mode the homing velocity
  // loop to rate 0 (a zero torque would leave the bars swinging free, up to the end-stop).
  double command = 0.0, motor_torque = 0.0;

  advance_enabling();
  if (state_ != core::RunState::kFault && state_ != core::RunState::kConfiguring) {
    if (const auto fault = check_faults(m); fault != core::FaultCode::kNone) enter_fault(fault);
  }

  if (state_ == core::RunState::kRunning) {
    core::StepInput in;
    in.sensor_torque_Nm = m.steer_torque_Nm;
    in.steer_angle_rad = m.steer_angle_rad;
    in.speed_mps = speed_measured_ ? m.speed_mps : speed_mps_;
    in.motor_torque_Nm = m.motor_torque_Nm;
    if (perturb_cycles_left_ > 0) {
      const double f =
          core::pulse_factor(perturb_shape_, perturb_cycles_ - perturb_cycles_left_, perturb_cycles_);
      in.roll_torque_Nm = roll_torque_Nm_ * f;
      in.steer_torque_offset_Nm = steer_torque_Nm_ * f;
      --perturb_cycles_left_;
    }
    const core::StepOutput& out = step_.step(in);
    if (!out.x.allFinite()) {
      enter_fault(core::FaultCode::kNonFiniteState);
      step_.reset_state(x0_, speed_mps_);  // never carry NaN into the next cycle
    } else if (std::abs(out.x(core::kRoll)) > cfg_.limits.fall_roll_deg * kRadPerDeg) {
      state_ = core::RunState::kFallen;  // handlebars held still until `reset`
    } else {
      command = out.steer_rate_command_radps;
      motor_torque = out.motor_torque_command_Nm;
    }
  } else if (homing_ && state_ == core::RunState::kReady) {
    command = homing_command(m);
  }
  if (torque_law_ && state_ != core::RunState::kRunning) motor_torque = homing_torque(command, m);

  if (state_ != core::RunState::kFault) command_rig(command, motor_torque);
  const core::Vector5& x = step_.last().x;
  rig_.present({x(core::kRoll), x(core::kRollRate), x(core::kSteer), x(core::kSteerRate), x(core::kYaw),
                step_.last().speed_mps});
  rig_.end_cycle(static_cast<std::uint64_t>(std::llround(cfg_.simulator.dt_s * 1e9)));
  fill_record(timing, m, command);
  next_cycle_ = timing.cycle + 1;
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

ipc::CommandOutcome Controller::apply(const ipc::ControlCommand& c) {
  ipc::CommandOutcome o{c.seq, next_cycle_, ipc::OutcomeKind::kApplied, ipc::RejectReason::kNone};
  const ipc::TableCell cell = ipc::allowed(state_, c.kind);
  if (cell.verdict == ipc::Verdict::kReject) {
    o.kind = ipc::OutcomeKind::kRejected;
    o.reason = cell.reason;
  } else if (cell.verdict == ipc::Verdict::kNoChange) {
    o.kind = ipc::OutcomeKind::kNoChange;
  } else {
    o = act(c, o);
  }
  if (o.kind != ipc::OutcomeKind::kPending) command_ack_ = std::max(command_ack_, c.seq);
  return o;
}

// The "apply" cells of the state table.
ipc::CommandOutcome Controller::act(const ipc::ControlCommand& c, ipc::CommandOutcome o) {
  using core::RunState;
  using ipc::CommandKind;
  switch (c.kind) {
    case CommandKind::kSetSpeed:
      if (!speed_measured_ && speed_mps_ == c.speed_mps) o.kind = ipc::OutcomeKind::kNoChange;
      speed_mps_ = c.speed_mps;
      speed_measured_ = false;  // an explicit speed overrides the rear-wheel measurement
      break;
    case CommandKind::kReset: {
      core::Vector5 x0 = x0_;
      if (c.has_x0) x0 << 0.0, c.x0[0], c.x0[1], c.x0[2], c.x0[3];
      if (cfg_.run.enable_drive) {
        start_homing(x0);
      } else {  // a disabled drive cannot move the bars: restart the model where they are, READY
        reset_model(x0);
        state_ = RunState::kReady;
      }
      break;
    }
    case CommandKind::kPause:
      homing_ = false;  // the bars stop where they are
      state_ = RunState::kPaused;
      break;
    case CommandKind::kResume:
      if (!cfg_.run.enable_drive) {
        o.kind = ipc::OutcomeKind::kRejected;
        o.reason = ipc::RejectReason::kDriveDisabled;
      } else if (homing_) {
        o.kind = ipc::OutcomeKind::kRejected;
        o.reason = ipc::RejectReason::kHoming;
      } else {
        state_ = RunState::kRunning;
      }
      break;
    case CommandKind::kPerturb:
      roll_torque_Nm_ = c.perturb_axis == ipc::PerturbAxis::kRoll ? c.amplitude_Nm : 0.0;
      steer_torque_Nm_ = c.perturb_axis == ipc::PerturbAxis::kSteer ? c.amplitude_Nm : 0.0;
      perturb_cycles_left_ = static_cast<std::uint64_t>(std::llround(c.duration_s / cfg_.simulator.dt_s));
      perturb_cycles_ = perturb_cycles_left_;
      perturb_shape_ = c.perturb_shape;
      break;
    case CommandKind::kClearFault: return clear_fault(o);
    case CommandKind::kShutdown: shutdown_ = true; break;
    case CommandKind::kCancel:  // the loop's schedule handles it (RtLoop::cancel); the table never lets it
                                // here
    case CommandKind::kNone: break;
  }
  return o;
}

// FAULT + clear_fault: the drive is asked to enable (CiA 402 fault reset first); the outcome is pending until
// the rig reports enabled (applied) or a fault (rejected). A cause that still holds is rejected at once.
ipc::CommandOutcome Controller::clear_fault(ipc::CommandOutcome o) {
  if (clear_seq_ != 0) {
    o.kind = ipc::OutcomeKind::kRejected;
    o.reason = ipc::RejectReason::kBusy;
    return o;
  }
  if (fault_cause_persists()) {
    o.kind = ipc::OutcomeKind::kRejected;
    o.reason = ipc::RejectReason::kStillFaulty;
    return o;
  }
  if (!cfg_.run.enable_drive) return clear_fault_drive_disabled(o);
  clear_seq_ = o.seq;
  rig_.request_enable();
  o.kind = ipc::OutcomeKind::kPending;
  return o;
}

// run.enable_drive = false: nothing to enable and no bars to move; the loop's own fault clears at once
// (READY). A fault the rig latched itself needs the drive's fault reset, which is part of the enable:
// refused.
ipc::CommandOutcome Controller::clear_fault_drive_disabled(ipc::CommandOutcome o) {
  if (rig_.status() == hal::RigStatus::kFault) {
    o.kind = ipc::OutcomeKind::kRejected;
    o.reason = ipc::RejectReason::kDriveDisabled;
    return o;
  }
  fault_ = core::FaultCode::kNone;
  stale_cycles_ = 0;
  reset_model(x0_);
  state_ = core::RunState::kReady;
  return o;
}

// Measurements that no enable can cure (the handlebars beyond the end-stop are cured by the move to x0).
bool Controller::fault_cause_persists() const {
  const hal::RigMeasurement& m = last_measurement_;
  return !std::isfinite(m.steer_angle_rad) || !std::isfinite(m.steer_torque_Nm);
}

}  // namespace bikesim::loop
