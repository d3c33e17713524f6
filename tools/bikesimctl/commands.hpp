#pragma once
// Registration of bikesimctl's subcommand groups (one file each) and helpers they share.
#include <CLI/CLI.hpp>
#include <atomic>
#include <optional>
#include <string>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "ctl_context.hpp"

namespace bikesim::ctl {

void add_status_commands(CLI::App& app, CtlContext& ctx);     // status, watch, stats
void add_record_command(CLI::App& app, CtlContext& ctx);      // record
void add_trial_command(CLI::App& app, CtlContext& ctx);       // trial run
void add_control_commands(CLI::App& app, CtlContext& ctx);    // set-speed, reset, pause, resume, perturb, ...
void add_calibrate_commands(CLI::App& app, CtlContext& ctx);  // calibrate torque-zero, calibrate torque-sign

// Attaches to the ring; on failure prints a message for a human (to stderr) and sets ctx.exit_code.
std::optional<ipc::StateRingReader> attach_or_explain(CtlContext& ctx, const ipc::RingReaderOptions& options);
ipc::RingReaderOptions default_reader_options(const CtlContext& ctx);

// Set by SIGINT/SIGTERM (watch, record).
extern std::atomic<bool> g_interrupted;
void install_interrupt_handler();

}  // namespace bikesim::ctl
