#include "bikesim/ipc/ring_owner.hpp"

#include <fmt/format.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <vector>

namespace bikesim::ipc {

namespace {

std::optional<uid_t> user_id(const char* name) {
  std::vector<char> buffer(16384);
  passwd pw{};
  passwd* found = nullptr;
  if (getpwnam_r(name, &pw, buffer.data(), buffer.size(), &found) != 0 || found == nullptr)
    return std::nullopt;
  return found->pw_uid;
}

std::string directory_of(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

}  // namespace

std::string describe_uid(uid_t uid) {
  std::vector<char> buffer(16384);
  passwd pw{};
  passwd* found = nullptr;
  if (getpwuid_r(uid, &pw, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    return fmt::format("uid {}", uid);
  }
  return fmt::format("uid {} ({})", uid, found->pw_name);
}

std::string untrusted_ring_owner(const std::string& path, uid_t owner) {
  if (owner == 0 || owner == geteuid()) return {};
  const auto daemon_user = user_id(kDaemonUser);
  if (daemon_user && owner == *daemon_user) return {};
  // A private directory (e.g. a developer's own run directory): only its owner can have put the file there.
  const std::string dir = directory_of(path);
  struct stat st {};
  const bool private_dir =
      lstat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode) && (st.st_mode & (S_IWGRP | S_IWOTH)) == 0;
  if (private_dir && st.st_uid == owner) return {};
  return fmt::format(
      "state ring {} is owned by {}, which is not the daemon's user (trusted owners: root, the user {}{}, "
      "the user "
      "of this reader{}): refusing to trust it; anyone who can write to {} may have put it there",
      path, describe_uid(owner), kDaemonUser, daemon_user ? "" : " (none on this host)",
      private_dir ? ", " + describe_uid(st.st_uid) + " who owns " + dir : "", dir);
}

std::string ring_directory_warning(const std::string& path) {
  const std::string dir = directory_of(path);
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || (st.st_mode & S_IWOTH) == 0) return {};
  const bool sticky = (st.st_mode & S_ISVTX) != 0;
  return fmt::format(
      "state ring {}: its directory {} is world-writable (mode {:04o}): any user can create a file at the "
      "ring's "
      "path before bikesimd does (readers then refuse it, and bikesimd cannot start){}; use the runtime "
      "directory "
      "/run/bikesim (docs/design.md §13, §16)",
      path, dir, st.st_mode & 07777,
      sticky ? " (the sticky bit only keeps others from removing the ring, not from taking its name)"
             : ", and remove or replace the ring while it runs");
}

}  // namespace bikesim::ipc
