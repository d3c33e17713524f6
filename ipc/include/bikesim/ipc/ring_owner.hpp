#pragma once
// Who may own a state ring file (docs/design.md §13, "Ownership"). Anyone who can write to the ring's
// directory can put a file at its path before bikesimd does; readers trust a ring only when its owner is the
// daemon's user, and bikesimd never removes a file that is not its own. Not RT (passwd lookups, stat()).
#include <sys/types.h>

#include <string>

namespace bikesim::ipc {

// The system user the installed service runs as (systemd/bikesimd.service.in, User=).
inline constexpr const char* kDaemonUser = "bikesim";

// Empty when `owner` may own the ring at `path`; else why not (names the path, the owner and the rule).
// Trusted: root; the caller's own effective uid; the user `bikesim` if it exists; the owner of the ring's
// directory when that directory (not a symbolic link) is writable by its owner only.
[[nodiscard]] std::string untrusted_ring_owner(const std::string& path, uid_t owner);

// Empty when nobody but its owner (and group) can create files in the ring's directory; else a warning naming
// the directory, its mode and what that allows (the sticky bit stops others removing the ring, not squatting
// its name).
[[nodiscard]] std::string ring_directory_warning(const std::string& path);

// "uid N (name)", or "uid N" when the uid has no passwd entry.
[[nodiscard]] std::string describe_uid(uid_t uid);

}  // namespace bikesim::ipc
