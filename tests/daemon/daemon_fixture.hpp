#pragma once
// A bikesimd process on the virtual rig with its own ring, socket and log, for integration tests.
#include <sys/socket.h>
#include <sys/un.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "contains.hpp"

namespace bikesim::test {

struct DaemonFiles {
  std::string name = unique_name("bikesim-test");
  std::string dir = "/tmp/" + name;
  std::string config = dir + "/daemon.toml";
  std::string ring = "/dev/shm/" + name;
  std::string socket = dir + "/control.sock";
  std::string log = dir + "/daemon.log";

  // `extra` is appended to the TOML (e.g. "[run]\nspeed_mps = 3.0\n"); sections must not repeat [ipc] or
  // [dds]. `ipc_extra` is added to [ipc] (e.g. "control_idle_timeout_s = 60\n").
  explicit DaemonFiles(const std::string& extra = "", const std::string& ipc_extra = "") {
    std::filesystem::create_directories(dir);
    std::ofstream f(config);
    f << "[loop]\nrequire_rt = false\n"
      << "[ipc]\nring_path = \"" << ring << "\"\ncontrol_socket = \"" << socket << "\"\n"
      << ipc_extra << "[dds]\nenabled = false\n"
      << extra;
  }
  ~DaemonFiles() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::remove(ring, ec);
  }
};

inline std::string bikesimd_path() { return std::string(BIKESIM_BINARY_DIR) + "/daemon/bikesimd"; }
inline std::string bikesimctl_path() {
  return std::string(BIKESIM_BINARY_DIR) + "/tools/bikesimctl/bikesimctl";
}

// Waits until `path` exists (the daemon created its ring / socket).
inline bool wait_for_path(const std::string& path, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// A datagram socket that plays systemd's NOTIFY_SOCKET.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
    timeval tv{0, 20000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~NotifySocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  struct Message {
    std::chrono::steady_clock::time_point at;
    std::string text;
  };
  // Collects messages for `duration`.
  std::vector<Message> collect(std::chrono::milliseconds duration) {
    std::vector<Message> out;
    const auto until = std::chrono::steady_clock::now() + duration;
    char buf[4096];
    while (std::chrono::steady_clock::now() < until) {
      const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
      if (n > 0)
        out.push_back({std::chrono::steady_clock::now(), std::string(buf, static_cast<std::size_t>(n))});
    }
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace bikesim::test
