#pragma once
// What `--version` prints for every bikesim executable: version, git commit (and whether the tree was dirty
// when it was built), build type, and the versions of the libraries that shape its behaviour (Fast DDS,
// Eigen).
#include <string>

namespace bikesim::platform {

struct BuildInfo {
  const char* version;     // project version, e.g. "0.1.0"
  const char* git_commit;  // short hash, or "unknown" outside a git checkout
  bool git_dirty;          // uncommitted changes in the tree at build time
  const char* build_type;  // CMAKE_BUILD_TYPE
  const char* fastdds_version;
  const char* eigen_version;
};

const BuildInfo& build_info();

// "bikesimd 0.1.0\ngit 2c84821 (dirty: built with uncommitted changes)\nbuild type Release\nFast DDS 2.9.1,
// Eigen 3.4.0"
std::string version_text(const std::string& program);

}  // namespace bikesim::platform
