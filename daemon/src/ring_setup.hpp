#pragma once
// The daemon's side of the state ring's ownership (docs/design.md §13): creating the ring with the configured
// group, the set-up error when the path holds something that is not ours, and the warnings about the ring's
// directory and a missing group. Supervisor thread, before the RT loop exists.
#include <cstdint>

#include "bikesim/config/config.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"

namespace bikesim::daemon {

// Creates cfg.ipc.ring_path (logging a warning first if its directory is world-writable). Throws SetupError:
// kBadConfig when the path names a file that is not ours (fix ipc.ring_path), else kFailure.
[[nodiscard]] ipc::StateRingWriter create_state_ring(const config::Config& cfg, std::uint64_t period_ns);

// Once, after the ring and the socket exist: a warning naming the group and both files when cfg.ipc.group
// does not exist on this host (they keep the daemon's own group).
void warn_if_group_missing(const config::Config& cfg);

}  // namespace bikesim::daemon
