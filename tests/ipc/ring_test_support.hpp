#pragma once
// Helpers shared by the ipc tests and the ring_test_peer program: unique shm names, self-checking records,
// child processes.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bikesim/core/cycle_record.hpp"

namespace bikesim::ipc::test {

using Words = std::array<std::uint64_t, core::kCycleRecordWords>;
inline constexpr std::size_t kCycleWord = offsetof(core::CycleRecord, cycle) / 8;
inline constexpr std::size_t kStampWord = offsetof(core::CycleRecord, stamp_ns) / 8;

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Checksum over every word except stamp_ns (which carries it).
inline std::uint64_t record_checksum(const Words& w) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i == kStampWord) continue;
    h = splitmix64(h ^ w[i]);
  }
  return h;
}

// Sample k: cycle = k, other words pseudo-random from k, stamp_ns = checksum.
inline core::CycleRecord make_checked_record(std::uint64_t k) {
  Words w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = splitmix64(k * 64 + i);
  w[kCycleWord] = k;
  w[kStampWord] = record_checksum(w);
  return std::bit_cast<core::CycleRecord>(w);
}

inline bool record_is_intact(const core::CycleRecord& r) {
  const auto w = std::bit_cast<Words>(r);
  return w[kStampWord] == record_checksum(w);
}

inline std::string unique_shm_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/dev/shm/bikesim-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

inline std::string unique_socket_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/tmp/bikesim-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".sock";
}

// A child process with its stdout (and stderr) on a pipe.
struct Child {
  pid_t pid = -1;
  int out_fd = -1;
  std::string output;

  // Reads what is available without blocking; returns true if EOF was reached.
  bool pump() {
    if (out_fd < 0) return true;
    char buf[4096];
    for (;;) {
      const ssize_t n = read(out_fd, buf, sizeof(buf));
      if (n > 0) {
        output.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) {
        close(out_fd);
        out_fd = -1;
        return true;
      }
      return false;  // EAGAIN
    }
  }
  // Waits until `text` appears in the output (or timeout).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const bool eof = pump();
      if (output.find(text) != std::string::npos) return true;
      if (eof) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  // Waits for exit (killing with SIGKILL after the timeout); returns the wait status.
  int wait(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    for (;;) {
      pump();
      const pid_t r = waitpid(pid, &status, WNOHANG);
      if (r == pid) break;
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    while (!pump()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    pid = -1;
    return status;
  }
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
    }
    if (out_fd >= 0) close(out_fd);
  }
};

inline std::unique_ptr<Child> spawn(const std::vector<std::string>& argv,
                                    const std::vector<std::string>& extra_env = {}) {
  // Everything is prepared before fork(): the parent may have threads, the child only calls async-signal-safe
  // functions.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings(extra_env);  // first, so they win over inherited values (getenv: first match)
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  std::vector<char*> env;
  for (auto& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return nullptr;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    execve(args[0], args.data(), env.data());
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  auto c = std::make_unique<Child>();
  c->pid = pid;
  c->out_fd = fds[0];
  return c;
}

inline int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace bikesim::ipc::test
