#include "bikesim/platform/version.hpp"

#include <fmt/format.h>

namespace bikesim::platform {

std::string version_text(const std::string& program) {
  const BuildInfo& b = build_info();
  // First line: "<program> <version>" only, the form help2man(1) and packaging tools read.
  return fmt::format("{} {}\ngit {}{}\nbuild type {}\nFast DDS {}, Eigen {}", program, b.version,
                     b.git_commit, b.git_dirty ? " (dirty: built with uncommitted changes)" : "",
                     b.build_type, b.fastdds_version, b.eigen_version);
}

}  // namespace bikesim::platform
