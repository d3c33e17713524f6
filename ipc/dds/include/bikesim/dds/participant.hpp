#pragma once
// One Fast DDS DomainParticipant created from a bikesim XML profile (config/dds-local.xml by default).
#include <cstdint>
#include <memory>
#include <string>

#include "bikesim/dds/types.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace bikesim::dds {

struct ParticipantOptions {
  std::uint32_t domain_id = kDefaultDomainId;  // the profile's <domainId> is ignored
  std::string profile_file;                    // empty: default_profile_file()
  std::string profile_name =
      "bikesim_local";  // "bikesim_local" (UDPv4 127.0.0.1), "bikesim_local_shm", "bikesim_lab"
  // Refuse a profile that could send off this host: built-in transports, more than one transport, UDP not
  // white-listed to 127.x, multicast discovery, non-loopback peers. True for everything but the lab profile.
  bool confine_to_host = true;
  // Refuse when a non-loopback interface is visible (ensure_loopback_only); also forced on by
  // BIKESIM_DDS_REQUIRE_LOOPBACK=1 (tests/support/netns-run sets it).
  bool require_loopback_only = false;
};

// $BIKESIM_DDS_PROFILES_FILE if set, else <sysconfdir>/bikesim/dds-local.xml if it exists, else the source
// tree's config/dds-local.xml.
[[nodiscard]] std::string default_profile_file();

// The participant profile a profile file offers: the one marked is_default_profile="true", else the first
// <participant profile_name=...>. Throws std::runtime_error naming the file if it has none or cannot be read.
// (For the daemon's [dds] profile_file: dds-local.xml -> "bikesim_local", dds-lab.xml -> "bikesim_lab".)
[[nodiscard]] std::string participant_profile_of(const std::string& profile_file);

// Throws std::runtime_error naming the profile and the offending setting if `qos` could reach another host.
void check_confined_to_host(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                            const std::string& profile_name);

// Loads `file` (once per process) and returns the participant QoS of `profile_name`; forces intra-process
// delivery off. Throws std::runtime_error naming the file/profile. Creates no participant (safe for the lab
// file).
[[nodiscard]] eprosima::fastdds::dds::DomainParticipantQos load_participant_qos(
    const std::string& file, const std::string& profile_name);

// RAII participant with the bikesim types registered ("bikesim::Pose", "bikesim::Status").
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);  // throws std::runtime_error
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant& get() const { return *participant_; }
  [[nodiscard]] const ParticipantOptions& options() const { return options_; }

 private:
  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace bikesim::dds
