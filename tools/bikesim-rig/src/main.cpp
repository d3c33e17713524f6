// bikesim-rig: the CAN rig emulator. Emulates the CiA 402 drive node and the sensor node of docs/design.md §6
// on a SocketCAN interface, with the physical rig of hal/sim behind them, until SIGINT/SIGTERM (or
// --duration-s).
//   bikesim-rig --can vcan0 [--config FILE] [--rider hands-off|balance|torque-script FILE]
//               [--fault-script FILE] [--fault "AT_MS ACTION ARGS"]... [--pv-only] [--duration-s S]
#include <poll.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/can/clock.hpp"
#include "bikesim/can/socketcan_bus.hpp"
#include "bikesim/config/choice_names.hpp"
#include "bikesim/platform/input_file.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/rig/can_config_file.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "bikesim/sim/config_names.hpp"
#include "bikesim/tools/finite_range.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
bikesim::can::MonotonicClock g_clock;
std::uint64_t g_t0 = 0;

void log_line(const std::string& s) {
  std::fprintf(stderr, "[bikesim-rig %10.3f ms] %s\n", double(g_clock.now_ns() - g_t0) / 1e6, s.c_str());
  std::fflush(stderr);
}

struct Options {
  std::string iface, config_path, fault_script;
  std::vector<std::string> rider_args, faults;
  bool pv_only = false;
  double duration_s = 0.0, speed_mps = 5.0;
  bool speed_mps_given = false;
};

// Parses the command line into `o`; an exit code when the program ends here (--help, --version, a bad
// option).
std::optional<int> parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"bikesim-rig: CAN rig emulator (CiA 402 drive + sensor node with the hal/sim plant)"};
  app.add_option("--can", o.iface, "SocketCAN interface (vcan0, can0)")->required();
  app.add_option("--config", o.config_path,
                 "TOML file; its [rig.can] table gives node ids, scale factors, period");
  app.add_option("--rider", o.rider_args,
                 "hands-off | balance | torque-script FILE (default: [rig.virtual.rider])")
      ->expected(1, 2);
  app.add_option("--fault-script", o.fault_script, "fault injection script (see fault_script.hpp)");
  app.add_option("--fault", o.faults, "one fault line \"AT_MS ACTION [ARGS]\" (repeatable)");
  app.add_flag("--pv-only", o.pv_only, "the drive supports profile velocity only (0x6502 without CSV)");
  // At most a year; the speed range is rig.virtual.speed_profile.constant_mps's (docs/configuration.md).
  app.add_option("--duration-s", o.duration_s, "exit after this many seconds (0 = until SIGINT/SIGTERM)")
      ->check(bikesim::tools::finite_in_range(0.0, true, 3.2e7));
  auto* speed_opt = app.add_option("--speed-mps", o.speed_mps,
                                   "roller speed (constant; default: [rig.virtual] of --config, else 5)")
                        ->check(bikesim::tools::finite_in_range(-20.0, true, 20.0));
  app.set_version_flag("--version", bikesim::platform::version_text("bikesim-rig"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (app.exit(e) == 0) return 0;
    std::fputs(app.help().c_str(), stderr);  // the usage, after CLI11's message naming the problem
    return bikesim::rig::kExitUsage;         // CLI11's own codes (106 for a missing option) are not ours
  }
  o.speed_mps_given = speed_opt->count() > 0;
  return std::nullopt;
}

// --config ([rig.can] and the plant of [rig.virtual]) with the command line's overrides; an exit code on a
// bad file.
std::optional<int> load_config(const Options& o, bikesim::rig::RigEmulatorConfig& cfg) {
  using namespace bikesim;
  if (!o.config_path.empty()) {
    std::string err;
    auto c = rig::load_rig_tool_config(o.config_path, err);
    if (!c) {
      std::fprintf(stderr, "bikesim-rig: bad configuration: %s\n", err.c_str());
      return rig::kExitBadConfig;
    }
    cfg.can = c->can;
    cfg.plant = c->plant;  // [rig.virtual]: the same plant as the daemon's virtual rig
  }
  cfg.supports_csv = !o.pv_only;
  if (o.speed_mps_given) {
    cfg.plant.speed_profile.kind = sim::SpeedProfileConfig::Kind::kConstant;
    cfg.plant.speed_profile.constant_mps = o.speed_mps;
  }
  cfg.plant.steer_encoder.counts_per_rev = static_cast<std::int64_t>(cfg.can.steer_encoder_counts_per_rev);
  cfg.plant.rear_wheel.counts_per_rev = static_cast<std::int64_t>(cfg.can.rear_wheel_counts_per_rev);
  cfg.plant.rear_wheel.wheel_radius_m = cfg.can.rear_wheel_radius_m;
  return std::nullopt;
}

// --rider (else the rider of [rig.virtual.rider], hands-off by default) into cfg.plant.rider; false after the
// message.
bool choose_rider(const Options& o, bikesim::sim::RiderConfig& rider) {
  using bikesim::sim::RiderConfig;
  const std::string kind = o.rider_args.empty() ? std::string("config") : o.rider_args[0];
  if (kind == "config") return true;
  const auto parsed = bikesim::sim::rider_from_name(kind);
  const bool script = parsed == RiderConfig::Kind::kTorqueScript;
  if (!parsed || (script && o.rider_args.size() != 2)) {
    const auto& names = bikesim::config::kRiderNames;
    std::fprintf(stderr, "bikesim-rig: --rider %s: allowed %s | %s | %s FILE\n", kind.c_str(),
                 names[0].data(), names[2].data(), names[1].data());
    return false;
  }
  rider.kind = *parsed;
  if (script) rider.torque_script_path = o.rider_args[1];
  // Over CAN the emulator does not see the virtual bicycle: the balance rider only damps the handlebar.
  if (rider.kind == RiderConfig::Kind::kBalance)
    log_line("note: rider 'balance' sees no virtual roll over CAN; it acts as handlebar damping only");
  return true;
}

// The events of --fault-script and of each --fault, in that order; an exit code after the message on a bad
// one.
std::optional<int> load_faults(const Options& o, std::vector<bikesim::rig::FaultEvent>& events) {
  using namespace bikesim;
  std::string err;
  if (!o.fault_script.empty()) {
    const platform::InputFileResult file =
        platform::read_input_file(o.fault_script, std::size_t{1} << 20, "fault script");
    if (!file.text) {
      std::fprintf(stderr, "bikesim-rig: %s\n", file.error.c_str());
      return rig::kExitUsage;
    }
    auto ev = rig::parse_fault_script(*file.text, o.fault_script, err);
    if (!ev) {
      std::fprintf(stderr, "bikesim-rig: %s\n", err.c_str());
      return 2;
    }
    events = *ev;
  }
  for (const auto& line : o.faults) {
    auto ev = rig::parse_fault_line(line, err);
    if (!ev) {
      std::fprintf(stderr, "bikesim-rig: --fault: %s\n", err.c_str());
      return 2;
    }
    events.push_back(*ev);
  }
  return std::nullopt;
}

// Powers the nodes on and serves the bus until SIGINT/SIGTERM or --duration-s, then logs the exit line.
void serve(bikesim::can::SocketCanBus& bus, bikesim::rig::RigEmulator& emu, const Options& o) {
  using namespace bikesim;
  const auto& c = emu.config().can;
  log_line("emulating drive node " + std::to_string(c.drive_node_id) + " and sensor node " +
           std::to_string(c.sensor_node_id) + " on " + o.iface);
  emu.power_on(g_clock.now_ns());
  const std::uint64_t end_ns = o.duration_s > 0 ? g_t0 + static_cast<std::uint64_t>(o.duration_s * 1e9) : 0;
  while (!g_stop && (end_ns == 0 || g_clock.now_ns() < end_ns)) {
    pollfd p{bus.fd(), POLLIN, 0};
    ::poll(&p, 1, 1);  // wake on a frame, else every 1 ms for the timers
    emu.poll(g_clock.now_ns());
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "exit: %llu SYNCs answered, drive %s, motor %s, rate %.4f rad/s",
                static_cast<unsigned long long>(emu.syncs()), can::cia402_state_name(emu.drive_state()),
                emu.motor_powered() ? "powered" : "unpowered", emu.motor_rate_radps());
  log_line(buf);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace bikesim;
  Options o;
  if (const auto code = parse_options(argc, argv, o)) return *code;
  g_t0 = g_clock.now_ns();
  rig::RigEmulatorConfig cfg;
  if (const auto code = load_config(o, cfg)) return *code;
  if (!choose_rider(o, cfg.plant.rider)) return 2;
  std::string err;
  auto rider = sim::make_rider(cfg.plant.rider, err);
  if (!rider) {
    std::fprintf(stderr, "bikesim-rig: rider: %s\n", err.c_str());
    return 2;
  }
  std::vector<rig::FaultEvent> events;
  if (const auto code = load_faults(o, events)) return *code;
  can::SocketCanBus bus;
  try {
    bus.open(o.iface);
  } catch (const can::SocketCanSetupError& e) {
    std::fprintf(stderr, "bikesim-rig: %s\n", e.what());
    return 3;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  rig::RigEmulator emu(bus, cfg, std::move(rider), log_line);
  emu.add_faults(events);
  serve(bus, emu, o);
  return 0;
}
