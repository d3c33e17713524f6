// bikesim-can-master: a small CANopen master for tests and benchmarks: CanRig in a plain 1 kHz loop (no
// daemon). Boots and enables the drive, then per cycle read() -> command -> end_cycle(), with a constant/sine
// command or the core's SimulatorStep in the loop (--closed-loop). Prints key=value lines that tests check:
//   START ok | START failed error=...      ENABLE ok | ENABLE failed error=...
//   FAULT cycle=K error=...                DISABLED cycle=J statusword=0x.... state=... controlword=0x....
//   target=N END status=... cycles=... ...
// Exit status: 0 when the run matched the expectation (--expect-fault / --expect-start-failure, else no
// fault), 1 otherwise, 2 bad arguments/config, 3 the interface could not be opened.
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <optional>
#include <string>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/socketcan_rig.hpp"
#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/rig/can_config_file.hpp"
#include "bikesim/tools/finite_range.hpp"

using bikesim::core::kPi;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void sleep_until(std::uint64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000ull), static_cast<long>(t_ns % 1'000'000'000ull)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

struct Options {
  std::string iface = "vcan0", config_path, csv_path;
  long cycles = 1000;
  double rate = 0.0, sine_amp = 0.0, sine_hz = 1.0, speed = 5.0, roll0_deg = 0.0;
  bool closed_loop = false, expect_fault = false, expect_start_failure = false, no_enable = false;
};

// Parses the command line into `o`; an exit code when the program ends here (--help, --version, a bad
// option).
std::optional<int> parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"bikesim-can-master: CanRig in a plain loop (tests, benchmarks)"};
  app.add_option("--can", o.iface, "SocketCAN interface");
  app.add_option("--config", o.config_path, "TOML file with a [rig.can] table");
  using bikesim::tools::finite_in_range;
  // The ranges of the config keys they stand for (docs/configuration.md): steer rates within
  // rig.can.max_steer_rate_degps's 2000 deg/s (34.9 rad/s), run.speed_mps, safety.fall_roll_deg; cycles at
  // most a day, the sine below the 500 Hz of a 1 kHz loop.
  app.add_option("--cycles", o.cycles, "cycles to run after enable (1 ms each)")
      ->check(finite_in_range(0.0, true, 86.4e6));
  app.add_option("--rate-radps", o.rate, "constant steer-rate command")
      ->check(finite_in_range(-35.0, true, 35.0));
  app.add_option("--sine-amplitude-radps", o.sine_amp, "sine steer-rate command amplitude")
      ->check(finite_in_range(0.0, true, 35.0));
  app.add_option("--sine-hz", o.sine_hz, "sine frequency")->check(finite_in_range(0.0, true, 500.0));
  app.add_flag("--closed-loop", o.closed_loop, "run core::SimulatorStep (benchmark bicycle) in the loop");
  app.add_option("--speed-mps", o.speed, "closed loop: fixed forward speed")
      ->check(finite_in_range(0.0, true, 20.0));
  app.add_option("--roll0-deg", o.roll0_deg, "closed loop: initial roll angle")
      ->check(finite_in_range(-89.0, true, 89.0));
  app.add_option("--csv", o.csv_path,
                 "write t_s,steer_rad,steer_rate_radps,torque_Nm,command_radps,roll_rad,health");
  app.add_flag("--expect-fault", o.expect_fault, "success = a fault is detected and the drive ends disabled");
  app.add_flag("--expect-start-failure", o.expect_start_failure, "success = start() fails with an error");
  app.add_flag("--no-enable", o.no_enable, "start only, never enable");
  app.set_version_flag("--version", bikesim::platform::version_text("bikesim-can-master"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0
               ? 0
               : bikesim::rig::kExitUsage;  // CLI11's own codes (106 for a missing option) are not ours
  }
  return std::nullopt;
}

// The closed-loop model, built (and its covariance primed) before the rig starts: once enabled, the drive
// expects our heartbeat and SYNCs without a gap.
std::optional<bikesim::core::SimulatorStep> make_model(const Options& o,
                                                       const bikesim::core::SimulatorConfig& scfg) {
  using namespace bikesim;
  std::optional<core::SimulatorStep> step;
  if (o.closed_loop) {
    step.emplace(core::BicycleParameters::benchmark(), scfg);
    core::Vector5 x0 = core::Vector5::Zero();
    x0[core::kRoll] = o.roll0_deg * kPi / 180.0;
    step->reset(x0, o.speed);
  }
  return step;
}

// start() and (unless --no-enable) enable_blocking(), printing START / BUSLOAD / ENABLE; an exit code when
// the run ends here.
std::optional<int> boot(bikesim::can::CanRig& rig, const Options& o, const bikesim::can::CanRigConfig& cfg) {
  using namespace bikesim;
  if (!rig.start()) {
    std::printf("START failed error=%s\n", rig.error().c_str());
    return o.expect_start_failure ? 0 : 1;
  }
  std::printf("START ok mode=%d\n", static_cast<int>(rig.drive_mode()));
  const can::BusLoad load = rig.bus_load(cfg.cycle_period_us * 1e-6);
  std::printf("BUSLOAD frames_per_cycle=%.3f bits_per_cycle=%.1f load_percent=%.2f bitrate_bps=%u\n",
              load.frames_per_cycle, load.bits_per_cycle, 100.0 * load.load_fraction, cfg.bitrate_bps);
  if (o.expect_start_failure) {
    rig.disable_blocking();
    return 1;
  }
  if (!o.no_enable) {
    if (!rig.enable_blocking()) {
      std::printf("ENABLE failed error=%s\n", rig.error().c_str());
      rig.disable_blocking();
      return 1;
    }
    std::printf("ENABLE ok\n");
  }
  return std::nullopt;
}

struct RunResult {
  long cycles = 0;           // loop iterations run
  long fault_cycle = -1;     // the cycle the rig first reported a fault, -1 none
  long disabled_cycle = -1;  // the first cycle after the fault with disable voltage and zero target, -1 none
};

// The cyclic part: read -> command (constant + sine, or the model's) -> end_cycle at the configured period,
// with the FAULT and DISABLED lines and the optional CSV, until --cycles (or, with --expect-fault, until the
// disable is seen).
RunResult run_loop(bikesim::can::CanRig& rig, bikesim::can::Clock& clock, const Options& o,
                   std::optional<bikesim::core::SimulatorStep>& step, double dt_s, std::uint64_t period) {
  using namespace bikesim;
  std::ofstream csv;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    csv << "t_s,steer_rad,steer_rate_radps,motor_torque_Nm,steer_torque_Nm,command_radps,roll_rad,health\n";
  }
  std::uint64_t next = clock.now_ns() + period;
  RunResult r;
  std::uint64_t fault_ns = 0;
  long& k = r.cycles;
  const long max_cycles = o.cycles + 2000;  // room to see the disable after a late fault
  for (; k < max_cycles && !g_stop; ++k) {
    sleep_until(next);
    next += period;
    const hal::RigMeasurement m = rig.read();
    double cmd = o.rate + o.sine_amp * std::sin(2 * kPi * o.sine_hz * static_cast<double>(k) * dt_s);
    double roll = 0.0;
    if (step) {
      core::StepInput in;
      in.sensor_torque_Nm = m.steer_torque_Nm;
      in.steer_angle_rad = m.steer_angle_rad;
      in.speed_mps = o.speed;
      const core::StepOutput& out = step->step(in);
      cmd = out.steer_rate_command_radps;
      roll = out.x[core::kRoll];
    }
    rig.command(cmd);
    rig.end_cycle(period);
    if (csv.is_open()) {
      csv << static_cast<double>(k) * dt_s << ',' << m.steer_angle_rad << ',' << m.steer_rate_radps << ','
          << m.motor_torque_Nm << ',' << m.steer_torque_Nm << ',' << cmd << ',' << roll << ',' << m.health
          << '\n';
    }
    if (r.fault_cycle < 0 && rig.status() == hal::RigStatus::kFault) {
      r.fault_cycle = k;
      fault_ns = clock.now_ns();
      std::printf("FAULT cycle=%ld health=0x%X error=%s\n", k, m.health, rig.describe(rig.fault()).c_str());
    }
    // Disabled as far as the master commands it: zero target and disable voltage. (The drive's own view
    // arrives with its TPDOs, which some faults suppress; tests take that from the emulator's log.)
    if (r.fault_cycle >= 0 && r.disabled_cycle < 0 && rig.controlword() == can::cw::kDisableVoltage &&
        rig.target_velocity_units() == 0) {
      r.disabled_cycle = k;
      std::printf(
          "DISABLED cycle=%ld after_fault_ms=%.1f controlword=0x%04X target=%d last_statusword=0x%04X "
          "last_state=%s%s\n",
          k, static_cast<double>(clock.now_ns() - fault_ns) / 1e6, rig.controlword(),
          rig.target_velocity_units(), rig.statusword(), can::cia402_state_name(rig.drive_state()),
          can::cia402_powered(rig.drive_state()) ? " (not confirmed by the drive yet)" : "");
    }
    // Normally stop after --cycles; with --expect-fault keep going (up to 2000 more cycles) until the fault
    // came.
    if (k >= o.cycles && !o.expect_fault && (r.fault_cycle < 0 || r.disabled_cycle >= 0)) break;
    if (k >= o.cycles && o.expect_fault && r.fault_cycle >= 0 && r.disabled_cycle >= 0) break;
    // With --expect-fault, stop 50 cycles after the disable (the drive keeps receiving SYNCs while it
    // brakes).
    if (o.expect_fault && r.disabled_cycle >= 0 && k >= r.disabled_cycle + 50) break;
  }
  return r;
}

void print_end(const bikesim::can::CanRig& rig, long cycles) {
  using namespace bikesim;
  const auto& c = rig.counters();
  std::printf(
      "END status=%s cycles=%ld drive_state=%s stale_cycles=%llu bad_dlc=%llu unexpected=%llu emcy=%llu "
      "tx_failures=%llu tpdo1=%llu sensor_tpdo=%llu\n",
      rig.status() == hal::RigStatus::kFault     ? "FAULT"
      : rig.status() == hal::RigStatus::kEnabled ? "ENABLED"
                                                 : "DISABLED",
      cycles, can::cia402_state_name(rig.drive_state()), static_cast<unsigned long long>(c.stale_cycles),
      static_cast<unsigned long long>(c.bad_dlc_frames), static_cast<unsigned long long>(c.unexpected_frames),
      static_cast<unsigned long long>(c.emcy_received), static_cast<unsigned long long>(c.tx_failures),
      static_cast<unsigned long long>(c.drive_tpdo1), static_cast<unsigned long long>(c.sensor_tpdo1));
}
}  // namespace

int main(int argc, char** argv) {
  using namespace bikesim;
  Options o;
  if (const auto code = parse_options(argc, argv, o)) return *code;
  const auto loaded = rig::can_rig_config_for_tool(o.config_path, "bikesim-can-master");
  if (!loaded) return rig::kExitBadConfig;
  can::CanRigConfig cfg = *loaded;
  cfg.interface = o.iface;
  std::optional<can::SocketCanRig> socket_rig;
  try {
    socket_rig.emplace(cfg);
  } catch (const can::SocketCanSetupError& e) {
    std::fprintf(stderr, "bikesim-can-master: %s\n", e.what());
    return 3;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  core::SimulatorConfig scfg;
  scfg.dt_s = cfg.cycle_period_us * 1e-6;
  std::optional<core::SimulatorStep> step = make_model(o, scfg);
  can::CanRig& rig = socket_rig->can_rig();
  if (const auto code = boot(rig, o, cfg)) return *code;
  const RunResult r =
      run_loop(rig, socket_rig->clock(), o, step, scfg.dt_s, std::uint64_t{cfg.cycle_period_us} * 1000);
  const bool faulted = r.fault_cycle >= 0;
  if (!faulted) rig.disable_blocking();
  print_end(rig, r.cycles);
  if (o.expect_fault) return (faulted && r.disabled_cycle >= 0) ? 0 : 1;
  return faulted ? 1 : 0;
}
