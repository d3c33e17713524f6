#include "ring_setup.hpp"

#include <grp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <vector>

#include "bikesim/ipc/ring_owner.hpp"
#include "setup_error.hpp"

namespace bikesim::daemon {

namespace {

bool group_exists(const std::string& name) {
  std::vector<char> buffer(16384);
  group grp{};
  group* found = nullptr;
  return getgrnam_r(name.c_str(), &grp, buffer.data(), buffer.size(), &found) == 0 && found != nullptr;
}

// The path holds a file the writer refused to touch: a configuration to fix, not a failure a restart could
// heal (systemd's RestartPreventExitStatus=78 then stops retrying).
bool refused_foreign_file(ipc::ErrorCode code) {
  return code == ipc::ErrorCode::kBadMagic || code == ipc::ErrorCode::kUntrustedOwner ||
         code == ipc::ErrorCode::kIncompatibleVersion || code == ipc::ErrorCode::kInvalidArgument;
}

}  // namespace

ipc::StateRingWriter create_state_ring(const config::Config& cfg, std::uint64_t period_ns) {
  if (const std::string warning = ipc::ring_directory_warning(cfg.ipc.ring_path); !warning.empty()) {
    spdlog::warn("{}", warning);
  }
  ipc::RingWriterOptions options;
  options.slot_count = static_cast<std::size_t>(cfg.ipc.ring_slots);
  options.period_ns = period_ns;
  options.group = cfg.ipc.group;
  auto ring = ipc::StateRingWriter::create(cfg.ipc.ring_path, options);
  if (ring) return std::move(ring.value());
  if (refused_foreign_file(ring.error().code)) {
    throw SetupError(SetupError::Kind::kBadConfig,
                     fmt::format("bad configuration: {}: ipc.ring_path = \"{}\": {}", cfg.source,
                                 cfg.ipc.ring_path, ring.error().message));
  }
  throw SetupError(SetupError::Kind::kFailure, "state ring: " + ring.error().message);
}

void warn_if_group_missing(const config::Config& cfg) {
  if (cfg.ipc.group.empty() || group_exists(cfg.ipc.group)) return;
  spdlog::warn(
      "group {} does not exist on this host: the state ring {} and the control socket {} keep the daemon's "
      "group "
      "(gid {}), so members of {} cannot use them; create the group (systemd-sysusers, docs/design.md §16) "
      "or set "
      "ipc.group",
      cfg.ipc.group, cfg.ipc.ring_path, cfg.ipc.control_socket, getegid(), cfg.ipc.group);
}

}  // namespace bikesim::daemon
