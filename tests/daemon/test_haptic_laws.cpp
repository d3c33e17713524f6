// The four haptic laws (core/haptic_law.hpp) through the daemon's cycle on the in-process VirtualRig: each
// law checked against its equation on the recorded cycles (core::CycleRecord, the ring's sample), the torque
// mode of the virtual drive, the start-up from the measured steer, and a run with the drive left disabled.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "bikesim/config/config.hpp"
#include "bikesim/core/haptic_law.hpp"
#include "bikesim/core/state_space.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/sim/virtual_rig.hpp"

using namespace bikesim;
using core::RunState;

namespace {

constexpr double kDeg = bikesim::core::kRadPerDeg;

// The balance rider keeps the bars moving and the sensor loaded, so that every term of each law is exercised.
const std::string kBase =
    "[run]\nspeed_mps = 5.0\ninitial_state_deg = [3.0, 2.0, 0.0, 0.0]\n"
    "[rig.virtual.rider]\nkind = \"balance\"\n";

struct Run {
  config::Config cfg;
  std::unique_ptr<sim::VirtualRig> rig;
  std::unique_ptr<loop::Controller> controller;
  std::vector<core::CycleRecord> records;

  explicit Run(const std::string& toml, double bars_rad = NAN)
      : cfg(config::parse_config(toml, "test.toml")) {
    rig = daemon::make_virtual_rig(cfg);
    REQUIRE(rig->start());
    if (std::isfinite(bars_rad)) rig->set_steer_state(bars_rad, 0.0);
    controller = std::make_unique<loop::Controller>(loop::controller_config(cfg), *rig);
    controller
        ->begin();  // requests the enable (unless run.enable_drive = false); the first cycle carries it out
  }
  void cycles(int n) {
    for (int i = 0; i < n; ++i) {
      loop::CycleTiming t;
      t.cycle = records.size() + 1;
      records.push_back(controller->cycle(t));
    }
  }
};

core::Vector5 state_of(const core::CycleRecord& r) {
  core::Vector5 x;
  x << r.psi_rad, r.phi_rad, r.delta_rad, r.phidot_radps, r.deltadot_radps;
  return x;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

}  // namespace

TEST_CASE("haptic_law = eq3 on recorded cycles: T_delta = I [A(v^-) x^-]_5 - T_S") {
  Run run(kBase);
  run.cycles(2000);
  const core::StateSpace ss(run.cfg.parameters);
  std::vector<double> err;
  double sensor_max = 0.0;
  for (std::size_t k = 1; k < run.records.size(); ++k) {
    const auto& prev = run.records[k - 1];
    const auto& r = run.records[k];
    const double expected =
        0.0413 * ss.A(prev.v_mps).row(core::kSteerRate).dot(state_of(prev)) - r.T_sensor_Nm;
    err.push_back(r.T_delta_Nm - expected);
    sensor_max = std::max(sensor_max, std::abs(r.T_sensor_Nm));
  }
  CHECK(sensor_max > 0.05);  // the sensor saw torque
  CHECK(max_abs(err) < 1e-9);
}

TEST_CASE(
    "haptic_law = torque-ratio on recorded cycles: T_delta = T_k + (0.0828/0.0413)(T_k - T_m), T_k = -T_S") {
  Run run(kBase + "[simulator]\nhaptic_law = \"torque-ratio\"\n");
  run.cycles(2000);
  std::vector<double> err;
  double motor_max = 0.0;
  for (const auto& r : run.records) {
    if (r.state != static_cast<std::uint64_t>(RunState::kRunning)) continue;
    const double t_k = -r.T_sensor_Nm;
    err.push_back(r.T_delta_Nm - (t_k + 0.0828 / 0.0413 * (t_k - r.motor_torque_Nm)));
    motor_max = std::max(motor_max, std::abs(r.motor_torque_Nm));
  }
  REQUIRE(err.size() > 1000);
  CHECK(motor_max > 0.01);
  CHECK(max_abs(err) < 1e-12);
}

TEST_CASE("haptic_law = zero-input on recorded cycles: T_delta = 0 while the rider pushes") {
  Run run(kBase + "[simulator]\nhaptic_law = \"zero-input\"\n");
  run.cycles(2000);
  double sensor_max = 0.0, delta_max = 0.0;
  for (const auto& r : run.records) {
    CHECK(r.T_delta_Nm == 0.0);
    sensor_max = std::max(sensor_max, std::abs(r.T_sensor_Nm));
    delta_max = std::max(delta_max, std::abs(r.delta_rad));
  }
  CHECK(sensor_max > 0.05);
  CHECK(delta_max > 0.5 * kDeg);  // the model still moves (from x0), the velocity-mode bars follow it
}

TEST_CASE("haptic_law = kinematic-torque: static torque from the measured steer, the drive in torque mode") {
  // At 9 m/s the static steer stiffness K11 - K01 K10 / K00 is positive (5.4 N m/rad at 8 m/s; negative below
  // about 7 m/s, where the bars diverge without a rider): hands-off the bars oscillate about straight ahead.
  Run run(
      "[run]\nspeed_mps = 9.0\ninitial_state_deg = [0.0, 1.5, 0.0, 0.0]\n"
      "[simulator]\nhaptic_law = \"kinematic-torque\"\n");
  CHECK(run.rig->torque_mode());
  run.cycles(2000);
  const core::StateSpace model(run.cfg.parameters);  // named: matrices() refers into it
  const auto& m = model.matrices();
  const double g = run.cfg.parameters.g;
  std::vector<double> torque_err, roll_err, motor_err;
  double delta_max = 0.0;
  const auto running = static_cast<std::uint64_t>(RunState::kRunning);
  for (std::size_t k = 0; k + 1 < run.records.size(); ++k) {
    const auto& r = run.records[k];
    if (r.state != running || run.records[k + 1].state != running) continue;
    const core::Matrix2 K = g * m.K0 + r.v_mps * r.v_mps * m.K2;  // (g K0 + v^2 K2) [phi delta] = [0 T_delta]
    torque_err.push_back(r.T_delta_Nm - (K(1, 1) - K(0, 1) * K(1, 0) / K(0, 0)) * r.delta_meas_rad);
    roll_err.push_back(K(0, 0) * r.phi_rad + K(0, 1) * r.delta_meas_rad);
    // The drive applied -T_delta (torque mode) during the next period: its torque actual in the next record.
    motor_err.push_back(run.records[k + 1].motor_torque_Nm + std::clamp(r.T_delta_Nm, -10.78, 10.78));
    delta_max = std::max(delta_max, std::abs(r.delta_meas_rad));
  }
  MESSAGE("kinematic-torque: ", torque_err.size(), " RUNNING cycles, max |delta| ", delta_max / kDeg,
          " deg, final state ", core::to_string(run.controller->state()));
  REQUIRE(torque_err.size() > 500);
  CHECK(delta_max > 1.0 * kDeg);
  CHECK(max_abs(torque_err) < 1e-9);
  CHECK(max_abs(roll_err) < 1e-9);
  CHECK(max_abs(motor_err) < 1e-9);
}

TEST_CASE("run.start_from_measured_steer: the run starts with the handlebars' angle, at rest (firmware x0)") {
  const double bars = 6.0 * kDeg;
  const std::string toml = "[run]\ninitial_state_deg = [0.0, 0.0, 0.0, 0.0]\n";
  Run from_bars(toml + "start_from_measured_steer = true\n", bars);
  from_bars.cycles(1);
  Run from_x0(toml, bars);
  from_x0.cycles(1);
  CHECK(std::abs(from_bars.records[0].delta_rad - bars) < 0.2 * kDeg);
  CHECK(from_bars.controller->initial_state()(core::kSteer) == doctest::Approx(bars).epsilon(1e-4));
  CHECK(std::abs(from_x0.records[0].delta_rad - bars) >
        3.0 * kDeg);  // x0's delta = 0, one update toward the bars
}

TEST_CASE(
    "run.enable_drive = false: READY with the drive disabled, resume refused, reset without homing, "
    "clear-fault without enabling, measurements go on") {
  Run run("[run]\nenable_drive = false\n[rig.virtual.rider]\nkind = \"balance\"\n");
  CHECK(run.controller->state() == RunState::kReady);
  ipc::ControlCommand resume;
  resume.kind = ipc::CommandKind::kResume;
  resume.seq = 1;
  const ipc::CommandOutcome refused = run.controller->apply(resume);
  CHECK(refused.kind == ipc::OutcomeKind::kRejected);
  CHECK(refused.reason == ipc::RejectReason::kDriveDisabled);
  run.cycles(100);
  CHECK(run.controller->state() == RunState::kReady);
  CHECK((run.records.back().rig_health & hal::kDriveNotEnabled) != 0);
  CHECK(run.records.back().command_ack == 1);
  // reset restarts the model where the bars are (a disabled drive cannot move them: no homing).
  ipc::ControlCommand reset;
  reset.kind = ipc::CommandKind::kReset;
  reset.seq = 2;
  CHECK(run.controller->apply(reset).kind == ipc::OutcomeKind::kApplied);
  CHECK_FALSE(run.controller->homing());
  CHECK(run.controller->state() == RunState::kReady);
  // A fault of the loop's own clears at once, without enabling the drive.
  run.controller->enter_fault(core::FaultCode::kOverruns);
  run.cycles(10);
  CHECK(run.controller->state() == RunState::kFault);
  ipc::ControlCommand clear;
  clear.kind = ipc::CommandKind::kClearFault;
  clear.seq = 3;
  CHECK(run.controller->apply(clear).kind == ipc::OutcomeKind::kApplied);
  run.cycles(100);
  CHECK(run.controller->state() == RunState::kReady);
  CHECK(run.rig->status() != hal::RigStatus::kEnabled);
  CHECK((run.records.back().rig_health & hal::kDriveNotEnabled) != 0);
  // A fault the rig latched itself needs the drive's fault reset (part of the enable): refused, and why.
  sim::FaultInjection drive_fault;
  drive_fault.drive_fault = true;
  run.rig->inject(drive_fault);
  run.cycles(10);
  REQUIRE(run.controller->state() == RunState::kFault);
  clear.seq = 4;
  const ipc::CommandOutcome not_cleared = run.controller->apply(clear);
  CHECK(not_cleared.kind == ipc::OutcomeKind::kRejected);
  CHECK(not_cleared.reason == ipc::RejectReason::kDriveDisabled);
  CHECK(run.controller->state() == RunState::kFault);
}

TEST_CASE(
    "kinematic-torque: once the bicycle has fallen, the drive holds the bars still (no free swing to the "
    "end-stop)") {
  // At 5 m/s the static steer stiffness is negative: hands-off the bars run away and the virtual bicycle
  // falls. In torque mode a zero torque would leave the bars swinging free; the hold is a velocity loop to
  // rate 0.
  Run run(
      "[run]\nspeed_mps = 5.0\ninitial_state_deg = [0.0, 1.5, 0.0, 0.0]\n"
      "[simulator]\nhaptic_law = \"kinematic-torque\"\n");
  const auto fallen = static_cast<std::uint64_t>(RunState::kFallen);
  for (int i = 0; i < 10000 && (run.records.empty() || run.records.back().state != fallen); ++i)
    run.cycles(1);
  REQUIRE(run.records.back().state == fallen);
  const std::size_t fell_at = run.records.size();
  run.cycles(1500);
  const double dt = run.cfg.simulator.dt_s;
  double rate_max = 0.0, motor_max = 0.0;
  std::size_t not_fallen = 0;
  for (std::size_t k = fell_at + 1000; k < run.records.size(); ++k) {
    if (run.records[k].state != fallen) ++not_fallen;
    rate_max =
        std::max(rate_max, std::abs(run.records[k].delta_meas_rad - run.records[k - 1].delta_meas_rad) / dt);
  }
  for (std::size_t k = fell_at; k < run.records.size(); ++k)
    motor_max = std::max(motor_max, std::abs(run.records[k].motor_torque_Nm));
  MESSAGE("fell at cycle ", fell_at, "; bars 1 s later: rate < ", rate_max / kDeg,
          " deg/s, hold torque up to ", motor_max, " N m");
  CHECK(not_fallen == 0);
  CHECK(rate_max < 0.5 * kDeg);
  CHECK(motor_max > 0.01);                              // the drive worked to stop them
  CHECK(run.controller->state() == RunState::kFallen);  // never reached the end-stop (FAULT)
}
