#pragma once
// The rig id: the DDS key of bikesim/pose and bikesim/status (config key dds.rig_id), so that several
// bikesimd on one DDS domain are told apart by every subscriber (bikesimctl pose --rig, bikesim-bridge, the
// viewer).
#include <cstddef>
#include <string>
#include <string_view>

namespace bikesim::config {

// The IDL bound of Pose.rig_id / Status.rig_id (string<64>).
inline constexpr std::size_t kRigIdMaxLength = 64;

// "" when `id` is a valid rig id: 1..64 bytes of printable ASCII (0x21..0x7e; no spaces, no control
// characters), else why it is not (for an error message that names the input).
[[nodiscard]] std::string rig_id_problem(std::string_view id);

// The default rig id: this host's name (gethostname), cut to 64 bytes; "rig" if it has none or it is not
// valid.
[[nodiscard]] std::string host_rig_id();

}  // namespace bikesim::config
