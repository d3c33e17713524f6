#include "bikesim/dds/loopback_guard.hpp"

#include <ifaddrs.h>
#include <net/if.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace bikesim::dds {

std::vector<std::string> non_loopback_interfaces(const ifaddrs* list) {
  std::vector<std::string> names;
  for (const ifaddrs* it = list; it != nullptr; it = it->ifa_next) {
    if (it->ifa_name == nullptr || (it->ifa_flags & IFF_LOOPBACK) != 0U) continue;
    std::string name(it->ifa_name);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
  }
  return names;
}

std::vector<std::string> visible_non_loopback_interfaces() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) {
    throw std::runtime_error(std::string("loopback guard: getifaddrs failed: ") + std::strerror(errno));
  }
  auto names = non_loopback_interfaces(list);
  freeifaddrs(list);
  return names;
}

void ensure_loopback_only() {
  const auto names = visible_non_loopback_interfaces();
  if (names.empty()) return;
  std::string joined;
  for (const auto& n : names) joined += (joined.empty() ? "" : ", ") + n;
  throw std::runtime_error(
      "refusing to create a DDS participant: non-loopback network interface(s) visible (" + joined +
      "); run inside tests/support/netns-run (a network namespace with only lo)");
}

bool loopback_guard_requested_by_environment() {
  const char* v = std::getenv("BIKESIM_DDS_REQUIRE_LOOPBACK");
  return v != nullptr && std::string_view(v) == "1";
}

}  // namespace bikesim::dds
