#pragma once
// bikesimctl's commands, one file per group, and helpers they share. Their options and subcommands are
// registered in command_line.cpp, the only file of bikesimctl that includes CLI11 (its headers cost the
// compiler far more than any command): a command here takes its options as a plain struct or values.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "ctl_context.hpp"

namespace bikesim::ctl {

// command_line.cpp: parses the command line and runs the chosen command; returns the exit code.
int run(int argc, char** argv);

// status_commands.cpp: status, watch, stats.
int run_status(CtlContext& ctx);
int run_watch(CtlContext& ctx, double rate_hz, long count);
int run_stats(CtlContext& ctx, bool all_bins);

// record_command.cpp: record.
struct RecordOptions {
  std::string file;
  double duration_s = 0.0;   // 0: until Ctrl-C or the daemon stops
  double wait_s = 0.0;       // wait this long for the daemon to appear
  bool from_oldest = false;  // start with the oldest sample still in the ring instead of the next one
  bool force = false;        // replace an existing file
};
int run_record(CtlContext& ctx, const RecordOptions& opt);

// trial_command.cpp: trial run.
struct TrialOptions {
  std::string protocol;
  std::string subject;
  std::string out;
  bool force = false;
  std::optional<std::uint64_t> seed;  // overrides [protocol].seed
};
int run_trial(CtlContext& ctx, const TrialOptions& opt);

// control_commands.cpp: set-speed, reset, pause, resume, clear-fault, shutdown, perturb. Each sends one
// request on the control socket with a deadline, then (unless ack.no_wait) waits for the loop's decision.
struct AckOptions {
  bool no_wait = false;
  double ack_timeout_s = 2.0;
  std::optional<std::uint64_t> at_cycle;
};
struct PerturbOptions {
  bool roll = false, steer = false;
  double amplitude_Nm = 0.0, duration_s = 0.0;
  std::string shape = "rectangular";
};
int run_set_speed(CtlContext& ctx, const AckOptions& ack, double speed_mps);
int run_reset(CtlContext& ctx, const AckOptions& ack, const std::vector<double>& x0_deg);
// A command without arguments: "pause", "resume", "clear_fault", "shutdown".
int run_plain_command(CtlContext& ctx, const AckOptions& ack, const std::string& cmd);
int run_perturb(CtlContext& ctx, const AckOptions& ack, const PerturbOptions& opt);

// calibrate_command.cpp: calibrate torque-zero, calibrate torque-sign.
struct CalibrateOptions {
  std::string config = "/etc/bikesim/rig.toml";
  double duration_s = 5.0;
  bool write = false;
  double max_steer_motion_deg = 0.5;  // torque-zero: the bars must stay within this
};
int run_calibration(CtlContext& ctx, const CalibrateOptions& opt, bool sign);

// Attaches to the ring; on failure prints a message for a human (to stderr) and sets ctx.exit_code.
std::optional<ipc::StateRingReader> attach_or_explain(CtlContext& ctx, const ipc::RingReaderOptions& options);
ipc::RingReaderOptions default_reader_options(const CtlContext& ctx);

// Set by SIGINT/SIGTERM (watch, record).
extern std::atomic<bool> g_interrupted;
void install_interrupt_handler();

}  // namespace bikesim::ctl
