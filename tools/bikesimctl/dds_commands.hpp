#pragma once
// Extension point for the DDS subcommands (`pose`, `status --dds`), implemented in dds_commands.cpp by the
// DDS layer. CMake compiles dds_commands.cpp when it exists, otherwise dds_commands_none.cpp (registers
// nothing). Called by main() after every other subcommand is registered, so app.get_subcommand("status") is
// available.
#include <CLI/CLI.hpp>

#include "ctl_context.hpp"

namespace bikesim::ctl {

void add_dds_commands(CLI::App& app, CtlContext& ctx);

}  // namespace bikesim::ctl
