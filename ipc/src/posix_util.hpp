#pragma once
// Small POSIX helpers shared by the ring and the control socket (private to ipc).
#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>

namespace bikesim::ipc::detail {

// "<what> PATH: strerror(errno)".
[[nodiscard]] std::string errno_message(const std::string& what, const std::string& path, int err);
// starttime (field 22 of /proc/<pid>/stat, clock ticks since boot); nullopt if the process does not exist or
// /proc is not available.
[[nodiscard]] std::optional<std::uint64_t> process_start_ticks(pid_t pid);
// True if a process with this pid exists (kill(pid, 0) succeeds or fails with EPERM), is not a zombie and,
// when both are known, has the same start time (guards against pid reuse).
[[nodiscard]] bool process_alive(pid_t pid, std::uint64_t expected_start_ticks);
// gid of the named group, nullopt if it does not exist (or the name is empty).
[[nodiscard]] std::optional<gid_t> group_id(const std::string& name);

}  // namespace bikesim::ipc::detail
