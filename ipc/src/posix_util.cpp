#include "posix_util.hpp"

#include <grp.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "bikesim/ipc/clock.hpp"

namespace bikesim::ipc {

namespace {
std::uint64_t clock_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return std::uint64_t(ts.tv_sec) * 1'000'000'000ull + std::uint64_t(ts.tv_nsec);
}
}  // namespace

std::uint64_t monotonic_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }
std::uint64_t realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }

}  // namespace bikesim::ipc

namespace bikesim::ipc::detail {

std::string errno_message(const std::string& what, const std::string& path, int err) {
  return what + " " + path + ": " + std::strerror(err);
}

namespace {
struct ProcStat {
  char state = '?';               // field 3: R, S, D, Z (zombie), X (dead), ...
  std::uint64_t start_ticks = 0;  // field 22
};

std::optional<ProcStat> read_proc_stat(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  // The command name (field 2) is in parentheses and may contain spaces: parse after the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  ProcStat st;
  std::string field;
  // Fields 3..22; starttime is field 22, i.e. the 20th after ')'.
  for (int i = 3; i <= 22; ++i) {
    if (!(rest >> field)) return std::nullopt;
    if (i == 3) st.state = field.empty() ? '?' : field[0];
  }
  try {
    st.start_ticks = std::stoull(field);
  } catch (...) {
    return std::nullopt;
  }
  return st;
}
}  // namespace

std::optional<std::uint64_t> process_start_ticks(pid_t pid) {
  const auto st = read_proc_stat(pid);
  if (!st) return std::nullopt;
  return st->start_ticks;
}

bool process_alive(pid_t pid, std::uint64_t expected_start_ticks) {
  if (pid <= 0) return false;
  if (kill(pid, 0) != 0 && errno != EPERM) return false;
  const auto st = read_proc_stat(pid);
  if (!st) return true;  // no /proc: trust kill()
  // A zombie (killed, not yet reaped by its parent) still answers kill(pid, 0), but it maps nothing any more.
  if (st->state == 'Z' || st->state == 'X') return false;
  return expected_start_ticks == 0 || st->start_ticks == expected_start_ticks;
}

std::optional<gid_t> group_id(const std::string& name) {
  if (name.empty()) return std::nullopt;
  std::vector<char> buffer(16384);
  group grp{};
  group* found = nullptr;
  if (getgrnam_r(name.c_str(), &grp, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    return std::nullopt;
  }
  return found->gr_gid;
}

}  // namespace bikesim::ipc::detail
