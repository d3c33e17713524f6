#include "bikesim/dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string_view>

#include "bikesim/dds/loopback_guard.hpp"

namespace bikesim::dds {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

namespace {

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

std::string canonical(const std::string& path) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : c.string();
}

bool is_loopback_v4(const std::string& address) { return address.rfind("127.", 0) == 0; }

void require_loopback_locators(const LocatorList_t& list, const std::string& profile, const char* what) {
  for (const Locator_t& l : list) {
    if (IPLocator::isMulticast(l) || !IPLocator::isLocal(l)) {
      throw std::runtime_error("DDS profile '" + profile + "': " + what + " contains " +
                               IPLocator::toIPv4string(l) +
                               "; only 127.0.0.1 is allowed for a host-local profile");
    }
  }
}

}  // namespace

std::string default_profile_file() {
  if (const char* env = std::getenv("BIKESIM_DDS_PROFILES_FILE"); env != nullptr && *env != '\0') return env;
  if (file_exists(BIKESIM_DDS_INSTALLED_PROFILES)) return BIKESIM_DDS_INSTALLED_PROFILES;
  return BIKESIM_DDS_SOURCE_PROFILES;
}

std::string participant_profile_of(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("DDS profile file '" + file + "' cannot be read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Comments may mention profiles: drop them first.
  std::string xml;
  for (std::size_t pos = 0; pos < text.size();) {
    const auto open = text.find("<!--", pos);
    xml.append(text, pos, open == std::string::npos ? std::string::npos : open - pos);
    if (open == std::string::npos) break;
    const auto close = text.find("-->", open + 4);
    pos = close == std::string::npos ? text.size() : close + 3;
  }
  // <participant ...attributes...>: plain string scanning (std::regex trips GCC 12's -Wmaybe-uninitialized).
  auto attribute = [](const std::string& attributes, const std::string& key) -> std::string {
    const auto at = attributes.find(key + "=\"");
    if (at == std::string::npos) return {};
    const auto begin = at + key.size() + 2;
    const auto close = attributes.find('"', begin);
    return close == std::string::npos ? std::string() : attributes.substr(begin, close - begin);
  };
  std::string first;
  for (auto pos = xml.find("<participant"); pos != std::string::npos;
       pos = xml.find("<participant", pos + 1)) {
    const auto after = pos + std::string_view("<participant").size();
    if (after >= xml.size() || (xml[after] != ' ' && xml[after] != '\t' && xml[after] != '\n')) continue;
    const auto close = xml.find('>', after);
    if (close == std::string::npos) break;
    const std::string attributes = xml.substr(after, close - after);
    const std::string name = attribute(attributes, "profile_name");
    if (name.empty()) continue;
    if (attribute(attributes, "is_default_profile") == "true") return name;
    if (first.empty()) first = name;
  }
  if (first.empty())
    throw std::runtime_error("DDS profile file '" + file + "' has no <participant profile_name=...>");
  return first;
}

void check_confined_to_host(const fdds::DomainParticipantQos& qos, const std::string& profile) {
  const auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    throw std::runtime_error(
        "DDS profile '" + profile +
        "': useBuiltinTransports must be false (the built-in UDP transport binds every interface)");
  }
  if (transport.user_transports.size() != 1) {
    throw std::runtime_error("DDS profile '" + profile + "': exactly one user transport is allowed, found " +
                             std::to_string(transport.user_transports.size()));
  }
  const auto* descriptor = transport.user_transports.front().get();
  if (const auto* udp = dynamic_cast<const rtps::UDPv4TransportDescriptor*>(descriptor)) {
    if (udp->interfaceWhiteList.empty()) {
      throw std::runtime_error("DDS profile '" + profile +
                               "': the UDPv4 transport needs interfaceWhiteList 127.0.0.1");
    }
    for (const auto& address : udp->interfaceWhiteList) {
      if (!is_loopback_v4(address)) {
        throw std::runtime_error("DDS profile '" + profile + "': interfaceWhiteList contains " + address +
                                 "; only 127.0.0.1 is allowed for a host-local profile");
      }
    }
    const auto& builtin = qos.wire_protocol().builtin;
    if (!builtin.metatrafficMulticastLocatorList.empty()) {
      throw std::runtime_error("DDS profile '" + profile +
                               "': multicast discovery is not allowed (unicast only)");
    }
    if (builtin.metatrafficUnicastLocatorList.empty()) {
      throw std::runtime_error(
          "DDS profile '" + profile +
          "': metatrafficUnicastLocatorList 127.0.0.1 is required (else discovery multicasts)");
    }
    require_loopback_locators(builtin.metatrafficUnicastLocatorList, profile,
                              "metatrafficUnicastLocatorList");
    require_loopback_locators(builtin.initialPeersList, profile, "initialPeersList");
    require_loopback_locators(qos.wire_protocol().default_unicast_locator_list, profile,
                              "defaultUnicastLocatorList");
    require_loopback_locators(qos.wire_protocol().default_multicast_locator_list, profile,
                              "defaultMulticastLocatorList");
  } else if (dynamic_cast<const rtps::SharedMemTransportDescriptor*>(descriptor) == nullptr) {
    throw std::runtime_error("DDS profile '" + profile +
                             "': only a UDPv4 (127.0.0.1) or SHM transport is allowed");
  }
}

fdds::DomainParticipantQos load_participant_qos(const std::string& file, const std::string& profile_name) {
  // Fast DDS parses a file name once per process; serialize the first load.
  static std::mutex mutex;
  static std::set<std::string> loaded;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  {
    std::lock_guard lock(mutex);
    if (loaded.empty()) {
      // The factory loads $FASTRTPS_DEFAULT_PROFILES_FILE by itself; loading it again would clash on every
      // name.
      (void)factory->load_profiles();
      if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env != nullptr && *env != '\0') {
        loaded.insert(canonical(env));
      }
    }
    if (loaded.count(canonical(file)) == 0) {
      if (!file_exists(file)) throw std::runtime_error("DDS profile file '" + file + "' cannot be read");
      if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("DDS profile file '" + file + "' is not a valid Fast DDS XML profile file");
      }
      loaded.insert(canonical(file));
    }
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_name, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profile '" + profile_name + "' not found in '" + file +
                             "' (shipped: bikesim_local, bikesim_local_shm in dds-local.xml; bikesim_lab, "
                             "bikesim_lab_vis in dds-lab.xml)");
  }
  // Intra-process delivery would run an in-process reader's listener inside the publisher's write().
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  return qos;
}

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options_.require_loopback_only || loopback_guard_requested_by_environment()) ensure_loopback_only();
  if (options_.profile_file.empty()) options_.profile_file = default_profile_file();
  auto qos = load_participant_qos(options_.profile_file, options_.profile_name);
  if (options_.confine_to_host) check_confined_to_host(qos, options_.profile_name);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(options_.domain_id, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("DDS participant (domain " + std::to_string(options_.domain_id) + ", profile '" +
                             options_.profile_name + "') could not be created");
  }
  fdds::TypeSupport pose_type(new PosePubSubType());
  fdds::TypeSupport status_type(new StatusPubSubType());
  if (pose_type.register_type(participant_) != ReturnCode_t::RETCODE_OK ||
      status_type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    factory->delete_participant(participant_);
    throw std::runtime_error("DDS types bikesim::Pose / bikesim::Status could not be registered");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace bikesim::dds
