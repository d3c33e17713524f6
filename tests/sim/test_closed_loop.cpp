// The closed loop of Algorithm 1 (core::SimulatorStep) through the virtual rig, against the Whipple model
// alone (core::WhippleIntegrator, the paper's Fig. 3b) and the real rig's log (Fig. 3a).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <string>

#include "bikesim/core/units.hpp"
#include "bikesim/core/whipple_integrator.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "closed_loop.hpp"
#include "fig3_initial_state.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim;
using namespace bikesim::sim;
using bikesim::test::fig3_x0_full_precision;

namespace {

struct Run {
  sim::test::ClosedLoopResult result;
  core::Vector5 x0;
};

Run run(const VirtualRigConfig& cfg, std::unique_ptr<Rider> rider, const core::Vector5& x0, double v,
        double seconds, double stop_roll_rad = 1e9, const core::SimulatorConfig& sc = {},
        bool measured_speed = false) {
  VirtualRig rig(cfg, std::move(rider));
  REQUIRE(rig.start());
  rig.set_steer_state(x0[core::kSteer], x0[core::kSteerRate]);  // the handlebar starts where the model does
  REQUIRE(rig.enable_now());
  core::SimulatorStep step(core::BicycleParameters::benchmark(), sc);
  step.reset(x0, v);
  sim::test::ClosedLoopOptions o;
  o.speed_mps = v;
  o.cycles = static_cast<std::size_t>(seconds * 1000.0);
  o.stop_when_roll_above_rad = stop_roll_rad;
  o.use_measured_speed = measured_speed;
  return {sim::test::run_closed_loop(rig, step, o), x0};
}

struct Rms {
  double phi_deg, delta_deg;
};
// RMS difference of roll and steer to the Whipple model alone, over the run.
Rms rms_vs_whipple(const Run& r, double v) {
  core::WhippleIntegrator w(core::BicycleParameters::benchmark(), v, 0.001, r.x0);
  double s_phi = 0.0, s_delta = 0.0;
  for (const auto& s : r.result.trace) {
    w.step();
    s_phi += std::pow(s.x[core::kRoll] - w.x()[core::kRoll], 2);
    s_delta += std::pow(s.x[core::kSteer] - w.x()[core::kSteer], 2);
  }
  const double n = static_cast<double>(r.result.trace.size());
  return {std::sqrt(s_phi / n) / kRadPerDeg, std::sqrt(s_delta / n) / kRadPerDeg};
}
}  // namespace

TEST_CASE(
    "hands-off at 5 m/s from the paper's x0: the virtual-rig loop tracks the Whipple model (Fig. 3a vs 3b)") {
  // Why the loop differs from the model at all: (1) hands off, the virtual torque T_delta = I_u delta''_model
  // - T_S is I_u (delta''_model - delta''_handlebar) plus sensor noise and quantization: only the drive's
  // tracking error and the ADC (RMS of T_delta checked below: < 0.05 N m); (2) the Kalman update pulls the
  // model towards the encoder, and the handlebar lags the model by the drive's tracking delay (~2.6 ms: 100
  // Hz filter + velocity loop), i.e. by deltadot * 2.6 ms ~ 0.1 deg at the 0.75 rad/s of x0. Measured
  // (default config): ~0.29 deg (phi), ~0.18 deg (delta). Stated bound: RMS over 3 s of the phi and delta
  // differences below 0.5 deg. It is below both the real rig's own difference to the model (fig3a log, test
  // below: ~1.1 deg phi, ~1.2 deg delta) and the difference of a loop with the wrong upper inertia (the March
  // 2017 firmware's 0.1314 kg m^2, rig-facts.md: ~0.85 deg), so it accepts the modelled rig imperfections and
  // rejects a wrong virtual-torque path (subcase).
  for (auto coupling :
       {SteeringAssemblyConfig::Coupling::kSpring, SteeringAssemblyConfig::Coupling::kRigid}) {
    CAPTURE(static_cast<int>(coupling));
    VirtualRigConfig cfg;
    cfg.steering.coupling = coupling;
    const Run r = run(cfg, nullptr, fig3_x0_full_precision(), 5.0, 3.0);
    const Rms e = rms_vs_whipple(r, 5.0);
    MESSAGE("RMS vs Whipple: phi " << e.phi_deg << " deg, delta " << e.delta_deg << " deg");
    CHECK(e.phi_deg < 0.5);
    CHECK(e.delta_deg < 0.5);
    double t_sum2 = 0.0;
    for (const auto& s : r.result.trace) t_sum2 += s.T_delta_Nm * s.T_delta_Nm;
    const double t_rms = std::sqrt(t_sum2 / static_cast<double>(r.result.trace.size()));
    MESSAGE("RMS of the hands-off virtual torque " << t_rms << " N m");
    CHECK(t_rms < 0.05);  // noise 0.009 + LSB 0.006 + tracking I_u * delta'' error (a few rad/s^2 * 0.0413)
  }
  SUBCASE("a wrong upper inertia in the loop breaks the bound") {
    core::SimulatorConfig sc;
    sc.upper_assembly_inertia_kgm2 = 0.1314;
    const Run r = run(VirtualRigConfig{}, nullptr, fig3_x0_full_precision(), 5.0, 3.0, 1e9, sc);
    const Rms e = rms_vs_whipple(r, 5.0);
    MESSAGE("with I_u = 0.1314 in the loop: phi " << e.phi_deg << " deg, delta " << e.delta_deg << " deg");
    CHECK(e.phi_deg > 0.5);
    CHECK(e.delta_deg > 0.5);
  }
}

TEST_CASE("hands-off at 5 m/s with the speed measured by the rear-wheel encoder (FOAW) instead of fixed") {
  // The rollers run at 5 m/s; the FOAW estimate moves in steps of 0.053 m/s around it (test_components), and
  // Ad, Bd are recomputed at every change. Same bound as with the fixed speed.
  VirtualRigConfig cfg;
  cfg.speed_profile.constant_mps = 5.0;
  const Run r = run(cfg, nullptr, fig3_x0_full_precision(), 5.0, 3.0, 1e9, {}, true);
  const Rms e = rms_vs_whipple(r, 5.0);
  MESSAGE("measured speed: RMS vs Whipple phi " << e.phi_deg << " deg, delta " << e.delta_deg << " deg");
  CHECK(e.phi_deg < 0.5);
  CHECK(e.delta_deg < 0.5);
}

TEST_CASE("hands-off at 3 m/s (below the weave speed 4.29 m/s) diverges: |phi| > 30 deg within 3 s") {
  core::Vector5 x0 = core::Vector5::Zero();
  x0[core::kRoll] = 5.0 * kRadPerDeg;
  const Run r = run(VirtualRigConfig{}, nullptr, x0, 3.0, 3.0, 30.0 * kRadPerDeg);
  MESSAGE("fell past 30 deg after " << r.result.cycles_run << " ms");
  CHECK(r.result.max_abs_roll_rad > 30.0 * kRadPerDeg);
  CHECK(r.result.cycles_run < 3000);
}

TEST_CASE("balance rider at 3 m/s keeps the bicycle upright for 60 s (|phi| < 10 deg)") {
  VirtualRigConfig cfg;
  cfg.rider.kind = RiderConfig::Kind::kBalance;
  core::Vector5 x0 = core::Vector5::Zero();
  x0[core::kRoll] = 5.0 * kRadPerDeg;  // a 5 deg lean to recover from
  const Run r = run(cfg, std::make_unique<BalanceRider>(cfg.rider), x0, 3.0, 60.0);
  REQUIRE(r.result.cycles_run == 60000);
  MESSAGE("max |phi| " << r.result.max_abs_roll_rad / kRadPerDeg << " deg");
  CHECK(r.result.max_abs_roll_rad < 10.0 * kRadPerDeg);
  // And it is the rider who does it: the last 10 s are quiet, with the rider's torque reaching the model.
  double late_max = 0.0, rider_max = 0.0;
  for (std::size_t k = 50000; k < r.result.trace.size(); ++k) {
    late_max = std::max(late_max, std::abs(r.result.trace[k].x[core::kRoll]));
  }
  for (const auto& s : r.result.trace) rider_max = std::max(rider_max, std::abs(s.rider_torque_Nm));
  CHECK(late_max < 1.0 * kRadPerDeg);
  CHECK(rider_max > 0.5);
}

TEST_CASE(
    "Fig. 3a: compared with the real rig's log, replaying its T_delta as a torque script comes closer") {
  const std::string log = std::string(BIKESIM_REFERENCE_DIR) + "/fig3a-rig-log.csv";
  auto phi = load_torque_script(log, "phi_deg");
  auto delta = load_torque_script(log, "delta_deg");
  REQUIRE(phi.script.has_value());
  REQUIRE(delta.script.has_value());
  auto rms_vs_log = [&](const Run& r) {
    double s_phi = 0.0, s_delta = 0.0;
    std::size_t n = 0;
    // trace[k] is x after cycle k, i.e. at t = (k + 1) ms = row k + 1 of the log.
    for (std::size_t k = 0; k + 1 < phi.script->t_s.size() && k < r.result.trace.size(); ++k, ++n) {
      s_phi += std::pow(r.result.trace[k].x[core::kRoll] / kRadPerDeg - phi.script->torque_Nm[k + 1], 2);
      s_delta += std::pow(r.result.trace[k].x[core::kSteer] / kRadPerDeg - delta.script->torque_Nm[k + 1], 2);
    }
    return Rms{std::sqrt(s_phi / static_cast<double>(n)), std::sqrt(s_delta / static_cast<double>(n))};
  };
  const Run hands_off = run(VirtualRigConfig{}, nullptr, fig3_x0_full_precision(), 5.0, 3.0);
  auto script = load_torque_script(log);  // T_delta_Nm
  REQUIRE(script.script.has_value());
  // The log's T_delta at row k is the torque the firmware used in cycle k; the rider applies it during cycle
  // k.
  const Run replay = run(VirtualRigConfig{}, std::make_unique<TorqueScriptRider>(*script.script),
                         fig3_x0_full_precision(), 5.0, 3.0);
  const Rms a = rms_vs_log(hands_off);
  const Rms b = rms_vs_log(replay);
  MESSAGE("RMS vs the real rig's log, hands-off: phi " << a.phi_deg << " deg, delta " << a.delta_deg
                                                       << " deg");
  MESSAGE("RMS vs the real rig's log, T_delta replayed: phi " << b.phi_deg << " deg, delta " << b.delta_deg
                                                              << " deg");
  CHECK(b.phi_deg < a.phi_deg);
  CHECK(b.delta_deg < a.delta_deg);
}
