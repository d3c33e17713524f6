#include "bikesim/config/rig_id.hpp"

#include <unistd.h>

#include <array>

namespace bikesim::config {

std::string rig_id_problem(std::string_view id) {
  if (id.empty()) return "must not be empty";
  if (id.size() > kRigIdMaxLength) {
    return "must be at most " + std::to_string(kRigIdMaxLength) + " bytes, got " + std::to_string(id.size());
  }
  for (std::size_t i = 0; i < id.size(); ++i) {
    const auto c = static_cast<unsigned char>(id[i]);
    if (c < 0x21 || c > 0x7e) {
      return "must be printable ASCII without spaces (0x21..0x7e); byte " + std::to_string(i) + " is " +
             std::to_string(static_cast<int>(c));
    }
  }
  return {};
}

std::string host_rig_id() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "rig";
  std::string id(name.data());
  if (id.size() > kRigIdMaxLength) id.resize(kRigIdMaxLength);
  return rig_id_problem(id).empty() ? id : "rig";
}

}  // namespace bikesim::config
