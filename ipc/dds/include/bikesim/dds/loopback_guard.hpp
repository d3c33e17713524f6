#pragma once
// Network rule of the project: tests and benchmarks run DDS only in a network namespace with only `lo`.
// This guard checks the visible interfaces (getifaddrs) so a participant is refused when something else is
// up.
#include <string>
#include <vector>

struct ifaddrs;

namespace bikesim::dds {

// Names of the interfaces in `list` that are not loopback (IFF_LOOPBACK clear), once each, in list order.
[[nodiscard]] std::vector<std::string> non_loopback_interfaces(const ifaddrs* list);
// Same, for the interfaces visible to this process now. Throws std::runtime_error if getifaddrs fails.
[[nodiscard]] std::vector<std::string> visible_non_loopback_interfaces();

// Throws std::runtime_error naming the visible non-loopback interfaces, if any.
void ensure_loopback_only();

// True when the environment asks for the guard (BIKESIM_DDS_REQUIRE_LOOPBACK=1, set by
// tests/support/netns-run).
[[nodiscard]] bool loopback_guard_requested_by_environment();

}  // namespace bikesim::dds
