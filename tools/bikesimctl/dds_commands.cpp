// bikesimctl's DDS subcommands (issue 6, docs/design.md §9), on bikesim_dds:
//   pose [--rig ID] [--count N] [--json] [--summary] [--max-age-ms A] [--timeout-s T]   subscribe to
//   bikesim/pose dds-status [--rig ID] [--count N] [--json] [--timeout-s T]      read bikesim/status (works
//   on remote hosts) status --dds                                                           the ring status,
//   then bikesim/status
// All use the host-local profile (config/dds-local.xml) unless --dds-profile-file/--dds-profile say
// otherwise.
#include "dds_commands.hpp"

#include <iostream>

#include "commands.hpp"

namespace bikesim::ctl {
namespace {

// How the read ended, or its set-up error -> bikesimctl exit code.
template <typename Run>
int exit_code_of(Run&& run) {
  try {
    switch (run()) {
      case StreamEnd::kDone: return kExitOk;
      case StreamEnd::kTimedOut:
        return kExitNotRunning;  // nobody publishes: no daemon (or another domain/profile)
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
  }
  return kExitError;
}

// A stream command's run: the global --json, Ctrl-C ends the stream, its end as exit code.
template <typename Options>
int run_stream(const CtlContext& ctx, Options options,
               StreamEnd (*run)(const Options&, std::ostream&, std::ostream&, const std::atomic<bool>*)) {
  options.json = ctx.json;
  install_interrupt_handler();
  return exit_code_of([&options, run] { return run(options, std::cout, std::cerr, &g_interrupted); });
}

}  // namespace

int run_pose(const CtlContext& ctx, const PoseCommandOptions& options) {
  return run_stream(ctx, options, run_pose_command);
}

int run_dds_status(const CtlContext& ctx, const StatusCommandOptions& options) {
  return run_stream(ctx, options, run_status_command);
}

int run_ring_dds_status(const CtlContext& ctx, const StatusCommandOptions& status) {
  auto options = status;
  options.json = ctx.json;
  options.count = 1;
  return exit_code_of(
      [&options] { return run_status_command(options, std::cout, std::cerr, &g_interrupted); });
}

}  // namespace bikesim::ctl
