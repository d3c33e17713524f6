#pragma once
// One 1 kHz cycle of bikesimd, without the clock: Algorithm 1 (core::SimulatorStep) against a hal::Rig, the
// state machine and safety checks of docs/design.md §5, perturbations, and the sample of the cycle
// (core::CycleRecord). The same code runs in the daemon (RtLoop, real time) and in `bikesim simulate --rig
// virtual` (virtual time). RT-safe: no allocation, no locks, no logging, no exceptions after construction; it
// makes only the rig's cycle calls (request_enable/request_disable, never a blocking enable). Commands follow
// the state table (ipc/command_table.hpp, docs/design.md §15); each gets an ipc::CommandOutcome.
#include <cstdint>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/hal/rig.hpp"
#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"
#include "bikesim/loop/controller_config.hpp"

namespace bikesim::loop {

struct CycleTiming {
  std::uint64_t cycle = 0;              // index since start (t = cycle * dt)
  double wake_latency_us = 0.0;         // how late this cycle woke up
  std::uint64_t overruns_total = 0;     // periods skipped so far
  std::uint64_t stamp_realtime_ns = 0;  // CLOCK_REALTIME now (for cross-process latency)
};

class Controller {
 public:
  Controller(const ControllerConfig& cfg, hal::Rig& rig);

  // The rig is started (lifecycle, done by the caller): requests the drive's enable. The state stays
  // CONFIGURING until the rig reports enabled (then RUNNING if run.autostart, else READY) or a fault (FAULT,
  // enable failed).
  void begin();
  // One cycle: read the rig, step the model (when RUNNING), command, advance the rig, fill the record.
  const core::CycleRecord& cycle(const CycleTiming& timing);
  // Acts on one command from the control socket (between cycles) as the state table says. The outcome is
  // final (applied / rejected / no change), except for clear_fault in FAULT: kPending, and its final outcome
  // comes from take_resolved() in the cycle the drive has enabled or failed to.
  ipc::CommandOutcome apply(const ipc::ControlCommand& command);
  // The final outcome of a pending command, once (false when there is none).
  bool take_resolved(ipc::CommandOutcome& outcome);
  // The loop itself declares a fault (e.g. consecutive overruns).
  void enter_fault(core::FaultCode code);

  [[nodiscard]] core::RunState state() const { return state_; }
  [[nodiscard]] core::FaultCode fault_code() const { return fault_; }
  // The rig's latched fault (cycle call, RT-safe).
  [[nodiscard]] hal::RigFault rig_fault() const { return rig_.fault(); }
  [[nodiscard]] bool shutdown_requested() const { return shutdown_; }
  [[nodiscard]] const core::CycleRecord& record() const { return record_; }
  // The handlebars are moving to x0 after reset / clear_fault (state READY).
  [[nodiscard]] bool homing() const { return homing_; }
  [[nodiscard]] const core::SimulatorStep& simulator() const { return step_; }
  // The configured initial state x0 (rad), yaw 0.
  [[nodiscard]] const core::Vector5& initial_state() const { return x0_; }

 private:
  void reset_model(const core::Vector5& x0);
  void advance_enabling();
  void resolve_clear(ipc::OutcomeKind kind, ipc::RejectReason reason);
  ipc::CommandOutcome act(const ipc::ControlCommand& c, ipc::CommandOutcome o);
  ipc::CommandOutcome clear_fault(ipc::CommandOutcome o);
  ipc::CommandOutcome clear_fault_drive_disabled(ipc::CommandOutcome o);
  [[nodiscard]] bool fault_cause_persists() const;
  [[nodiscard]] core::RunState after_restart() const;
  void start_homing(const core::Vector5& x0);
  double homing_command(const hal::RigMeasurement& m);
  [[nodiscard]] double homing_torque(double rate_radps, const hal::RigMeasurement& m) const;
  void command_rig(double steer_rate_radps, double motor_torque_Nm);
  void start_from_bars(const hal::RigMeasurement& m);
  core::FaultCode check_faults(const hal::RigMeasurement& m);
  void fill_record(const CycleTiming& t, const hal::RigMeasurement& m, double command);

  const ControllerConfig cfg_;  // a copy: the caller's may be a temporary
  hal::Rig& rig_;
  core::SimulatorStep step_;
  core::PitchSolver pitch_solver_;
  core::Vector5 x0_;
  core::RunState state_ = core::RunState::kInit;
  core::FaultCode fault_ = core::FaultCode::kNone;
  double speed_mps_;
  bool speed_measured_;
  double pitch_rad_;
  int stale_cycles_ = 0;
  double last_measured_steer_rad_ = 0.0;
  bool torque_law_;        // haptic_law = kinematic-torque: the rig gets torque commands
  bool waiting_for_bars_;  // run.start_from_measured_steer: the first fresh steer angle sets x0's steer
  bool shutdown_ = false;
  std::uint64_t command_ack_ = 0;
  std::uint64_t next_cycle_ = 0;  // the cycle a command applied now takes effect in
  hal::RigMeasurement last_measurement_{};
  std::uint64_t clear_seq_ = 0;  // a clear_fault waiting for the drive to enable (0: none)
  // After reset / clear_fault: the handlebars move to homing_x0_'s steer (READY), then the model restarts
  // there.
  bool homing_ = false;
  core::Vector5 homing_x0_;
  std::uint64_t homing_cycles_left_ = 0;
  ipc::CommandOutcome resolved_{};
  bool has_resolved_ = false;
  // Active perturbation pulse.
  double roll_torque_Nm_ = 0.0, steer_torque_Nm_ = 0.0;
  std::uint64_t perturb_cycles_left_ = 0;
  std::uint64_t perturb_cycles_ = 0;  // of the active pulse (its shape runs over them)
  core::PulseShape perturb_shape_ = core::PulseShape::kRectangular;
  core::CycleRecord record_{};
};

}  // namespace bikesim::loop
