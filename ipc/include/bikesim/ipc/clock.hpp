#pragma once
// The host clocks in nanoseconds, as the ring and the control socket use them: CLOCK_MONOTONIC is the clock
// of the ring's heartbeat_ns and of a command's deadline_ns, CLOCK_REALTIME that of wall-clock stamps.
#include <cstdint>

namespace bikesim::ipc {

[[nodiscard]] std::uint64_t monotonic_ns() noexcept;
[[nodiscard]] std::uint64_t realtime_ns() noexcept;

}  // namespace bikesim::ipc
