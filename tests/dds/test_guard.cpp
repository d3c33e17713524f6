// The loopback guard: a DDS participant is refused when a non-loopback interface is visible.
// Runs in its own network namespace (netns-run), where a veth pair can be created without touching the host.
#include <doctest/doctest.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "bikesim/dds/loopback_guard.hpp"
#include "bikesim/dds/participant.hpp"

using namespace bikesim;

TEST_CASE("non_loopback_interfaces lists every non-loopback name once - in order") {
  char lo[] = "lo", eth[] = "eth0", wl[] = "wlan0";
  ifaddrs c{};
  c.ifa_name = wl;
  c.ifa_flags = IFF_UP;
  ifaddrs b2{};
  b2.ifa_name = eth;
  b2.ifa_flags = IFF_UP;
  b2.ifa_next = &c;
  ifaddrs b{};
  b.ifa_name = eth;
  b.ifa_flags = IFF_UP | IFF_BROADCAST;
  b.ifa_next = &b2;
  ifaddrs a{};
  a.ifa_name = lo;
  a.ifa_flags = IFF_UP | IFF_LOOPBACK;
  a.ifa_next = &b;
  const auto names = dds::non_loopback_interfaces(&a);
  REQUIRE(names.size() == 2);
  CHECK(names[0] == "eth0");
  CHECK(names[1] == "wlan0");
  CHECK(dds::non_loopback_interfaces(&c).size() == 1);
  a.ifa_next = nullptr;
  CHECK(dds::non_loopback_interfaces(&a).empty());
  CHECK(dds::non_loopback_interfaces(nullptr).empty());
}

TEST_CASE("inside netns-run only lo is visible and the environment asks for the guard") {
  CHECK(dds::loopback_guard_requested_by_environment());
  CHECK(dds::visible_non_loopback_interfaces().empty());
  CHECK_NOTHROW(dds::ensure_loopback_only());
}

TEST_CASE("a visible non-loopback interface makes the guard refuse to create a participant") {
  // A veth pair inside this test's private namespace: both ends stay in it, nothing can leave.
  if (std::system("ip link add bksv0 type veth peer name bksv1 2>/dev/null") != 0) {
    MESSAGE("cannot create a veth pair here (no privileges or no veth); only the list-based check ran");
    return;
  }
  const auto names = dds::visible_non_loopback_interfaces();
  CHECK(names.size() == 2);
  try {
    dds::ensure_loopback_only();
    FAIL("ensure_loopback_only accepted a non-loopback interface");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("bksv0") != std::string::npos);
  }
  dds::ParticipantOptions options;
  options.domain_id = 100;
  CHECK_THROWS_WITH_AS(dds::Participant{options}, doctest::Contains("non-loopback"), std::runtime_error);
  CHECK(std::system("ip link del bksv0") == 0);
  CHECK(dds::visible_non_loopback_interfaces().empty());
}
