// The daemon's cycle (Controller) against the in-process VirtualRig: the paper's Fig. 3a check, the state
// machine (FALLEN, FAULT, pause/resume, reset, clear_fault) and perturbations. Same code as bikesimd and
// `bikesim simulate`.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "bikesim/config/config.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/core/whipple_integrator.hpp"
#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/sim/virtual_rig.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim;
using core::RunState;

namespace {

struct Bench {
  config::Config cfg;
  std::unique_ptr<sim::VirtualRig> rig;
  std::unique_ptr<loop::Controller> controller;
  std::uint64_t k = 0;

  explicit Bench(const std::string& toml) : cfg(config::parse_config(toml, "test.toml")) {
    rig = daemon::make_virtual_rig(cfg);
    REQUIRE(rig->start());
    controller = std::make_unique<loop::Controller>(loop::controller_config(cfg), *rig);
    controller->begin();
  }
  const core::CycleRecord& cycle() {
    loop::CycleTiming t;
    t.cycle = ++k;
    return controller->cycle(t);
  }
  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) cycle();
  }
  ipc::CommandOutcome command(ipc::CommandKind kind, std::uint64_t seq) {
    ipc::ControlCommand c;
    c.kind = kind;
    c.seq = seq;
    return controller->apply(c);
  }
  // Cycles until the state is `s` (at most `limit`); false if it never was.
  bool run_until(RunState s, int limit) {
    for (int i = 0; i < limit; ++i) {
      if (controller->state() == s) return true;
      cycle();
    }
    return controller->state() == s;
  }
  // The final outcome of a pending command, resolved in one of the next `limit` cycles.
  ipc::CommandOutcome resolve(int limit) {
    ipc::CommandOutcome o;
    for (int i = 0; i < limit; ++i) {
      cycle();
      if (controller->take_resolved(o)) return o;
    }
    return o;
  }
};

const char* kFig3 =
    "[run]\nspeed_mps = 5.0\ninitial_state_deg = [22.72, 13.15, 29.94, 42.86]\n"
    "[simulator]\nkalman_q = 1.0\nkalman_r = 0.001\n";

// Fig. 3a vs 3b: 3 s of the bench's run against the pure Whipple model from the configured x0 and speed, RMS
// [deg].
struct RmsDeg {
  double phi, delta;
};
RmsDeg rms_vs_whipple(Bench& b) {
  core::Vector5 x0 = core::Vector5::Zero();
  for (std::size_t i = 0; i < 4; ++i)
    x0(core::kRoll + static_cast<int>(i)) = b.cfg.run.initial_state_deg[i] * kRadPerDeg;
  core::WhippleIntegrator whipple(b.cfg.parameters, b.cfg.run.speed_mps, 0.001, x0);
  double sum_phi = 0.0, sum_delta = 0.0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const auto& r = b.cycle();
    whipple.step();
    sum_phi += std::pow(r.phi_rad - whipple.x()(core::kRoll), 2);
    sum_delta += std::pow(r.delta_rad - whipple.x()(core::kSteer), 2);
  }
  const double rms_phi = std::sqrt(sum_phi / n) / kRadPerDeg,
               rms_delta = std::sqrt(sum_delta / n) / kRadPerDeg;
  return {rms_phi, rms_delta};
}

}  // namespace

TEST_CASE("Fig. 3a vs 3b: hands-off at 5 m/s the virtual rig tracks the pure Whipple model") {
  Bench b(kFig3);
  const auto [rms_phi, rms_delta] = rms_vs_whipple(b);
  MESSAGE("virtual rig vs Whipple over 3 s: RMS phi ", rms_phi, " deg, delta ", rms_delta, " deg");
  // Bound: 1.5 deg RMS on both, i.e. ~7 % of the initial roll of 22.7 deg. The ideal-rig test of core
  // (perfect tracking, no sensor) already leaves 0.3 deg from the one-cycle lag of eq. 3-4; the rig adds the
  // drive's velocity loop (~4 ms lag), the torque sensor's spring and noise, and encoder quantization. The
  // paper's own Fig. 3a/3b comparison is visual ("similar damped oscillating behavior"); 1.5 deg is below the
  // line width of its plots.
  CHECK(rms_phi < 1.5);
  CHECK(rms_delta < 1.5);
  CHECK(b.controller->state() == RunState::kRunning);
}

TEST_CASE("Fig. 3a vs 3b under config/profiles/icsc2017.toml (the firmware behind the paper's Fig. 3a)") {
  // The profile's eq. 3 inertia 0.1314 is the firmware's, not the bars' 0.0413: the virtual rig then feels a
  // heavier steering than the model, which moves phi further from the ideal Whipple run (rig-facts.md).
  std::ifstream file(std::string(BIKESIM_SOURCE_DIR) + "/config/profiles/icsc2017.toml");
  REQUIRE(file);
  const std::string profile((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  Bench b(profile);
  REQUIRE(b.cfg.profile == "icsc2017");
  const auto [rms_phi, rms_delta] = rms_vs_whipple(b);
  MESSAGE("icsc2017 virtual rig vs Whipple over 3 s: RMS phi ", rms_phi, " deg, delta ", rms_delta, " deg");
  CHECK(rms_phi < 1.5);  // the same bound as the default test above
  CHECK(rms_delta < 1.5);
  CHECK(b.controller->state() == RunState::kRunning);
}

TEST_CASE("hands-off at 3 m/s (below the weave speed) the bicycle falls: FALLEN, handlebars held") {
  Bench b("[run]\nspeed_mps = 3.0\ninitial_state_deg = [2.0, 0.0, 0.0, 0.0]\n");
  int cycles = 0;
  while (b.controller->state() != RunState::kFallen && cycles < 20000) {
    b.cycle();
    ++cycles;
  }
  REQUIRE(b.controller->state() == RunState::kFallen);
  MESSAGE("fell after ", cycles, " ms");
  // After the fall the command is zero and the drive holds the handlebars: the measured steer stops moving.
  b.run(500);
  const double held = b.controller->record().delta_meas_rad;
  for (int i = 0; i < 500; ++i) {
    const auto& r = b.cycle();
    CHECK(r.deltadot_cmd_radps == 0.0);
  }
  CHECK(std::abs(b.controller->record().delta_meas_rad - held) < 0.2 * kRadPerDeg);
  CHECK(b.rig->status() == hal::RigStatus::kEnabled);
  // resume is refused while FALLEN; reset moves the handlebars back to delta0 = 0 (READY), then RUNNING from
  // x0.
  CHECK(b.command(ipc::CommandKind::kResume, 1).reason == ipc::RejectReason::kFallen);
  const ipc::CommandOutcome reset = b.command(ipc::CommandKind::kReset, 2);
  CHECK(reset.kind == ipc::OutcomeKind::kApplied);
  CHECK(b.controller->state() == RunState::kReady);
  CHECK(b.controller->homing());
  CHECK(b.cycle().command_ack == 2);
  REQUIRE(b.run_until(RunState::kRunning, 10000));
  CHECK(std::abs(b.controller->record().delta_meas_rad) < 0.5 * kRadPerDeg);
  b.cycle();
  CHECK(std::abs(b.controller->record().phi_rad - 2.0 * kRadPerDeg) < 0.1 * kRadPerDeg);
}

TEST_CASE("the balance rider keeps the bicycle upright at 3 m/s for 60 s") {
  Bench b(
      "[run]\nspeed_mps = 3.0\ninitial_state_deg = [3.0, 0.0, 0.0, 0.0]\n[rig.virtual.rider]\nkind = "
      "\"balance\"\n");
  double max_roll = 0.0;
  for (int i = 0; i < 60000; ++i) max_roll = std::max(max_roll, std::abs(b.cycle().phi_rad));
  MESSAGE("balance rider: max |phi| ", max_roll / kRadPerDeg, " deg");
  CHECK(b.controller->state() == RunState::kRunning);
  CHECK(max_roll < 10.0 * kRadPerDeg);
}

TEST_CASE("faults: stale sensor data, drive fault and end-stop each end in FAULT with the drive disabled") {
  SUBCASE("stale steer encoder") {
    Bench b(kFig3);
    b.run(10);
    sim::FaultInjection f;
    f.steer_encoder_stale = true;
    b.rig->inject(f);
    b.run(b.cfg.safety.stale_cycles_max);
    CHECK(b.controller->state() == RunState::kFault);
    CHECK(b.controller->fault_code() == core::FaultCode::kStaleRigData);
    CHECK(b.rig->status() != hal::RigStatus::kEnabled);
    CHECK(b.cycle().deltadot_cmd_radps == 0.0);
    // The encoder injection does not block the enable; clear it first so that the fault does not come back.
    b.rig->inject(sim::FaultInjection{});
    CHECK(b.command(ipc::CommandKind::kReset, 4).reason == ipc::RejectReason::kFaultLatched);
    CHECK(b.command(ipc::CommandKind::kClearFault, 5).kind == ipc::OutcomeKind::kPending);
    const ipc::CommandOutcome cleared = b.resolve(10);
    CHECK(cleared.seq == 5);
    CHECK(cleared.kind == ipc::OutcomeKind::kApplied);
    CHECK(b.controller->record().command_ack == 5);
    CHECK(b.run_until(RunState::kRunning, 5000));  // after the handlebars are back at delta0
  }
  SUBCASE("drive fault") {
    Bench b(kFig3);
    b.run(10);
    sim::FaultInjection f;
    f.drive_fault = true;
    b.rig->inject(f);
    b.run(2);
    CHECK(b.controller->state() == RunState::kFault);
    CHECK(b.controller->fault_code() == core::FaultCode::kDriveFault);
    b.command(ipc::CommandKind::kClearFault, 2);  // the drive refuses enable while faulted
    const ipc::CommandOutcome refused = b.resolve(10);
    CHECK(refused.kind == ipc::OutcomeKind::kRejected);
    CHECK(refused.reason == ipc::RejectReason::kEnableFailed);
    CHECK(b.controller->state() == RunState::kFault);
    CHECK(b.controller->fault_code() == core::FaultCode::kEnableFailed);
    CHECK(b.rig->fault().kind == hal::RigFaultKind::kInjectedDriveFault);
  }
  SUBCASE("steer beyond the end-stop") {
    Bench b("[safety]\nsteer_angle_max_deg = 10.0\n[run]\ninitial_state_deg = [5.0, 9.0, 0.0, 200.0]\n");
    b.run(200);
    CHECK(b.controller->state() == RunState::kFault);
    CHECK(b.controller->fault_code() == core::FaultCode::kSteerEndStop);
  }
}

TEST_CASE("pause freezes the virtual bicycle, resume continues, a roll perturbation lasts its duration") {
  Bench b(kFig3);
  b.run(100);
  b.command(ipc::CommandKind::kPause, 1);
  const double roll = b.cycle().phi_rad;
  b.run(100);
  CHECK(b.controller->state() == RunState::kPaused);
  CHECK(b.controller->record().phi_rad == roll);
  CHECK(b.controller->record().deltadot_cmd_radps == 0.0);
  b.command(ipc::CommandKind::kResume, 2);
  CHECK(b.cycle().phi_rad != roll);

  ipc::ControlCommand push;
  push.kind = ipc::CommandKind::kPerturb;
  push.perturb_axis = ipc::PerturbAxis::kRoll;
  push.amplitude_Nm = 20.0;
  push.duration_s = 0.05;
  push.seq = 3;
  b.controller->apply(push);
  int pushed = 0;
  for (int i = 0; i < 200; ++i) pushed += b.cycle().T_phi_Nm == 20.0 ? 1 : 0;
  CHECK(pushed == 50);
}

namespace {
ipc::ControlCommand roll_pulse(double amplitude_Nm, double duration_s, std::uint64_t seq) {
  ipc::ControlCommand c;
  c.kind = ipc::CommandKind::kPerturb;
  c.perturb_axis = ipc::PerturbAxis::kRoll;
  c.amplitude_Nm = amplitude_Nm;
  c.duration_s = duration_s;
  c.seq = seq;
  return c;
}

// clear-fault (FAULT only), then reset, then resume: each outcome as the state table says, ending RUNNING.
void recover(Bench& b, std::uint64_t seq, bool autostart) {
  if (b.controller->state() == RunState::kFault) {
    CHECK(b.command(ipc::CommandKind::kResume, seq).reason == ipc::RejectReason::kFaultLatched);
    CHECK(b.command(ipc::CommandKind::kClearFault, seq + 1).kind == ipc::OutcomeKind::kPending);
    CHECK(b.resolve(100).kind == ipc::OutcomeKind::kApplied);
    CHECK(b.controller->state() == RunState::kReady);
    REQUIRE(b.run_until(autostart ? RunState::kRunning : RunState::kReady, 10000));
  }
  const ipc::CommandOutcome reset = b.command(ipc::CommandKind::kReset, seq + 2);
  CHECK(reset.kind == ipc::OutcomeKind::kApplied);
  CHECK(b.command(ipc::CommandKind::kResume, seq + 3).reason == ipc::RejectReason::kHoming);
  for (int i = 0; i < 10000 && b.controller->homing(); ++i) b.cycle();
  CHECK_FALSE(b.controller->homing());
  CHECK(std::abs(b.controller->record().delta_meas_rad) < 0.5 * kRadPerDeg);
  const ipc::CommandOutcome resume = b.command(ipc::CommandKind::kResume, seq + 4);
  CHECK(resume.kind == (autostart ? ipc::OutcomeKind::kNoChange : ipc::OutcomeKind::kApplied));
  CHECK(b.controller->state() == RunState::kRunning);
  b.run(100);
  CHECK(b.controller->state() == RunState::kRunning);
}
}  // namespace

TEST_CASE(
    "fault recovery: 3 m/s, a 10 N m 0.1 s roll pulse -> FAULT (end-stop), clear-fault, reset, resume -> "
    "RUNNING") {
  for (bool autostart : {true, false}) {
    CAPTURE(autostart);
    Bench b(std::string("[run]\nspeed_mps = 5.0\nautostart = ") + (autostart ? "true" : "false") + "\n");
    if (!autostart)
      CHECK(b.command(ipc::CommandKind::kResume, 1).kind == ipc::OutcomeKind::kRejected);  // starting
    b.run(10);
    if (!autostart) CHECK(b.command(ipc::CommandKind::kResume, 2).kind == ipc::OutcomeKind::kApplied);
    ipc::ControlCommand speed;
    speed.kind = ipc::CommandKind::kSetSpeed;
    speed.speed_mps = 3.0;
    speed.seq = 3;
    CHECK(b.controller->apply(speed).kind == ipc::OutcomeKind::kApplied);
    CHECK(b.controller->apply(speed).kind == ipc::OutcomeKind::kNoChange);
    b.run(900);
    CHECK(b.controller->apply(roll_pulse(10.0, 0.1, 4)).kind == ipc::OutcomeKind::kApplied);
    REQUIRE(b.run_until(RunState::kFault, 20000));
    CHECK(b.controller->fault_code() == core::FaultCode::kSteerEndStop);
    b.run(1000);  // the drive is disabled: the handlebars stay where they stopped
    CHECK(b.rig->status() != hal::RigStatus::kEnabled);
    recover(b, 10, autostart);
    // In RUNNING, clear-fault and resume are no change, not applied.
    CHECK(b.command(ipc::CommandKind::kClearFault, 20).kind == ipc::OutcomeKind::kNoChange);
    CHECK(b.command(ipc::CommandKind::kResume, 21).kind == ipc::OutcomeKind::kNoChange);
    CHECK(b.cycle().command_ack == 21);
  }
}

TEST_CASE("fall recovery: FALLEN at 3 m/s, reset, resume -> RUNNING") {
  for (bool autostart : {true, false}) {
    CAPTURE(autostart);
    Bench b(std::string("[run]\nspeed_mps = 3.0\ninitial_state_deg = [2.0, 0.0, 0.0, 0.0]\nautostart = ") +
            (autostart ? "true" : "false") + "\n");
    b.run(2);
    if (!autostart) CHECK(b.command(ipc::CommandKind::kResume, 1).kind == ipc::OutcomeKind::kApplied);
    REQUIRE(b.run_until(RunState::kFallen, 20000));
    CHECK(b.command(ipc::CommandKind::kClearFault, 2).kind == ipc::OutcomeKind::kNoChange);
    CHECK(b.command(ipc::CommandKind::kPerturb, 3).reason == ipc::RejectReason::kNotRunning);
    recover(b, 10, autostart);
  }
}

TEST_CASE(
    "fault recovery in torque mode (kinematic-torque): a steer pulse -> FAULT (end-stop), clear-fault homes "
    "the "
    "bars with torque commands, reset, resume -> RUNNING") {
  for (bool autostart : {true, false}) {
    CAPTURE(autostart);
    // Roll is tied to the steer here (7.8 x delta at 9 m/s), so the bicycle falls (30 deg) at 3.9 deg of
    // steer: a 3 deg end-stop is reached first. (Once FALLEN the drive holds the bars still.)
    Bench b(std::string("[run]\nspeed_mps = 9.0\nautostart = ") + (autostart ? "true" : "false") +
            "\n[simulator]\nhaptic_law = \"kinematic-torque\"\n[safety]\nsteer_angle_max_deg = 3.0\n");
    REQUIRE(b.rig->torque_mode());
    b.run(10);
    if (!autostart) CHECK(b.command(ipc::CommandKind::kResume, 2).kind == ipc::OutcomeKind::kApplied);
    b.run(500);
    ipc::ControlCommand pulse = roll_pulse(5.0, 0.5, 4);
    pulse.perturb_axis = ipc::PerturbAxis::kSteer;  // added to the motor torque in this law
    CHECK(b.controller->apply(pulse).kind == ipc::OutcomeKind::kApplied);
    REQUIRE(b.run_until(RunState::kFault, 20000));
    CHECK(b.controller->fault_code() == core::FaultCode::kSteerEndStop);
    b.run(1000);
    CHECK(b.rig->status() != hal::RigStatus::kEnabled);
    CHECK(std::abs(b.controller->record().delta_meas_rad) > b.cfg.safety.steer_angle_max_deg * kRadPerDeg);
    recover(b, 10, autostart);  // the move back to x0 happens in torque (the drive takes no rates)
  }
}
