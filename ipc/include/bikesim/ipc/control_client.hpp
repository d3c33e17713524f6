#pragma once
// Client side of the control socket (bikesimctl, tests): connect, send one request line, read one response line.
#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

class ControlClient {
 public:
  // kMissing: no socket file; kConnectionRefused: the file exists but nobody listens (daemon dead);
  // kPermission: not allowed (not in group bikesim).
  [[nodiscard]] static Result<ControlClient> connect(const std::string& socket_path);

  ControlClient(ControlClient&& other) noexcept;
  ControlClient& operator=(ControlClient&& other) noexcept;
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;
  ~ControlClient();

  // Sends `line` + '\n' as is (no validation: tests send malformed lines with it) and waits for one response line.
  [[nodiscard]] Result<std::string> request_line(const std::string& line,
                                                 std::chrono::milliseconds timeout = std::chrono::seconds(2));
  // request_line(request.dump()) parsed as JSON.
  [[nodiscard]] Result<nlohmann::json> request(const nlohmann::json& request,
                                               std::chrono::milliseconds timeout = std::chrono::seconds(2));

 private:
  ControlClient() = default;
  int fd_ = -1;
  std::string path_;
  std::string pending_;  // bytes received after the last response line
};

}  // namespace bikesim::ipc
