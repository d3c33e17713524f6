#pragma once
// bikesimctl's DDS subcommands (`pose`, `dds-status`, `status --dds`), in dds_commands.cpp on bikesim_dds;
// their options are registered in command_line.cpp.
#include "ctl_context.hpp"
#include "dds_output.hpp"

namespace bikesim::ctl {

// pose, dds-status: with the global --json, until the count or Ctrl-C; the exit code of the stream's end
// (0, 3 when nothing arrived in time, 1 on a set-up error).
int run_pose(const CtlContext& ctx, const PoseCommandOptions& options);
int run_dds_status(const CtlContext& ctx, const StatusCommandOptions& options);
// status --dds: one status from bikesim/status, after the ring status.
int run_ring_dds_status(const CtlContext& ctx, const StatusCommandOptions& status);

}  // namespace bikesim::ctl
