// Built when tools/bikesimctl/dds_commands.cpp does not exist: no DDS subcommands.
#include "dds_commands.hpp"

namespace bikesim::ctl {

void add_dds_commands(CLI::App& /*app*/, CtlContext& /*ctx*/) {}

}  // namespace bikesim::ctl
