#pragma once
// The daemon's typed configuration (TOML, toml++). Every key carries its unit in its name, has a default and
// an allowed range; unknown keys are errors. Documented key by key in docs/configuration.md.
#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bikesim/config/can_rig_config.hpp"
#include "bikesim/config/choice_names.hpp"
#include "bikesim/config/table_reader.hpp"
#include "bikesim/config/virtual_rig_config.hpp"
#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/simulator_step.hpp"

namespace bikesim::config {

// The choice keys the daemon compares, as enums from load time on (spelled by choice_names.hpp).
enum class SpeedSource : std::uint8_t { kFixed, kMeasured };  // run.speed_source
enum class RigBackend : std::uint8_t { kVirtual, kCan };      // rig.backend

[[nodiscard]] constexpr std::string_view name_of(SpeedSource v) {
  return kSpeedSourceNames[static_cast<std::size_t>(v)];
}
[[nodiscard]] constexpr std::string_view name_of(RigBackend v) {
  return kRigBackendNames[static_cast<std::size_t>(v)];
}

struct LoopConfig {
  double rate_hz = 1000.0;  // [100, 10000]; the paper's loop runs at 1 kHz
  bool require_rt = true;   // refuse to run without SCHED_FIFO + mlockall (false: warn once, best effort)
  int priority = 80;        // SCHED_FIFO priority [1, 99]
  int cpu = -1;             // CPU to pin the RT thread to; -1 = no affinity
  int prefault_stack_kib = 256;       // stack pre-faulted before the loop [16, 8192]
  int prefault_heap_mib = 8;          // heap pre-faulted and kept (M_TRIM_THRESHOLD) [0, 1024]
  int max_consecutive_overruns = 20;  // FAULT after this many consecutive overrun cycles [1, 100000]
};

struct RunConfig {
  double speed_mps = 5.0;  // virtual forward speed at start [0, speed_max_mps]
  SpeedSource speed_source =
      SpeedSource::kFixed;                    // fixed (the paper's runs) or measured (rear-wheel encoder)
  std::array<double, 4> initial_state_deg{};  // x0 = [phi, delta, phidot, deltadot] in deg and deg/s
  bool autostart = true;                      // READY -> RUNNING as soon as the rig is enabled
  bool start_from_measured_steer =
      false;                 // the run starts with delta = the handlebars' angle, deltadot = 0 (firmware)
  bool enable_drive = true;  // false: the drive stays disabled (bars free, model idle; calibration)
};

struct SafetyConfig {
  double steer_angle_max_deg = 45.0;    // end-stop: |delta_pi| beyond -> FAULT [1, 90]
  double fall_roll_deg = 30.0;          // |phi| beyond -> FALLEN (linear model meaningless there) [5, 89]
  int stale_cycles_max = 10;            // consecutive cycles without fresh rig data -> FAULT [1, 1000]
  double speed_max_mps = 10.0;          // largest speed set_speed accepts (0, 20]
  double perturb_roll_max_Nm = 100.0;   // largest roll-torque pulse (0, 1000]
  double perturb_steer_max_Nm = 10.0;   // largest steer-torque pulse (0, 50]
  double perturb_duration_max_s = 2.0;  // longest pulse (0, 10]
  double homing_rate_deg_s =
      20.0;  // reset / clear-fault move the handlebars to x0's steer at most this fast [1, 90]
};

struct IpcConfig {
  std::string ring_path = "/run/bikesim/state";  // the runtime directory (unit RuntimeDirectory=, tmpfiles.d)
  int ring_slots = 16384;                        // power of two [1024, 1048576]; 16384 = 16 s at 1 kHz
  std::string control_socket = "/run/bikesim/control.sock";
  std::string group = "bikesim";        // the ring and the socket are given to this group ("": left alone)
  double control_idle_timeout_s = 5.0;  // [0.1, 3600]; a connection without a complete request line is closed
};

struct DdsConfig {
  bool enabled = true;
  int domain_id = 42;            // [0, 232]; not 0 so tests never meet other DDS users
  std::string profile_file;      // "" = default lookup; relative paths: relative to the config file's folder
  double pose_rate_hz = 120.0;   // [1, 1000]; the paper's visualization rate
  double status_rate_hz = 10.0;  // [0.1, 100]
  std::string rig_id;            // DDS key of pose/status; the loader puts the host name when absent
};

struct LogConfig {
  std::string level = "info";  // trace, debug, info, warn, error
};

struct Config {
  std::string source;                 // the file it was read from
  std::vector<std::string> drop_ins;  // the drop-in files merged over it, in order (FILE.d/*.toml)
  std::string profile;                // "" or the firmware profile this file declares (profiles.hpp)
  core::BicycleParameters parameters = core::BicycleParameters::benchmark();
  core::SimulatorConfig simulator{};
  LoopConfig loop{};
  RunConfig run{};
  SafetyConfig safety{};
  IpcConfig ipc{};
  DdsConfig dds{};
  LogConfig log{};
  RigBackend rig_backend = RigBackend::kVirtual;  // virtual (hal/sim in-process) or can (SocketCAN + CiA 402)
  VirtualRigConfig virtual_rig{};                 // [rig.virtual]; also the plant of the CAN rig emulator
  CanRigConfig can_rig{};                         // [rig.can]
  std::vector<std::string> effective;             // "key = value" lines, for --check-config
};

// The largest config file (or drop-in) read (the shipped ones are a few kB).
inline constexpr std::size_t kConfigMaxBytes = std::size_t{1} << 20;

// Reads (regular files only, without blocking, at most kConfigMaxBytes each) and validates a file and its
// drop-ins (every `*.toml` in the folder `path + ".d"`, in name order, each replacing the values it names;
// tables merge); throws ConfigError naming the file, the key, the value and what is allowed.
[[nodiscard]] Config load_config(const std::string& path);
// The drop-in folder of a config file (`/etc/bikesim/rig.toml` -> `/etc/bikesim/rig.toml.d`) and its files in
// order.
[[nodiscard]] std::string drop_in_dir(const std::string& path);
[[nodiscard]] std::vector<std::string> drop_in_files(const std::string& path);
// Same for a TOML text (tests); `source` names it in errors.
[[nodiscard]] Config parse_config(std::string_view toml_text, const std::string& source);

// The [model.parameters] table: all 26 keys required (named as in Meijaard 2007, Table 1), each finite and
// physical.
[[nodiscard]] core::BicycleParameters read_bicycle_parameters(TableReader& table);

// The initial state x0 = [phi, delta, phidot, deltadot] (deg, deg/s) every path accepts
// (run.initial_state_deg, bikesim simulate --x0-deg, the reset command): each value finite and within
// +-kInitialStateMaxDeg, |phi| below safety.fall_roll_deg, |delta| below safety.steer_angle_max_deg. Returns
// "" when allowed, else what is allowed.
inline constexpr double kInitialStateMaxDeg = 1000.0;
[[nodiscard]] std::string check_initial_state_deg(const std::array<double, 4>& x0_deg,
                                                  const SafetyConfig& safety);

// The virtual rig's initial handlebar angle and rate follow delta0 and deltadot0 of run.initial_state_deg
// (the paper's Fig. 3a starts the bars at delta0): the loader calls it, and every tool that changes the
// initial state after loading.
void follow_initial_state(Config& c);

// Resolves `path` relative to the folder of the config file `source` (absolute paths pass through).
[[nodiscard]] std::string resolve_relative(const std::string& source, const std::string& path);

}  // namespace bikesim::config

// Logs and messages print the choices by their config spelling.
template <>
struct fmt::formatter<bikesim::config::SpeedSource> : fmt::formatter<std::string_view> {
  auto format(bikesim::config::SpeedSource v, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(bikesim::config::name_of(v), ctx);
  }
};
template <>
struct fmt::formatter<bikesim::config::RigBackend> : fmt::formatter<std::string_view> {
  auto format(bikesim::config::RigBackend v, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(bikesim::config::name_of(v), ctx);
  }
};
