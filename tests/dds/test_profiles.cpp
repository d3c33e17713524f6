// The shipped XML profiles: the local one is confined to this host, the lab one parses (no participant is
// ever created from it), bad files and names are reported by name.
#include <doctest/doctest.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <string>

#include "bikesim/dds/participant.hpp"

namespace fdds = eprosima::fastdds::dds;

namespace {
const std::string kLocal = std::string(BIKESIM_SOURCE_DIR) + "/config/dds-local.xml";
const std::string kLab = std::string(BIKESIM_SOURCE_DIR) + "/config/dds-lab.xml";

eprosima::fastrtps::rtps::Locator_t ipv4_locator(const std::string& address) {
  eprosima::fastrtps::rtps::Locator_t locator;
  REQUIRE(eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address));
  return locator;
}

// check_confined_to_host refuses `qos` with a message that contains `text`.
void refused_naming(const fdds::DomainParticipantQos& qos, const char* text) {
  CHECK_THROWS_WITH_AS(bikesim::dds::check_confined_to_host(qos, "x"), doctest::Contains(text),
                       std::runtime_error);
}
}  // namespace

TEST_CASE(
    "bikesim_local: one UDPv4 transport white-listed to 127.0.0.1 - unicast discovery - intra-process off") {
  const auto qos = bikesim::dds::load_participant_qos(kLocal, "bikesim_local");
  CHECK_FALSE(qos.transport().use_builtin_transports);
  REQUIRE(qos.transport().user_transports.size() == 1);
  const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
      qos.transport().user_transports[0].get());
  REQUIRE(udp != nullptr);
  REQUIRE(udp->interfaceWhiteList.size() == 1);
  CHECK(udp->interfaceWhiteList[0] == "127.0.0.1");
  CHECK(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  CHECK(qos.wire_protocol().builtin.initialPeersList.size() == 1);
  CHECK_NOTHROW(bikesim::dds::check_confined_to_host(qos, "bikesim_local"));
  CHECK(eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings().intraprocess_delivery ==
        eprosima::fastrtps::INTRAPROCESS_OFF);
}

TEST_CASE("bikesim_local_shm: shared memory only") {
  const auto qos = bikesim::dds::load_participant_qos(kLocal, "bikesim_local_shm");
  CHECK_FALSE(qos.transport().use_builtin_transports);
  REQUIRE(qos.transport().user_transports.size() == 1);
  CHECK(dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
            qos.transport().user_transports[0].get()) != nullptr);
  CHECK_NOTHROW(bikesim::dds::check_confined_to_host(qos, "bikesim_local_shm"));
}

TEST_CASE("a participant created without naming a profile gets the confined default profile") {
  (void)bikesim::dds::load_participant_qos(kLocal,
                                           "bikesim_local");  // loads the file (is_default_profile="true")
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* p = factory->create_participant(101, fdds::PARTICIPANT_QOS_DEFAULT);
  REQUIRE(p != nullptr);
  const auto qos = p->get_qos();
  CHECK_FALSE(qos.transport().use_builtin_transports);
  CHECK_NOTHROW(bikesim::dds::check_confined_to_host(qos, "default"));
  factory->delete_participant(p);
}

TEST_CASE("the lab profile parses - and the host-local check rejects it (it names a lab interface)") {
  // Parse only: no participant is ever created from dds-lab.xml here.
  const auto qos = bikesim::dds::load_participant_qos(kLab, "bikesim_lab");
  CHECK_FALSE(qos.transport().use_builtin_transports);
  REQUIRE(qos.transport().user_transports.size() == 1);
  CHECK_THROWS_WITH_AS(bikesim::dds::check_confined_to_host(qos, "bikesim_lab"),
                       doctest::Contains("192.168.50.10"), std::runtime_error);
}

TEST_CASE("profiles that could leave the host are refused by name") {
  fdds::DomainParticipantQos builtin;  // Fast DDS defaults: built-in UDP on every interface + multicast
  refused_naming(builtin, "useBuiltinTransports");
  auto qos = bikesim::dds::load_participant_qos(kLocal, "bikesim_local");
  auto two = qos;
  two.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  refused_naming(two, "exactly one");
  auto multicast = qos;
  multicast.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(ipv4_locator("239.255.0.1"));
  refused_naming(multicast, "multicast");
  auto peer = qos;
  peer.wire_protocol().builtin.initialPeersList.push_back(ipv4_locator("10.0.0.7"));
  refused_naming(peer, "10.0.0.7");
}

TEST_CASE("bad profile inputs are reported with the file or profile name") {
  CHECK_THROWS_WITH_AS((void)bikesim::dds::load_participant_qos("/nonexistent/dds.xml", "bikesim_local"),
                       doctest::Contains("/nonexistent/dds.xml"), std::runtime_error);
  CHECK_THROWS_WITH_AS((void)bikesim::dds::load_participant_qos(kLocal, "no_such_profile"),
                       doctest::Contains("no_such_profile"), std::runtime_error);
  const std::string broken = std::string(BIKESIM_BINARY_DIR) + "/test_dds_profiles_broken.xml";
  std::ofstream(broken) << "<dds><profiles><participant profile_name=\"x\"><rtps>";
  CHECK_THROWS_WITH_AS((void)bikesim::dds::load_participant_qos(broken, "x"),
                       doctest::Contains("not a valid"), std::runtime_error);
  std::remove(broken.c_str());
}

TEST_CASE("participant_profile_of: the default participant profile of each shipped file") {
  CHECK(bikesim::dds::participant_profile_of(kLocal) == "bikesim_local");
  CHECK(bikesim::dds::participant_profile_of(kLab) == "bikesim_lab");
  CHECK_THROWS_WITH_AS((void)bikesim::dds::participant_profile_of("/nonexistent.xml"),
                       doctest::Contains("/nonexistent.xml"), std::runtime_error);
}
